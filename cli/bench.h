// `tdb bench`: the performance benchmark. Runs one drop study several times and summarizes wall time per
// simulated second, solver work and the headline metrics as medians, so a change in speed or in results shows
// up in one command. The caller loops over RunBenchOnce (and may print progress between runs).
#ifndef TDB_CLI_BENCH_H_
#define TDB_CLI_BENCH_H_

#include <string>
#include <vector>

#include "cli/study_loader.h"
#include "core/metrics.h"

namespace tdb::cli {

struct BenchRun {
  bool ok = false;
  std::string message;     // why the run failed, when it did
  double wall_time_s = 0;  // [s] around Simulate, model set-up included
  DropMetrics metrics;
};

// The study with `duration` [s] simulated; throws InputError when the options no longer hold together
// (e.g. a duration shorter than the output interval).
Study BenchStudy(Study study, double duration);

BenchRun RunBenchOnce(const Study& study);

// The table of medians, minima and maxima over the runs.
std::string BenchTable(const Study& study, const std::vector<BenchRun>& runs);

}  // namespace tdb::cli

#endif  // TDB_CLI_BENCH_H_
