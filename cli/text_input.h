// Reading the text a user gives tdb (study files, measured-drop CSVs) so that it cannot hurt: only a regular file
// of a bounded size is read, with a bounded read (never a stream of unknown length: `tdb check /dev/zero` is
// refused at once), and the text must be UTF-8 (a byte that is not is refused at its LINE:COL, before a JSON
// writer meets it). A UTF-8 byte-order mark at the start is accepted and dropped.
#ifndef TDB_CLI_TEXT_INPUT_H_
#define TDB_CLI_TEXT_INPUT_H_

#include <cstdint>
#include <string>
#include <string_view>

namespace tdb::cli {

// The largest study file tdb reads (real ones are a few kB; a sweep's longest list of values well below 1 MiB).
inline constexpr std::uintmax_t kMaxStudyFileBytes = std::uintmax_t{16} << 20;  // 16 MiB
// The largest measured-drop recording (CSV) tdb reads: a few million samples of a dozen channels.
inline constexpr std::uintmax_t kMaxRecordingFileBytes = std::uintmax_t{256} << 20;  // 256 MiB

// The whole of the regular file `path`, at most `max_bytes` long. `what` names the kind of file in the message
// about the limit ("a study file", "a recording"). InputError, one line naming the path:
//   "PATH: cannot open: No such file or directory", "PATH: cannot open: Is a directory",
//   "PATH: not a regular file (a character device); tdb reads a study file only from a regular file",
//   "PATH: is 17 MiB (17825792 bytes); a study file is at most 16 MiB"
std::string ReadBoundedFile(const std::string& path, std::uintmax_t max_bytes, std::string_view what);

// "16 MiB", "256 MiB", "1.5 KiB", "12 bytes": a size as messages show it.
std::string DescribeSize(std::uintmax_t bytes);

// `text` without a UTF-8 byte-order mark at its start.
std::string_view WithoutByteOrderMark(std::string_view text);

// Where `text` stops being UTF-8 (a stray byte, a truncated, overlong or surrogate sequence, a code point beyond
// U+10FFFF): the 0-based byte offset of the sequence's first byte, or npos when it is UTF-8 throughout.
std::size_t FindInvalidUtf8(std::string_view text);

// InputError "SOURCE:LINE:COL: not UTF-8: byte 0xNN (...)" when `text` is not UTF-8; LINE and COL are 1-based,
// COL counted in bytes as the other located messages are.
void CheckUtf8(std::string_view text, const std::string& source);

}  // namespace tdb::cli

#endif  // TDB_CLI_TEXT_INPUT_H_
