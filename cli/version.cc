#include "cli/version.h"

#include <chrono>
#include <ctime>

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

namespace {
std::string& CommandLineStore() {
  static std::string line;
  return line;
}
}  // namespace

void RecordCommandLine(int argc, const char* const* argv) {
  std::string& line = CommandLineStore();
  line.clear();
  for (int i = 0; i < argc; ++i) {
    const std::string word = argv[i];
    const bool plain = !word.empty() && word.find_first_of(" \t\"'$`\\") == std::string::npos;
    line += (i ? " " : "") + (plain ? word : "'" + word + "'");
  }
  RunStartDate();  // fixes the start time now
}

const std::string& CommandLine() { return CommandLineStore(); }

const std::string& RunStartDate() {
  static const std::string date = [] {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char text[64];
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    return std::string(text);
  }();
  return date;
}

}  // namespace tdb::cli
