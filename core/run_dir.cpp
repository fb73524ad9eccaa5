#include "core/run_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <vector>

#include "core/errors.h"
#include "core/io.h"

namespace sixpack::core {

namespace fs = std::filesystem;

std::string run_directory(const std::string& root, const std::string& name,
                          const std::string& key) {
  const fs::path path(name);
  const bool parts_ok = std::none_of(path.begin(), path.end(), [](const fs::path& part) {
    return part.empty() || part == "." || part == "..";
  });
  check(!name.empty() && path.is_relative() && parts_ok,
        "{}: expected a folder name under {} (parts other than '', '.' and '..'), got '{}'", key,
        root, name);
  return (fs::path(root) / path).string();
}

namespace {

bool process_running(int pid) { return pid == ::getpid() || ::kill(pid, 0) == 0 || errno == EPERM; }

}  // namespace

DirectoryLock::DirectoryLock(const std::string& dir) {
  const std::string path = (fs::path(dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0644);
  check(fd_ >= 0, "{}: cannot open the lock file {}: {}", dir, path, std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int error = errno;
  ::close(fd_);
  check(error != EWOULDBLOCK,
        "{}: another sixpack process is writing here (it holds {}); wait for it to end or write "
        "elsewhere",
        dir, path);
  fail("{}: cannot lock {}: {}", dir, path, std::strerror(error));
}

DirectoryLock::~DirectoryLock() { ::close(fd_); }

// A lock refused leaves the folder to whoever holds it, even one made here a moment after theirs.
RunFolder::RunFolder(const std::string& dir)
    : dir_(dir), made_(fs::create_directories(dir)), lock_(std::make_unique<DirectoryLock>(dir)) {}

RunFolder::~RunFolder() {
  std::error_code ignored;
  if (made_ && !kept_) fs::remove_all(dir_, ignored);
}

int remove_stale_temps(const std::string& dir) {
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    int pid = 0;
    if (!temp_name_pid(it->path().filename().string(), pid) || process_running(pid)) continue;
    stale.push_back(it->path());
    if (it->is_directory()) it.disable_recursion_pending();
  }
  for (const auto& path : stale) fs::remove_all(path);
  return static_cast<int>(stale.size());
}

StagedOutput::StagedOutput(const std::string& dir)
    : dir_(dir), staging_(temp_path((fs::path(dir) / ".staged").string())) {
  fs::create_directory(staging_);
}

StagedOutput::~StagedOutput() {
  std::error_code ignored;
  if (!committed_) fs::remove_all(staging_, ignored);
}

void StagedOutput::commit() {
  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(staging_)) entries.push_back(entry.path());
  for (const auto& entry : entries) {
    const fs::path target = fs::path(dir_) / entry.filename();
    if (fs::is_directory(fs::symlink_status(target))) {
      // A folder cannot be renamed over a full one: the old one goes aside first.
      const fs::path old = temp_path(target.string());
      fs::rename(target, old);
      fs::rename(entry, target);
      fs::remove_all(old);
    } else {
      fs::rename(entry, target);
    }
  }
  fs::remove(staging_);
  committed_ = true;
}

}  // namespace sixpack::core
