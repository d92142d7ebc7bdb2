// What `tdb --version` and summary.json report: the project version and the git revision of the build.
#ifndef TDB_CLI_VERSION_H_
#define TDB_CLI_VERSION_H_

#include <string>

namespace tdb::cli {

const char* ToolVersion();   // e.g. "0.1.0"
const char* GitRevision();   // e.g. "abc123def456", "-dirty" appended for uncommitted changes, or "unknown"
std::string VersionLine();   // "tdb 0.1.0 (git abc123def456)"

}  // namespace tdb::cli

#endif  // TDB_CLI_VERSION_H_
