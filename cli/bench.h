// `tdb bench`: the performance benchmark. Runs one drop study several times and summarizes wall time per
// simulated second, solver work and the headline metrics as medians, so a change in speed or in results shows
// up in one command. The caller loops over RunBenchOnce (and may print progress between runs). With
// --waterfall: the paper's waterfall sweep on 1 and on 2 threads, the wall time of each and the speed-up; with
// --rundown: a whole drop to its end beside the 1 s drop.
#ifndef TDB_CLI_BENCH_H_
#define TDB_CLI_BENCH_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "cli/study_loader.h"
#include "core/metrics.h"
#include "core/sensitivity_probe.h"

namespace tdb::cli {

struct BenchRun {
  bool ok = false;
  std::string message;     // why the run failed, when it did
  double wall_time_s = 0;  // [s] around Simulate, model set-up included
  double simulated_time_s = 0;  // [s] the last time integrated
  std::string end;         // how it ended: DropEndName ("standstill", ...) when ok, else the status name
  std::string end_description;  // the result's one line on it ("standstill at 2712 s"), may be empty
  DropMetrics metrics;
};

// The embedded paper_3000rpm drop, or the study in `path`.
Study DropBenchStudy(const std::string& path);

// The study with `duration` [s] simulated; throws InputError when the options no longer hold together
// (e.g. a duration shorter than the output interval).
Study BenchStudy(Study study, double duration);

BenchRun RunBenchOnce(const Study& study);

// The table of medians, minima and maxima over the runs.
std::string BenchTable(const Study& study, const std::vector<BenchRun>& runs);

// A rigid-rotor study (rotor.configuration = rigid_rotor) is timed beside itself as the single-plane model (its
// upper TDB alone), alternating in the same call (issue 18: at most 2x): that study, and the ratio of the medians
// of wall time per simulated second.
Study SinglePlaneOf(const Study& study);
std::string RigidRotorBenchRatio(const std::vector<BenchRun>& rigid, const std::vector<BenchRun>& single);

// `tdb bench --waterfall`: a sweep study (the paper's waterfall, embedded) run as `tdb run` runs it, each time
// into a fresh temporary folder so that every case is computed and every file written.
struct WaterfallBenchRun {
  int threads = 1;
  bool ok = false;
  std::string message;
  double wall_time_s = 0;    // [s] the whole sweep: cases, extra drops, files
  double case_time_s = 0;    // [s] the sum of the cases' own simulation wall times (the work to share out)
  std::size_t extra_drops = 0, extra_unused = 0;
  std::string summary;       // summary.json with the wall times taken out, to compare runs
};

// The embedded paper_waterfall study, or the sweep study in `path`; throws InputError when it is not a sweep.
Study WaterfallBenchStudy(const std::string& path);

WaterfallBenchRun RunWaterfallBenchOnce(const Study& study, int threads);

// Medians of each thread count, their ratio, and whether the results are the same on both.
std::string WaterfallBenchTable(const Study& study, const std::vector<WaterfallBenchRun>& serial,
                                const std::vector<WaterfallBenchRun>& parallel);

// `tdb bench --optimize`: an optimize study (the embedded default design optimization) run as `tdb run` runs it,
// each time into a fresh temporary folder so that every design is simulated (nothing replayed).
struct OptimizeBenchRun {
  bool ok = false;
  std::string status;        // "converged", "budget_exhausted", ...
  std::string message;
  double wall_time_s = 0;    // [s] the whole run: evaluations, files, the optimum's traces
  double optimizer_time_s = 0;  // [s] the optimization alone (summary.json's wall_time_s)
  int evaluations = 0;       // designs
  int simulations = 0;       // drops
  double objective = 0;      // at the optimum
  std::string optimum;       // the optimum's design variables, for comparing runs
};

// The embedded default study, or the optimize study in `path`; throws InputError for another kind.
Study OptimizeBenchStudy(const std::string& path);

OptimizeBenchRun RunOptimizeBenchOnce(const Study& study, int threads);

// Medians of wall time to converge, evaluations per second and drops per second, and whether every run found
// the same optimum.
std::string OptimizeBenchTable(const Study& study, const std::vector<OptimizeBenchRun>& runs, int threads);

// `tdb bench --rundown`: a whole drop to its end (standstill, a speed, runaway or the time limit, as the study
// says), timed beside the 1 s drop of `tdb bench` in the same call (the two alternate, so that both see the same
// machine). The embedded studies/soft_support_6000rpm_rundown.yaml, or the simulate study in `path`; throws
// InputError for another kind, or when no study was embedded at build time and no path is given.
Study RundownBenchStudy(const std::string& path);

// Medians of the run-down's wall time, simulated time and wall time per simulated second, how it ended, and the
// 1 s drop's wall time per simulated second from the same call.
std::string RundownBenchTable(const Study& rundown_study, const std::vector<BenchRun>& rundowns,
                              const Study& drop_study, const std::vector<BenchRun>& drops);

// `tdb bench --gradient`: whether gradients of the design problem are worth their cost (issue 16 item 5). At a
// design of an optimize study (the embedded default study, or FILE; its initial design, or `at` in scaled box
// coordinates): every scenario's smooth metrics differentiated by central differences at each step (2 n drops per
// step and scenario), and by the forward sensitivities of core/sensitivity_probe.h, with the cost of each.
struct GradientBenchSettings {
  std::vector<double> steps = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};  // [scaled] central-difference steps
  std::optional<double> tolerance;  // simulation.relative_tolerance; empty: the study's
  std::optional<double> duration;   // [s] simulation.duration; empty: the study's
  std::vector<double> at;           // [scaled] the design; empty: the study's initial design
  bool differences = true;          // measure the central differences
  bool sensitivities = true;        // measure the forward sensitivities
  SensitivityProbeOptions probe;
  int threads = 2;                  // for the central differences' drops
};

// The embedded default study, or the optimize study in `path`; throws InputError for another kind.
Study GradientBenchStudy(const std::string& path);

// Runs the measurement and returns its tables (one per scenario and metric: the variables against the steps, the
// sensitivities' value and its relative difference to each step; the cost; the sensitivities' growth).
std::string GradientBench(const Study& study, const GradientBenchSettings& settings);

// `tdb bench --jacobian` (issue 17 item 3): at the initial values of a calibrate study (studies/
// paper_calibration.yaml from the working folder, or FILE), the residual Jacobian from the forward sensitivities
// against central differences at `steps` and their Richardson extrapolations, all at `tolerance`
// (calibration/jacobian_check.h); then, at the study's own tolerance, the fit by each calibrate.jacobian method
// (single start, no profiles, posterior or validation) `repeat` times, alternating, with the median wall times.
struct JacobianBenchSettings {
  std::vector<double> steps = {0.02, 0.01, 0.005, 0.0025};  // [fitted coordinate] descending
  double tolerance = 1e-10;  // [-] of the Jacobian comparison
  bool fits = true;          // time the fits
  int repeat = 1;            // fits per method
  int threads = 2;
};

// The calibrate study in `path` (empty: studies/paper_calibration.yaml); throws InputError for another kind or
// when the default is not in the working folder.
Study JacobianBenchStudy(const std::string& path);

// Runs both measurements and returns their tables.
std::string JacobianBench(const Study& study, const JacobianBenchSettings& settings);

// A summary.json text with every "wall_time_s" set to null: what must not differ between two runs.
std::string WithoutWallTimes(const std::string& summary_json);

}  // namespace tdb::cli

#endif  // TDB_CLI_BENCH_H_
