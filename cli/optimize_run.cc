#include "cli/optimize_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/csv.h"
#include "cli/effective_study.h"
#include "cli/fingerprint.h"
#include "cli/progress_bar.h"
#include "cli/results_writer.h"
#include "cli/study_loader.h"
#include "study/metric_catalog.h"
#include "study/model_keys.h"
#include "cli/version.h"
#include "core/parallel_for.h"
#include "optim/optimize_design.h"
#include "optim/uncertainty.h"
#include "optim/pareto.h"
#include "cli/pareto_output.h"
#include "study/optimize_problem.h"

namespace tdb::cli {
namespace {

using optim::DesignPoint;
using optim::DesignResult;
using optim::ScenarioOutcome;

// ---- evaluations.csv and its legend, evaluations.meta.json ----
//
// A plain CSV: one header row of `name [unit]` (SI, as timeseries.csv writes them; [1] a dimensionless number;
// no unit: an index, a 0/1 indicator or a name), then one row per design. The study hash and the legend of the
// indicators and names are in the side file, so that a spreadsheet or pandas reads the table as it is.

constexpr char kMetaFile[] = "evaluations.meta.json";

// What a column holds (the legend's "kind").
enum class ColumnKind { kIndex, kNumber, kIndicator, kName, kText };

const char* ColumnKindName(ColumnKind kind) {
  switch (kind) {
    case ColumnKind::kIndex: return "index";
    case ColumnKind::kNumber: return "number";
    case ColumnKind::kIndicator: return "indicator";
    case ColumnKind::kName: return "name";
    case ColumnKind::kText: return "text";
  }
  return "number";
}

// A linear estimate of the objective's change is only that; when it is larger than the objective itself (it
// would take a positive objective below zero) it says that the objective falls steeply there, not by how much.
std::string LinearEstimateNote(double change, double objective) {
  if (std::abs(change) > std::abs(objective))
    return "linear estimate, beyond its range: the objective falls steeply there; only a run with it relaxed "
           "says by how much";
  return "linear estimate";
}

struct Column {
  std::string name;
  std::string unit;  // SI, "1" for a dimensionless number, "" for what is not a quantity
  ColumnKind kind = ColumnKind::kNumber;
  std::string Header() const { return unit.empty() ? name : name + " [" + unit + "]"; }
};

// The unit and kind of a metric (optim::DesignMetricNames): its name carries its SI unit as a suffix, as
// summary.json writes it ("peak_radial_force_N", "temperature_rise_K.inner_ring", "solver.wall_time_s"); the
// dissipated energies are in J; a name without a unit suffix is a dimensionless number ("whirl_ratio",
// "min_static_safety", the solver's counts), but for the whirl state (a name) and the 0/1 indicators.
Column MetricColumn(const std::string& name) {
  Column column{name, "", ColumnKind::kNumber};
  if (name == "whirl_state") {
    column.kind = ColumnKind::kName;
    return column;
  }
  if (name == "thermal_runaway" || name.rfind("is_", 0) == 0) {
    column.kind = ColumnKind::kIndicator;
    return column;
  }
  if (name.rfind("dissipated_energy.", 0) == 0) {
    column.unit = "J";
    return column;
  }
  // the longer suffixes first: "_rad_s" before "_s", "_Pa_m_s" before "_s"
  static const std::vector<std::pair<std::string, std::string>> suffixes = {
      {"_Pa_m_s", "Pa*m/s"}, {"_W_m2", "W/m^2"}, {"_rad_s", "rad/s"}, {"_K_per_s", "K/s"}, {"_Pa", "Pa"},
      {"_N", "N"},           {"_K", "K"},        {"_J", "J"},         {"_s", "s"},         {"_m", "m"}};
  auto suffix_unit = [&](const std::string& part) -> std::string {
    for (const auto& [suffix, unit] : suffixes)
      if (part.size() > suffix.size() && part.compare(part.size() - suffix.size(), suffix.size(), suffix) == 0)
        return unit;
    return std::string();
  };
  // "temperature_rise_K.inner_ring": the unit is on the quantity, before the node; "solver.wall_time_s": after
  const std::size_t dot = name.find('.');
  column.unit = suffix_unit(name.substr(0, dot));
  if (column.unit.empty() && dot != std::string::npos) column.unit = suffix_unit(name.substr(name.rfind('.') + 1));
  if (column.unit.empty()) column.unit = "1";
  return column;
}

std::string MetricUnit(const std::string& name) {
  const Column column = MetricColumn(name);
  return column.unit.empty() ? "1" : column.unit;
}

struct CsvLayout {
  std::vector<Column> columns;
  std::vector<std::string> header;  // the columns' Header()
  std::vector<std::string> metric_names;
  std::vector<ColumnKind> metric_kinds;  // per metric name
};

CsvLayout Layout(const optim::DesignProblem& problem) {
  CsvLayout layout;
  layout.metric_names = optim::DesignMetricNames();
  for (const std::string& m : layout.metric_names) layout.metric_kinds.push_back(MetricColumn(m).kind);
  auto& c = layout.columns;
  c.push_back({"index", "", ColumnKind::kIndex});
  for (const auto& v : problem.variables) {
    const KeySpec* spec = FindKey(v.name);
    const std::string unit = spec ? std::string(spec->SiUnit()) : std::string();
    c.push_back({v.name, unit.empty() ? "1" : unit, ColumnKind::kNumber});
  }
  c.push_back({"objective", "1", ColumnKind::kNumber});  // J: every term normalized by its reference
  for (const auto& constraint : problem.constraints)
    c.push_back({fmt::format("constraint {} {} {}", constraint.metric, optim::ConstraintSenseName(constraint.sense),
                             FormatNumber(constraint.limit)),
                 MetricUnit(constraint.metric), ColumnKind::kNumber});
  c.push_back({"feasible", "", ColumnKind::kIndicator});
  c.push_back({"status", "", ColumnKind::kName});
  c.push_back({"message", "", ColumnKind::kText});
  for (const auto& s : problem.scenarios) {
    c.push_back({s.name + ".status", "", ColumnKind::kName});
    for (const std::string& m : layout.metric_names) {
      Column column = MetricColumn(m);
      column.name = s.name + "." + m;
      c.push_back(std::move(column));
    }
  }
  for (const Column& column : c) layout.header.push_back(column.Header());
  return layout;
}

// A metric's cell: the whirl state by its name, every other metric as a number.
std::string MetricCell(ColumnKind kind, double value) {
  if (kind != ColumnKind::kName) return CsvNumber(value);
  if (!std::isfinite(value)) return std::string();
  return WhirlStateName(static_cast<WhirlState>(static_cast<int>(value)));
}

double ParseMetricCell(ColumnKind kind, const std::string& cell) {
  if (kind != ColumnKind::kName) return ParseCsvNumber(cell);
  const std::optional<WhirlState> state = WhirlStateFromName(cell);
  return state ? static_cast<double>(static_cast<int>(*state)) : optim::kNaN;
}

std::string CsvRow(const CsvLayout& layout, const optim::DesignEvaluationRecord& r) {
  std::vector<std::string> cells;
  cells.push_back(std::to_string(r.index));
  for (const double x : r.x_si) cells.push_back(CsvNumber(x));
  cells.push_back(CsvNumber(r.objective));
  for (const double c : r.constraint_values) cells.push_back(CsvNumber(c));
  cells.push_back(r.feasible ? "1" : "0");
  cells.push_back(r.ok ? "ok" : "failed");
  cells.push_back(CsvField(r.message));
  for (const ScenarioOutcome& s : *r.scenarios) {
    cells.push_back(SimulationStatusName(s.status));
    for (std::size_t k = 0; k < layout.metric_names.size(); ++k) {
      const auto value = optim::FindMetric(s.metrics, layout.metric_names[k]);
      cells.push_back(value ? MetricCell(layout.metric_kinds[k], *value) : std::string());
    }
  }
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
  return line + "\n";
}

std::string HeaderText(const CsvLayout& layout) {
  std::string text;
  for (std::size_t i = 0; i < layout.header.size(); ++i) text += (i ? "," : "") + CsvField(layout.header[i]);
  return text + "\n";
}

// evaluations.meta.json: the study hash the replay checks, and the legend of the columns.
std::string MetaText(const std::string& hash, const CsvLayout& layout) {
  nlohmann::ordered_json j;
  j["file"] = "evaluations.csv";
  j["study_hash"] = hash;
  j["study_hash_of"] =
      "the effective study without the optimizer settings, its name and description: a rerun with the same -o "
      "replays evaluations.csv only while this is unchanged (a bigger budget continues it)";
  j["tool"] = {{"version", ToolVersion()}, {"git", GitRevision()}};
  j["format"] =
      "one header row, `name [unit]` with the unit in SI ([1]: a dimensionless number; no unit: an index, a 0/1 "
      "indicator, a name or a text), then one row per distinct design in the order it was asked for (the "
      "baseline first, the sensitivity's designs last); numbers are the shortest decimal that reads back to the "
      "same double; an empty cell is not available (NaN, or a metric a failed drop did not give)";
  nlohmann::ordered_json kinds;
  kinds["index"] = "0 for the baseline (the initial design), then in the order the optimizer asked for the design";
  kinds["number"] = "a value in the column's unit";
  kinds["indicator"] = "1 yes, 0 no";
  kinds["name"] = "one of the names the legend lists for the column";
  kinds["text"] = "free text (in double quotes when it holds a comma or a quote)";
  j["kinds"] = kinds;
  nlohmann::ordered_json names;  // what the indicators and the names stand for
  names["feasible"] = "1: every scenario simulated, every metric finite and every constraint met within the "
                      "feasibility tolerance; 0: not";
  names["thermal_runaway"] = "1: a temperature passed thermal.runaway_temperature in the drop; 0: not";
  names["is_<state>"] = "1: the drop's whirl_state is <state>; 0: not (usable as constraints)";
  names["status"] = {{"ok", "every scenario simulated and every metric the objective and constraints need is finite"},
                     {"failed", "not (the message says why)"}};
  nlohmann::ordered_json simulation = nlohmann::ordered_json::object();
  for (const SimulationStatus status : {SimulationStatus::kOk, SimulationStatus::kInvalidInput,
                                        SimulationStatus::kIntegratorFailure, SimulationStatus::kInterrupted})
    simulation[SimulationStatusName(status)] =
        status == SimulationStatus::kOk              ? "the drop ran to its end"
        : status == SimulationStatus::kInvalidInput  ? "the simulator refused the scenario's parameters"
        : status == SimulationStatus::kIntegratorFailure ? "the integrator failed (the drop's metrics up to then)"
                                                         : "the drop was stopped";
  names["SCENARIO.status"] = simulation;
  // the whirl state of the settle window (core/metrics.h ClassifyWhirl; the paper's §3)
  const std::pair<WhirlState, const char*> whirl[] = {
      {WhirlState::kNoContact, "no radial contact in the settle window"},
      {WhirlState::kBouncing, "radial contact less than 90 % of the settle window"},
      {WhirlState::kSynchronousWhirl, "forward whirl, |whirl ratio - 1| <= 0.03: dry-friction (rolling) whirl"},
      {WhirlState::kSubsynchronousWhip, "forward whirl, whirl ratio < 0.97: dry-friction whip (sliding)"},
      {WhirlState::kSupersynchronousWhirl, "forward whirl, whirl ratio > 1.03"},
      {WhirlState::kBackwardWhirl, "whirl against the spin"}};
  nlohmann::ordered_json states = nlohmann::ordered_json::object();
  for (const auto& [state, meaning] : whirl) states[WhirlStateName(state)] = meaning;
  names["SCENARIO.whirl_state"] = states;
  j["legend"] = names;
  nlohmann::ordered_json columns = nlohmann::ordered_json::array();
  for (const Column& column : layout.columns)
    columns.push_back({{"name", column.name},
                       {"unit", column.unit.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(column.unit)},
                       {"kind", ColumnKindName(column.kind)}});
  j["columns"] = columns;
  return j.dump(2) + "\n";
}

// The study hash evaluations.meta.json records, or "" when there is no readable one.
std::string RecordedHash(const std::filesystem::path& meta_path) {
  std::ifstream in(meta_path);
  if (!in) return std::string();
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto it = j.find("study_hash");
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
  } catch (const nlohmann::json::exception&) {
    return std::string();
  }
}

// The seeds of an earlier evaluations.csv (its rows past the header), when evaluations.meta.json says this
// study wrote it.
std::vector<optim::DesignSeed> ReadSeeds(const std::filesystem::path& path, const std::filesystem::path& meta_path,
                                         const std::string& hash, const optim::DesignProblem& problem,
                                         const CsvLayout& layout, std::string* rows_text) {
  std::ifstream in(path);
  std::vector<optim::DesignSeed> seeds;
  if (!in) return seeds;
  std::string line;
  std::getline(in, line);
  if (line.rfind("# study-hash: ", 0) == 0)
    throw InputError(fmt::format(
        "{}: written by an earlier tdb (its first line is the study hash; the hash is now in {}), so its "
        "evaluations cannot be replayed; use another -o, or delete the file to start again",
        path.string(), kMetaFile));
  const std::string recorded = RecordedHash(meta_path);
  if (recorded.empty())
    throw InputError(fmt::format(
        "{}: {} beside it, which holds the hash of the study that wrote it, is missing or has no study_hash, so "
        "its evaluations cannot be replayed; use another -o, or delete the file to start again",
        path.string(), meta_path.filename().string()));
  if (recorded != hash)
    throw InputError(fmt::format(
        "{}: written by a different study (study hash {} in {}; this study's is {}): the study changed since "
        "that run, so its evaluations cannot be replayed; use another -o, or delete the file to start again",
        path.string(), recorded, meta_path.filename().string(), hash));
  if (SplitCsvLine(line) != layout.header)
    throw InputError(fmt::format("{}: its columns do not match this study's; use another -o", path.string()));
  const std::size_t n = problem.variables.size();
  const std::size_t first_scenario = 1 + n + 1 + problem.constraints.size() + 3;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() != layout.header.size()) break;  // a torn last line cannot happen (atomic), but be safe
    optim::DesignSeed seed;
    // the design exactly as written (the shortest decimal of the double reads back to it bit for bit)
    for (std::size_t j = 0; j < n; ++j) seed.x_si.push_back(ParseCsvNumber(cells[1 + j]));
    const std::string message = cells[first_scenario - 1];
    std::size_t column = first_scenario;
    for (const auto& scenario : problem.scenarios) {
      ScenarioOutcome outcome;
      outcome.scenario = scenario.name;
      outcome.status = optim::SimulationStatusFromName(cells[column++]).value_or(SimulationStatus::kIntegratorFailure);
      if (!outcome.ok()) outcome.message = message;
      for (std::size_t k = 0; k < layout.metric_names.size(); ++k)
        outcome.metrics.emplace_back(layout.metric_names[k], ParseMetricCell(layout.metric_kinds[k], cells[column++]));
      seed.scenarios.push_back(std::move(outcome));
    }
    seeds.push_back(std::move(seed));
    *rows_text += line + "\n";
  }
  return seeds;
}

nlohmann::ordered_json NumberJson(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

// a design's variables by name [SI]
nlohmann::ordered_json DesignJson(const DesignResult& result, const DesignPoint& point) {
  nlohmann::ordered_json x = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < point.x_si.size() && i < result.variable_names.size(); ++i)
    x[result.variable_names[i]] = NumberJson(point.x_si[i]);
  return x;
}

nlohmann::ordered_json PointJson(const DesignResult& result, const DesignPoint& point,
                                 const optim::DesignProblem& problem) {
  nlohmann::ordered_json j;
  j["x"] = DesignJson(result, point);
  j["ok"] = point.ok;
  j["message"] = point.message;
  j["objective"] = NumberJson(point.objective);
  nlohmann::ordered_json terms = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < point.objective_terms.size() && i < result.term_metrics.size(); ++i)
    terms[result.term_metrics[i]] = NumberJson(point.objective_terms[i]);
  j["objective_terms"] = terms;
  nlohmann::ordered_json constraints = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < point.constraint_values.size() && i < problem.constraints.size(); ++i)
    constraints[problem.constraints[i].metric] = NumberJson(point.constraint_values[i]);
  j["constraints"] = constraints;
  j["feasible"] = point.feasible;
  nlohmann::ordered_json scenarios = nlohmann::ordered_json::object();
  for (const ScenarioOutcome& s : point.scenarios) {
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    for (const auto& [name, value] : s.metrics) metrics[name] = NumberJson(value);
    scenarios[s.scenario] = {{"status", SimulationStatusName(s.status)}, {"message", s.message}, {"metrics", metrics}};
  }
  j["scenarios"] = scenarios;
  return j;
}

double ScenarioMetric(const DesignPoint& point, std::size_t scenario, const std::string& metric) {
  if (scenario >= point.scenarios.size()) return optim::kNaN;
  return optim::FindMetric(point.scenarios[scenario].metrics, metric).value_or(optim::kNaN);
}

// The drop histories of the initial and the optimal design per scenario, simulated again with the time series
// kept (an evaluation keeps only its metrics): for the verdicts, the report's overlaid traces and the engineer's
// own plots. Two simulations per scenario, run in parallel; [2 s] is the baseline, [2 s + 1] the optimum.
std::vector<SimulationResult> SimulateScenarioDrops(const optim::DesignProblem& problem, const DesignResult& result,
                                                    int threads) {
  if (result.baseline.x_si.empty() || result.optimum.x_si.empty()) return {};
  std::vector<SimulationResult> runs(problem.scenarios.size() * 2);
  ParallelFor(runs.size(), threads, [&](std::size_t task) {
    const DesignPoint& point = task % 2 == 0 ? result.baseline : result.optimum;
    runs[task] = tdb::Simulate(problem.ModelAt(point.x_si, static_cast<int>(task / 2)), problem.simulation);
  });
  return runs;
}

// The verdicts of each scenario's drop of one design (`design` 0: baseline, 1: optimum).
std::vector<std::vector<study::Verdict>> ScenarioVerdicts(const optim::DesignProblem& problem, const DesignResult& result,
                                                          const std::vector<SimulationResult>& runs, int design) {
  std::vector<std::vector<study::Verdict>> verdicts;
  const DesignPoint& point = design == 0 ? result.baseline : result.optimum;
  for (std::size_t s = 0; s < problem.scenarios.size() && 2 * s + 1 < runs.size(); ++s) {
    const SimulationResult& run = runs[2 * s + static_cast<std::size_t>(design)];
    verdicts.push_back(study::JudgeDrop(problem.ModelAt(point.x_si, static_cast<int>(s)), run.metrics,
                                        study::DropEndOf(run, problem.simulation), problem.simulation));
  }
  return verdicts;
}

// The optimization's own verdicts: converged, the optimum feasible.
std::vector<study::Verdict> OptimizerVerdicts(const DesignResult& result) {
  study::Verdict converged;
  converged.name = "optimizer";
  converged.title = "optimizer converged";
  converged.unit = "-";
  converged.value_text = optim::OptimizationStatusName(result.status);
  converged.limit_text = "converged";
  converged.state = result.status == optim::OptimizationStatus::kConverged        ? study::VerdictState::kPass
                    : result.status == optim::OptimizationStatus::kBudgetExhausted ? study::VerdictState::kReview
                                                                                   : study::VerdictState::kFail;
  converged.reason = result.status == optim::OptimizationStatus::kConverged ? result.termination_reason : result.message;
  study::Verdict feasible;
  feasible.name = "feasible";
  feasible.title = "optimum feasible";
  feasible.unit = "-";
  feasible.value_text = result.optimum.feasible ? "yes" : "no";
  feasible.limit_text = "every constraint met";
  feasible.state = result.optimum.feasible ? study::VerdictState::kPass : study::VerdictState::kFail;
  return {converged, feasible};
}

// scenarios/<name>/baseline_timeseries.csv and optimum_timeseries.csv.
void WriteScenarioTraces(const optim::DesignProblem& problem, const std::vector<SimulationResult>& runs,
                         const std::filesystem::path& folder, int threads) {
  ParallelFor(runs.size(), threads, [&](std::size_t task) {
    const std::filesystem::path file = folder / "scenarios" / problem.scenarios[task / 2].name /
                                       (std::string(task % 2 == 0 ? "baseline" : "optimum") + "_timeseries.csv");
    CreateFolder(file.parent_path());
    WriteFileAtomically(file, TimeSeriesCsv(runs[task].series));
  });  // rethrows an OutputError
}

// Where the part `key` of the optimize section was written (its nearest written ancestor), or the section.
std::string WhereWritten(const OptimizeDefinition& definition, std::string key) {
  while (!key.empty()) {
    if (const auto it = definition.where.find(key); it != definition.where.end()) return it->second;
    const std::size_t cut = key.find_last_of(".[");
    key = cut == std::string::npos ? std::string() : key.substr(0, cut);
  }
  const auto section = definition.where.find("");
  return section != definition.where.end() ? section->second : std::string("<study>");
}

// What holds the optimum (optim/sensitivity.h): per variable its bound, per constraint its activity, and the
// objective's change estimated for relaxing each by 10 %, in the objective's units and in % of the optimum's.
nlohmann::ordered_json HoldsJson(const optim::DesignProblem& problem, const DesignResult& result) {
  const optim::OptimumSensitivity& s = result.sensitivity;
  nlohmann::ordered_json j;
  j["computed"] = s.computed;
  j["method"] = s.method;
  j["message"] = s.message;
  j["relaxation_fraction"] = optim::kRelaxationFraction;
  j["on_bound_tolerance"] = optim::kOnBoundTolerance;
  j["extra_designs"] = s.points;
  j["extra_designs_simulated"] = s.evaluated;
  j["extra_drops_simulated"] = s.evaluated * static_cast<int>(problem.scenarios.size());
  j["wall_time_s"] = s.wall_time_s;
  const double objective = result.optimum.objective;
  auto percent = [&](double change) { return NumberJson(objective != 0 ? 100 * change / std::abs(objective) : optim::kNaN); };
  nlohmann::ordered_json variables = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < s.variables.size() && k < problem.variables.size(); ++k) {
    const optim::VariableSensitivity& v = s.variables[k];
    const optim::DesignVariable& variable = problem.variables[k];
    const bool on = v.bound != optim::VariableSensitivity::Bound::kNone;
    const bool lower = v.bound == optim::VariableSensitivity::Bound::kLower;
    // a bound relaxed past what the key allows (a clearance below 0) buys nothing a design can have
    const double relaxed = on ? optim::RelaxedBound(variable, lower, optim::kRelaxationFraction) : optim::kNaN;
    const study::KeySpec* spec = study::FindKey(variable.name);
    const bool allowed = !spec || spec->range.Contains(relaxed);
    variables.push_back(
        {{"key", variable.name},
         {"value", NumberJson(k < result.optimum.x_si.size() ? result.optimum.x_si[k] : optim::kNaN)},
         {"bound", optim::BoundName(v.bound)},
         {"bound_value", on ? NumberJson(lower ? variable.lower : variable.upper) : nullptr},
         {"relaxed_bound", on && allowed ? NumberJson(relaxed) : nullptr},
         {"slope_into_box", NumberJson(v.slope_into_box)},
         {"objective_change_if_relaxed", on && allowed ? NumberJson(v.relaxation_change) : nullptr},
         {"objective_change_if_relaxed_percent", on && allowed ? percent(v.relaxation_change) : nullptr}});
  }
  j["variables"] = variables;
  nlohmann::ordered_json constraints = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.constraints.size() && i < problem.constraints.size(); ++i) {
    const optim::ConstraintSensitivity& c = s.constraints[i];
    const optim::MetricConstraint& def = problem.constraints[i];
    const double shift = optim::kRelaxationFraction * def.EffectiveScale();
    constraints.push_back(
        {{"metric", def.metric},
         {"active", c.active},
         {"limit", NumberJson(def.limit)},
         {"relaxed_limit", NumberJson(def.sense == optim::ConstraintSense::kAtMost ? def.limit + shift : def.limit - shift)},
         {"multiplier", NumberJson(c.multiplier)},
         {"objective_change_if_relaxed", NumberJson(c.relaxation_change)},
         {"objective_change_if_relaxed_percent", c.active ? percent(c.relaxation_change) : nullptr}});
  }
  j["constraints"] = constraints;
  return j;
}

// Per scenario the limit-speed estimate and the whirl state, baseline against optimum (optim/design_review.h).
nlohmann::ordered_json WhirlJson(const DesignResult& result) {
  nlohmann::ordered_json j;
  j["limit_speed_source"] =
      "estimate sqrt(K_eff/m_r) of the radial path (contact, ball set and support in series): an optimization "
      "runs no drop-speed sweep; the paper model's bisected limit speed is 3539 r/min against the estimate's 4000";
  j["summary"] = result.whirl.summary;
  nlohmann::ordered_json scenarios = nlohmann::ordered_json::array();
  for (const optim::ScenarioWhirlReview& r : result.whirl.scenarios)
    scenarios.push_back({{"scenario", r.scenario},
                         {"drop_speed_rpm", {{"baseline", NumberJson(r.drop_speed_baseline / kRpm)},
                                             {"optimum", NumberJson(r.drop_speed_optimum / kRpm)}}},
                         {"limit_speed_estimate_rpm", {{"baseline", NumberJson(r.limit_estimate_baseline / kRpm)},
                                                       {"optimum", NumberJson(r.limit_estimate_optimum / kRpm)}}},
                         {"whirl_state", {{"baseline", r.state_baseline}, {"optimum", r.state_optimum}}},
                         {"whirl_state_changed", r.state_changed},
                         {"drop_crossed_the_estimate", r.crossed},
                         {"text", r.sentence}});
  j["scenarios"] = scenarios;
  return j;
}

// Robust design: the nominal and the robust optimum over the samples, for a person.
std::string RobustBrief(const optim::DesignProblem& problem, const DesignResult& result) {
  const optim::RobustComparison& r = result.robust;
  const optim::SampleLayout& layout = problem.samples;
  std::string b = fmt::format("  robust design over {} samples ({} of the objective, {} of the constraints):\n",
                              layout.samples, optim::SampleAggregationName(layout.objective.aggregation),
                              optim::SampleAggregationName(layout.constraints.aggregation));
  if (!r.computed) return b + "    no nominal optimum to compare: " + r.message + "\n";
  auto line = [&](const char* what, const DesignPoint& point) {
    std::string x;
    for (std::size_t i = 0; i < point.x_si.size(); ++i)
      x += fmt::format("{}{} = {}", i ? ", " : "", problem.variables[i].name,
                       study::ReadableKeyValue(problem.variables[i].name, point.x_si[i]));
    std::string metrics;
    for (const optim::ObjectiveTerm& term : problem.objective.terms)
      for (const optim::MetricSpread& s : optim::SpreadOverSamples(problem, point.scenarios, term.metric, 1.0))
        metrics += fmt::format("; {} {} {} nominal, {} .. {} over the samples", s.scenario, term.metric,
                               study::ReadableMetricValue(term.metric, s.nominal),
                               study::ReadableMetricValue(term.metric, s.min),
                               study::ReadableMetricValue(term.metric, s.max));
    return fmt::format("    {}: J = {:.6g}{} ({}){}\n", what, point.objective, point.feasible ? "" : " INFEASIBLE", x,
                       metrics);
  };
  b += line("nominal optimum", r.nominal_optimum);
  b += line("robust optimum ", result.optimum);
  return b + fmt::format("    (the nominal optimization: {} designs, {} simulated, {:.1f} s)\n", r.nominal_evaluations,
                         r.nominal_simulated, r.nominal_wall_time_s);
}

// Robust design (optim/uncertainty.h): the uncertainty and its sample set, the nominal run, and for the baseline,
// the nominal optimum and the robust optimum the objective over the samples and every objective and constraint
// metric per scenario over them (nominal value, min, median, the quantile, max, each sample): what robustness costs
// at the nominal values and buys over the samples.
nlohmann::ordered_json RobustJson(const OptimizeDefinition& definition, const optim::DesignProblem& problem,
                                  const DesignResult& result) {
  const optim::SampleLayout& layout = problem.samples;
  const OptimizeUncertaintyDef& u = definition.uncertain;
  const double q = layout.objective.aggregation == optim::SampleAggregation::kQuantile ? layout.objective.quantile
                                                                                      : layout.constraints.quantile;
  nlohmann::ordered_json j;
  nlohmann::ordered_json parameters = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < layout.parameters.size(); ++i)
    parameters.push_back({{"key", layout.parameters[i]}, {"distribution", layout.distributions[i]}});
  j["parameters"] = parameters;
  j["samples"] = layout.samples;
  j["sampling"] = optim::SamplingName(u.sampling);
  j["seed"] = u.seed;
  j["aggregate"] = {{"objective", optim::SampleAggregationName(layout.objective.aggregation)},
                    {"constraints", optim::SampleAggregationName(layout.constraints.aggregation)}};
  j["quantile"] = q;
  nlohmann::ordered_json values = nlohmann::ordered_json::array();
  for (const std::vector<double>& sample : layout.values) {
    nlohmann::ordered_json v = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < sample.size() && i < layout.parameters.size(); ++i) v[layout.parameters[i]] = sample[i];
    values.push_back(v);
  }
  j["sample_values"] = values;
  const optim::RobustComparison& r = result.robust;
  j["nominal_run"] = {{"computed", r.computed},
                      {"message", r.message},
                      {"status", optim::OptimizationStatusName(r.nominal_status)},
                      {"algorithm", r.nominal_algorithm},
                      {"evaluations", r.nominal_evaluations},
                      {"simulated", r.nominal_simulated},
                      {"wall_time_s", r.nominal_wall_time_s},
                      {"objective_nominal", NumberJson(r.nominal_objective)},
                      {"optimum_simulated_over_samples", r.nominal_optimum_simulated}};
  // the metrics shown: the objective's terms, then the constraints', each once
  std::vector<std::pair<std::string, std::string>> shown;  // metric, role
  auto show = [&](const std::string& metric, const std::string& role) {
    for (const auto& [m, existing] : shown)
      if (m == metric) return;
    shown.emplace_back(metric, role);
  };
  for (const optim::ObjectiveTerm& term : problem.objective.terms) show(term.metric, "objective");
  for (const optim::MetricConstraint& c : problem.constraints)
    show(c.metric, fmt::format("constraint {} {}", optim::ConstraintSenseName(c.sense), FormatNumber(c.limit)));
  auto spread = [&](const optim::MetricSpread& s) {
    nlohmann::ordered_json samples = nlohmann::ordered_json::array();
    for (double v : s.samples) samples.push_back(NumberJson(v));
    return nlohmann::ordered_json{{"nominal", NumberJson(s.nominal)}, {"min", NumberJson(s.min)},
                                  {"median", NumberJson(s.median)},   {"quantile", NumberJson(s.quantile)},
                                  {"max", NumberJson(s.max)},         {"samples", samples}};
  };
  auto design = [&](const DesignPoint& point) {
    nlohmann::ordered_json d;
    d["x"] = DesignJson(result, point);
    d["ok"] = point.ok;
    d["objective"] = NumberJson(point.objective);
    d["feasible"] = point.feasible;
    const std::vector<double> objectives = optim::SampleObjectives(problem, result.references, point.scenarios);
    nlohmann::ordered_json per_sample = nlohmann::ordered_json::array();
    for (double v : objectives) per_sample.push_back(NumberJson(v));
    d["sample_objectives"] = per_sample;
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    for (const auto& [metric, role] : shown) {
      nlohmann::ordered_json scenarios = nlohmann::ordered_json::object();
      for (const optim::MetricSpread& s : optim::SpreadOverSamples(problem, point.scenarios, metric, q))
        scenarios[s.scenario] = spread(s);
      metrics[metric] = {{"unit", MetricUnit(metric)}, {"role", role}, {"scenarios", scenarios}};
    }
    d["metrics"] = metrics;
    return d;
  };
  nlohmann::ordered_json designs;
  designs["baseline"] = design(result.baseline);
  if (r.computed) designs["nominal_optimum"] = design(r.nominal_optimum);
  designs["robust_optimum"] = design(result.optimum);
  j["designs"] = designs;
  return j;
}

}  // namespace

OptimizeRunOutcome RunOptimize(const Study& study, const std::filesystem::path& folder,
                               const OptimizeRunOptions& run_options) {
  const optim::DesignProblem problem = BuildDesignProblem(study.optimize, study.parameters);
  const optim::OptimizerOptions options = OptimizerOptionsOf(study.optimize, run_options.threads);
  const CsvLayout layout = Layout(problem);

  // the fingerprint: the effective study without the optimizer settings (a bigger budget may resume)
  Study hashed = study;
  hashed.optimize = WithoutOptimizerSettings(study.optimize);
  hashed.name.clear();
  hashed.description.clear();
  const std::string hash = Fingerprint(EffectiveStudyYaml(hashed));

  const std::filesystem::path csv_path = folder / "evaluations.csv";
  const std::filesystem::path meta_path = folder / kMetaFile;
  std::string rows;
  const std::vector<optim::DesignSeed> seeds = ReadSeeds(csv_path, meta_path, hash, problem, layout, &rows);
  const std::string header = HeaderText(layout);
  // written with the first evaluation (or at the end), so that a study the baseline shows to be bad input
  // leaves no file behind; the legend with the study hash first, so that an evaluations.csv is never without
  // the hash that lets a rerun replay it
  bool csv_written = false;
  auto write_csv = [&] {
    if (!csv_written) WriteFileAtomically(meta_path, MetaText(hash, layout));
    WriteFileAtomically(csv_path, header + rows);
    csv_written = true;
  };

  // the console: a short line now and then (cli/progress_bar.h), not one per design
  std::vector<std::string> variable_keys;
  for (const auto& v : problem.variables) variable_keys.push_back(v.name);
  OptimizationProgress progress(variable_keys);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const optim::DesignObserver observer = [&](const optim::DesignEvaluationRecord& r) {
    if (!r.replayed) {
      rows += CsvRow(layout, r);
      write_csv();
    }
    if (run_options.on_evaluation) {
      const std::string line = progress.Add(
          {r.index, r.replayed, r.ok, r.feasible, r.objective, r.x_si, r.message}, elapsed());
      if (!line.empty()) run_options.on_evaluation(line);
    }
  };
  // one optimum, or a Pareto front whose knee is the run's optimum (the rest of this function reports it)
  std::optional<optim::ParetoResult> front;
  if (study.optimize.pareto)
    front = optim::ParetoFront(problem, options, study::ParetoSpecOf(*study.optimize.pareto), seeds, observer);
  const DesignResult result = front ? front->chosen : optim::OptimizeDesign(problem, options, seeds, observer);
  if (run_options.on_evaluation)
    if (const std::string line = progress.Finish(elapsed()); !line.empty()) run_options.on_evaluation(line);

  if (result.status == optim::OptimizationStatus::kInvalidInput) {
    std::error_code ignored;
    if (csv_written && seeds.empty()) {  // only the rejected baseline
      std::filesystem::remove(csv_path, ignored);
      std::filesystem::remove(meta_path, ignored);
    }
    std::string message = result.message;
    if (!result.invalid_key.empty() && message.compare(0, result.invalid_key.size() + 2, result.invalid_key + ": ") == 0)
      message.erase(0, result.invalid_key.size() + 2);
    throw InputError(fmt::format("{}: optimize.{}: {}", WhereWritten(study.optimize, result.invalid_key),
                                 result.invalid_key.empty() ? std::string("optimizer") : result.invalid_key, message));
  }
  if (!csv_written) write_csv();

  // summary.json
  nlohmann::ordered_json summary;
  AddSummaryHeader(summary, study, result.ok(), result.message);
  nlohmann::ordered_json o;
  o["algorithm"] = result.algorithm;
  o["algorithm_note"] = result.algorithm_note;
  o["status"] = optim::OptimizationStatusName(result.status);
  o["termination"] = result.termination_reason;
  o["evaluations"] = result.evaluations;
  o["simulated"] = result.simulated;
  o["replayed"] = result.replayed;
  o["simulations"] = result.simulations;
  o["wall_time_s"] = result.wall_time_s;
  o["evaluations_per_second"] = NumberJson(result.evaluations_per_second);
  o["objective"] = {{"terms", result.term_metrics}, {"aggregate", result.aggregation}, {"references", result.references}};
  // the drops with their histories and verdicts: of the study's scenarios (a robust problem's nominal cases)
  const optim::DesignProblem shown = optim::NominalProblem(problem);
  const std::vector<SimulationResult> runs = SimulateScenarioDrops(shown, result, run_options.threads);
  const auto baseline_verdicts = ScenarioVerdicts(shown, result, runs, 0);
  const auto optimum_verdicts = ScenarioVerdicts(shown, result, runs, 1);
  o["baseline"] = PointJson(result, result.baseline, problem);
  o["optimum"] = PointJson(result, result.optimum, problem);
  std::vector<std::pair<std::string, std::vector<study::Verdict>>> sets;
  for (std::size_t s = 0; s < optimum_verdicts.size(); ++s) {
    const std::string& name = problem.scenarios[s].name;
    o["baseline"]["scenarios"][name]["verdicts"] = VerdictsJson(baseline_verdicts[s]);
    o["optimum"]["scenarios"][name]["verdicts"] = VerdictsJson(optimum_verdicts[s]);
    sets.emplace_back("scenario " + name, optimum_verdicts[s]);
  }
  // the optimization's, then per verdict the worst scenario of the optimum
  std::vector<study::Verdict> verdicts = OptimizerVerdicts(result);
  for (study::Verdict& v : study::WorstOf(sets)) verdicts.push_back(std::move(v));
  o["improvement_percent"] = NumberJson(result.improvement_percent);
  nlohmann::ordered_json constraints = nlohmann::ordered_json::array();
  for (const optim::ConstraintActivity& c : result.constraints)
    constraints.push_back({{"metric", c.metric},
                           {"sense", optim::ConstraintSenseName(c.sense)},
                           {"limit", NumberJson(c.limit)},
                           {"value", NumberJson(c.value)},
                           {"margin", NumberJson(c.margin)},
                           {"relative_margin", NumberJson(c.relative_margin)},
                           {"activity", optim::ConstraintStateName(c.state)}});
  o["constraints"] = constraints;
  o["what_holds_the_optimum"] = HoldsJson(problem, result);
  o["whirl"] = WhirlJson(result);
  if (problem.samples.robust()) o["robust"] = RobustJson(study.optimize, problem, result);
  if (front) o["pareto"] = ParetoJson(problem, *front);
  summary["optimize"] = o;
  summary["verdict"] = study::VerdictStateName(study::WorstState(verdicts));
  summary["verdicts"] = VerdictsJson(verdicts);

  // best.yaml: a simulate study of the optimum design (the first scenario's overrides are not applied)
  if (!result.optimum.x_si.empty()) {
    Study best;
    best.name = study.name + "_best";
    best.kind = StudyKind::kSimulate;
    best.description = fmt::format("the optimum of optimize study '{}' (objective {:.6g}, {} evaluations); the "
                                   "scenarios' overrides are not applied",
                                   study.name, result.optimum.objective, result.evaluations);
    best.parameters.model = result.optimum_model;
    best.parameters.options = study.parameters.options;
    WriteFileAtomically(folder / "best.yaml", EffectiveStudyYaml(best));
  }
  if (front) WriteParetoFront(study, problem, *front, folder);
  WriteFileAtomically(folder / "summary.json", summary.dump(2) + "\n");
  WriteScenarioTraces(shown, runs, folder, run_options.threads);

  OptimizeRunOutcome outcome;
  outcome.verdict = study::WorstState(verdicts);
  outcome.ok = result.ok();
  outcome.message = result.message;
  std::string& b = outcome.brief;
  b += fmt::format("optimize: {} ({}), {} evaluations in {:.1f} s (replayed {}, computed {})\n",
                   optim::OptimizationStatusName(result.status), result.algorithm, result.evaluations,
                   result.wall_time_s, result.replayed, result.simulated);
  b += fmt::format("  objective: baseline {:.6g} -> optimum {:.6g} ({:+.1f} %)\n", result.baseline.objective,
                   result.optimum.objective, -result.improvement_percent);
  for (std::size_t s = 0; s < shown.scenarios.size(); ++s)
    b += fmt::format("  {}: peak radial force {} -> {}, inner-ring temperature rise {:.3g} -> {:.3g} K\n",
                     problem.scenarios[s].name,
                     study::ReadableMetricValue("peak_radial_force_N", ScenarioMetric(result.baseline, s, "peak_radial_force_N")),
                     study::ReadableMetricValue("peak_radial_force_N", ScenarioMetric(result.optimum, s, "peak_radial_force_N")),
                     ScenarioMetric(result.baseline, s, "temperature_rise_K.inner_ring"),
                     ScenarioMetric(result.optimum, s, "temperature_rise_K.inner_ring"));
  std::string x;
  for (std::size_t i = 0; i < result.optimum.x_si.size(); ++i)
    x += fmt::format("{}{} = {}", i ? ", " : "", problem.variables[i].name,
                     study::ReadableKeyValue(problem.variables[i].name, result.optimum.x_si[i]));
  b += "  optimum: " + x + "\n";
  // what holds the optimum, and what the design did to the whirl
  if (result.sensitivity.computed) {
    b += fmt::format("  what holds the optimum ({}; {} extra designs, {} simulated, {:.1f} s):\n",
                     result.sensitivity.method, result.sensitivity.points, result.sensitivity.evaluated,
                     result.sensitivity.wall_time_s);
    for (std::size_t j = 0; j < result.sensitivity.variables.size() && j < problem.variables.size(); ++j) {
      const optim::VariableSensitivity& v = result.sensitivity.variables[j];
      if (v.bound == optim::VariableSensitivity::Bound::kNone) continue;
      const bool lower = v.bound == optim::VariableSensitivity::Bound::kLower;
      const study::KeySpec* spec = study::FindKey(problem.variables[j].name);
      if (spec && !spec->range.Contains(optim::RelaxedBound(problem.variables[j], lower, optim::kRelaxationFraction))) {
        b += fmt::format("    {} on its {} bound: relaxing it by 10 % of its span would leave what the key allows "
                         "({})\n",
                         problem.variables[j].name, optim::BoundName(v.bound), spec->range.Describe(spec->SiUnit()));
        continue;
      }
      // a slope whose perturbed point failed, or an objective of 0, gives no percentage to print
      if (!std::isfinite(v.relaxation_change) || result.optimum.objective == 0) {
        b += fmt::format("    {} on its {} bound: what relaxing it would buy is not known (its perturbed design "
                         "failed, or the objective is 0)\n",
                         problem.variables[j].name, optim::BoundName(v.bound));
        continue;
      }
      b += fmt::format("    {} on its {} bound: relaxing it by 10 % of its span would change the objective by "
                       "about {:+.1f} % ({})\n",
                       problem.variables[j].name, optim::BoundName(v.bound),
                       100 * v.relaxation_change / std::abs(result.optimum.objective),
                       LinearEstimateNote(v.relaxation_change, result.optimum.objective));
    }
  }
  if (!result.whirl.summary.empty()) b += "  " + result.whirl.summary + "\n";
  if (problem.samples.robust()) b += RobustBrief(problem, result);
  for (std::size_t j = 0; j < result.constraints.size(); ++j) {
    const optim::ConstraintActivity& c = result.constraints[j];
    b += fmt::format("  constraint {} {} {}: {} ({})", c.metric, optim::ConstraintSenseName(c.sense),
                     study::ReadableMetricValue(c.metric, c.limit), study::ReadableMetricValue(c.metric, c.value),
                     optim::ConstraintStateName(c.state));
    // an active constraint holds the optimum: what relaxing its limit by 10 % of its scale would buy
    const bool known = result.sensitivity.computed && j < result.sensitivity.constraints.size();
    if (known && result.sensitivity.constraints[j].active && result.optimum.objective != 0 &&
        std::isfinite(result.sensitivity.constraints[j].relaxation_change)) {
      const optim::ConstraintSensitivity& cs = result.sensitivity.constraints[j];
      b += fmt::format(": it holds the optimum (multiplier {:.3g}); relaxing the limit by 10 % would change the "
                       "objective by about {:+.1f} % ({})",
                       cs.multiplier, 100 * cs.relaxation_change / std::abs(result.optimum.objective),
                       LinearEstimateNote(cs.relaxation_change, result.optimum.objective));
    }
    b += "\n";
  }
  if (!result.ok()) b += "  " + result.message + "\n";
  if (front) b += ParetoBrief(problem, *front);
  b += study::VerdictLines(verdicts);
  return outcome;
}

}  // namespace tdb::cli
