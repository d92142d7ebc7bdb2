#include "cli/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace tdb::cli {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const char* what, int error) {
  throw OutputError(path.string() + ": " + what + ": " + std::strerror(error));
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  // same folder, so the rename never crosses a file system; the pid keeps parallel runs apart
  std::filesystem::path temporary = path;
  temporary.replace_filename("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()));
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, "cannot write", errno);
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      ::unlink(temporary.c_str());
      Fail(path, "cannot write", error);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  // complete in the file before the rename: a killed run leaves the old file or the new one, never a part.
  // No fsync: the contract is about killed runs, and a sweep writes ~80 files, where an fsync each cost more
  // than the simulations (a power cut may still leave a file empty; rerunning the study recomputes it).
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    Fail(path, "cannot write", error);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    Fail(path, "cannot write", error);
  }
}

void CreateFolder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw OutputError(folder.string() + ": cannot create the folder: " + error.message());
  if (!std::filesystem::is_directory(folder, error))
    throw OutputError(folder.string() + ": cannot create the folder: it exists and is not a folder");
}

}  // namespace tdb::cli
