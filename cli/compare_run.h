// `tdb compare DIR_A DIR_B [...] [-o OUT] [--force]`: finished runs side by side (study/compare.h works out what
// differs). This reads the run folders, decides what of each is compared, writes OUT/compare.json and gives the
// table the terminal prints; report/compare.cc draws OUT/report.html from the same Comparison.
//
// What of a folder is compared (README "Comparing runs"):
// - a simulate run: its drop (summary.json, study.yaml, timeseries.csv);
// - an optimize run given alone: its baseline against its optimum, in each scenario (one group per scenario);
// - an optimize run among other folders: its optimum, in each scenario. When every folder is an optimize run the
//   optima are compared per scenario (one group per scenario name); with simulate runs among them, every drop is
//   in one group;
// - a sweep or a calibration is refused with what to compare instead (a sweep's cases/NNN/ are simulate runs).
#ifndef TDB_CLI_COMPARE_RUN_H_
#define TDB_CLI_COMPARE_RUN_H_

#include <filesystem>
#include <string>
#include <vector>

#include "cli/study_loader.h"
#include "study/compare.h"

namespace tdb::cli {

// One folder given to `tdb compare`.
struct ComparedRun {
  std::filesystem::path folder;  // as given
  std::string kind;              // "simulate" or "optimize"
  std::string study;             // the study's name
  std::string status;            // summary.json "status": "ok", "failed", "interrupted"
  std::string compared;          // what of it is compared: "its drop", "its optimum in each scenario", ...
};

struct Comparison {
  std::vector<ComparedRun> runs;
  std::vector<study::GroupComparison> groups;  // >= 1, each of >= 2 drops
  std::vector<std::string> notes;              // what a reader must know: a scenario only one run has, ...
};

// Reads the folders and compares them. Throws InputError naming the folder or file for what cannot be compared: a
// folder that does not exist, one without summary.json or study.yaml (no finished run), a sweep or calibration,
// an optimization without an optimum, a single simulate run (compared with nothing).
Comparison CompareRuns(const std::vector<std::filesystem::path>& folders);

// Why `out` may not take the comparison of `inputs`, or "" when it may: it is a file; it is one of the compared
// run folders (its report.html would be replaced: refused even with --force); without `force`, it holds a run
// (study.yaml) or the comparison of other folders (compare.json).
std::string CompareOutputProblem(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs,
                                 bool force);

// OUT/compare.json: the runs, and per group its drops, the inputs that differ (empty: all equal), every metric
// (SI, shown, difference, percent) and every verdict side by side. Numbers NaN as null.
std::string ComparisonJson(const Comparison& comparison);

// The terminal's table: per group the inputs that differ, the metrics that differ (value, difference and % of
// each drop against the first, in engineering units) and the verdicts side by side.
std::string ComparisonTable(const Comparison& comparison);

}  // namespace tdb::cli

#endif  // TDB_CLI_COMPARE_RUN_H_
