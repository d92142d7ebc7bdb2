// Analytic problems with known optima for the optimizer tests, and an evaluator that counts its calls and
// remembers every point it was asked for (to prove the cache never evaluates a point twice).
#ifndef TDB_TESTS_OPTIM_ANALYTIC_PROBLEMS_H_
#define TDB_TESTS_OPTIM_ANALYTIC_PROBLEMS_H_

#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "optim/evaluator.h"
#include "optim/optimizer.h"

namespace tdb::optim::testing {

// An evaluator from plain functions, counting its calls.
class AnalyticEvaluator : public Evaluator {
 public:
  using Function = std::function<double(const std::vector<double>&)>;
  AnalyticEvaluator(std::size_t dimension, Function objective, std::vector<Function> constraints = {})
      : dimension_(dimension), objective_(std::move(objective)), constraints_(std::move(constraints)) {}

  std::size_t Dimension() const override { return dimension_; }
  std::size_t ConstraintCount() const override { return constraints_.size(); }
  PointEvaluation Evaluate(const std::vector<double>& x) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++calls_;
      if (!seen_.insert(x).second) ++repeats_;
    }
    PointEvaluation value;
    if (fails_ && fails_(x)) {
      value.message = "analytic failure region";
      return value;
    }
    value.ok = true;
    value.objective = objective_(x);
    for (const Function& g : constraints_) value.constraints.push_back(g(x));
    return value;
  }
  // points where Evaluate reports a failure
  void FailWhere(std::function<bool(const std::vector<double>&)> fails) { fails_ = std::move(fails); }

  int calls() const { return calls_; }
  int repeats() const { return repeats_; }  // points evaluated more than once (must stay 0)

 private:
  std::size_t dimension_;
  Function objective_;
  std::vector<Function> constraints_;
  std::function<bool(const std::vector<double>&)> fails_;
  std::mutex mutex_;
  std::set<std::vector<double>> seen_;
  std::atomic<int> calls_{0};
  std::atomic<int> repeats_{0};
};

struct AnalyticProblem {
  std::string name;
  std::function<std::unique_ptr<AnalyticEvaluator>()> make;
  SearchSpace space;
  std::vector<double> optimum;
  double optimal_objective;
};

// min (1 - x)^2 + 100 (y - x^2)^2  s.t.  x^2 + y^2 <= 2 on [-1.5, 2] x [-1, 2] from (-1, 0.5): optimum (1, 1),
// f = 0 (on the constraint's boundary, multiplier 0). The box is asymmetric so that no DIRECT trisection centre
// lands on the optimum by chance.
inline AnalyticProblem ConstrainedRosenbrock() {
  AnalyticProblem p;
  p.name = "constrained_rosenbrock";
  p.make = [] {
    return std::make_unique<AnalyticEvaluator>(
        2, [](const std::vector<double>& x) { return std::pow(1 - x[0], 2) + 100 * std::pow(x[1] - x[0] * x[0], 2); },
        std::vector<AnalyticEvaluator::Function>{
            [](const std::vector<double>& x) { return x[0] * x[0] + x[1] * x[1] - 2; }});
  };
  p.space = {{-1.5, -1.0}, {2.0, 2.0}, {-1.0, 0.5}};
  p.optimum = {1.0, 1.0};
  p.optimal_objective = 0.0;
  return p;
}

// min (x - 2)^2 + (y - 0.3)^2 + (z + 1)^2 on [0, 1]^3 from (0.5, 0.5, 0.5): optimum (1, 0.3, 0) with two
// bounds active, f = 2
inline AnalyticProblem BoundActive() {
  AnalyticProblem p;
  p.name = "bound_active";
  p.make = [] {
    return std::make_unique<AnalyticEvaluator>(3, [](const std::vector<double>& x) {
      return std::pow(x[0] - 2, 2) + std::pow(x[1] - 0.3, 2) + std::pow(x[2] + 1, 2);
    });
  };
  p.space = {{0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}};
  p.optimum = {1.0, 0.3, 0.0};
  p.optimal_objective = 2.0;
  return p;
}

// min (x - 2)^2 + (y - 1)^2  s.t.  x^2 + y^2 <= 1 on [-2, 2]^2 from (0, 0): the projection of (2, 1) on the
// unit disk, (2, 1)/sqrt(5), f = (sqrt(5) - 1)^2; the constraint is strongly active (multiplier sqrt(5) - 1)
inline AnalyticProblem DiskProjection() {
  AnalyticProblem p;
  p.name = "disk_projection";
  p.make = [] {
    return std::make_unique<AnalyticEvaluator>(
        2, [](const std::vector<double>& x) { return std::pow(x[0] - 2, 2) + std::pow(x[1] - 1, 2); },
        std::vector<AnalyticEvaluator::Function>{
            [](const std::vector<double>& x) { return x[0] * x[0] + x[1] * x[1] - 1; }});
  };
  p.space = {{-2, -2}, {2, 2}, {0, 0}};
  p.optimum = {2 / std::sqrt(5.0), 1 / std::sqrt(5.0)};
  p.optimal_objective = std::pow(std::sqrt(5.0) - 1, 2);
  return p;
}

inline double MaxAbsError(const std::vector<double>& x, const std::vector<double>& optimum) {
  double error = 0;
  for (std::size_t j = 0; j < x.size(); ++j) error = std::max(error, std::fabs(x[j] - optimum[j]));
  return error;
}

}  // namespace tdb::optim::testing

#endif  // TDB_TESTS_OPTIM_ANALYTIC_PROBLEMS_H_
