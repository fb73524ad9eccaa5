#include "core/io.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/errors.h"

namespace sixpack::core {

namespace fs = std::filesystem;

namespace {
void fsync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;  // best effort: some filesystems refuse opening directories
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

std::string temp_path(const std::string& target) {
  std::random_device rd;
  return target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(rd());
}

bool temp_name_pid(const std::string& name, int& pid) {
  const size_t tmp = name.rfind(".tmp.");
  if (tmp == std::string::npos) return false;
  const char* begin = name.data() + tmp + 5;
  const char* end = name.data() + name.size();
  const auto [dot, error] = std::from_chars(begin, end, pid);
  if (error != std::errc() || dot == begin || dot == end || *dot != '.' || dot + 1 == end)
    return false;
  return std::all_of(dot + 1, end, [](char c) { return c >= '0' && c <= '9'; });
}

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string tmp = temp_path(target.string());
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      check(out.good(), "{}: cannot open for writing: {}", tmp, std::strerror(errno));
      write(out);
      out.flush();
      check(out.good(), "{}: write failed: {}", tmp, std::strerror(errno));
    }
    fsync_path(tmp, O_RDONLY);
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  fsync_path(target.has_parent_path() ? target.parent_path() : fs::path("."),
             O_RDONLY | O_DIRECTORY);
}

void write_text_atomic(const std::string& path, const std::string& text) {
  write_file_atomic(path, [&](std::ostream& out) { out << text; });
}

void write_bytes_atomic(const std::string& path, const std::vector<uint8_t>& bytes) {
  write_file_atomic(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  });
}

std::vector<double> parse_numbers(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::vector<double> numbers;
  std::string token;
  while (in >> token) {
    size_t used = 0;
    try {
      numbers.push_back(std::stod(token, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    check(used == token.size() && used > 0, "{}: '{}' is not a number", where, token);
  }
  return numbers;
}

std::string fnv1a_hex(const std::string& text) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis and prime
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::string read_text(const std::string& path, uint64_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  check(in.good(), "{}: cannot open: {}", path,
        fs::exists(path) ? std::strerror(errno) : "no such file");
  // An ifstream opens a directory and reads it as empty.
  check(!fs::is_directory(path), "{}: is a directory, expected a file", path);
  std::error_code error;
  const uintmax_t size = fs::file_size(path, error);
  check(error || size <= max_bytes, "{}: {} bytes, more than the {} this file may have", path, size,
        max_bytes);
  std::string text;
  for (std::array<char, 65536> buffer{};
       in.read(buffer.data(), buffer.size()) || in.gcount() > 0;) {
    text.append(buffer.data(), static_cast<size_t>(in.gcount()));
    // A pipe or device has no size up front.
    check(text.size() <= max_bytes, "{}: more than the {} bytes this file may have", path,
          max_bytes);
  }
  check(!in.bad(), "{}: read failed: {}", path, std::strerror(errno));
  return text;
}

std::vector<uint8_t> read_bytes(const std::string& path, uint64_t max_bytes) {
  const std::string text = read_text(path, max_bytes);
  return {text.begin(), text.end()};
}

}  // namespace sixpack::core
