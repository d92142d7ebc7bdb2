// `tdb run`: a study of any kind run into its folder, with one outcome for every kind. The runners write their
// files and return; this is the one place that turns what they return into what a person reads and an exit
// status (cli/main.cc prints it).
#ifndef TDB_CLI_RUN_STUDY_H_
#define TDB_CLI_RUN_STUDY_H_

#include <filesystem>
#include <functional>
#include <string>

#include "cli/study_loader.h"

namespace tdb::cli {

class ProgressBar;

// The exit statuses of `tdb` (the README's "Exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;  // a bug, or a tool the run needs is missing (gnuplot, Chromium)
inline constexpr int kExitBadInput = 2;  // the study, a data file, the command line, an output folder
inline constexpr int kExitRunFailed = 3;  // the run failed; what was computed is written

enum class RunStatus {
  kOk,         // the run ended as asked
  kRejected,   // a library rejected the study as a problem (bad input found only when it ran)
  kFailed,     // a simulation, the optimizer or the fit failed; what was computed is written
};

struct RunOutcome {
  RunStatus status = RunStatus::kOk;
  std::string brief;    // what the run found, a few lines for the terminal
  std::string files;    // what it wrote: "study.yaml, summary.json, ..."
  std::string problem;  // for kRejected and kFailed: what went wrong, one line
};

struct RunStudyOptions {
  int threads = 1;                    // sweeps, optimization scenarios, calibration drops
  ProgressBar* progress = nullptr;    // may be null
  // progress lines a person may follow (an optimization's evaluations, a fit starting); may be empty
  std::function<void(const std::string& line)> say;
};

// Runs `study` into `folder`: creates it, writes the effective study first (an interrupted run can be repeated
// from its folder), then the kind's files. Throws InputError (bad input found while running) and OutputError.
RunOutcome RunStudy(const Study& study, const std::filesystem::path& folder, const RunStudyOptions& options);

// The exit status of an outcome (the README's exit codes): 0 ok, 2 rejected, 3 failed.
int ExitCodeOf(RunStatus status);

}  // namespace tdb::cli

#endif  // TDB_CLI_RUN_STUDY_H_
