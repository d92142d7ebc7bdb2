// A design optimization problem over drop scenarios: the design space (variables with setters into
// ModelParameters, bounds, scaling), the scenarios every design is judged on, the objective and constraints on
// the drop metrics; and DesignEvaluator, the Evaluator that simulates one design point.
//
// Pure: no files, no printing, no YAML. The CLI maps dotted study keys to setters and metric names to terms.
#ifndef TDB_OPTIM_DESIGN_PROBLEM_H_
#define TDB_OPTIM_DESIGN_PROBLEM_H_

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/metrics.h"
#include "core/parameters.h"
#include "core/simulation.h"
#include "optim/evaluator.h"

namespace tdb::optim {

// ---- design space ----

enum class Scaling {
  kLinear,  // scaled s = (x - lower) / (upper - lower)
  kLog,     // scaled s = (log10 x - log10 lower) / (log10 upper - log10 lower); needs lower > 0
};
const char* ScalingName(Scaling scaling);  // "linear", "log"

// One design variable. The optimizer works in scaled unit coordinates s in [0, 1] per variable.
struct DesignVariable {
  std::string name;  // the dotted key, e.g. "tdb.radial_clearance"; in messages, reports and CSV headers
  std::function<void(ModelParameters&, double)> set;  // writes the value [SI] into the model
  double lower = 0;    // [SI] finite, < upper; > 0 for log scaling
  double upper = 0;    // [SI] finite
  double initial = 0;  // [SI] in [lower, upper]: the baseline design
  Scaling scaling = Scaling::kLinear;
};

// Scaled unit coordinate of an SI value, and back. ToSi clamps s to [0, 1] and returns the bounds exactly at
// the ends; it is deterministic (the cache keys on its result).
double ToScaled(const DesignVariable& variable, double si);
double ToSi(const DesignVariable& variable, double scaled);
std::vector<double> ToScaled(const std::vector<DesignVariable>& variables, const std::vector<double>& si);
std::vector<double> ToSi(const std::vector<DesignVariable>& variables, const std::vector<double>& scaled);

// ---- scenarios ----

// A drop case every design is judged on: a modifier applied after the design variables (e.g. drop speed
// 3000 r/min). SimulationOptions are shared by all scenarios.
struct Scenario {
  std::string name;  // non-empty, unique; in reports and CSV headers, e.g. "3000rpm"
  std::function<void(ModelParameters&)> apply;  // may be empty: the design as it is
};

// ---- metrics ----

// Every scalar metric of a drop by name: NamedScalarMetrics (summary.json names) plus the 0/1 whirl-state
// indicators "is_no_contact", "is_bouncing", "is_synchronous_whirl", "is_subsynchronous_whip",
// "is_supersynchronous_whirl", "is_backward_whirl".
using MetricValues = std::vector<std::pair<std::string, double>>;
MetricValues DesignMetrics(const DropMetrics& metrics);
std::vector<std::string> DesignMetricNames();  // the names DesignMetrics gives, in its order
// "is_" + WhirlStateName(state), e.g. "is_synchronous_whirl"
std::string WhirlStateIndicator(WhirlState state);
// The value of `name` in `metrics`, or nothing when absent.
std::optional<double> FindMetric(const MetricValues& metrics, const std::string& name);

// ---- objective and constraints ----

enum class Aggregation { kMax, kMean, kMin };
const char* AggregationName(Aggregation aggregation);  // "max", "mean", "min"
double Aggregate(Aggregation aggregation, const std::vector<double>& values);

// One term w * A_s[m(s)] / |r| of the objective: the metric m aggregated over the scenarios s, normalized by a
// reference r. Negative weights maximize.
struct ObjectiveTerm {
  std::string metric;   // a DesignMetricNames() name, e.g. "peak_radial_force_N"
  double weight = 1.0;  // [-] finite, != 0
  // [metric's unit] finite, != 0; empty: the aggregate at the baseline (initial) design, so that the baseline
  // scores sum(weights) and every term is O(1)
  std::optional<double> reference;
};

// J = sum_i w_i A[m_i] / |r_i|, each A over the scenarios by `aggregation` ("minimize the larger of the peak
// radial forces at 3000 and 6000 r/min": one term, kMax).
struct Objective {
  std::vector<ObjectiveTerm> terms;  // >= 1
  Aggregation aggregation = Aggregation::kMax;
};

enum class ConstraintSense { kAtMost, kAtLeast };
const char* ConstraintSenseName(ConstraintSense sense);  // "<=", ">="

// A[metric] <= limit (or >= limit), A over the scenarios. The optimizer sees g = (A - limit) / scale for <=
// and (limit - A) / scale for >=, feasible when g <= 0.
struct MetricConstraint {
  std::string metric;  // a DesignMetricNames() name
  ConstraintSense sense = ConstraintSense::kAtMost;
  double limit = 0;    // [metric's unit] finite
  // empty: the worst case, kMax for <= and kMin for >= (every scenario must satisfy it)
  std::optional<Aggregation> aggregation;
  // [metric's unit] > 0; empty: |limit|, or 1 when the limit is 0
  std::optional<double> scale;
  Aggregation EffectiveAggregation() const;
  double EffectiveScale() const;
};

// "every scenario ends in `state`": is_<state> >= 0.5 with the worst case (min) over the scenarios; a 0/1
// metric, so g = +1 (violated) or -1 (satisfied, inactive). Only for derivative-free algorithms.
MetricConstraint RequireWhirlState(WhirlState state);

// ---- over a sample set of uncertain parameters (robust design, optim/uncertainty.h) ----

enum class SampleAggregation {
  kWorst,     // the worst sample: max of what is minimized or bounded above, min of what is bounded below
  kMean,      // the mean over the samples
  kQuantile,  // the quantile at `SampleStatistic::quantile` of what is bad when large (1 - it when bad when small)
};
const char* SampleAggregationName(SampleAggregation aggregation);  // "worst", "mean", "quantile"
std::optional<SampleAggregation> SampleAggregationFromName(const std::string& name);

struct SampleStatistic {
  SampleAggregation aggregation = SampleAggregation::kWorst;
  double quantile = 0.9;  // [-] in [0, 1]; kQuantile only
  // the level of the quantile taken of a quantity that is bad when large (or, false, when small)
  double Level(bool larger_is_worse) const { return larger_is_worse ? quantile : 1 - quantile; }
};

// The q-quantile of `values` (q in [0, 1]) by linear interpolation between the order statistics: with the sorted
// x_0 <= ... <= x_(n-1) and h = (n - 1) q, x_floor(h) + (h - floor h)(x_floor(h)+1 - x_floor(h)) (Hyndman and Fan,
// Am. Stat. 50, 1996, definition 7; the default of R and NumPy): q = 0 the min, 1 the max, 0.5 the median. NaN for
// no values.
double Quantile(std::vector<double> values, double q);
// The statistic of `values` over the samples, for a quantity that is bad when large (or, false, when small).
double SampleAggregate(const SampleStatistic& statistic, bool larger_is_worse, const std::vector<double>& values);

// How the scenarios of a robust problem are laid out (RobustProblem in optim/uncertainty.h): scenarios[0, S) the
// study's scenarios at the nominal values (recorded, not scored), then scenario s at sample k at S + s K + k.
// A nominal problem has samples = 0.
struct SampleLayout {
  std::size_t scenarios = 0;  // S: the study's scenarios
  std::size_t samples = 0;    // K: the sample set's size; 0: no uncertainty
  SampleStatistic objective;    // J = statistic over k of J_k, J_k the objective over the scenarios at sample k
  SampleStatistic constraints;  // A = statistic over k of A_k, A_k a constraint's aggregate at sample k
  std::vector<std::string> parameters;     // the uncertain keys
  std::vector<std::string> distributions;  // per key, e.g. "uniform [0.1, 0.3]", for reports
  std::vector<std::vector<double>> values;  // [sample][parameter] [SI]
  bool robust() const { return samples > 0; }
  std::size_t CaseOf(std::size_t scenario, std::size_t sample) const { return scenarios + scenario * samples + sample; }
};

// ---- the problem ----

struct DesignProblem {
  ModelParameters base_model;    // the design before the variables are set (derived defaults unresolved)
  SimulationOptions simulation;  // shared by every scenario
  std::vector<DesignVariable> variables;   // >= 1
  std::vector<Scenario> scenarios;         // >= 1
  Objective objective;
  std::vector<MetricConstraint> constraints;
  SampleLayout samples;  // robust design: how `scenarios` expand over a sample set (none by default)

  // The model of design x (SI) in a scenario (index), or the design alone (scenario < 0).
  ModelParameters ModelAt(const std::vector<double>& x_si, int scenario = -1) const;
};

// The first problem with the problem's definition, located by a key in the style of the study file, e.g.
// {"design_variables[1].upper", "0.0002 must be > lower 0.0005 (tdb.radial_clearance)"}, {"objective.terms[0]
// .metric", "unknown metric 'peak_force'; did you mean 'peak_axial_force_N'?"}; nothing when it is valid.
std::optional<ParameterProblem> FindProblem(const DesignProblem& problem);

// ---- one evaluated design ----

struct ScenarioOutcome {
  std::string scenario;  // Scenario::name
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;   // the simulation's message when not ok
  MetricValues metrics;  // DesignMetrics of the drop (what was computed up to a failure)
  bool ok() const { return status == SimulationStatus::kOk; }
};
std::optional<SimulationStatus> SimulationStatusFromName(const std::string& name);  // inverse of SimulationStatusName

// The simulator's payload of a PointEvaluation (PointEvaluation::details).
struct DesignDetails : EvaluationDetails {
  std::vector<ScenarioOutcome> scenarios;  // in DesignProblem::scenarios order
  std::vector<double> objective_terms;     // A[m_i] per objective term [metric's unit]; NaN where not computed
  std::vector<double> constraint_values;   // A[metric] per constraint [metric's unit]; NaN where not computed
};
const DesignDetails* DetailsOf(const PointEvaluation& value);  // null for a non-design evaluation

// The Evaluator of a DesignProblem: x in scaled unit coordinates; one Simulate per scenario, the scenarios of
// one point and the points of EvaluateMany all in parallel threads (Simulate is re-entrant). Natural(x) is the
// design in SI. Relative noise: the integrator's relative tolerance.
class DesignEvaluator : public Evaluator {
 public:
  // `problem` must outlive the evaluator and be valid (FindProblem). References: one per objective term,
  // resolved (SetReferences) before the first Score.
  DesignEvaluator(const DesignProblem& problem, int max_threads);

  std::size_t Dimension() const override { return problem_.variables.size(); }
  std::size_t ConstraintCount() const override { return problem_.constraints.size(); }
  PointEvaluation Evaluate(const std::vector<double>& x) override;
  std::vector<PointEvaluation> EvaluateMany(const std::vector<std::vector<double>>& points, int max_threads) override;
  // ToSi, except that the anchor (the baseline) maps to its SI values exactly, not through a log/pow round trip
  std::vector<double> Natural(const std::vector<double>& x) const override;
  void SetAnchor(std::vector<double> x_scaled, std::vector<double> x_si);
  double RelativeNoise() const override { return problem_.simulation.relative_tolerance; }

  // The simulations of design x_si, one per scenario (in parallel).
  std::vector<ScenarioOutcome> SimulateDesign(const std::vector<double>& x_si) const;
  // Objective, constraints and feasibility from the scenario outcomes (cheap, pure): what Evaluate returns, and
  // what a replayed record becomes. Fails (ok = false) when a scenario failed or a metric is NaN or missing.
  PointEvaluation Score(std::vector<ScenarioOutcome> outcomes) const;

  // The reference of every objective term: given, or the term's aggregate in `baseline`. Fails (returns the
  // term's key, "objective.terms[N]", and what is wrong) when a reference taken from the baseline is zero or not
  // finite.
  std::optional<ParameterProblem> SetReferences(const std::vector<ScenarioOutcome>& baseline);
  const std::vector<double>& references() const { return references_; }

  // The objective term values (A[m_i] per term), the objective and the constraint aggregates over the study's
  // scenarios in `outcomes` (one per scenario, in order; for a robust problem those of one sample), with the
  // current references; NaN and the reason in `failure` where a metric is missing or not finite.
  struct Aggregates {
    std::vector<double> terms;
    double objective = kNaN;
    std::vector<double> constraints;
  };
  Aggregates AggregateScenarios(const std::vector<const ScenarioOutcome*>& outcomes, std::string* failure) const;

 private:
  ScenarioOutcome SimulateScenario(const std::vector<double>& x_si, std::size_t scenario) const;

  const DesignProblem& problem_;
  int max_threads_;
  std::vector<double> references_;
  std::vector<double> anchor_scaled_, anchor_si_;
};

}  // namespace tdb::optim

#endif  // TDB_OPTIM_DESIGN_PROBLEM_H_
