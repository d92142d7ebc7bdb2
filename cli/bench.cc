#include "cli/bench.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/embedded_study.h"
#include "cli/optimize_run.h"
#include "cli/results_writer.h"
#include "cli/sweep_store.h"
#include "cli/version.h"
#include "core/rigid_rotor_simulation.h"
#include "core/simulation.h"
#include "optim/gradient_probe.h"
#include "study/optimize_problem.h"

namespace tdb::cli {
namespace {

struct Spread {
  double median = 0, min = 0, max = 0;
};

// A fresh temporary folder for one benchmarked run (nothing to reuse, every file written), removed afterwards.
class ScratchRunFolder {
 public:
  ScratchRunFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "tdb_bench.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw OutputError(pattern + ": cannot create a temporary folder");
    path_ = pattern;
  }
  ~ScratchRunFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchRunFolder(const ScratchRunFolder&) = delete;
  ScratchRunFolder& operator=(const ScratchRunFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

Spread SpreadOf(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const double median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  return {median, values.front(), values.back()};
}

// One table row: the label in a column `width` wide, then median, min and max of value(run) over the runs.
template <class Run>
std::string SpreadRow(const std::string& label, std::size_t width, const std::vector<Run>& runs,
                      const std::function<double(const Run&)>& value, const char* format) {
  std::vector<double> values;
  for (const Run& run : runs) values.push_back(value(run));
  const Spread s = SpreadOf(values);
  std::string out = fmt::format("{:<{}}", label, width);
  for (double v : {s.median, s.min, s.max}) out += fmt::format(fmt::runtime(format), v);
  return out + "\n";
}

}  // namespace

Study BenchStudy(Study study, double duration) {
  study.parameters.options.duration = duration;
  if (auto problem = FindProblem(study.parameters.options))
    throw InputError(fmt::format("--duration {}: {}: {}", duration, problem->key, problem->message));
  return study;
}

Study DropBenchStudy(const std::string& path) {
  return path.empty() ? LoadStudyText(EmbeddedDropStudyText(), "<embedded paper_3000rpm study>", EmbeddedDropStudyName())
                      : LoadStudyFile(path);
}

BenchRun RunBenchOnce(const Study& study) {
  const ModelParameters model = ResolveDerivedDefaults(study.parameters.model);
  const auto start = std::chrono::steady_clock::now();
  // the rigid rotor on both TDBs (core/rigid_rotor_simulation.h): its upper bearing's drop stands for it
  const SimulationResult result = model.rotor.configuration == RotorConfiguration::kRigidRotor
                                      ? SimulateRigidRotor(model, study.parameters.options).planes[0]
                                      : Simulate(model, study.parameters.options);
  const auto stop = std::chrono::steady_clock::now();
  BenchRun run;
  run.ok = result.ok();
  run.message = result.message;
  run.wall_time_s = std::chrono::duration<double>(stop - start).count();
  run.simulated_time_s = result.end_time;
  run.end = result.ok() ? DropEndName(result.end) : SimulationStatusName(result.status);
  run.end_description = result.ok() ? result.end_description : result.message;
  run.metrics = result.metrics;
  return run;
}

Study SinglePlaneOf(const Study& study) {
  Study single = study;
  single.parameters.model.rotor.configuration = RotorConfiguration::kSinglePlane;
  single.name = study.name + " as the single-plane model (its upper TDB alone)";
  return single;
}

std::string RigidRotorBenchRatio(const std::vector<BenchRun>& rigid, const std::vector<BenchRun>& single) {
  std::vector<double> a, b;
  for (const BenchRun& r : rigid) a.push_back(r.wall_time_s / std::max(r.simulated_time_s, 1e-300));
  for (const BenchRun& r : single) b.push_back(r.wall_time_s / std::max(r.simulated_time_s, 1e-300));
  const double ratio = SpreadOf(a).median / SpreadOf(b).median;
  return fmt::format("rigid rotor / single plane, median wall time per simulated second (same call, alternating): "
                     "{:.2f}\n",
                     ratio);
}

std::string BenchTable(const Study& study, const std::vector<BenchRun>& runs) {
  const double duration = study.parameters.options.duration;
  std::string out = fmt::format("tdb bench: {}, {} runs of {} s simulated ({})\n", study.name, runs.size(),
                                duration, VersionLine());
  out += fmt::format("{:<34}{:>14}{:>14}{:>14}\n", "", "median", "min", "max");
  auto row = [&](const char* label, const std::function<double(const BenchRun&)>& value, const char* format) {
    out += SpreadRow(label, 34, runs, value, format);
  };
  row("wall time per simulated second [s]", [&](const BenchRun& r) { return r.wall_time_s / duration; },
      "{:>14.4f}");
  // the metrics after the integration (bearing capacity at every output time, excursion, rub, heat): their
  // share of the drop, measured in the same runs
  row("  of which drop metrics [s]", [&](const BenchRun& r) { return r.metrics.solver.metrics_wall_time_s / duration; },
      "{:>14.4f}");
  row("  drop metrics' share [%]",
      [&](const BenchRun& r) { return 100 * r.metrics.solver.metrics_wall_time_s / r.metrics.solver.wall_time_s; },
      "{:>14.1f}");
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

namespace {

void NullWallTimes(nlohmann::ordered_json* json) {
  if (json->is_object()) {
    for (auto& [key, value] : json->items()) {
      if (key == "wall_time_s") {
        value = nullptr;
      } else {
        NullWallTimes(&value);
      }
    }
  } else if (json->is_array()) {
    for (auto& value : *json) NullWallTimes(&value);
  }
}

}  // namespace

std::string WithoutWallTimes(const std::string& summary_json) {
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(summary_json);
  NullWallTimes(&json);
  return json.dump(2) + "\n";
}

Study WaterfallBenchStudy(const std::string& path) {
  Study study = path.empty() ? LoadStudyText(EmbeddedWaterfallStudyText(), "<embedded waterfall study>",
                                             EmbeddedWaterfallStudyName())
                             : LoadStudyFile(path);
  if (study.kind != StudyKind::kSweep)
    throw InputError(fmt::format("{}: study.kind: --waterfall times a sweep study, and this one is of kind '{}'",
                                 path, StudyKindName(study.kind)));
  return study;
}

WaterfallBenchRun RunWaterfallBenchOnce(const Study& study, int threads) {
  const ScratchRunFolder scratch;
  const std::filesystem::path& folder = scratch.path();
  WaterfallBenchRun run;
  run.threads = threads;
  const auto start = std::chrono::steady_clock::now();
  WriteEffectiveStudy(folder, study);
  const SweepRun sweep = RunSweepInFolder(study, folder, threads);
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.ok = sweep.result.ok;
  run.message = sweep.result.message;
  run.extra_drops = sweep.result.extra_drops;
  run.extra_unused = sweep.result.extra_unused;
  const nlohmann::json summary = nlohmann::json::parse(sweep.summary_json);
  for (const nlohmann::json& c : summary["cases"])
    if (c["metrics"]["solver"]["wall_time_s"].is_number())
      run.case_time_s += c["metrics"]["solver"]["wall_time_s"].get<double>();
  run.summary = WithoutWallTimes(sweep.summary_json);
  return run;
}

std::string WaterfallBenchTable(const Study& study, const std::vector<WaterfallBenchRun>& serial,
                                const std::vector<WaterfallBenchRun>& parallel) {
  auto spread = [](const std::vector<WaterfallBenchRun>& runs, double WaterfallBenchRun::*field) {
    std::vector<double> values;
    for (const WaterfallBenchRun& run : runs) values.push_back(run.*field);
    return SpreadOf(values);
  };
  const int threads = parallel.empty() ? 2 : parallel.front().threads;
  std::string out = fmt::format("tdb bench --waterfall: {}, {} cases + {} extra drops, {} runs per thread count ({})\n",
                                study.name, study.sweep.CaseCount(), serial.empty() ? 0 : serial.front().extra_drops,
                                serial.size(), VersionLine());
  out += fmt::format("{:<34}{:>14}{:>14}{:>14}\n", "", "median", "min", "max");
  for (const auto* runs : {&serial, &parallel}) {
    if (runs->empty()) continue;
    const Spread wall = spread(*runs, &WaterfallBenchRun::wall_time_s);
    const Spread work = spread(*runs, &WaterfallBenchRun::case_time_s);
    const int n = runs->front().threads;
    out += fmt::format("{:<34}{:>14.3f}{:>14.3f}{:>14.3f}\n",
                       fmt::format("wall time, {} thread{} [s]", n, n == 1 ? "" : "s"), wall.median, wall.min,
                       wall.max);
    out += fmt::format("{:<34}{:>14.3f}{:>14.3f}{:>14.3f}\n", "  sum of the cases' simulations [s]", work.median,
                       work.min, work.max);
  }
  if (!serial.empty() && !parallel.empty()) {
    const double ratio = spread(serial, &WaterfallBenchRun::wall_time_s).median /
                         spread(parallel, &WaterfallBenchRun::wall_time_s).median;
    out += fmt::format("{:<34}{:>14.2f}\n", fmt::format("speed-up, {} threads vs 1", threads), ratio);
    bool same = true;
    for (const WaterfallBenchRun& run : parallel) same = same && run.summary == serial.front().summary;
    for (const WaterfallBenchRun& run : serial) same = same && run.summary == serial.front().summary;
    out += fmt::format("{:<34}{}\n", "summaries (wall times aside)", same ? "identical" : "DIFFER");
    std::size_t unused = 0;
    for (const WaterfallBenchRun& run : parallel) unused = std::max(unused, run.extra_unused);
    if (unused > 0)
      out += fmt::format("{:<34}{}\n", "extra drops computed ahead, unused", unused);
  }
  for (const auto* runs : {&serial, &parallel})
    for (const WaterfallBenchRun& run : *runs)
      if (!run.ok) out += fmt::format("a run on {} thread(s) failed: {}\n", run.threads, run.message);
  return out;
}

Study RundownBenchStudy(const std::string& path) {
  if (path.empty() && *EmbeddedRundownStudyText() == '\0')
    throw InputError(fmt::format("tdb bench --rundown: no run-down study was built in (studies/{}.yaml did not exist "
                                 "when tdb was configured); give one with --study FILE",
                                 EmbeddedRundownStudyName()));
  const std::string source = path.empty() ? fmt::format("<embedded {} study>", EmbeddedRundownStudyName()) : path;
  Study study = path.empty() ? LoadStudyText(EmbeddedRundownStudyText(), source, EmbeddedRundownStudyName())
                             : LoadStudyFile(path);
  if (study.kind != StudyKind::kSimulate)
    throw InputError(fmt::format("{}: study.kind: --rundown times one drop (kind 'simulate'), and this one is of "
                                 "kind '{}'",
                                 source, StudyKindName(study.kind)));
  return study;
}

std::string RundownBenchTable(const Study& rundown_study, const std::vector<BenchRun>& rundowns,
                              const Study& drop_study, const std::vector<BenchRun>& drops) {
  std::string out = fmt::format("tdb bench --rundown: {} to its end, {} runs, alternating with {} ({} s) ({})\n",
                                rundown_study.name, rundowns.size(), drop_study.name,
                                drop_study.parameters.options.duration, VersionLine());
  out += fmt::format("{:<44}{:>14}{:>14}{:>14}\n", "", "median", "min", "max");
  auto row = [&](const std::string& label, const std::vector<BenchRun>& runs,
                 const std::function<double(const BenchRun&)>& value, const char* format) {
    out += SpreadRow(label, 44, runs, value, format);
  };
  auto per_simulated_second = [](const BenchRun& r) {
    return r.simulated_time_s > 0 ? r.wall_time_s / r.simulated_time_s : std::nan("");
  };
  row("run-down: wall time [s]", rundowns, [](const BenchRun& r) { return r.wall_time_s; }, "{:>14.3f}");
  row("  simulated time [s]", rundowns, [](const BenchRun& r) { return r.simulated_time_s; }, "{:>14.6g}");
  row("  wall time per simulated second [s]", rundowns, per_simulated_second, "{:>14.4g}");
  row("  steps", rundowns, [](const BenchRun& r) { return static_cast<double>(r.metrics.solver.steps); },
      "{:>14.0f}");
  row(fmt::format("{} s drop: wall time per simulated second [s]", drop_study.parameters.options.duration), drops,
      per_simulated_second, "{:>14.4f}");

  // how the run-down ended is a category: the most frequent one (with a run's own line on it) and how many agree
  std::map<std::string, int> ends;
  for (const BenchRun& run : rundowns) ++ends[run.end];
  const auto most = std::max_element(ends.begin(), ends.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  if (most != ends.end()) {
    const auto example = std::find_if(rundowns.begin(), rundowns.end(),
                                      [&](const BenchRun& r) { return r.end == most->first; });
    out += fmt::format("{:<44}{} ({} of {} runs){}\n", "run-down ended", most->first, most->second, rundowns.size(),
                       example->end_description.empty() ? "" : ": " + example->end_description);
  }
  for (const auto* runs : {&rundowns, &drops}) {
    const auto failed = std::count_if(runs->begin(), runs->end(), [](const BenchRun& r) { return !r.ok; });
    if (failed > 0)
      out += fmt::format("{} of {} {} runs failed\n", failed, runs->size(), runs == &rundowns ? "run-down" : "drop");
  }
  return out;
}

Study OptimizeBenchStudy(const std::string& path) {
  Study study = path.empty() ? LoadEmbeddedDefaultStudy() : LoadStudyFile(path);
  if (study.kind != StudyKind::kOptimize)
    throw InputError(fmt::format("{}: study.kind: --optimize times an optimize study, and this one is of kind '{}'",
                                 path.empty() ? kEmbeddedStudySource : path, StudyKindName(study.kind)));
  return study;
}

OptimizeBenchRun RunOptimizeBenchOnce(const Study& study, int threads) {
  const ScratchRunFolder scratch;
  const std::filesystem::path& folder = scratch.path();
  OptimizeBenchRun run;
  const auto start = std::chrono::steady_clock::now();
  WriteEffectiveStudy(folder, study);
  OptimizeRunOptions options;
  options.threads = threads;
  const OptimizeRunOutcome outcome = RunOptimize(study, folder, options);
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.ok = outcome.ok;
  run.message = outcome.ok ? outcome.brief : outcome.message;
  std::ifstream in(folder / "summary.json");
  const nlohmann::json o = nlohmann::json::parse(in)["optimize"];
  run.status = o.value("status", std::string("?"));
  run.optimizer_time_s = o.value("wall_time_s", 0.0);
  run.evaluations = o.value("evaluations", 0);
  run.simulations = o.value("simulations", 0);
  run.objective = o["optimum"].value("objective", std::nan(""));
  run.optimum = o["optimum"]["x"].dump();
  return run;
}

std::string OptimizeBenchTable(const Study& study, const std::vector<OptimizeBenchRun>& runs, int threads) {
  auto spread = [&](const std::function<double(const OptimizeBenchRun&)>& value) {
    std::vector<double> values;
    for (const OptimizeBenchRun& run : runs) values.push_back(value(run));
    return SpreadOf(values);
  };
  std::string out = fmt::format("tdb bench --optimize: {}, {} ({} scenarios, {} design variables), {} runs on {} threads ({})\n",
                                study.name, optim::AlgorithmName(study.optimize.algorithm), study.optimize.scenarios.size(),
                                study.optimize.variables.size(), runs.size(), threads, VersionLine());
  out += fmt::format("{:<34}{:>14}{:>14}{:>14}\n", "", "median", "min", "max");
  auto row = [&](const char* label, const std::function<double(const OptimizeBenchRun&)>& value, const char* format) {
    const Spread s = spread(value);
    out += fmt::format("{:<34}", label);
    for (double v : {s.median, s.min, s.max}) out += fmt::format(fmt::runtime(format), v);
    out += "\n";
  };
  row("wall time to converge [s]", [](const OptimizeBenchRun& r) { return r.wall_time_s; }, "{:>14.2f}");
  row("  of which the optimizer [s]", [](const OptimizeBenchRun& r) { return r.optimizer_time_s; }, "{:>14.2f}");
  row("evaluations (designs)", [](const OptimizeBenchRun& r) { return double(r.evaluations); }, "{:>14.0f}");
  row("evaluations per second", [](const OptimizeBenchRun& r) { return r.evaluations / r.optimizer_time_s; }, "{:>14.2f}");
  row("drops simulated per second", [](const OptimizeBenchRun& r) { return r.simulations / r.optimizer_time_s; }, "{:>14.2f}");
  row("objective at the optimum", [](const OptimizeBenchRun& r) { return r.objective; }, "{:>14.6g}");
  bool same = true;
  for (const OptimizeBenchRun& run : runs) same = same && run.optimum == runs.front().optimum;
  out += fmt::format("{:<34}{}\n", "optimum", runs.empty() ? "n/a" : same ? "identical in every run" : "DIFFERS between runs");
  for (const OptimizeBenchRun& run : runs)
    if (run.status != "converged") out += fmt::format("a run ended {}: {}\n", run.status, run.message);
  return out;
}

}  // namespace tdb::cli

namespace tdb::cli {

Study GradientBenchStudy(const std::string& path) {
  Study study = path.empty() ? LoadEmbeddedDefaultStudy() : LoadStudyFile(path);
  if (study.kind != StudyKind::kOptimize)
    throw InputError(fmt::format("{}: study.kind: --gradient measures an optimize study's gradient, and this one is "
                                 "of kind '{}'",
                                 path.empty() ? kEmbeddedStudySource : path, StudyKindName(study.kind)));
  return study;
}

std::string GradientBench(const Study& input, const GradientBenchSettings& settings) {
  Study study = input;
  if (settings.tolerance) study.parameters.options.relative_tolerance = *settings.tolerance;
  if (settings.duration) study.parameters.options.duration = *settings.duration;
  if (auto problem = FindProblem(study.parameters.options))
    throw InputError(fmt::format("--tolerance/--duration: {}: {}", problem->key, problem->message));
  const optim::DesignProblem problem = BuildDesignProblem(study.optimize, study.parameters);
  const std::size_t n = problem.variables.size();
  std::vector<double> x = settings.at;
  if (x.empty()) {
    for (const optim::DesignVariable& v : problem.variables) x.push_back(optim::ToScaled(v, v.initial));
  } else if (x.size() != n) {
    throw InputError(fmt::format("--at: {} coordinates given, the study has {} design variables", x.size(), n));
  }
  for (std::size_t j = 0; j < x.size(); ++j)
    if (!(x[j] >= 0 && x[j] <= 1))
      throw InputError(fmt::format("--at: coordinate {} ({}) is {}, allowed: 0 ... 1 (the scaled box)", j + 1,
                                   problem.variables[j].name, x[j]));
  for (double h : settings.steps)
    if (!(h > 0 && h <= 0.5))
      throw InputError(fmt::format("--steps: {} is not a step in the scaled box, allowed: (0, 0.5]", h));
  const std::vector<std::string> metrics = optim::GradientProbeMetrics();
  const SimulationOptions& options = problem.simulation;

  std::string out = fmt::format("tdb bench --gradient: {} ({})\n", study.name, VersionLine());
  out += fmt::format("design x (scaled box coordinates):");
  for (std::size_t j = 0; j < n; ++j)
    out += fmt::format(" {} = {:.4g} ({:.4g} SI)", problem.variables[j].name, x[j],
                       optim::UnclampedSi(problem.variables, x)[j]);
  out += fmt::format("\nrelative tolerance {:g}, duration {:g} s, output interval {:g} s\n", options.relative_tolerance,
                     options.duration, options.output_interval);

  optim::CentralDifferenceStudy differences;
  if (settings.differences) {
    differences = optim::MeasureCentralDifferences(problem, x, settings.steps, settings.threads);
    out += fmt::format("central differences: {} drops in {:.1f} s on {} threads\n",
                       problem.scenarios.size() * (1 + 2 * n * settings.steps.size()), differences.wall_time_s,
                       settings.threads);
  }
  std::vector<optim::SensitivityGradient> sensitivities;
  if (settings.sensitivities) sensitivities = optim::MeasureSensitivityGradients(problem, x, settings.probe);

  // the probe's value of metric m (NaN where it has none: the peak is not smooth)
  auto sensitivity = [&](std::size_t s, std::size_t m, std::size_t j) {
    if (sensitivities.empty() || !sensitivities[s].sensitivities.ok()) return std::nan("");
    const DropSensitivities& d = sensitivities[s].sensitivities;
    switch (m) {
      case 0: return d.ks_radial_gradient[j];
      case 1: return d.ks_axial_gradient[j];
      case 2: return d.temperature_rise_gradient[j][kNodeInnerRing];
      default: return std::nan("");
    }
  };
  auto probe_value = [&](std::size_t s, std::size_t m) {
    if (sensitivities.empty() || !sensitivities[s].sensitivities.ok()) return std::nan("");
    const DropSensitivities& d = sensitivities[s].sensitivities;
    return m == 0 ? d.ks_radial_force_N : m == 1 ? d.ks_axial_force_N
                                      : m == 2 ? d.temperature_rise_K[kNodeInnerRing] : std::nan("");
  };
  for (std::size_t s = 0; s < problem.scenarios.size(); ++s) {
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const double value = settings.differences ? differences.center[s][m] : probe_value(s, m);
      out += fmt::format("\n{} / {} = {:.6g} (probe: {:.6g}): derivative per scaled unit\n", problem.scenarios[s].name,
                         metrics[m], value, probe_value(s, m));
      out += fmt::format("{:<30}", "variable");
      if (settings.differences)
        for (double h : settings.steps) out += fmt::format("{:>12}", fmt::format("h={:g}", h));
      out += fmt::format("{:>12}{:>22}\n", "sensitivity", "closest |cd-s|/|s|");
      for (std::size_t j = 0; j < n; ++j) {
        out += fmt::format("{:<30}", problem.variables[j].name);
        const double sj = sensitivity(s, m, j);
        double closest = std::nan(""), closest_step = 0;
        if (settings.differences)
          for (const optim::CentralDifference& row : differences.rows) {
            if (row.scenario != s || row.variable != j) continue;
            out += fmt::format("{:>12.4g}", row.derivative[m]);
            const double deviation = std::abs(row.derivative[m] - sj) / std::abs(sj);
            if (std::isfinite(deviation) && !(deviation >= closest)) closest = deviation, closest_step = row.step;
          }
        out += fmt::format("{:>12.4g}", sj);
        out += std::isfinite(closest) ? fmt::format("{:>14.2e} at {:g}\n", closest, closest_step)
                                      : fmt::format("{:>22}\n", "-");
      }
    }
  }
  if (!sensitivities.empty()) {
    out += fmt::format("\nforward sensitivities (CV_STAGGERED, {} parameters, jump conditions {}, sensitivity error "
                       "control {}):\n",
                       n, settings.probe.jump_conditions ? "on" : "off", settings.probe.error_control ? "on" : "off");
    out += fmt::format("{:<16}{:>10}{:>14}{:>17}{:>8}{:>12}{:>12}{:>12}{:>12}{:>12}{:>8}{:>14}\n", "scenario",
                       "drop [s]", "2n drops [s]", "sensitivity [s]", "ratio", "drop steps", "steps", "drop rhs",
                       "state rhs", "all rhs", "events", "largest jump");
    for (const optim::SensitivityGradient& g : sensitivities) {
      const DropSensitivities& d = g.sensitivities;
      out += fmt::format("{:<16}{:>10.3f}{:>14.3f}{:>17.3f}{:>8.2f}{:>12}{:>12}{:>12}{:>12}{:>12}{:>8}{:>14.2e}{}\n",
                         problem.scenarios[g.scenario].name, g.drop_wall_time_s, 2.0 * n * g.drop_wall_time_s,
                         d.wall_time_s, d.wall_time_s / (2.0 * n * g.drop_wall_time_s), g.drop_steps, d.steps,
                         g.drop_rhs_evaluations, d.state_rhs_evaluations, d.total_rhs_evaluations, d.events,
                         d.largest_jump,
                         (d.repeated_roots > 0 ? fmt::format("  ({} roots found again at their event, ignored)",
                                                             d.repeated_roots)
                                               : std::string()) +
                             (d.ok() ? "" : "  FAILED: " + d.message));
    }
    // the growth of the tangent: |s_j| in state scales per scaled unit, at decades of time
    out += "\nsensitivity growth: max_i |dy_i/dx_j| / scale_i along the drop\n";
    for (const optim::SensitivityGradient& g : sensitivities) {
      const DropSensitivities& d = g.sensitivities;
      out += fmt::format("{:<16}{:<30}", problem.scenarios[g.scenario].name, "t [s] ->");
      std::vector<std::size_t> at;
      for (double t : {1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0, 10.0}) {
        std::size_t k = 0;
        while (k + 1 < d.norm_times.size() && d.norm_times[k] < t - 1e-12) ++k;
        if (!d.norm_times.empty() && (at.empty() || k != at.back())) at.push_back(k);
      }
      for (std::size_t k : at) out += fmt::format("{:>10.3g}", d.norm_times[k]);
      out += "\n";
      for (std::size_t j = 0; j < n && j < d.norms.size(); ++j) {
        out += fmt::format("{:<16}{:<30}", "", problem.variables[j].name);
        for (std::size_t k : at) out += fmt::format("{:>10.3g}", d.norms[j][k]);
        out += "\n";
      }
    }
  }
  return out;
}

}  // namespace tdb::cli
