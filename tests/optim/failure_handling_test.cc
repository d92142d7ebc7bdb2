// Failed evaluations never crash a solver: NLopt sees a finite penalty (worse than every ok point, every
// constraint violated) and steers away; Ipopt gets `false` and shortens its step. A failing initial point ends
// the run with kFailed; an evaluator that throws is a failed evaluation, not an exception through a callback.
//
// A failure region is a cliff the solvers cannot model: they stop at its edge, but not necessarily at the best
// point along the edge. So the numerical fact asserted is that the best point is ok, outside the region, and
// closes at least half of the gap f(initial) - f(edge optimum).
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "optim/evaluator.h"
#include "optim/optimizer.h"
#include "tests/optim/analytic_problems.h"

namespace tdb::optim::testing {
namespace {

// the bound-active problem whose evaluations fail for x0 > 0.9: its optimum moves to the edge of the failure
// region, (0.9, 0.3, 0), f = 1.1^2 + 1 = 2.21
AnalyticProblem FailingAboveNineTenths() {
  AnalyticProblem p = BoundActive();
  p.name = "bound_active_failing_above_0.9";
  const auto make = p.make;
  p.make = [make] {
    auto evaluator = make();
    evaluator->FailWhere([](const std::vector<double>& x) { return x[0] > 0.9; });
    return evaluator;
  };
  p.optimum = {0.9, 0.3, 0.0};
  p.optimal_objective = 1.1 * 1.1 + 1.0;
  return p;
}

// the objective that closes half of the gap between the initial point and the optimum
double HalfGap(double initial, double optimum) { return optimum + 0.5 * (initial - optimum); }

int Failures(const EvaluationCache& cache) {
  int failures = 0;
  for (const EvaluatedPoint* point : cache.History()) failures += point->value.ok ? 0 : 1;
  return failures;
}

// every NLopt family and Ipopt: no crash, failures recorded, the best point ok and at the edge
TEST(FailureHandlingTest, SolversSteerAroundFailingRegion) {
  const AnalyticProblem problem = FailingAboveNineTenths();
  for (Algorithm algorithm : {Algorithm::kLnCobyla, Algorithm::kLnBobyqa, Algorithm::kLnSbplx,
                              Algorithm::kLnNelderMead, Algorithm::kGnDirectL, Algorithm::kGnCrs2Lm,
                              Algorithm::kGnIsres, Algorithm::kGnMlslLds, Algorithm::kAuglag, Algorithm::kIpopt}) {
    auto evaluator = problem.make();
    OptimizerOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 3000;
    options.xtol_rel = 1e-8;
    EvaluationCache cache(*evaluator, options.feasibility_tolerance, 1);
    const MinimizeResult result = Minimize(cache, problem.space, options);
    SCOPED_TRACE(AlgorithmName(algorithm));
    EXPECT_NE(result.status, OptimizationStatus::kFailed) << result.BriefReport();
    EXPECT_NE(result.status, OptimizationStatus::kInvalidInput) << result.BriefReport();
    EXPECT_GT(Failures(cache), 0) << "the solver never tried the failing region";
    ASSERT_TRUE(result.best.value.ok);
    EXPECT_LE(result.best.x[0], 0.9);
    EXPECT_LE(result.best.value.objective, HalfGap(result.initial.value.objective, problem.optimal_objective))
        << result.BriefReport();
    EXPECT_EQ(evaluator->repeats(), 0);
  }
}

// NLopt's penalty: a failed point costs more than the worst ok point seen, and its constraints are violated
TEST(FailureHandlingTest, NloptSeesFailedPointsAsWorseThanEveryOkPoint) {
  // a 1-D problem min x s.t. x >= 0.2 (g = 0.2 - x), failing for x < 0.5: without the penalty (say f = 0 at a
  // failure) COBYLA would walk into the failing region; with it, it stops at the edge 0.5
  AnalyticEvaluator evaluator(
      1, [](const std::vector<double>& x) { return x[0]; },
      std::vector<AnalyticEvaluator::Function>{[](const std::vector<double>& x) { return 0.2 - x[0]; }});
  evaluator.FailWhere([](const std::vector<double>& x) { return x[0] < 0.5; });
  OptimizerOptions options;
  options.algorithm = Algorithm::kLnCobyla;
  options.xtol_rel = 1e-8;
  EvaluationCache cache(evaluator, options.feasibility_tolerance, 1);
  const MinimizeResult result = Minimize(cache, SearchSpace{{0}, {1}, {0.9}}, options);
  EXPECT_NE(result.status, OptimizationStatus::kFailed) << result.BriefReport();
  EXPECT_GT(Failures(cache), 0);
  EXPECT_NEAR(result.best.x[0], 0.5, 1e-3) << result.BriefReport();
  EXPECT_TRUE(result.best.feasible);
}

// Ipopt: eval_f returning false makes it back off; a failure at a perturbed point falls back to one side
TEST(FailureHandlingTest, IpoptBacksOffFromFailedPoints) {
  AnalyticEvaluator evaluator(2, [](const std::vector<double>& x) { return std::pow(x[0] - 2, 2) + std::pow(x[1] - 0.5, 2); });
  evaluator.FailWhere([](const std::vector<double>& x) { return x[0] > 1.2; });
  OptimizerOptions options;
  options.algorithm = Algorithm::kIpopt;
  options.max_evaluations = 1000;
  EvaluationCache cache(evaluator, options.feasibility_tolerance, 1);
  const MinimizeResult result = Minimize(cache, SearchSpace{{-3, -3}, {3, 3}, {0, 0}}, options);
  EXPECT_NE(result.status, OptimizationStatus::kFailed) << result.BriefReport();
  EXPECT_GT(Failures(cache), 0);
  ASSERT_TRUE(result.best.value.ok);
  EXPECT_LE(result.best.x[0], 1.2);
  // the edge optimum (1.2, 0.5), f = 0.64, from f = 4.25 at (0, 0)
  EXPECT_LE(result.best.value.objective, HalfGap(4.25, 0.64)) << result.BriefReport();
}

TEST(FailureHandlingTest, FailingInitialPointEndsTheRunWithItsMessage) {
  for (Algorithm algorithm : {Algorithm::kLnCobyla, Algorithm::kIpopt}) {
    auto evaluator = BoundActive().make();
    evaluator->FailWhere([](const std::vector<double>&) { return true; });
    OptimizerOptions options;
    options.algorithm = algorithm;
    EvaluationCache cache(*evaluator, options.feasibility_tolerance, 1);
    const MinimizeResult result = Minimize(cache, BoundActive().space, options);
    EXPECT_EQ(result.status, OptimizationStatus::kFailed);
    EXPECT_NE(result.message.find("analytic failure region"), std::string::npos) << result.message;
    EXPECT_EQ(evaluator->calls(), 1);
  }
}

// an evaluator that throws gives a failed evaluation with the exception's message; nothing unwinds a solver
class ThrowingEvaluator : public Evaluator {
 public:
  std::size_t Dimension() const override { return 2; }
  std::size_t ConstraintCount() const override { return 0; }
  PointEvaluation Evaluate(const std::vector<double>& x) override {
    if (x[0] + x[1] > 1.5) throw std::runtime_error("model blew up");
    PointEvaluation value;
    value.ok = true;
    value.objective = std::pow(x[0] - 1, 2) + std::pow(x[1] - 1, 2);
    return value;
  }
};

TEST(FailureHandlingTest, ThrowingEvaluatorIsAFailedEvaluation) {
  for (Algorithm algorithm : {Algorithm::kLnBobyqa, Algorithm::kGnDirectL, Algorithm::kIpopt}) {
    ThrowingEvaluator evaluator;
    OptimizerOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 500;
    EvaluationCache cache(evaluator, options.feasibility_tolerance, 1);
    MinimizeResult result;
    EXPECT_NO_THROW(result = Minimize(cache, SearchSpace{{0, 0}, {2, 2}, {0.2, 0.2}}, options));
    SCOPED_TRACE(AlgorithmName(algorithm));
    EXPECT_NE(result.status, OptimizationStatus::kFailed) << result.BriefReport();
    bool saw_message = false;
    for (const EvaluatedPoint* point : cache.History())
      saw_message = saw_message || point->value.message == "evaluation threw: model blew up";
    EXPECT_TRUE(saw_message);
    // the optimum of the ok region x + y <= 1.5 is (0.75, 0.75), f = 0.125, from f = 1.28 at (0.2, 0.2)
    EXPECT_LE(result.best.x[0] + result.best.x[1], 1.5);
    EXPECT_LE(result.best.value.objective, HalfGap(1.28, 0.125)) << result.BriefReport();
  }
}

// non-finite results of an "ok" evaluation are failures too
TEST(FailureHandlingTest, NonFiniteObjectiveIsAFailure) {
  AnalyticEvaluator evaluator(1, [](const std::vector<double>& x) { return x[0] < 0.3 ? std::nan("") : x[0]; });
  EvaluationCache cache(evaluator, 1e-6, 1);
  const EvaluatedPoint& point = cache.Evaluate({0.1});
  EXPECT_FALSE(point.value.ok);
  EXPECT_EQ(point.value.message, "objective is not finite");
  EXPECT_FALSE(point.feasible);
}

}  // namespace
}  // namespace tdb::optim::testing
