#include "cli/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <utility>

#include "cli/atomic_file.h"

namespace tdb::cli {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, int error) {
  throw OutputError(path.string() + ": cannot write: " + std::strerror(error));
}

std::string ReadAll(int fd) {
  std::string text;
  char buffer[4096];
  for (off_t offset = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    offset += n;
    if (text.size() > 65536) break;
  }
  return text;
}

LockHolder ParseHolder(const std::string& text) {
  LockHolder holder;
  const std::size_t end = text.find('\n');
  if (end == std::string::npos) return holder;  // not written in full yet
  holder.pid = text.substr(0, end);
  std::string rest = text.substr(end + 1);
  while (!rest.empty() && rest.back() == '\n') rest.pop_back();
  holder.command_line = rest;
  return holder;
}

}  // namespace

std::optional<FolderLock> FolderLock::Take(const std::filesystem::path& folder, const std::string& command_line,
                                           LockHolder* holder) {
  const std::filesystem::path path = folder / kLockFileName;
  for (;;) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) Fail(path, errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      if (error != EWOULDBLOCK) {
        ::close(fd);
        Fail(path, error);
      }
      // the holder writes who it is just after it took the lock: give it a moment
      *holder = ParseHolder(ReadAll(fd));
      for (int i = 0; i < 50 && holder->pid.empty(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        *holder = ParseHolder(ReadAll(fd));
      }
      ::close(fd);
      return std::nullopt;
    }
    // the holder before us removes the file before it drops the lock: a lock on a removed file is no lock
    struct stat opened {}, named {};
    if (::fstat(fd, &opened) == 0 && ::stat(path.c_str(), &named) == 0 && opened.st_dev == named.st_dev &&
        opened.st_ino == named.st_ino) {
      const std::string text = std::to_string(::getpid()) + "\n" + command_line + "\n";
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
        const int error = errno;
        ::unlink(path.c_str());
        ::close(fd);
        Fail(path, error);
      }
      return FolderLock(path, fd);
    }
    ::close(fd);
  }
}

FolderLock::FolderLock(FolderLock&& other) noexcept : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    Release();
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

FolderLock::~FolderLock() { Release(); }

void FolderLock::Release() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // still holding the lock: a run waiting for it sees the file gone and makes a new one
  ::close(fd_);
  fd_ = -1;
}

std::string FolderLockedMessage(const std::filesystem::path& folder, const LockHolder& holder) {
  std::string who = holder.pid.empty() ? "pid unknown" : "pid " + holder.pid;
  if (!holder.command_line.empty()) who += ": " + holder.command_line;
  return folder.string() + " is being written by another tdb run (" + who + "); wait for it or use another -o";
}

}  // namespace tdb::cli
