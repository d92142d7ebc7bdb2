// The lock of a run's folder (the README's "Robustness"): while `tdb run` writes DIR it holds an advisory lock,
// flock(2) on DIR/.tdb.lock, whose text says who holds it (first line the pid, second the command line). A
// second run into the same DIR sees the lock and is refused before it writes anything. The kernel drops the lock
// when the holder ends, however it ends, so a killed run never leaves a folder locked.
#ifndef TDB_CLI_RUN_LOCK_H_
#define TDB_CLI_RUN_LOCK_H_

#include <filesystem>
#include <optional>
#include <string>
#include <utility>

namespace tdb::cli {

// The name of the lock file in a run's folder.
inline constexpr const char* kLockFileName = ".tdb.lock";

// Who holds a folder's lock, as its lock file says.
struct LockHolder {
  std::string pid;           // "" when the holder has not written it yet
  std::string command_line;  // "" when unknown
};

class FolderLock {
 public:
  // Takes the lock of `folder` (which must exist) and writes this process's pid and `command_line` into it.
  // Returns nullopt with `*holder` filled when another process holds it. Throws OutputError when the lock file
  // cannot be made.
  static std::optional<FolderLock> Take(const std::filesystem::path& folder, const std::string& command_line,
                                        LockHolder* holder);

  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();  // removes the lock file, then drops the lock

 private:
  FolderLock(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  void Release();

  std::filesystem::path path_;
  int fd_ = -1;
};

// "DIR is being written by another tdb run (pid N: COMMAND); wait for it or use another -o"
std::string FolderLockedMessage(const std::filesystem::path& folder, const LockHolder& holder);

}  // namespace tdb::cli

#endif  // TDB_CLI_RUN_LOCK_H_
