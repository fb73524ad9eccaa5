#pragma once
// Folders that commands write their results into (a training run, an evaluation's report): one
// writer at a time, no debris of killed processes, and nothing changed by a command that fails.
#include <memory>
#include <string>

namespace sixpack::core {

// ROOT/NAME; an Error naming `key` unless NAME is a relative path whose parts are none of "", "."
// and ".." (an empty NAME would write into ROOT itself).
std::string run_directory(const std::string& root, const std::string& name, const std::string& key);

// An exclusive flock on DIR/.lock (created if missing; DIR must exist), held until destruction or
// the process's end, whichever comes first: the kernel drops it when a killed process dies. An
// Error naming DIR when another process holds it. The file stays empty: a command that fails
// changes nothing.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// A command's output folder, made if missing and locked (DirectoryLock) for the object's life.
// Unless keep() is called, a folder it made is removed again on destruction: a command that fails
// leaves no new folder behind.
class RunFolder {
 public:
  explicit RunFolder(const std::string& dir);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  void keep() { kept_ = true; }

 private:
  std::string dir_;
  bool made_ = false, kept_ = false;
  std::unique_ptr<DirectoryLock> lock_;
};

// Removes, anywhere under DIR, the temporary files and folders (core::temp_name_pid) of processes
// that are no longer running: what a kill -9 during a write leaves behind. Returns how many.
int remove_stale_temps(const std::string& dir);

// Output staged in a temporary folder inside DIR and moved into DIR by commit(), so that a
// command failing half-way changes nothing that was there before. Uncommitted, it is removed.
class StagedOutput {
 public:
  explicit StagedOutput(const std::string& dir);  // DIR must exist
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  // Where the command writes, with the names the files are to have in DIR.
  const std::string& path() const { return staging_; }
  // Moves each entry of path() into DIR, replacing the entry of that name (a folder as a whole).
  void commit();

 private:
  std::string dir_, staging_;
  bool committed_ = false;
};

}  // namespace sixpack::core
