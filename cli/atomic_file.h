// Writing result files so that a killed run never leaves a half-written one (the README's "What a run writes"): the content goes
// to a temporary file in the same folder, which is then renamed over the target, which POSIX
// makes atomic.
#ifndef TDB_CLI_ATOMIC_FILE_H_
#define TDB_CLI_ATOMIC_FILE_H_

#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace tdb::cli {

// A file or folder that could not be written; the message names it and says why.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputError; on failure the target is untouched and no temporary file is left behind.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// Creates `folder` and its parents when missing; throws OutputError.
void CreateFolder(const std::filesystem::path& folder);

}  // namespace tdb::cli

#endif  // TDB_CLI_ATOMIC_FILE_H_
