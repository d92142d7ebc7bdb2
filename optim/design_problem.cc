#include "optim/design_problem.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <sstream>

#include "core/parallel_for.h"

namespace tdb::optim {
namespace {

constexpr WhirlState kWhirlStates[] = {WhirlState::kNoContact,          WhirlState::kBouncing,
                                       WhirlState::kSynchronousWhirl,   WhirlState::kSubsynchronousWhip,
                                       WhirlState::kSupersynchronousWhirl, WhirlState::kBackwardWhirl};

std::string Number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// Levenshtein distance, for "did you mean" on metric names
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> UnknownMetric(const std::string& name) {
  const std::vector<std::string> names = DesignMetricNames();
  if (std::find(names.begin(), names.end(), name) != names.end()) return std::nullopt;
  std::string message = "unknown metric '" + name + "'";
  std::size_t best = name.size() / 2 + 2;
  std::string suggestion;
  for (const std::string& candidate : names) {
    const std::size_t distance = EditDistance(name, candidate);
    if (distance < best) best = distance, suggestion = candidate;
  }
  if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
  return message;
}

double Log10(double value) { return std::log10(value); }

}  // namespace

const char* ScalingName(Scaling scaling) { return scaling == Scaling::kLog ? "log" : "linear"; }

double ToScaled(const DesignVariable& v, double si) {
  if (v.scaling == Scaling::kLog) return (Log10(si) - Log10(v.lower)) / (Log10(v.upper) - Log10(v.lower));
  return (si - v.lower) / (v.upper - v.lower);
}

double ToSi(const DesignVariable& v, double scaled) {
  if (!(scaled > 0)) return v.lower;  // also NaN: never outside the bounds
  if (scaled >= 1) return v.upper;
  if (v.scaling == Scaling::kLog)
    return std::pow(10.0, Log10(v.lower) + scaled * (Log10(v.upper) - Log10(v.lower)));
  return v.lower + scaled * (v.upper - v.lower);
}

std::vector<double> ToScaled(const std::vector<DesignVariable>& variables, const std::vector<double>& si) {
  std::vector<double> scaled(variables.size());
  for (std::size_t j = 0; j < variables.size(); ++j) scaled[j] = ToScaled(variables[j], si[j]);
  return scaled;
}

std::vector<double> ToSi(const std::vector<DesignVariable>& variables, const std::vector<double>& scaled) {
  std::vector<double> si(variables.size());
  for (std::size_t j = 0; j < variables.size(); ++j) si[j] = ToSi(variables[j], scaled[j]);
  return si;
}

std::string WhirlStateIndicator(WhirlState state) { return std::string("is_") + WhirlStateName(state); }

MetricValues DesignMetrics(const DropMetrics& metrics) {
  MetricValues values = NamedScalarMetrics(metrics);
  for (WhirlState state : kWhirlStates)
    values.emplace_back(WhirlStateIndicator(state), metrics.whirl_state == state ? 1.0 : 0.0);
  return values;
}

std::vector<std::string> DesignMetricNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const auto& [name, value] : DesignMetrics(DropMetrics{})) all.push_back(name);
    return all;
  }();
  return names;
}

std::optional<double> FindMetric(const MetricValues& metrics, const std::string& name) {
  for (const auto& [key, value] : metrics)
    if (key == name) return value;
  return std::nullopt;
}

const char* AggregationName(Aggregation aggregation) {
  switch (aggregation) {
    case Aggregation::kMax: return "max";
    case Aggregation::kMean: return "mean";
    case Aggregation::kMin: return "min";
  }
  return "max";
}

double Aggregate(Aggregation aggregation, const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  switch (aggregation) {
    case Aggregation::kMax: return *std::max_element(values.begin(), values.end());
    case Aggregation::kMin: return *std::min_element(values.begin(), values.end());
    case Aggregation::kMean: {
      double sum = 0;
      for (double v : values) sum += v;
      return sum / static_cast<double>(values.size());
    }
  }
  return kNaN;
}

const char* SampleAggregationName(SampleAggregation aggregation) {
  switch (aggregation) {
    case SampleAggregation::kWorst: return "worst";
    case SampleAggregation::kMean: return "mean";
    case SampleAggregation::kQuantile: return "quantile";
  }
  return "worst";
}

std::optional<SampleAggregation> SampleAggregationFromName(const std::string& name) {
  for (SampleAggregation a : {SampleAggregation::kWorst, SampleAggregation::kMean, SampleAggregation::kQuantile})
    if (name == SampleAggregationName(a)) return a;
  return std::nullopt;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty() || !(q >= 0 && q <= 1)) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * q;
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= values.size()) return values.back();
  return values[below] + (h - static_cast<double>(below)) * (values[below + 1] - values[below]);
}

double SampleAggregate(const SampleStatistic& statistic, bool larger_is_worse, const std::vector<double>& values) {
  for (double v : values)
    if (std::isnan(v)) return kNaN;
  switch (statistic.aggregation) {
    case SampleAggregation::kWorst: return Aggregate(larger_is_worse ? Aggregation::kMax : Aggregation::kMin, values);
    case SampleAggregation::kMean: return Aggregate(Aggregation::kMean, values);
    case SampleAggregation::kQuantile: return Quantile(values, statistic.Level(larger_is_worse));
  }
  return kNaN;
}

const char* ConstraintSenseName(ConstraintSense sense) { return sense == ConstraintSense::kAtMost ? "<=" : ">="; }

Aggregation MetricConstraint::EffectiveAggregation() const {
  if (aggregation) return *aggregation;
  return sense == ConstraintSense::kAtMost ? Aggregation::kMax : Aggregation::kMin;
}

double MetricConstraint::EffectiveScale() const {
  if (scale) return *scale;
  return limit != 0 ? std::fabs(limit) : 1.0;
}

MetricConstraint RequireWhirlState(WhirlState state) {
  MetricConstraint constraint;
  constraint.metric = WhirlStateIndicator(state);
  constraint.sense = ConstraintSense::kAtLeast;
  constraint.limit = 0.5;
  return constraint;
}

ModelParameters DesignProblem::ModelAt(const std::vector<double>& x_si, int scenario) const {
  ModelParameters model = base_model;
  for (std::size_t j = 0; j < variables.size() && j < x_si.size(); ++j) variables[j].set(model, x_si[j]);
  if (scenario >= 0 && static_cast<std::size_t>(scenario) < scenarios.size() && scenarios[scenario].apply)
    scenarios[scenario].apply(model);
  return model;
}

std::optional<ParameterProblem> FindProblem(const DesignProblem& problem) {
  auto at = [](const std::string& list, std::size_t i, const std::string& field) {
    return list + "[" + std::to_string(i) + "]" + (field.empty() ? "" : "." + field);
  };
  // design variables: names, setters, bounds in order, the initial value inside
  if (problem.variables.empty()) return ParameterProblem{"design_variables", "at least one design variable is needed"};
  std::set<std::string> names;
  for (std::size_t i = 0; i < problem.variables.size(); ++i) {
    const DesignVariable& v = problem.variables[i];
    const std::string who = " (" + v.name + ")";
    if (v.name.empty()) return ParameterProblem{at("design_variables", i, "name"), "a design variable needs a name"};
    if (!names.insert(v.name).second)
      return ParameterProblem{at("design_variables", i, "name"), "'" + v.name + "' is a design variable twice"};
    if (!v.set) return ParameterProblem{at("design_variables", i, ""), "no setter for '" + v.name + "'"};
    if (!std::isfinite(v.lower))
      return ParameterProblem{at("design_variables", i, "lower"), Number(v.lower) + " must be finite" + who};
    if (!std::isfinite(v.upper))
      return ParameterProblem{at("design_variables", i, "upper"), Number(v.upper) + " must be finite" + who};
    if (!(v.lower < v.upper))
      return ParameterProblem{at("design_variables", i, "upper"),
                              Number(v.upper) + " must be > lower " + Number(v.lower) + who};
    if (v.scaling == Scaling::kLog && !(v.lower > 0))
      return ParameterProblem{at("design_variables", i, "lower"),
                              Number(v.lower) + " must be > 0 for log scaling" + who};
    if (!(v.initial >= v.lower && v.initial <= v.upper))
      return ParameterProblem{at("design_variables", i, "initial"), Number(v.initial) + " must be in [" +
                                                                        Number(v.lower) + ", " + Number(v.upper) +
                                                                        "]" + who};
  }
  // scenarios: named, unique
  if (problem.scenarios.empty()) return ParameterProblem{"scenarios", "at least one scenario is needed"};
  std::set<std::string> scenario_names;
  for (std::size_t i = 0; i < problem.scenarios.size(); ++i) {
    const std::string& name = problem.scenarios[i].name;
    if (name.empty()) return ParameterProblem{at("scenarios", i, "name"), "a scenario needs a name"};
    if (!scenario_names.insert(name).second)
      return ParameterProblem{at("scenarios", i, "name"), "'" + name + "' is a scenario name twice"};
  }
  // a robust problem: the S nominal scenarios and S x K sample cases, a quantile level in [0, 1]
  const SampleLayout& layout = problem.samples;
  if (layout.robust()) {
    if (problem.scenarios.size() != layout.scenarios * (1 + layout.samples))
      return ParameterProblem{"scenarios", "have " + std::to_string(problem.scenarios.size()) + " scenarios for " +
                                               std::to_string(layout.scenarios) + " scenarios x (1 + " +
                                               std::to_string(layout.samples) + " samples)"};
    if (layout.values.size() != layout.samples)
      return ParameterProblem{"uncertain.samples", "have " + std::to_string(layout.values.size()) +
                                                       " sample values for " + std::to_string(layout.samples) + " samples"};
    for (const SampleStatistic* s : {&layout.objective, &layout.constraints})
      if (!(s->quantile >= 0 && s->quantile <= 1))
        return ParameterProblem{"uncertain.quantile", Number(s->quantile) + " must be in [0, 1]"};
  }
  // objective
  if (problem.objective.terms.empty()) return ParameterProblem{"objective", "at least one objective term is needed"};
  for (std::size_t i = 0; i < problem.objective.terms.size(); ++i) {
    const ObjectiveTerm& term = problem.objective.terms[i];
    if (auto unknown = UnknownMetric(term.metric)) return ParameterProblem{at("objective.terms", i, "metric"), *unknown};
    if (!std::isfinite(term.weight) || term.weight == 0)
      return ParameterProblem{at("objective.terms", i, "weight"), Number(term.weight) + " must be finite and != 0"};
    if (term.reference && (!std::isfinite(*term.reference) || *term.reference == 0))
      return ParameterProblem{at("objective.terms", i, "reference"),
                              Number(*term.reference) + " must be finite and != 0"};
  }
  // constraints
  for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
    const MetricConstraint& c = problem.constraints[i];
    if (auto unknown = UnknownMetric(c.metric)) return ParameterProblem{at("constraints", i, "metric"), *unknown};
    if (!std::isfinite(c.limit)) return ParameterProblem{at("constraints", i, "limit"), Number(c.limit) + " must be finite"};
    if (c.scale && !(std::isfinite(*c.scale) && *c.scale > 0))
      return ParameterProblem{at("constraints", i, "scale"), Number(*c.scale) + " must be finite and > 0"};
  }
  // the shared simulation options (keys "simulation.*")
  return FindProblem(problem.simulation);
}

std::optional<SimulationStatus> SimulationStatusFromName(const std::string& name) {
  for (SimulationStatus status :
       {SimulationStatus::kOk, SimulationStatus::kInvalidInput, SimulationStatus::kIntegratorFailure,
        SimulationStatus::kInterrupted})
    if (name == SimulationStatusName(status)) return status;
  return std::nullopt;
}

const DesignDetails* DetailsOf(const PointEvaluation& value) {
  return dynamic_cast<const DesignDetails*>(value.details.get());
}

DesignEvaluator::DesignEvaluator(const DesignProblem& problem, int max_threads)
    : problem_(problem), max_threads_(max_threads) {
  for (const ObjectiveTerm& term : problem.objective.terms) references_.push_back(term.reference.value_or(kNaN));
}

ScenarioOutcome DesignEvaluator::SimulateScenario(const std::vector<double>& x_si, std::size_t scenario) const {
  ScenarioOutcome outcome;
  outcome.scenario = problem_.scenarios[scenario].name;
  // a setter or modifier that throws fails this scenario, it does not unwind a solver
  try {
    const ModelParameters model = problem_.ModelAt(x_si, static_cast<int>(scenario));
    const SimulationResult result = tdb::Simulate(model, problem_.simulation);
    outcome.status = result.status;
    outcome.message = result.message;
    outcome.metrics = DesignMetrics(result.metrics);
  } catch (const std::exception& error) {
    outcome.status = SimulationStatus::kInvalidInput;
    outcome.message = std::string("setting up the scenario threw: ") + error.what();
  }
  return outcome;
}

std::vector<ScenarioOutcome> DesignEvaluator::SimulateDesign(const std::vector<double>& x_si) const {
  std::vector<ScenarioOutcome> outcomes(problem_.scenarios.size());
  ParallelFor(outcomes.size(), max_threads_, [&](std::size_t s) { outcomes[s] = SimulateScenario(x_si, s); });
  return outcomes;
}

namespace {

// The outcomes scored together: every scenario of a nominal problem, or per sample k the study's scenarios at k.
std::vector<std::vector<const ScenarioOutcome*>> ScoredGroups(const SampleLayout& layout,
                                                              const std::vector<ScenarioOutcome>& outcomes) {
  std::vector<std::vector<const ScenarioOutcome*>> groups;
  if (!layout.robust()) {
    groups.emplace_back();
    for (const ScenarioOutcome& outcome : outcomes) groups.back().push_back(&outcome);
    return groups;
  }
  for (std::size_t k = 0; k < layout.samples; ++k) {
    groups.emplace_back();
    for (std::size_t s = 0; s < layout.scenarios; ++s)
      if (layout.CaseOf(s, k) < outcomes.size()) groups.back().push_back(&outcomes[layout.CaseOf(s, k)]);
  }
  return groups;
}

}  // namespace

DesignEvaluator::Aggregates DesignEvaluator::AggregateScenarios(const std::vector<const ScenarioOutcome*>& outcomes,
                                                                std::string* failure) const {
  // the aggregate of one metric over the scenarios, or NaN with the reason in `failure` (the first one kept)
  auto aggregate = [&](const std::string& metric, Aggregation aggregation) {
    if (!failure->empty()) return kNaN;
    std::vector<double> values;
    for (const ScenarioOutcome* outcome : outcomes) {
      const std::optional<double> v = FindMetric(outcome->metrics, metric);
      if (!v || !std::isfinite(*v)) {
        *failure = "metric '" + metric + "' is " + (v ? Number(*v) : std::string("missing")) + " in scenario '" +
                   outcome->scenario + "'";
        return kNaN;
      }
      values.push_back(*v);
    }
    return Aggregate(aggregation, values);
  };
  Aggregates result;
  result.objective = 0;
  for (std::size_t i = 0; i < problem_.objective.terms.size(); ++i) {
    const ObjectiveTerm& term = problem_.objective.terms[i];
    const double a = aggregate(term.metric, problem_.objective.aggregation);
    result.terms.push_back(a);
    result.objective += term.weight * a / std::fabs(references_[i]);
  }
  for (const MetricConstraint& c : problem_.constraints)
    result.constraints.push_back(aggregate(c.metric, c.EffectiveAggregation()));
  return result;
}

std::optional<ParameterProblem> DesignEvaluator::SetReferences(const std::vector<ScenarioOutcome>& baseline) {
  const SampleLayout& layout = problem_.samples;
  const auto groups = ScoredGroups(layout, baseline);
  for (std::size_t i = 0; i < problem_.objective.terms.size(); ++i) {
    const ObjectiveTerm& term = problem_.objective.terms[i];
    if (term.reference) {
      references_[i] = *term.reference;
      continue;
    }
    // the term's aggregate over the scenarios, and for a robust problem its statistic over the samples
    std::vector<double> values;
    for (const auto& group : groups) {
      std::string ignored;
      values.push_back(AggregateScenarios(group, &ignored).terms[i]);
    }
    const double reference = layout.robust() ? SampleAggregate(layout.objective, term.weight > 0, values)
                                             : (values.empty() ? kNaN : values.front());
    const std::string over = std::string(AggregationName(problem_.objective.aggregation)) +
                             (layout.robust() ? std::string(" (") + SampleAggregationName(layout.objective.aggregation) +
                                                    " over the samples)"
                                              : std::string());
    if (!std::isfinite(reference) || reference == 0)
      return ParameterProblem{"objective.terms[" + std::to_string(i) + "]",
                              "the baseline's " + over + " of '" + term.metric + "' is " + Number(reference) +
                                  ", which cannot normalize the term; give it a reference (a typical size of '" +
                                  term.metric + "', in its unit)"};
    references_[i] = reference;
  }
  return std::nullopt;
}

PointEvaluation DesignEvaluator::Score(std::vector<ScenarioOutcome> outcomes) const {
  PointEvaluation value;
  auto details = std::make_shared<DesignDetails>();
  details->scenarios = std::move(outcomes);
  const std::vector<ScenarioOutcome>& scenarios = details->scenarios;
  std::string failure;

  // a failed scenario fails the point (for a robust problem also a nominal case: its drop is the report's)
  for (const ScenarioOutcome& outcome : scenarios)
    if (!outcome.ok() && failure.empty())
      failure = "scenario '" + outcome.scenario + "': " + SimulationStatusName(outcome.status) +
                (outcome.message.empty() ? "" : ": " + outcome.message);
  if (scenarios.size() != problem_.scenarios.size() && failure.empty())
    failure = "have " + std::to_string(scenarios.size()) + " scenario outcomes for " +
              std::to_string(problem_.scenarios.size()) + " scenarios";

  // the objective J = sum_i w_i A[m_i] / |r_i| and the constraint aggregates over the scenarios; for a robust
  // problem of each sample k, then their statistics over the samples: J of the J_k (larger is worse), each
  // constraint of its A_k (larger is worse for <=, smaller for >=), each term of its A_k (for the record)
  const SampleLayout& layout = problem_.samples;
  std::vector<Aggregates> per_group;
  for (const auto& group : ScoredGroups(layout, scenarios)) per_group.push_back(AggregateScenarios(group, &failure));
  Aggregates scored;
  if (!layout.robust()) {
    scored = per_group.front();
  } else {
    auto over_samples = [&](const SampleStatistic& statistic, bool larger_is_worse, auto pick) {
      std::vector<double> values;
      for (const Aggregates& a : per_group) values.push_back(pick(a));
      return failure.empty() ? SampleAggregate(statistic, larger_is_worse, values) : kNaN;
    };
    for (std::size_t i = 0; i < problem_.objective.terms.size(); ++i)
      scored.terms.push_back(over_samples(layout.objective, problem_.objective.terms[i].weight > 0,
                                          [i](const Aggregates& a) { return a.terms[i]; }));
    scored.objective = over_samples(layout.objective, true, [](const Aggregates& a) { return a.objective; });
    for (std::size_t i = 0; i < problem_.constraints.size(); ++i)
      scored.constraints.push_back(over_samples(layout.constraints,
                                                problem_.constraints[i].sense == ConstraintSense::kAtMost,
                                                [i](const Aggregates& a) { return a.constraints[i]; }));
  }
  details->objective_terms = scored.terms;
  details->constraint_values = scored.constraints;
  // constraints: g = (A - limit) / scale for <=, (limit - A) / scale for >=
  for (std::size_t i = 0; i < problem_.constraints.size(); ++i) {
    const MetricConstraint& c = problem_.constraints[i];
    const double a = failure.empty() ? scored.constraints[i] : kNaN;
    value.constraints.push_back((c.sense == ConstraintSense::kAtMost ? a - c.limit : c.limit - a) / c.EffectiveScale());
  }
  const double objective = failure.empty() ? scored.objective : kNaN;
  if (failure.empty() && !std::isfinite(objective)) failure = "objective is not finite (a reference is not set)";
  value.ok = failure.empty();
  value.message = failure;
  value.objective = objective;
  value.details = std::move(details);
  return value;
}

std::vector<double> DesignEvaluator::Natural(const std::vector<double>& x) const {
  if (!anchor_scaled_.empty() && x == anchor_scaled_) return anchor_si_;
  return ToSi(problem_.variables, x);
}

void DesignEvaluator::SetAnchor(std::vector<double> x_scaled, std::vector<double> x_si) {
  anchor_scaled_ = std::move(x_scaled);
  anchor_si_ = std::move(x_si);
}

PointEvaluation DesignEvaluator::Evaluate(const std::vector<double>& x) {
  return Score(SimulateDesign(Natural(x)));
}

std::vector<PointEvaluation> DesignEvaluator::EvaluateMany(const std::vector<std::vector<double>>& points,
                                                           int max_threads) {
  // every (point, scenario) pair is one task: two cores stay busy with one scenario or many points
  const std::size_t scenarios = problem_.scenarios.size();
  std::vector<std::vector<double>> designs;
  designs.reserve(points.size());
  for (const std::vector<double>& x : points) designs.push_back(Natural(x));
  std::vector<std::vector<ScenarioOutcome>> outcomes(points.size(), std::vector<ScenarioOutcome>(scenarios));
  ParallelFor(points.size() * scenarios, max_threads, [&](std::size_t task) {
    outcomes[task / scenarios][task % scenarios] = SimulateScenario(designs[task / scenarios], task % scenarios);
  });
  std::vector<PointEvaluation> values;
  values.reserve(points.size());
  for (std::vector<ScenarioOutcome>& point : outcomes) values.push_back(Score(std::move(point)));
  return values;
}

}  // namespace tdb::optim
