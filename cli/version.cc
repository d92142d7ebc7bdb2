#include "cli/version.h"

// set for this file only (cli/CMakeLists.txt), so a new revision recompiles one file
#ifndef TDB_VERSION
#error "TDB_VERSION must be defined by the build"
#endif
#ifndef TDB_GIT_REVISION
#error "TDB_GIT_REVISION must be defined by the build"
#endif

namespace tdb::cli {

const char* ToolVersion() { return TDB_VERSION; }
const char* GitRevision() { return TDB_GIT_REVISION; }
std::string VersionLine() { return std::string("tdb ") + TDB_VERSION + " (git " + TDB_GIT_REVISION + ")"; }

}  // namespace tdb::cli
