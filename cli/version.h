// What `tdb --version` and summary.json report: the project version and the git revision of the build.
#ifndef TDB_CLI_VERSION_H_
#define TDB_CLI_VERSION_H_

#include <string>

namespace tdb::cli {

const char* ToolVersion();   // e.g. "0.1.0"
const char* GitRevision();   // e.g. "abc123def456", "-dirty" appended for uncommitted changes, or "unknown"
std::string VersionLine();   // "tdb 0.1.0 (git abc123def456)"

// The provenance a report gives: the command line of this process (main records it first thing) and the time
// the run started, "YYYY-MM-DD HH:MM:SS UTC".
void RecordCommandLine(int argc, const char* const* argv);
const std::string& CommandLine();  // "" when main did not record one (tests calling the library)
const std::string& RunStartDate();

}  // namespace tdb::cli

#endif  // TDB_CLI_VERSION_H_
