#include "optim/optimize_design.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "optim/uncertainty.h"

namespace tdb::optim {
namespace {

const std::vector<ScenarioOutcome>& NoScenarios() {
  static const std::vector<ScenarioOutcome> none;
  return none;
}

DesignEvaluationRecord RecordOf(const EvaluatedPoint& point) {
  DesignEvaluationRecord record;
  record.index = point.index;
  record.replayed = point.replayed;
  record.x_si = point.natural;
  record.x_scaled = point.x;
  record.ok = point.value.ok;
  record.message = point.value.message;
  record.objective = point.value.ok ? point.value.objective : kNaN;
  record.constraint_residuals = point.value.constraints;
  record.feasible = point.feasible;
  const DesignDetails* details = DetailsOf(point.value);
  record.scenarios = details ? &details->scenarios : &NoScenarios();
  if (details) {
    record.objective_terms = details->objective_terms;
    record.constraint_values = details->constraint_values;
  }
  return record;
}

DesignPoint PointOf(const EvaluatedPoint& point) {
  const DesignEvaluationRecord record = RecordOf(point);
  DesignPoint design;
  design.x_si = record.x_si;
  design.x_scaled = record.x_scaled;
  design.ok = record.ok;
  design.message = record.message;
  design.objective = record.objective;
  design.objective_terms = record.objective_terms;
  design.constraint_values = record.constraint_values;
  design.feasible = record.feasible;
  design.scenarios = *record.scenarios;
  return design;
}

// the seeds' outcomes in the problem's scenario order, or the located reason why a seed does not fit
std::optional<std::string> OrderSeed(const DesignProblem& problem, const DesignSeed& seed, std::size_t index,
                                     std::vector<ScenarioOutcome>* ordered) {
  const std::string where = "seeds[" + std::to_string(index) + "]: ";
  if (seed.x_si.size() != problem.variables.size())
    return where + "has " + std::to_string(seed.x_si.size()) + " design values, the problem " +
           std::to_string(problem.variables.size()) + " variables";
  std::map<std::string, const ScenarioOutcome*> by_name;
  for (const ScenarioOutcome& outcome : seed.scenarios) by_name[outcome.scenario] = &outcome;
  ordered->clear();
  for (const Scenario& scenario : problem.scenarios) {
    auto found = by_name.find(scenario.name);
    if (found == by_name.end()) return where + "has no outcome for scenario '" + scenario.name + "'";
    ordered->push_back(*found->second);
  }
  if (seed.scenarios.size() != problem.scenarios.size())
    return where + "has " + std::to_string(seed.scenarios.size()) + " scenario outcomes, the problem " +
           std::to_string(problem.scenarios.size()) + " scenarios";
  return std::nullopt;
}

std::string Number(double value, int precision = 6) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

// The seeds' outcomes of the scenarios of `nominal` (matched by name): a robust run's records replayed into its
// nominal problem.
std::vector<DesignSeed> NominalSeeds(const DesignProblem& nominal, const std::vector<DesignSeed>& seeds) {
  std::vector<DesignSeed> kept;
  for (const DesignSeed& seed : seeds) {
    DesignSeed s;
    s.x_si = seed.x_si;
    for (const Scenario& scenario : nominal.scenarios)
      for (const ScenarioOutcome& outcome : seed.scenarios)
        if (outcome.scenario == scenario.name) s.scenarios.push_back(outcome);
    if (s.scenarios.size() == nominal.scenarios.size()) kept.push_back(std::move(s));
  }
  return kept;
}

DesignResult RunDesign(const DesignProblem& problem, const OptimizerOptions& options,
                       const std::vector<DesignSeed>& seeds, const DesignObserver& observer,
                       const DesignPoint* compare);

}  // namespace

const char* ConstraintStateName(ConstraintState state) {
  switch (state) {
    case ConstraintState::kActive: return "active";
    case ConstraintState::kInactive: return "inactive";
    case ConstraintState::kViolated: return "violated";
  }
  return "violated";
}

std::vector<ConstraintActivity> ConstraintActivities(const DesignProblem& problem, const DesignPoint& point,
                                                     const OptimizerOptions& options) {
  std::vector<ConstraintActivity> activities;
  for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
    const MetricConstraint& c = problem.constraints[i];
    ConstraintActivity activity;
    activity.metric = c.metric;
    activity.sense = c.sense;
    activity.limit = c.limit;
    activity.value = i < point.constraint_values.size() ? point.constraint_values[i] : kNaN;
    activity.margin = c.sense == ConstraintSense::kAtMost ? c.limit - activity.value : activity.value - c.limit;
    activity.relative_margin = activity.margin / c.EffectiveScale();
    if (!(activity.relative_margin >= -options.feasibility_tolerance)) activity.state = ConstraintState::kViolated;
    else if (activity.relative_margin <= options.active_constraint_tolerance) activity.state = ConstraintState::kActive;
    else activity.state = ConstraintState::kInactive;
    activities.push_back(activity);
  }
  return activities;
}

DesignResult OptimizeDesign(const DesignProblem& problem, const OptimizerOptions& options,
                            const std::vector<DesignSeed>& seeds, const DesignObserver& observer) {
  if (!problem.samples.robust() || FindProblem(problem)) return RunDesign(problem, options, seeds, observer, nullptr);
  // robust: the nominal problem first (cheap: S drops a design against S (1 + K)), then the robust one, which
  // judges the nominal optimum over the samples after its own designs
  const auto start = std::chrono::steady_clock::now();
  const DesignProblem nominal = NominalProblem(problem);
  const DesignResult nominal_result = RunDesign(nominal, options, NominalSeeds(nominal, seeds), {}, nullptr);
  // its best design even when the nominal problem ended infeasible or on its budget: what it would pick
  const bool have_nominal = nominal_result.optimum.ok && !nominal_result.optimum.x_scaled.empty();
  DesignResult result = RunDesign(problem, options, seeds, observer, have_nominal ? &nominal_result.optimum : nullptr);
  RobustComparison& r = result.robust;
  r.nominal_status = nominal_result.status;
  r.nominal_algorithm = nominal_result.algorithm;
  r.nominal_evaluations = nominal_result.evaluations;
  r.nominal_simulated = nominal_result.simulated;
  r.nominal_wall_time_s = nominal_result.wall_time_s;
  r.nominal_objective = nominal_result.optimum.objective;
  if (!have_nominal) r.message = "the nominal optimization evaluated no usable design: " + nominal_result.message;
  else if (!nominal_result.ok() || !nominal_result.optimum.feasible)
    r.message = "the nominal optimization ended " + std::string(OptimizationStatusName(nominal_result.status)) +
                (nominal_result.optimum.feasible ? "" : " (its best design infeasible)") + ": " + nominal_result.message;
  else if (!r.computed && r.message.empty()) r.message = "the robust run ended before the nominal optimum was judged";
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

DesignResult RunDesign(const DesignProblem& problem, const OptimizerOptions& options,
                       const std::vector<DesignSeed>& seeds, const DesignObserver& observer,
                       const DesignPoint* compare) {
  const auto start = std::chrono::steady_clock::now();
  DesignResult result;
  for (const DesignVariable& v : problem.variables) result.variable_names.push_back(v.name);
  for (const Scenario& s : problem.scenarios) result.scenario_names.push_back(s.name);
  for (const ObjectiveTerm& term : problem.objective.terms) result.term_metrics.push_back(term.metric);
  result.aggregation = AggregationName(problem.objective.aggregation);
  auto finish = [&]() -> DesignResult& {
    result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.simulations = result.simulated * static_cast<int>(problem.scenarios.size());
    result.evaluations_per_second = result.wall_time_s > 0 ? result.simulated / result.wall_time_s : 0;
    return result;
  };

  // validate the problem, the options and the seeds before simulating anything
  std::string why;
  if (auto located = FindProblem(problem)) {
    result.status = OptimizationStatus::kInvalidInput;
    result.message = located->key + ": " + located->message;
    result.invalid_key = located->key;
    return finish();
  }
  if (!options.IsValid(&why)) {
    result.status = OptimizationStatus::kInvalidInput;
    result.message = "optimizer." + why;
    return finish();
  }
  std::vector<std::vector<ScenarioOutcome>> seed_outcomes(seeds.size());
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    if (auto problem_with_seed = OrderSeed(problem, seeds[i], i, &seed_outcomes[i])) {
      result.status = OptimizationStatus::kInvalidInput;
      result.message = *problem_with_seed;
      return finish();
    }
  }

  // the baseline: replayed from a seed when one has exactly the initial design, simulated otherwise
  DesignEvaluator evaluator(problem, options.max_threads);
  std::vector<double> x0_si;
  for (const DesignVariable& v : problem.variables) x0_si.push_back(v.initial);
  const std::vector<double> x0 = ToScaled(problem.variables, x0_si);
  evaluator.SetAnchor(x0, x0_si);
  int baseline_seed = -1;
  for (std::size_t i = 0; i < seeds.size() && baseline_seed < 0; ++i)
    if (seeds[i].x_si == x0_si) baseline_seed = static_cast<int>(i);
  const std::vector<ScenarioOutcome> baseline_outcomes =
      baseline_seed >= 0 ? seed_outcomes[baseline_seed] : evaluator.SimulateDesign(x0_si);
  bool baseline_simulated_ok = true;
  for (const ScenarioOutcome& outcome : baseline_outcomes) baseline_simulated_ok = baseline_simulated_ok && outcome.ok();
  // a reference the baseline cannot give ends the run before any evaluation is recorded: the input is at fault
  if (baseline_simulated_ok) {
    if (const std::optional<ParameterProblem> reference_problem = evaluator.SetReferences(baseline_outcomes)) {
      result.status = OptimizationStatus::kInvalidInput;
      result.message = reference_problem->key + ": " + reference_problem->message;
      result.invalid_key = reference_problem->key;
      result.simulated = baseline_seed >= 0 ? 0 : 1;
      return finish();
    }
  }

  // the cache, told about every distinct design through the observer; the seeds go in before anything is asked
  EvaluationCache::Observer record_observer;
  if (observer) record_observer = [&observer](const EvaluatedPoint& point) { observer(RecordOf(point)); };
  EvaluationCache cache(evaluator, options.feasibility_tolerance, options.max_threads, record_observer);
  for (std::size_t i = 0; i < seeds.size(); ++i) cache.Seed(seeds[i].x_si, evaluator.Score(seed_outcomes[i]));
  const EvaluatedPoint& baseline =
      baseline_seed >= 0 ? cache.Evaluate(x0) : cache.Insert(x0, evaluator.Score(baseline_outcomes));
  result.baseline = PointOf(baseline);
  result.references = evaluator.references();
  auto count = [&] {
    result.evaluations = cache.distinct_points();
    result.simulated = cache.evaluated();
    result.replayed = cache.replayed();
  };

  // a baseline that cannot be scored ends the run
  if (!baseline.value.ok) {
    bool invalid = false;
    for (std::size_t s = 0; s < baseline_outcomes.size(); ++s) {
      if (baseline_outcomes[s].status != SimulationStatus::kInvalidInput || invalid) continue;
      invalid = true;
      result.invalid_key = "scenarios[" + std::to_string(s) + "]";
    }
    result.status = invalid ? OptimizationStatus::kInvalidInput : OptimizationStatus::kFailed;
    result.message = "the baseline design fails: " + baseline.value.message;
    count();
    return finish();
  }

  // the optimizer, in scaled unit coordinates from the baseline
  SearchSpace space;
  space.lower.assign(problem.variables.size(), 0.0);
  space.upper.assign(problem.variables.size(), 1.0);
  space.initial = x0;
  const MinimizeResult run = Minimize(cache, space, options);
  result.status = run.status;
  result.message = run.message;
  result.termination_reason = run.termination_reason;
  result.algorithm = run.algorithm;
  result.algorithm_note = run.algorithm_note;
  result.optimum = PointOf(run.best);
  result.optimum_model = problem.ModelAt(result.optimum.x_si);
  if (result.baseline.ok && result.optimum.ok && result.baseline.objective != 0)
    result.improvement_percent =
        100.0 * (result.baseline.objective - result.optimum.objective) / std::fabs(result.baseline.objective);

  // constraint activity at the optimum
  result.constraints = ConstraintActivities(problem, result.optimum, options);
  count();

  // what holds the optimum, through the same cache (a design the optimizer evaluated is not simulated again):
  // Ipopt's multipliers when its final iterate is the optimum, else one-sided differences with Ipopt's step
  if (result.ok() && run.best.value.ok) {
    std::vector<bool> active;
    for (const ConstraintActivity& c : result.constraints) active.push_back(c.state == ConstraintState::kActive);
    const double step = options.finite_difference_step > 0 ? options.finite_difference_step
                                                           : FiniteDifferenceStep(evaluator.RelativeNoise());
    // an interior-point run stopped by its budget ends on multipliers of a barrier problem (about mu over the
    // distance to a bound), not of the optimum: only a converged run's are used
    const bool converged = run.status == OptimizationStatus::kConverged;
    result.sensitivity = SensitivityAtOptimum(cache, space, run.best.x, active, step,
                                              converged ? run.multipliers : std::nullopt);
  }
  if (result.baseline.ok && result.optimum.ok) {
    // of the study's scenarios: a robust problem's nominal cases come first
    const DesignProblem reviewed = NominalProblem(problem);
    const auto first = [&](const std::vector<ScenarioOutcome>& all) {
      return std::vector<ScenarioOutcome>(all.begin(), all.begin() + std::min(all.size(), reviewed.scenarios.size()));
    };
    result.whirl = ReviewWhirl(reviewed, result.baseline.x_si, first(result.baseline.scenarios), result.optimum.x_si,
                               first(result.optimum.scenarios));
  }
  // robust design: the nominal optimum over the samples, through this run's cache (x_scaled of the same
  // variables: the cache key is exactly the nominal run's design)
  if (compare) {
    const int before = cache.evaluated();
    result.robust.nominal_optimum = PointOf(cache.Evaluate(compare->x_scaled));
    result.robust.nominal_optimum_simulated = cache.evaluated() - before;
    result.robust.computed = true;
  }
  return finish();
}

}  // namespace

std::string DesignResult::BriefReport() const {
  std::ostringstream out;
  out << "optimization: " << OptimizationStatusName(status);
  if (!termination_reason.empty()) out << " (" << termination_reason << ")";
  if (!algorithm.empty()) out << " with " << algorithm;
  out << "\n";
  if (!message.empty()) out << "  " << message << "\n";
  if (!algorithm_note.empty()) out << "  note: " << algorithm_note << "\n";
  out << "  " << evaluations << " evaluations (" << simulated << " simulated, " << replayed << " replayed; "
      << simulations << " simulations) in " << Number(wall_time_s, 3) << " s";
  if (simulated > 0) out << ", " << Number(evaluations_per_second, 3) << " evaluations/s";
  out << "\n";
  if (!baseline.ok) return out.str();
  out << "  objective: " << Number(baseline.objective) << " -> " << Number(optimum.objective);
  if (std::isfinite(improvement_percent)) out << " (improvement " << Number(improvement_percent, 3) << " %)";
  out << (optimum.feasible ? "" : " INFEASIBLE") << "\n";
  out << "  design (baseline -> optimum, SI):\n";
  for (std::size_t j = 0; j < variable_names.size() && j < optimum.x_si.size(); ++j)
    out << "    " << std::left << std::setw(36) << variable_names[j] << std::right << Number(baseline.x_si[j])
        << " -> " << Number(optimum.x_si[j]) << "\n";
  if (!optimum.objective_terms.empty()) {
    out << "  objective terms, " << aggregation << " over " << scenario_names.size()
        << " scenarios (baseline -> optimum):\n";
    for (std::size_t i = 0; i < optimum.objective_terms.size() && i < baseline.objective_terms.size(); ++i)
      out << "    " << std::left << std::setw(36) << (i < term_metrics.size() ? term_metrics[i] : "?") << std::right
          << Number(baseline.objective_terms[i]) << " -> " << Number(optimum.objective_terms[i]) << " (reference "
          << Number(i < references.size() ? references[i] : kNaN) << ")\n";
  }
  if (sensitivity.computed) {
    out << "  what holds the optimum (" << sensitivity.method << "; " << sensitivity.evaluated
        << " extra designs simulated):\n";
    for (std::size_t j = 0; j < sensitivity.variables.size() && j < variable_names.size(); ++j) {
      const VariableSensitivity& v = sensitivity.variables[j];
      if (v.bound == VariableSensitivity::Bound::kNone) continue;
      out << "    " << variable_names[j] << " on its " << BoundName(v.bound) << " bound: relaxing it by "
          << Number(100 * kRelaxationFraction, 2) << " % of its span would change the objective by about "
          << Number(v.relaxation_change, 3) << " (linear estimate)\n";
    }
  }
  if (!whirl.summary.empty()) out << "  whirl: " << whirl.summary << "\n";
  if (robust.computed)
    out << "  robust design: the nominal optimum (without the uncertainty, " << robust.nominal_evaluations
        << " designs) scores " << Number(robust.nominal_optimum.objective) << " over the samples"
        << (robust.nominal_optimum.feasible ? "" : " INFEASIBLE") << ", the robust optimum " << Number(optimum.objective)
        << "\n";
  else if (!robust.message.empty())
    out << "  robust design: " << robust.message << "\n";
  if (!constraints.empty()) {
    out << "  constraints at the optimum:\n";
    for (const ConstraintActivity& c : constraints)
      out << "    " << c.metric << " " << ConstraintSenseName(c.sense) << " " << Number(c.limit) << ": "
          << Number(c.value) << " (margin " << Number(c.margin) << ", " << ConstraintStateName(c.state) << ")\n";
  }
  return out.str();
}

}  // namespace tdb::optim
