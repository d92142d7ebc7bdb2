// `kind: sweep`: a grid of drops over one or two model keys, run in parallel, and what a designer reads off it
// along the drop speed: the limit speed (synchronous whirl -> sub-synchronous whip, refined by bisection with
// extra drops), the waterfall (the full orbit spectrum of each drop, the paper's Figure 7) and the peak force and
// heating trends (Figure 8).
//
// What a sweep writes in DIR (INTERFACE.md): study.yaml (by the caller), then per case cases/NNN/ with the
// case's study.yaml (a simulate study: `tdb run DIR/cases/NNN/study.yaml` repeats it), summary.json and
// timeseries.csv as a simulate run writes them, and case.json, the case record (fingerprint of the case's
// study.yaml, overrides, status, metrics, the whole orbit spectrum), written last: its presence says the case is
// complete, and a rerun reuses it when the case's study text is unchanged. The extra drops of the limit-speed
// search go to refinement/NNN/ (refinement/LLL/NNN/ for line LLL of a 2-D grid) the same way. DIR/summary.json
// is built from the records alone, so a rerun that reuses finished cases writes the same summary.
#ifndef TDB_CLI_SWEEP_H_
#define TDB_CLI_SWEEP_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli/study_loader.h"

namespace tdb::cli {

class ProgressBar;

using Overrides = std::vector<std::pair<std::string, double>>;  // (model key, SI value) in parameter order

// One case of a sweep: the base study with the case's values.
struct SweepCase {
  std::size_t index = 0;  // grid order: the first parameter varies slowest
  Overrides overrides;
  Study study;  // kind simulate, named <sweep name>_case_NNN
};

// The cases of a sweep study in grid order.
std::vector<SweepCase> SweepCases(const Study& sweep);

// The cases with one value of the other key of a 2-D grid (or all cases of a 1-D grid), by increasing drop
// speed: the lines along which the limit speed is searched and the waterfall drawn. None when the drop speed
// is not swept.
struct DropSpeedLine {
  std::optional<std::pair<std::string, double>> fixed;  // the other key and its value (2-D only)
  std::vector<std::size_t> cases;                       // indices into `cases`
};
std::vector<DropSpeedLine> DropSpeedLines(const Study& sweep, const std::vector<SweepCase>& cases);

// One drop of a sweep study: the base case with `overrides` applied, as a simulate study.
Study DropStudy(const Study& sweep, const Overrides& overrides, const std::string& name,
                const std::string& description);

// "000", "001", ... (at least three digits, more when the count needs them).
std::string CaseFolderName(std::size_t index, std::size_t count);

// FNV-1a, 64 bits, as 16 hex digits: the fingerprint of a case's inputs in its record.
std::string Fingerprint(std::string_view text);

struct SweepRunOptions {
  int threads = 1;                     // worker threads; each runs one drop (one SUNDIALS context) at a time
  ProgressBar* progress = nullptr;     // may be null
};

struct SweepRunOutcome {
  bool ok = true;        // every case and extra drop ran to its end (exit 3 otherwise)
  std::string message;   // summary.json "message": which drops failed
  std::size_t cases = 0, cases_computed = 0, cases_reused = 0, cases_failed = 0;
  std::size_t extra_drops = 0, extra_computed = 0, extra_reused = 0, extra_failed = 0;
  std::size_t extra_unused = 0;  // extra drops computed ahead on idle threads and not needed by the bisection
  std::string summary_json;      // what DIR/summary.json holds
  std::string brief;             // a few lines for the terminal: counts, limit speed(s)
};

// Runs the sweep into `folder` (which the caller created and wrote study.yaml to), reusing every finished case
// whose record matches its inputs, and writes DIR/summary.json last. Throws OutputError.
SweepRunOutcome RunSweep(const Study& study, const std::filesystem::path& folder, const SweepRunOptions& options);

}  // namespace tdb::cli

#endif  // TDB_CLI_SWEEP_H_
