#include "cli/bench.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "cli/version.h"
#include "core/simulation.h"

namespace tdb::cli {
namespace {

struct Spread {
  double median = 0, min = 0, max = 0;
};

Spread SpreadOf(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const double median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  return {median, values.front(), values.back()};
}

}  // namespace

Study BenchStudy(Study study, double duration) {
  study.parameters.options.duration = duration;
  if (auto problem = FindProblem(study.parameters.options))
    throw InputError(fmt::format("--duration {}: {}: {}", duration, problem->key, problem->message));
  return study;
}

BenchRun RunBenchOnce(const Study& study) {
  const ModelParameters model = ResolveDerivedDefaults(study.parameters.model);
  const auto start = std::chrono::steady_clock::now();
  const SimulationResult result = Simulate(model, study.parameters.options);
  const auto stop = std::chrono::steady_clock::now();
  BenchRun run;
  run.ok = result.ok();
  run.message = result.message;
  run.wall_time_s = std::chrono::duration<double>(stop - start).count();
  run.metrics = result.metrics;
  return run;
}

std::string BenchTable(const Study& study, const std::vector<BenchRun>& runs) {
  const double duration = study.parameters.options.duration;
  std::string out = fmt::format("tdb bench: {}, {} runs of {} s simulated ({})\n", study.name, runs.size(),
                                duration, VersionLine());
  out += fmt::format("{:<34}{:>14}{:>14}{:>14}\n", "", "median", "min", "max");
  auto row = [&](const char* label, const std::function<double(const BenchRun&)>& value, const char* format) {
    std::vector<double> values;
    for (const BenchRun& run : runs) values.push_back(value(run));
    const Spread s = SpreadOf(values);
    out += fmt::format("{:<34}", label);
    for (double v : {s.median, s.min, s.max}) out += fmt::format(fmt::runtime(format), v);
    out += "\n";
  };
  row("wall time per simulated second [s]", [&](const BenchRun& r) { return r.wall_time_s / duration; },
      "{:>14.4f}");
  row("steps", [](const BenchRun& r) { return static_cast<double>(r.metrics.solver.steps); }, "{:>14.0f}");
  row("rhs evaluations", [](const BenchRun& r) { return static_cast<double>(r.metrics.solver.rhs_evaluations); },
      "{:>14.0f}");
  row("jacobian evaluations",
      [](const BenchRun& r) { return static_cast<double>(r.metrics.solver.jacobian_evaluations); }, "{:>14.0f}");
  row("peak axial force [N]", [](const BenchRun& r) { return r.metrics.peak_axial_force_N; }, "{:>14.6g}");
  row("peak radial force [N]", [](const BenchRun& r) { return r.metrics.peak_radial_force_N; }, "{:>14.6g}");

  // the whirl state is a category: the most frequent one and how many runs agree
  std::map<std::string, int> states;
  for (const BenchRun& run : runs) ++states[WhirlStateName(run.metrics.whirl_state)];
  const auto most = std::max_element(states.begin(), states.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  if (most != states.end())
    out += fmt::format("{:<34}{} ({} of {} runs)\n", "whirl state", most->first, most->second, runs.size());
  const auto failed = std::count_if(runs.begin(), runs.end(), [](const BenchRun& r) { return !r.ok; });
  if (failed > 0) out += fmt::format("{} of {} runs failed\n", failed, runs.size());
  return out;
}

}  // namespace tdb::cli
