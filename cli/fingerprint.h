// What identifies the inputs of a stored result: a sweep's finished drop (case.json) and an optimization's
// evaluations (evaluations.csv) are reused only while the fingerprint of their effective study is unchanged.
#ifndef TDB_CLI_FINGERPRINT_H_
#define TDB_CLI_FINGERPRINT_H_

#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace tdb::cli {

// FNV-1a, 64 bits, as 16 hex digits.
inline std::string Fingerprint(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace tdb::cli

#endif  // TDB_CLI_FINGERPRINT_H_
