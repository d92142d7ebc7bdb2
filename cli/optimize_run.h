// `tdb run` of a study of kind optimize: the DesignProblem of the study, the optimization through
// optim::OptimizeDesign, and what it writes in DIR: evaluations.csv (a plain CSV, one header row of
// `name [unit]` and a row per design, rewritten atomically after every evaluation), evaluations.meta.json (its
// legend and the study hash, the fingerprint of the effective study without the optimizer settings: a rerun
// with the same -o replays evaluations.csv, and refuses to when the study changed), summary.json and best.yaml.
#ifndef TDB_CLI_OPTIMIZE_RUN_H_
#define TDB_CLI_OPTIMIZE_RUN_H_

#include <filesystem>
#include <functional>
#include <string>

#include "cli/study_loader.h"
#include "optim/design_problem.h"
#include "optim/optimizer.h"
#include "study/verdicts.h"

namespace tdb::cli {

struct OptimizeRunOptions {
  int threads = 0;  // <= 0: all cores
  // progress lines for a person to follow (cli/progress_bar.h OptimizationProgress: designs so far, the best
  // feasible one, how the latest went; at most about one a second); may be empty
  std::function<void(const std::string& line)> on_evaluation;
};

struct OptimizeRunOutcome {
  bool ok = true;      // the optimizer ran to its end (a budget or a tolerance)
  std::string message;  // why not
  std::string brief;   // what improved, for a person
  // the worst of the optimization's verdicts and of the optimum's drops (summary.json "verdict")
  study::VerdictState verdict = study::VerdictState::kNotJudged;
};

// Runs the optimization into `folder` (created, study.yaml written by the caller). Throws InputError (a resume of
// a changed study) and OutputError.
OptimizeRunOutcome RunOptimize(const Study& study, const std::filesystem::path& folder,
                               const OptimizeRunOptions& options);

}  // namespace tdb::cli

#endif  // TDB_CLI_OPTIMIZE_RUN_H_
