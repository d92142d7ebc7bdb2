// The cache on the design point: the same x is never evaluated twice (NLopt's objective and constraint
// callbacks, Ipopt's eval_f / eval_g / eval_grad_f / eval_jac_g all share it), seeds are replayed without
// evaluating, the observer sees every distinct point once in order, and an exception from the observer
// crosses no solver callback but comes back to the caller.
#include <set>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "optim/evaluator.h"
#include "optim/optimizer.h"
#include "tests/optim/analytic_problems.h"

namespace tdb::optim::testing {
namespace {

TEST(EvaluationCacheTest, SamePointIsEvaluatedOnce) {
  auto evaluator = DiskProjection().make();
  EvaluationCache cache(*evaluator, 1e-6, 2);
  const std::vector<double> x = {0.3, 0.4};
  const EvaluatedPoint& first = cache.Evaluate(x);
  const EvaluatedPoint& second = cache.Evaluate(x);
  EXPECT_EQ(&first, &second);
  EXPECT_EQ(evaluator->calls(), 1);
  EXPECT_EQ(cache.requests(), 2);
  EXPECT_EQ(cache.distinct_points(), 1);
  // a batch with repeats and a known point: only the new point is evaluated, once
  const auto batch = cache.EvaluateMany({{0.1, 0.1}, x, {0.1, 0.1}});
  EXPECT_EQ(evaluator->calls(), 2);
  EXPECT_EQ(batch[0], batch[2]);
  EXPECT_EQ(batch[1], &first);
  EXPECT_DOUBLE_EQ(first.value.objective, std::pow(0.3 - 2, 2) + std::pow(0.4 - 1, 2));
  EXPECT_DOUBLE_EQ(first.value.constraints[0], 0.25 - 1);
  EXPECT_TRUE(first.feasible);
}

// Ipopt asks for f, g, grad f and jac g at the same x every iteration; the stencil points are shared too
TEST(EvaluationCacheTest, IpoptNeverEvaluatesAPointTwice) {
  auto evaluator = ConstrainedRosenbrock().make();
  OptimizerOptions options;
  options.algorithm = Algorithm::kIpopt;
  options.max_evaluations = 1000;
  EvaluationCache cache(*evaluator, options.feasibility_tolerance, 2);
  const MinimizeResult result = Minimize(cache, ConstrainedRosenbrock().space, options);
  ASSERT_EQ(result.status, OptimizationStatus::kConverged) << result.BriefReport();
  EXPECT_EQ(evaluator->repeats(), 0);
  EXPECT_EQ(evaluator->calls(), result.evaluations);
  // the solver asked far more often than the evaluator computed: f and g (and grad f, jac g) at one x share
  EXPECT_GT(result.solver_requests, result.evaluations + result.iterations);
}

TEST(EvaluationCacheTest, NloptObjectiveAndConstraintCallbacksShareOneEvaluation) {
  auto evaluator = DiskProjection().make();
  OptimizerOptions options;
  options.algorithm = Algorithm::kLnCobyla;
  EvaluationCache cache(*evaluator, options.feasibility_tolerance, 1);
  const MinimizeResult result = Minimize(cache, DiskProjection().space, options);
  EXPECT_EQ(evaluator->repeats(), 0);
  EXPECT_EQ(evaluator->calls(), result.evaluations);
  // every point is asked for twice (objective, constraints) but evaluated once
  EXPECT_GE(result.solver_requests, 2 * result.evaluations - 1);
}

// a rerun seeded with the first run's records evaluates nothing and ends at the same point
TEST(EvaluationCacheTest, SeedsAreReplayedWithoutEvaluating) {
  for (Algorithm algorithm : {Algorithm::kLnBobyqa, Algorithm::kIpopt, Algorithm::kGnCrs2Lm}) {
    OptimizerOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 400;
    std::vector<EvaluatedPoint> log;
    auto first_evaluator = DiskProjection().make();
    EvaluationCache first(*first_evaluator, options.feasibility_tolerance, 2,
                          [&log](const EvaluatedPoint& point) { log.push_back(point); });
    const MinimizeResult a = Minimize(first, DiskProjection().space, options);
    ASSERT_EQ(static_cast<int>(log.size()), a.evaluations);

    // the rerun: every record as a seed
    auto second_evaluator = DiskProjection().make();
    std::vector<bool> replayed;
    EvaluationCache second(*second_evaluator, options.feasibility_tolerance, 2,
                           [&replayed](const EvaluatedPoint& point) { replayed.push_back(point.replayed); });
    for (const EvaluatedPoint& point : log) second.Seed(point.natural, point.value);
    const MinimizeResult b = Minimize(second, DiskProjection().space, options);
    EXPECT_EQ(second_evaluator->calls(), 0) << AlgorithmName(algorithm);
    EXPECT_EQ(b.replayed, a.evaluations) << AlgorithmName(algorithm);
    EXPECT_EQ(b.evaluated, 0) << AlgorithmName(algorithm);
    EXPECT_EQ(b.best.x, a.best.x) << AlgorithmName(algorithm);
    EXPECT_EQ(b.best.value.objective, a.best.value.objective) << AlgorithmName(algorithm);
    EXPECT_EQ(b.termination_reason, a.termination_reason) << AlgorithmName(algorithm);
    EXPECT_EQ(static_cast<int>(replayed.size()), a.evaluations);
    for (bool flag : replayed) EXPECT_TRUE(flag);
  }
}

// an interrupted run (half of its records) resumes: the known half is replayed, the rest evaluated, nothing twice
TEST(EvaluationCacheTest, InterruptedRunResumesWithoutRepeatingAPoint) {
  OptimizerOptions options;
  options.algorithm = Algorithm::kLnCobyla;
  std::vector<EvaluatedPoint> log;
  auto full_evaluator = BoundActive().make();
  EvaluationCache full(*full_evaluator, options.feasibility_tolerance, 1,
                       [&log](const EvaluatedPoint& point) { log.push_back(point); });
  const MinimizeResult uninterrupted = Minimize(full, BoundActive().space, options);

  auto resumed_evaluator = BoundActive().make();
  EvaluationCache resumed(*resumed_evaluator, options.feasibility_tolerance, 1);
  std::set<std::vector<double>> seeded;
  for (std::size_t i = 0; i < log.size() / 2; ++i) {
    resumed.Seed(log[i].natural, log[i].value);
    seeded.insert(log[i].natural);
  }
  const MinimizeResult result = Minimize(resumed, BoundActive().space, options);
  EXPECT_EQ(result.replayed, static_cast<int>(log.size() / 2));
  EXPECT_EQ(resumed_evaluator->calls(), uninterrupted.evaluations - static_cast<int>(log.size() / 2));
  EXPECT_EQ(resumed_evaluator->repeats(), 0);
  EXPECT_EQ(result.best.x, uninterrupted.best.x);
}

TEST(EvaluationCacheTest, ObserverSeesEveryDistinctPointOnceInOrder) {
  auto evaluator = ConstrainedRosenbrock().make();
  std::vector<int> indices;
  std::set<std::vector<double>> points;
  EvaluationCache cache(*evaluator, 1e-6, 2, [&](const EvaluatedPoint& point) {
    indices.push_back(point.index);
    points.insert(point.x);
  });
  OptimizerOptions options;
  options.algorithm = Algorithm::kIpopt;
  const MinimizeResult result = Minimize(cache, ConstrainedRosenbrock().space, options);
  ASSERT_EQ(static_cast<int>(indices.size()), result.evaluations);
  for (std::size_t i = 0; i < indices.size(); ++i) EXPECT_EQ(indices[i], static_cast<int>(i));
  EXPECT_EQ(points.size(), indices.size());
}

// an observer that throws (say, the disk is full) stops NLopt and Ipopt; the exception reaches the caller
TEST(EvaluationCacheTest, ObserverExceptionStopsTheSolverAndIsRethrown) {
  for (Algorithm algorithm : {Algorithm::kLnCobyla, Algorithm::kLnBobyqa, Algorithm::kGnMlslLds, Algorithm::kIpopt}) {
    auto evaluator = DiskProjection().make();
    int seen = 0;
    EvaluationCache cache(*evaluator, 1e-6, 1, [&seen](const EvaluatedPoint&) {
      if (++seen == 10) throw std::runtime_error("evaluations.csv: no space left on device");
    });
    OptimizerOptions options;
    options.algorithm = algorithm;
    EXPECT_THROW(
        {
          try {
            Minimize(cache, DiskProjection().space, options);
          } catch (const std::runtime_error& error) {
            EXPECT_STREQ(error.what(), "evaluations.csv: no space left on device");
            throw;
          }
        },
        std::runtime_error)
        << AlgorithmName(algorithm);
    // the solver stopped at once: at most one more batch of points after the throw
    EXPECT_LE(evaluator->calls(), 10 + 4) << AlgorithmName(algorithm);
  }
}

}  // namespace
}  // namespace tdb::optim::testing
