// Pareto fronts of two objectives over a DesignProblem by the epsilon-constraint method (Haimes, Lasdon and
// Wismer 1971; Miettinen, Nonlinear Multiobjective Optimization, 1999, §3.2): the problem's own objective f1 is
// minimized again and again under its constraints plus f2 <= epsilon, for epsilons spaced evenly between the
// two anchors (the minimum of f1, and the minimum of f2). Each solve is an OptimizeDesign run with the study's
// optimizer, warm-started from the previous point, and every design any of them evaluated is handed to the next
// as a seed, so a design is simulated once for the whole front. Unlike a weighted sum, the epsilon-constraint
// method also finds the points of a non-convex front. The knee, proposed as the compromise, is the point
// farthest from the straight line through the two anchors in objectives normalized by their ranges (Das 1999,
// "On characterizing the knee of the Pareto curve based on normal-boundary intersection").
//
// Pure: no files, no printing. The observer sees every distinct design once, scored by the original problem
// (its objective and constraints, whatever sub-problem asked for it), with indices running over the whole front.
#ifndef TDB_OPTIM_PARETO_H_
#define TDB_OPTIM_PARETO_H_

#include <string>
#include <vector>

#include "optim/design_problem.h"
#include "optim/optimize_design.h"
#include "optim/optimizer.h"

namespace tdb::optim {

// The second objective: a metric aggregated over the scenarios (max: the worst scenario).
struct ParetoSpec {
  std::string metric;  // a DesignMetricNames() name, continuous
  Aggregation aggregation = Aggregation::kMax;
  int points = 10;  // >= 3: the two anchors and points - 2 epsilon solves between them
};

// The first problem with the spec (key below "pareto."), or nothing.
std::optional<ParameterProblem> FindProblem(const DesignProblem& problem, const ParetoSpec& spec);

struct ParetoPoint {
  enum class Kind { kFirstAnchor, kSecondAnchor, kEpsilon };
  Kind kind = Kind::kEpsilon;
  double epsilon = kNaN;     // [second metric's unit] the bound f2 <= epsilon of this solve (NaN for anchors)
  OptimizationStatus status = OptimizationStatus::kFailed;  // of this solve
  std::string message;
  DesignPoint design;        // the solve's optimum, scored by the original problem
  double objective = kNaN;   // [-] J of the original problem
  double first = kNaN;       // [first term's metric unit] the first objective term's aggregate (f1 when one term)
  double second = kNaN;      // [second metric's unit] A[f2]
  // [first metric's unit per second metric's unit] the front's local slope d first / d second from the multiplier
  // of f2 <= epsilon (how much of the first objective one unit more of the second buys); NaN where not known
  double tradeoff = kNaN;
  bool on_front = false;     // feasible, and no other feasible point is at least as good in both and better in one
  int evaluations = 0;       // distinct designs this solve asked for
  int simulated = 0;         // of which simulated (not known from an earlier solve or a seed)
};
const char* ParetoPointKindName(ParetoPoint::Kind kind);  // "first_anchor", "second_anchor", "epsilon"

struct ParetoResult {
  OptimizationStatus status = OptimizationStatus::kFailed;  // kConverged when every solve ended ok
  std::string message;
  std::string metric;                 // the second objective's metric
  std::string aggregation;            // its aggregation over the scenarios
  std::vector<ParetoPoint> points;    // in the order solved: first anchor, second anchor, then epsilons
  int knee = -1;                      // index into points of the proposed compromise (-1: none on the front)
  // the knee as a design run: the study's baseline against the knee, its constraints, what holds it and the whirl
  // review, for everything that reports one optimum (verdicts, best.yaml, the report's traces)
  DesignResult chosen;
  int evaluations = 0, simulated = 0, replayed = 0;
  double wall_time_s = 0;
  bool ok() const { return status == OptimizationStatus::kConverged || status == OptimizationStatus::kBudgetExhausted; }
};

// The front. Invalid input (problem or spec) gives kInvalidInput with `chosen.invalid_key` set ("pareto.metric",
// or the problem's key) and nothing evaluated. A solve that fails is kept with its status; the front is built
// from the feasible points of the others.
ParetoResult ParetoFront(const DesignProblem& problem, const OptimizerOptions& options, const ParetoSpec& spec,
                         const std::vector<DesignSeed>& seeds = {}, const DesignObserver& observer = {});

}  // namespace tdb::optim

#endif  // TDB_OPTIM_PARETO_H_
