#include "cli/text_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "cli/input_error.h"

namespace tdb::cli {
namespace {

// closes the descriptor however the read ends
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

const char* FileTypeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

[[noreturn]] void TooLarge(const std::string& path, std::uintmax_t size, bool at_least, std::uintmax_t max_bytes,
                           std::string_view what) {
  throw InputError(fmt::format("{}: is {}{} ({} bytes); {} is at most {}", path, at_least ? "more than " : "",
                               DescribeSize(size), size, what, DescribeSize(max_bytes)));
}

}  // namespace

std::string DescribeSize(std::uintmax_t bytes) {
  if (bytes < 1024) return fmt::format("{} bytes", bytes);
  const char* const units[] = {"KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes) / 1024;
  int unit = 0;
  while (value >= 1024 && unit < 3) value /= 1024, ++unit;
  if (value == static_cast<double>(static_cast<std::uintmax_t>(value))) return fmt::format("{} {}", value, units[unit]);
  return fmt::format("{:.1f} {}", value, units[unit]);
}

std::string ReadBoundedFile(const std::string& path, std::uintmax_t max_bytes, std::string_view what) {
  // O_NONBLOCK: opening a pipe must not wait for a writer (it is refused right after); no effect on a file
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) {
    if (errno == EISDIR) throw InputError(path + ": cannot open: Is a directory");
    throw InputError(path + ": cannot open: " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw InputError(path + ": cannot open: Is a directory");
  if (!S_ISREG(info.st_mode))
    throw InputError(fmt::format("{}: not a regular file ({}); tdb reads {} only from a regular file", path,
                                 FileTypeName(info.st_mode), what));
  const auto size = static_cast<std::uintmax_t>(info.st_size);
  if (size > max_bytes) TooLarge(path, size, false, max_bytes, what);
  // a bounded read: at most one byte beyond the limit, however the file changes meanwhile
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  std::size_t have = 0;
  for (;;) {
    if (have == text.size()) {
      if (text.size() > max_bytes) TooLarge(path, max_bytes, true, max_bytes, what);
      text.resize(static_cast<std::size_t>(std::min<std::uintmax_t>(max_bytes + 1, text.size() + 65536)));
    }
    const ssize_t n = ::read(file.fd, text.data() + have, text.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot read: " + std::strerror(errno));
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  text.resize(have);
  if (have > max_bytes) TooLarge(path, max_bytes, true, max_bytes, what);
  return text;
}

std::string_view WithoutByteOrderMark(std::string_view text) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

std::size_t FindInvalidUtf8(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char lead = byte(i);
    if (lead < 0x80) {
      ++i;
      continue;
    }
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;  // the range of the second byte (Unicode, table 3-7)
    if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;   // no overlong forms
      if (lead == 0xED) high = 0x9F;  // no surrogates
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;   // no overlong forms
      if (lead == 0xF4) high = 0x8F;  // nothing beyond U+10FFFF
    } else {
      return i;  // a continuation byte without a lead, C0, C1, F5..FF
    }
    if (i + length > text.size()) return i;
    if (byte(i + 1) < low || byte(i + 1) > high) return i;
    for (std::size_t k = 2; k < length; ++k)
      if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return i;
    i += length;
  }
  return std::string_view::npos;
}

void CheckUtf8(std::string_view text, const std::string& source) {
  auto where = [&](std::size_t bad) {
    int line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < bad; ++i)
      if (text[i] == '\n') ++line, line_start = i + 1;
    return fmt::format("{}:{}:{}", source, line, bad - line_start + 1);
  };
  const std::size_t bad = FindInvalidUtf8(text);
  if (bad != std::string_view::npos)
    throw InputError(fmt::format("{}: not UTF-8: byte 0x{:02X}; tdb reads UTF-8 text (save the file as UTF-8)",
                                 where(bad), static_cast<unsigned char>(text[bad])));
  // valid UTF-8 but not text: a NUL or another control character (tab, line feed and carriage return aside) has
  // no place in a study or a recording, and one written back into a file would not read the same
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F)
      throw InputError(fmt::format("{}: a control character (byte 0x{:02X}), not text; remove it", where(i), c));
  }
}

}  // namespace tdb::cli
