// The abstract evaluator the optimizer adapters work over (x -> objective, constraints, ok), and the cache on
// the design point that sits between every solver and its evaluator: the same x is never evaluated twice.
//
// Both the analytic test problems and the simulator (DesignEvaluator, optim/design_problem.h) implement
// Evaluator; NLopt and Ipopt only ever see an EvaluationCache.
#ifndef TDB_OPTIM_EVALUATOR_H_
#define TDB_OPTIM_EVALUATOR_H_

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace tdb::optim {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Problem-specific payload of an evaluation (for the simulator: every scenario's metrics, see DesignDetails).
// The generic layer passes it through untouched.
struct EvaluationDetails {
  virtual ~EvaluationDetails() = default;
};

// What one evaluation of one design point gives.
struct PointEvaluation {
  bool ok = false;                  // false: the evaluation failed (penalized for NLopt, `false` for Ipopt)
  std::string message;              // empty when ok; otherwise what failed and why
  double objective = kNaN;          // [-] minimized; finite when ok
  std::vector<double> constraints;  // [-] g_i(x) <= 0 is feasible, each normalized to O(1); finite when ok
  std::shared_ptr<const EvaluationDetails> details;  // may be null (analytic problems)
};

// x -> objective and constraints. x is in the optimizer's coordinates (for a design space: the scaled unit
// coordinates); `Natural(x)` is the same point in the problem's own units (SI for a design space), which is the
// key of the cache and what observers and seeds use.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual std::size_t Dimension() const = 0;
  virtual std::size_t ConstraintCount() const = 0;
  // Must be safe to call from several threads at once (EvaluateMany's default runs it in parallel).
  // May throw: the cache turns an exception into a failed evaluation.
  virtual PointEvaluation Evaluate(const std::vector<double>& x) = 0;
  // Several points at once; the default evaluates them in parallel threads with Evaluate.
  virtual std::vector<PointEvaluation> EvaluateMany(const std::vector<std::vector<double>>& points, int max_threads);
  // The point in the problem's own units; identity by default. Must be deterministic (it is the cache key).
  virtual std::vector<double> Natural(const std::vector<double>& x) const { return x; }
  // [-] > 0; relative noise of the objective and constraints, which sets the automatic finite-difference step
  // h = cbrt(noise) (FiniteDifferenceStep). Machine epsilon for an analytic function; the integrator's relative
  // tolerance for the simulator.
  virtual double RelativeNoise() const { return std::numeric_limits<double>::epsilon(); }
};

// One distinct point a run asked for, in the order of first request.
struct EvaluatedPoint {
  int index = -1;                // 0, 1, 2, ... in request order (0 is the initial point of a design run)
  bool replayed = false;         // true: taken from a seed (a previous run's record), not evaluated again
  bool feasible = false;         // ok and every constraint <= feasibility tolerance
  std::vector<double> x;         // optimizer coordinates
  std::vector<double> natural;   // problem units (the cache key)
  PointEvaluation value;
};

// Sum of the constraint violations max(0, g_i) [-]; +inf for a failed evaluation.
double TotalViolation(const PointEvaluation& value);

// True when `candidate` is a better point than `incumbent`: feasible beats infeasible, then the lower objective
// among feasible points, the lower total violation among infeasible ones; failed points are never better.
bool IsBetter(const EvaluatedPoint& candidate, const EvaluatedPoint& incumbent);

// The cache on the design point. Thread-safe. Every distinct point (by Natural(x), compared exactly) is
// evaluated at most once in the cache's life; seeds are replayed without evaluating. The observer is called
// once per distinct point this run requests, in request order, never concurrently (for an append-only log:
// `replayed` tells which points are already in it). An exception from the observer propagates to the caller
// of Evaluate/EvaluateMany (the solver adapters catch it, stop the solver and rethrow it after).
class EvaluationCache {
 public:
  using Observer = std::function<void(const EvaluatedPoint&)>;

  // `feasibility_tolerance` [-] >= 0: g_i <= tolerance counts as satisfied. `max_threads` <= 0: all cores.
  EvaluationCache(Evaluator& evaluator, double feasibility_tolerance, int max_threads, Observer observer = {});

  // A record of a previous run, keyed on the natural point; replayed when the run asks for that point.
  void Seed(const std::vector<double>& natural, PointEvaluation value);
  // Stores a point evaluated outside the cache (the baseline of a design run) as if Evaluate had done it.
  const EvaluatedPoint& Insert(const std::vector<double>& x, PointEvaluation value);

  // The evaluation at x: from the cache, from a seed, or evaluated now. The reference stays valid for the
  // cache's life.
  const EvaluatedPoint& Evaluate(const std::vector<double>& x);
  // Several points; the missing ones are evaluated in parallel (Evaluator::EvaluateMany). Duplicates allowed.
  std::vector<const EvaluatedPoint*> EvaluateMany(const std::vector<std::vector<double>>& points);

  // True when x has a value without evaluating (asked for before, or seeded).
  bool Knows(const std::vector<double>& x) const;

  // Points this run asked for, in request order (seeds that were never asked for are not in it).
  std::vector<const EvaluatedPoint*> History() const;
  const EvaluatedPoint* Best() const;  // the best point asked for so far (IsBetter), null before the first
  int requests() const;        // calls for single points, counting repeats (the solver's own evaluation count)
  int distinct_points() const;  // points asked for (evaluated + replayed)
  int evaluated() const;       // points evaluated by the evaluator in this run
  int replayed() const;        // points taken from seeds

  Evaluator& evaluator() const { return evaluator_; }
  double feasibility_tolerance() const { return feasibility_tolerance_; }
  int max_threads() const { return max_threads_; }

 private:
  struct Entry {
    PointEvaluation value;
    bool pending = false;  // being evaluated by some thread: wait for it instead of evaluating again
    bool seeded = false;
    const EvaluatedPoint* requested = nullptr;  // set when this run first asked for it
  };
  // with mutex_ held: the request record of a ready entry (created, and the observer told, on first request)
  const EvaluatedPoint& Request(const std::vector<double>& x, const std::vector<double>& natural, Entry& entry);

  Evaluator& evaluator_;
  double feasibility_tolerance_;
  int max_threads_;
  Observer observer_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;  // an entry stopped being pending
  std::map<std::vector<double>, Entry> entries_;  // keyed on Natural(x)
  std::vector<std::unique_ptr<EvaluatedPoint>> history_;
  const EvaluatedPoint* best_ = nullptr;
  int requests_ = 0;
  int evaluated_ = 0;
  int replayed_ = 0;
};

}  // namespace tdb::optim

#endif  // TDB_OPTIM_EVALUATOR_H_
