#include "optim/pareto.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <memory>
#include <set>
#include <sstream>

#include "optim/design_review.h"

namespace tdb::optim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A[metric] over the scenarios of a design point (NaN when a scenario lacks it).
double SecondObjective(const ParetoSpec& spec, const std::vector<ScenarioOutcome>& scenarios) {
  std::vector<double> values;
  for (const ScenarioOutcome& outcome : scenarios) {
    const std::optional<double> value = FindMetric(outcome.metrics, spec.metric);
    if (!value || !std::isfinite(*value)) return kNaN;
    values.push_back(*value);
  }
  return values.empty() ? kNaN : Aggregate(spec.aggregation, values);
}

std::string Number(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

}  // namespace

const char* ParetoPointKindName(ParetoPoint::Kind kind) {
  switch (kind) {
    case ParetoPoint::Kind::kFirstAnchor: return "first_anchor";
    case ParetoPoint::Kind::kSecondAnchor: return "second_anchor";
    case ParetoPoint::Kind::kEpsilon: return "epsilon";
  }
  return "epsilon";
}

std::optional<ParameterProblem> FindProblem(const DesignProblem& problem, const ParetoSpec& spec) {
  if (auto located = FindProblem(problem)) return located;
  const std::vector<std::string> names = DesignMetricNames();
  if (std::find(names.begin(), names.end(), spec.metric) == names.end())
    return ParameterProblem{"pareto.metric", "unknown metric '" + spec.metric + "'"};
  if (spec.points < 3 || spec.points > 50)
    return ParameterProblem{"pareto.points", std::to_string(spec.points) +
                                                 " must be in [3, 50]: the two anchors and at least one point between"};
  for (const ObjectiveTerm& term : problem.objective.terms)
    if (term.metric == spec.metric && problem.objective.terms.size() == 1)
      return ParameterProblem{"pareto.metric", "'" + spec.metric + "' is already the objective: a front needs a second one"};
  return std::nullopt;
}

ParetoResult ParetoFront(const DesignProblem& problem, const OptimizerOptions& options, const ParetoSpec& spec,
                         const std::vector<DesignSeed>& seeds, const DesignObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  ParetoResult result;
  result.metric = spec.metric;
  result.aggregation = AggregationName(spec.aggregation);
  auto finish = [&]() -> ParetoResult& {
    result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.chosen.wall_time_s = result.wall_time_s;
    result.chosen.evaluations = result.evaluations;
    result.chosen.simulated = result.simulated;
    result.chosen.replayed = result.replayed;
    result.chosen.simulations = result.simulated * static_cast<int>(problem.scenarios.size());
    result.chosen.evaluations_per_second = result.wall_time_s > 0 ? result.simulated / result.wall_time_s : 0;
    return result;
  };
  if (auto located = FindProblem(problem, spec)) {
    result.status = OptimizationStatus::kInvalidInput;
    result.message = located->key + ": " + located->message;
    result.chosen.status = OptimizationStatus::kInvalidInput;
    result.chosen.message = result.message;
    result.chosen.invalid_key = located->key;
    return finish();
  }

  // every design known so far goes to the next solve as a seed; each is passed on to the observer once
  std::vector<DesignSeed> known = seeds;
  std::set<std::vector<double>> known_x, forwarded;
  for (const DesignSeed& seed : seeds) known_x.insert(seed.x_si);
  std::unique_ptr<DesignEvaluator> scorer;  // the original problem with its references fixed: scores any design
  DesignProblem fixed = problem;
  int next_index = 0;

  auto score = [&](DesignPoint point) {
    if (!scorer) return point;
    const PointEvaluation value = scorer->Score(point.scenarios);
    point.ok = value.ok;
    point.message = value.message;
    point.objective = value.ok ? value.objective : kNaN;
    point.feasible = value.ok;
    for (double g : value.constraints) point.feasible = point.feasible && g <= options.feasibility_tolerance;
    if (const DesignDetails* details = DetailsOf(value)) {
      point.objective_terms = details->objective_terms;
      point.constraint_values = details->constraint_values;
    }
    return point;
  };
  auto forward = [&](const DesignEvaluationRecord& record) {
    if (known_x.insert(record.x_si).second) known.push_back(DesignSeed{record.x_si, *record.scenarios});
    if (!forwarded.insert(record.x_si).second) return;
    if (!record.replayed) ++result.simulated;
    else ++result.replayed;
    ++result.evaluations;
    if (!observer) return;
    DesignEvaluationRecord out = record;
    out.index = next_index++;
    if (scorer) {  // scored once by the original problem, whatever sub-problem asked for the design
      const PointEvaluation value = scorer->Score(*record.scenarios);
      out.ok = value.ok;
      out.message = value.message;
      out.objective = value.ok ? value.objective : kNaN;
      out.constraint_residuals = value.constraints;
      out.feasible = value.ok;
      for (double g : value.constraints) out.feasible = out.feasible && g <= options.feasibility_tolerance;
      if (const DesignDetails* details = DetailsOf(value)) {
        out.objective_terms = details->objective_terms;
        out.constraint_values = details->constraint_values;
      }
    }
    observer(out);
  };

  auto add_point = [&](ParetoPoint::Kind kind, double epsilon, const DesignResult& run) {
    ParetoPoint point;
    point.kind = kind;
    point.epsilon = epsilon;
    point.status = run.status;
    point.message = run.message;
    point.design = kind == ParetoPoint::Kind::kFirstAnchor ? run.optimum : score(run.optimum);
    point.objective = point.design.objective;
    point.first = point.design.objective_terms.empty() ? kNaN : point.design.objective_terms[0];
    point.second = SecondObjective(spec, point.design.scenarios);
    point.evaluations = run.evaluations;
    point.simulated = run.simulated;
    // f2 <= epsilon is the solve's last constraint; its multiplier is dJ per unit relaxation of
    // g = (A - epsilon) / scale, so dJ/d(epsilon) = -multiplier / scale and, with one objective term
    // J = w f1 / |r|, d f1 / d f2 = dJ/d(epsilon) |r| / w
    if (kind == ParetoPoint::Kind::kEpsilon && run.sensitivity.computed && !run.sensitivity.constraints.empty() &&
        problem.objective.terms.size() == 1 && !result.chosen.references.empty()) {
      const ConstraintSensitivity& c = run.sensitivity.constraints.back();
      const double scale = std::abs(result.points.front().second - result.points[1].second);
      if (c.active && std::isfinite(c.multiplier) && scale > 0)
        point.tradeoff = -c.multiplier / scale * std::abs(result.chosen.references[0]) /
                         problem.objective.terms[0].weight;
    }
    result.points.push_back(point);
    return result.points.size() - 1;
  };

  // 1. the first anchor: the problem itself, from the study's initial design
  const DesignResult first = OptimizeDesign(problem, options, known, forward);
  result.chosen = first;
  if (first.status == OptimizationStatus::kInvalidInput || !first.baseline.ok) {
    result.status = first.status;
    result.message = "the first objective's solve: " + first.message;
    return finish();
  }
  add_point(ParetoPoint::Kind::kFirstAnchor, kNaN, first);
  for (std::size_t i = 0; i < fixed.objective.terms.size() && i < first.references.size(); ++i)
    fixed.objective.terms[i].reference = first.references[i];
  scorer = std::make_unique<DesignEvaluator>(fixed, options.max_threads);
  scorer->SetReferences(first.baseline.scenarios);

  // 2. the second anchor: the second objective alone under the same constraints, from the same initial design
  DesignProblem second_problem = fixed;
  second_problem.objective.terms = {ObjectiveTerm{spec.metric, 1.0, std::nullopt}};
  second_problem.objective.aggregation = spec.aggregation;
  const DesignResult second = OptimizeDesign(second_problem, options, known, forward);
  add_point(ParetoPoint::Kind::kSecondAnchor, kNaN, second);

  // 3. the epsilon solves from the first anchor toward the second, each warm-started from the one before
  const double f2_first = result.points[0].second, f2_second = result.points[1].second;
  bool all_ok = first.ok() && second.ok();
  std::ostringstream note;
  if (!(std::isfinite(f2_first) && std::isfinite(f2_second))) {
    note << "the anchors' " << spec.metric << " is not known: no epsilon solves";
  } else if (!(f2_second < f2_first * (1 - 1e-6) - 1e-300)) {
    note << "no trade-off: the first objective's optimum also has the least " << spec.metric << " ("
         << Number(f2_first) << " against " << Number(f2_second) << ")";
  } else {
    std::vector<double> warm = result.points[0].design.x_si;
    // the best design known for a solve: feasible under the problem's constraints and f2 <= epsilon, least J (any
    // design evaluated so far, by any solve: a warm start that already satisfies the new bound)
    auto best_known = [&](double epsilon) {
      double best_objective = kInf;
      std::vector<double> best_x;
      for (const DesignSeed& seed : known) {
        const PointEvaluation value = scorer->Score(seed.scenarios);
        bool feasible = value.ok && SecondObjective(spec, seed.scenarios) <= epsilon;
        for (double g : value.constraints) feasible = feasible && g <= options.feasibility_tolerance;
        if (feasible && value.objective < best_objective) best_objective = value.objective, best_x = seed.x_si;
      }
      return best_x;
    };
    for (int k = 1; k <= spec.points - 2; ++k) {
      const double epsilon = f2_first + (f2_second - f2_first) * k / (spec.points - 1);
      if (std::vector<double> start = best_known(epsilon); !start.empty()) warm = std::move(start);
      DesignProblem sub = fixed;
      for (std::size_t j = 0; j < sub.variables.size() && j < warm.size(); ++j)
        sub.variables[j].initial = std::clamp(warm[j], sub.variables[j].lower, sub.variables[j].upper);
      MetricConstraint bound;
      bound.metric = spec.metric;
      bound.sense = ConstraintSense::kAtMost;
      bound.limit = epsilon;
      bound.aggregation = spec.aggregation;
      bound.scale = std::abs(f2_first - f2_second);  // tolerances relative to the front's extent
      sub.constraints.push_back(bound);
      const DesignResult run = OptimizeDesign(sub, options, known, forward);
      all_ok = all_ok && run.ok();
      const std::size_t index = add_point(ParetoPoint::Kind::kEpsilon, epsilon, run);
      if (result.points[index].design.ok) warm = result.points[index].design.x_si;
    }
  }

  // 4. the front: the feasible points no other feasible point dominates (a repeat of an earlier point is left out)
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    ParetoPoint& p = result.points[i];
    if (!p.design.ok || !p.design.feasible || !std::isfinite(p.objective) || !std::isfinite(p.second)) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < result.points.size() && !dominated; ++j) {
      const ParetoPoint& q = result.points[j];
      if (i == j || !q.design.ok || !q.design.feasible || !std::isfinite(q.objective) || !std::isfinite(q.second))
        continue;
      const bool no_worse = q.objective <= p.objective && q.second <= p.second;
      const bool better = q.objective < p.objective || q.second < p.second;
      dominated = (no_worse && better) || (j < i && q.design.x_si == p.design.x_si);
    }
    p.on_front = !dominated;
  }
  // the knee: farthest below the line through the front's two ends, the objectives normalized by their ranges
  double j_min = kInf, j_max = -kInf, s_min = kInf, s_max = -kInf;
  for (const ParetoPoint& p : result.points)
    if (p.on_front) {
      j_min = std::min(j_min, p.objective), j_max = std::max(j_max, p.objective);
      s_min = std::min(s_min, p.second), s_max = std::max(s_max, p.second);
    }
  double best = -kInf;
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const ParetoPoint& p = result.points[i];
    if (!p.on_front) continue;
    const double u = j_max > j_min ? (p.objective - j_min) / (j_max - j_min) : 0.0;
    const double v = s_max > s_min ? (p.second - s_min) / (s_max - s_min) : 0.0;
    const double distance = 1.0 - u - v;  // times 1/sqrt(2): the distance below the line u + v = 1
    if (distance > best + 1e-12) best = distance, result.knee = static_cast<int>(i);
  }

  // the knee as the run's optimum: the study's baseline against it
  int on_front = 0;
  for (const ParetoPoint& p : result.points) on_front += p.on_front ? 1 : 0;
  if (result.knee >= 0) {
    const ParetoPoint& knee = result.points[static_cast<std::size_t>(result.knee)];
    DesignResult& c = result.chosen;
    if (result.knee != 0) {
      c.optimum = knee.design;
      c.optimum_model = problem.ModelAt(knee.design.x_si);
      c.improvement_percent = c.baseline.objective != 0 ? 100.0 * (c.baseline.objective - knee.objective) /
                                                              std::fabs(c.baseline.objective)
                                                        : kNaN;
      c.constraints = ConstraintActivities(problem, knee.design, options);
      // what holds it: its own solve's sensitivity (the constraint f2 <= epsilon left out), unless it is the second
      // anchor, which minimized the other objective
      c.sensitivity = OptimumSensitivity{};
      c.sensitivity.message = "the knee of the Pareto front: what holds it is the front's trade-off (pareto)";
      c.whirl = ReviewWhirl(problem, c.baseline.x_si, c.baseline.scenarios, knee.design.x_si, knee.design.scenarios);
    }
    c.status = knee.status;
  }
  std::ostringstream message;
  message << on_front << " points on the front of " << result.points.size() << " solves";
  if (result.knee >= 0) message << "; the knee (point " << result.knee << ") is proposed as the compromise";
  if (!note.str().empty()) message << "; " << note.str();
  result.message = message.str();
  result.status = result.knee < 0 ? OptimizationStatus::kInfeasible
                                  : (all_ok ? OptimizationStatus::kConverged : OptimizationStatus::kBudgetExhausted);
  result.chosen.status = result.status;
  result.chosen.message = result.message;
  return finish();
}

}  // namespace tdb::optim
