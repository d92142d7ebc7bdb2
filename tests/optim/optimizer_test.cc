// The optimizer adapters on analytic problems with known optima: every listed NLopt algorithm (each local one,
// each global one with a budget, AUGLAG) and Ipopt reach the optimum within a stated tolerance.
//
// Tolerances, on max_j |x_j - x*_j| of the best point (and the same on f - f*):
//   local NLopt (LN_*, AUGLAG)   1e-3   with xtol_rel 1e-8 and up to 20000 evaluations (COBYLA on Rosenbrock
//                                       crawls along the valley: ~16000 evaluations)
//   global NLopt (GN_*)          5e-3   with 5000 evaluations (GN_ISRES, an evolution strategy: 20000)
//   Ipopt                        1e-5   central differences at h = cbrt(eps) = 6e-6 of the box
// A constraint counts as satisfied within feasibility_tolerance = 1e-6, so an active-constraint optimum may be
// reported up to ~1e-6 outside the disk (f slightly below f*).
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <limits>
#include <mutex>
#include <ostream>
#include <thread>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "optim/optimizer.h"
#include "tests/optim/analytic_problems.h"

namespace tdb::optim::testing {
namespace {

struct Case {
  Algorithm algorithm;
  int budget;
  double tolerance;
};

std::vector<Case> Cases() {
  return {
      {Algorithm::kLnCobyla, 20000, 1e-3},    {Algorithm::kLnBobyqa, 20000, 1e-3},
      {Algorithm::kLnSbplx, 20000, 1e-3},     {Algorithm::kLnNelderMead, 20000, 1e-3},
      {Algorithm::kGnDirectL, 5000, 5e-3},    {Algorithm::kGnCrs2Lm, 5000, 5e-3},
      {Algorithm::kGnIsres, 20000, 5e-3},     {Algorithm::kGnMlslLds, 5000, 5e-3},
      {Algorithm::kAuglag, 20000, 1e-3},      {Algorithm::kIpopt, 2000, 1e-5},
  };
}

void PrintTo(const Case& c, std::ostream* out) {
  *out << AlgorithmName(c.algorithm) << ", " << c.budget << " evaluations, tolerance " << c.tolerance;
}

class AnalyticOptimumTest : public ::testing::TestWithParam<Case> {};

void ExpectOptimum(const AnalyticProblem& problem, const Case& c) {
  auto evaluator = problem.make();
  OptimizerOptions options;
  options.algorithm = c.algorithm;
  options.max_evaluations = c.budget;
  options.xtol_rel = 1e-8;
  EvaluationCache cache(*evaluator, options.feasibility_tolerance, 1);
  const MinimizeResult result = Minimize(cache, problem.space, options);
  const double error = MaxAbsError(result.best.x, problem.optimum);
  // the figures of the report: evaluations and error per algorithm and problem
  std::printf("[ figures  ] %-22s %-13s %-17s %-24s evaluations %5d  |x - x*| %.2e  f - f* %+.2e  %s\n",
              problem.name.c_str(), AlgorithmName(c.algorithm), OptimizationStatusName(result.status),
              result.termination_reason.c_str(), result.evaluations, error,
              result.best.value.objective - problem.optimal_objective, result.algorithm.c_str());
  EXPECT_TRUE(result.ok() || result.status == OptimizationStatus::kStopped) << result.BriefReport();
  EXPECT_TRUE(result.best.feasible) << result.BriefReport();
  EXPECT_LE(error, c.tolerance) << result.BriefReport();
  EXPECT_NEAR(result.best.value.objective, problem.optimal_objective, c.tolerance * (1 + problem.optimal_objective))
      << result.BriefReport();
  // the cache promise, on every run: no point evaluated twice
  EXPECT_EQ(evaluator->repeats(), 0);
  EXPECT_EQ(evaluator->calls(), result.evaluated);
  // a constrained problem with a bound-only algorithm says that it wrapped it in AUGLAG
  if (evaluator->ConstraintCount() > 0 && !HandlesConstraints(c.algorithm)) {
    EXPECT_NE(result.algorithm_note.find("AUGLAG"), std::string::npos) << result.algorithm_note;
  }
}

TEST_P(AnalyticOptimumTest, ConstrainedRosenbrockReachesOneOne) { ExpectOptimum(ConstrainedRosenbrock(), GetParam()); }
TEST_P(AnalyticOptimumTest, BoundActiveProblemEndsOnItsBounds) { ExpectOptimum(BoundActive(), GetParam()); }
TEST_P(AnalyticOptimumTest, DiskProjectionFindsTheActiveConstraintOptimum) { ExpectOptimum(DiskProjection(), GetParam()); }

INSTANTIATE_TEST_SUITE_P(EveryAlgorithm, AnalyticOptimumTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = AlgorithmName(info.param.algorithm);
                           for (char& ch : name)
                             if (ch == '_') ch = 'x';
                           return name;
                         });

TEST(OptimizerOptionsTest, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(OptimizerOptions{}.IsValid(&why)) << why;
}

TEST(OptimizerOptionsTest, InvalidFieldIsNamedWithItsValue) {
  OptimizerOptions options;
  options.max_evaluations = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("max_evaluations = 0"), std::string::npos) << why;
  options = OptimizerOptions{};
  options.local_algorithm = Algorithm::kGnDirectL;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("local_algorithm = GN_DIRECT_L"), std::string::npos) << why;
  options = OptimizerOptions{};
  options.finite_difference_step = 0.3;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("finite_difference_step"), std::string::npos) << why;
}

TEST(OptimizerOptionsTest, InvalidOptionsEvaluateNothing) {
  auto evaluator = BoundActive().make();
  OptimizerOptions options;
  options.xtol_rel = -1;
  EvaluationCache cache(*evaluator, 1e-6, 1);
  const MinimizeResult result = Minimize(cache, BoundActive().space, options);
  EXPECT_EQ(result.status, OptimizationStatus::kInvalidInput);
  EXPECT_EQ(evaluator->calls(), 0);
}

TEST(AlgorithmNameTest, EveryNameRoundTripsInAnyCase) {
  for (Algorithm algorithm : AllAlgorithms()) {
    EXPECT_EQ(AlgorithmFromName(AlgorithmName(algorithm)), algorithm);
    std::string lower = AlgorithmName(algorithm);
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    EXPECT_EQ(AlgorithmFromName(lower), algorithm);
  }
  EXPECT_FALSE(AlgorithmFromName("LN_COBYLAX").has_value());
  EXPECT_EQ(AllAlgorithms().size(), 10u);
}

// BOBYQA needs two variables: a one-variable problem gets COBYLA and says so
TEST(NloptAdapterTest, OneVariableBobyqaFallsBackToCobyla) {
  AnalyticEvaluator evaluator(1, [](const std::vector<double>& x) { return std::pow(x[0] - 0.25, 2); });
  OptimizerOptions options;
  options.algorithm = Algorithm::kLnBobyqa;
  options.xtol_rel = 1e-8;
  EvaluationCache cache(evaluator, 1e-6, 1);
  const MinimizeResult result = Minimize(cache, SearchSpace{{0}, {1}, {0.9}}, options);
  EXPECT_NE(result.algorithm_note.find("LN_COBYLA"), std::string::npos) << result.algorithm_note;
  EXPECT_NEAR(result.best.x[0], 0.25, 1e-4) << result.BriefReport();
}

// the budget ends a global algorithm, and the status says so
TEST(NloptAdapterTest, GlobalAlgorithmStopsOnItsEvaluationBudget) {
  auto evaluator = BoundActive().make();
  OptimizerOptions options;
  options.algorithm = Algorithm::kGnIsres;
  options.max_evaluations = 300;
  EvaluationCache cache(*evaluator, 1e-6, 1);
  const MinimizeResult result = Minimize(cache, BoundActive().space, options);
  EXPECT_EQ(result.status, OptimizationStatus::kBudgetExhausted) << result.BriefReport();
  EXPECT_EQ(result.termination_reason, "NLOPT_MAXEVAL_REACHED");
  EXPECT_LE(result.solver_requests, 300 + 1);  // + the initial point, asked for before the solver starts
}

TEST(IpoptAdapterTest, EvaluationBudgetStopsItWithinOneIteration) {
  auto evaluator = ConstrainedRosenbrock().make();
  OptimizerOptions options;
  options.algorithm = Algorithm::kIpopt;
  options.max_evaluations = 40;
  EvaluationCache cache(*evaluator, 1e-6, 1);
  const MinimizeResult result = Minimize(cache, ConstrainedRosenbrock().space, options);
  EXPECT_EQ(result.status, OptimizationStatus::kBudgetExhausted) << result.BriefReport();
  EXPECT_EQ(result.termination_reason, "User_Requested_Stop");
  // one iteration costs 1 + 2n points plus the line search: at most ~10 beyond the budget for n = 2
  EXPECT_LE(result.evaluations, 40 + 10);
}

// central differences inside the box, the one-sided second-order stencil within h of a bound; both O(h^2):
// the truncation error is h^2 |f'''| / 6 (central) and h^2 |f'''| / 3 (one-sided), at h = 1e-3 for
// f = x^3 + sin(y): 1e-6 and 2e-6 in x (f''' = 6), 1.7e-7 and 3.3e-7 in y; and no stencil point leaves the box
TEST(FiniteDifferenceTest, MatchesTheAnalyticGradientAndStaysInTheBox) {
  std::vector<std::vector<double>> asked;
  std::mutex mutex;
  AnalyticEvaluator evaluator(
      2,
      [&](const std::vector<double>& x) {
        std::lock_guard<std::mutex> lock(mutex);
        asked.push_back(x);
        return x[0] * x[0] * x[0] + std::sin(x[1]);
      },
      std::vector<AnalyticEvaluator::Function>{[](const std::vector<double>& x) { return x[0] * x[1]; }});
  EvaluationCache cache(evaluator, 1e-6, 2);
  const SearchSpace space{{0, 0}, {1, 1}, {0.5, 0.5}};
  const double h = 1e-3;
  for (const std::vector<double>& x : {std::vector<double>{0.5, 0.5}, std::vector<double>{0.0002, 0.9995}}) {
    const FiniteDifferenceResult d = FiniteDifferenceGradient(cache, space, x, h);
    ASSERT_TRUE(d.ok) << d.message;
    EXPECT_NEAR(d.objective_gradient[0], 3 * x[0] * x[0], 2.2e-6);  // 2e-6 + rounding
    EXPECT_NEAR(d.objective_gradient[1], std::cos(x[1]), 4e-7);
    EXPECT_NEAR(d.constraint_jacobian[0][0], x[1], 1e-9);  // bilinear: exact up to rounding
    EXPECT_NEAR(d.constraint_jacobian[0][1], x[0], 1e-9);
    EXPECT_EQ(d.perturbed_points, 4);
  }
  for (const std::vector<double>& x : asked) {
    EXPECT_GE(std::min(x[0], x[1]), 0.0);
    EXPECT_LE(std::max(x[0], x[1]), 1.0);
  }
  // the automatic step: cbrt of the noise
  EXPECT_NEAR(FiniteDifferenceStep(1e-4), 0.0464159, 1e-6);
  EXPECT_NEAR(FiniteDifferenceStep(std::numeric_limits<double>::epsilon()), 6.055e-6, 1e-9);
}

// the wall-time budget ends a run on a slow evaluator (5 ms a point), for NLopt and Ipopt alike
TEST(BudgetTest, TimeBudgetEndsTheRun) {
  for (Algorithm algorithm : {Algorithm::kLnSbplx, Algorithm::kIpopt}) {
    AnalyticEvaluator evaluator(2, [](const std::vector<double>& x) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      return std::pow(1 - x[0], 2) + 100 * std::pow(x[1] - x[0] * x[0], 2);
    });
    OptimizerOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 100000;
    options.max_time_s = 0.2;
    options.xtol_rel = options.ftol_rel = 0;
    options.ipopt_tolerance = 1e-30;
    options.ipopt_acceptable_tolerance = 1e-30;
    options.ipopt_max_iterations = 100000;
    EvaluationCache cache(evaluator, 1e-6, 1);
    const MinimizeResult result = Minimize(cache, SearchSpace{{-2, -2}, {2, 2}, {-1, 1}}, options);
    EXPECT_EQ(result.status, OptimizationStatus::kBudgetExhausted) << result.BriefReport();
    EXPECT_NE(result.message.find("time budget"), std::string::npos) << result.message;
    // the budget plus at most one Ipopt iteration (5 points, 25 ms), the start-up and slack for a loaded machine
    EXPECT_LT(result.wall_time_s, 0.2 + 0.3) << AlgorithmName(algorithm);
  }
}

// Ipopt is not thread-safe (sequential MUMPS): solves from two threads are serialized and both converge
TEST(IpoptAdapterTest, ConcurrentSolvesAreSerializedAndBothConverge) {
  MinimizeResult results[2];
  auto solve = [&results](int k) {
    auto evaluator = ConstrainedRosenbrock().make();
    OptimizerOptions options;
    options.algorithm = Algorithm::kIpopt;
    options.max_evaluations = 2000;
    options.max_threads = 1;
    EvaluationCache cache(*evaluator, options.feasibility_tolerance, 1);
    results[k] = Minimize(cache, ConstrainedRosenbrock().space, options);
  };
  std::thread first(solve, 0), second(solve, 1);
  first.join();
  second.join();
  for (const MinimizeResult& result : results) {
    EXPECT_EQ(result.status, OptimizationStatus::kConverged) << result.BriefReport();
    EXPECT_LE(MaxAbsError(result.best.x, {1.0, 1.0}), 1e-5);
  }
  EXPECT_EQ(results[0].evaluations, results[1].evaluations);  // the same deterministic solve
}

}  // namespace
}  // namespace tdb::optim::testing
