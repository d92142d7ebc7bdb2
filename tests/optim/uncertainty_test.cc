// Robust design without the simulator: the sample designs (Latin hypercube stratification, Sobol' points with
// their direction numbers, determinism per seed), the inverse normal CDF, the quantile and the statistics over
// samples on known values, and the scoring of a problem expanded over a sample set.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "optim/design_problem.h"
#include "optim/uncertainty.h"

namespace tdb::optim {
namespace {

// ---- Latin hypercube

TEST(LatinHypercube, PutsOneSampleInEachStratumOfEveryDimension) {
  for (const std::size_t n : {1u, 5u, 7u, 64u}) {
    const auto points = LatinHypercube(n, 3, 42);
    ASSERT_EQ(points.size(), n);
    for (std::size_t j = 0; j < 3; ++j) {
      std::set<std::size_t> strata;
      for (const auto& p : points) {
        ASSERT_GT(p[j], 0.0);
        ASSERT_LT(p[j], 1.0);
        strata.insert(static_cast<std::size_t>(std::floor(p[j] * static_cast<double>(n))));
      }
      EXPECT_EQ(strata.size(), n) << "dimension " << j << ", n " << n;  // n distinct strata of n: one each
    }
  }
}

TEST(LatinHypercube, IsTheSameForTheSameSeedAndOtherwiseDifferent) {
  EXPECT_EQ(LatinHypercube(8, 2, 7), LatinHypercube(8, 2, 7));  // bit for bit
  EXPECT_NE(LatinHypercube(8, 2, 7), LatinHypercube(8, 2, 8));
  // the dimensions are paired by independent permutations: not all on the diagonal
  const auto points = LatinHypercube(16, 2, 3);
  int same = 0;
  for (const auto& p : points) same += std::floor(p[0] * 16) == std::floor(p[1] * 16);
  EXPECT_LT(same, 16);
}

TEST(LatinHypercube, MeanOfManySamplesIsAHalf) {
  // each stratum once: the mean of n points is 1/2 within 1/(2n) whatever the positions inside the strata
  const auto points = LatinHypercube(1000, 1, 11);
  double sum = 0;
  for (const auto& p : points) sum += p[0];
  EXPECT_NEAR(sum / 1000, 0.5, 0.5 / 1000);
}

// ---- Sobol'

// the unshifted Sobol' point of a shifted set: bits of u_i XOR bits of u_0 (u_0 is the shift itself)
std::uint32_t Bits(double u) { return static_cast<std::uint32_t>(std::floor(u * 0x1.0p32)); }

TEST(SobolPoints, FollowTheJoeKuoDirectionNumbersUnderTheDigitalShift) {
  const auto points = SobolPoints(8, 3, 5);
  // dimension 1 is van der Corput: 0, 1/2, 3/4, 1/4, 3/8, 7/8, 5/8, 1/8 in Gray-code order; dimension 2
  // (x + 1, m = 1): 0, 1/2, 1/4, 3/4, 3/8, 7/8, 1/8, 5/8; dimension 3 (x^2 + x + 1, m = 1, 3):
  // 0, 1/2, 1/4, 3/4, 5/8, 1/8, 7/8, 3/8 (the values of Joe and Kuo's own generator)
  const double expected[3][8] = {{0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125},
                                 {0, 0.5, 0.25, 0.75, 0.375, 0.875, 0.125, 0.625},
                                 {0, 0.5, 0.25, 0.75, 0.625, 0.125, 0.875, 0.375}};
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 8; ++i)
      EXPECT_EQ((Bits(points[i][j]) ^ Bits(points[0][j])) * 0x1.0p-32, expected[j][i]) << "dimension " << j + 1
                                                                                        << ", point " << i;
}

TEST(SobolPoints, SixteenPointsStratifyEveryAxisAndTheFirstTwoDimensionsAsANet) {
  const auto points = SobolPoints(16, 4, 9);
  for (std::size_t j = 0; j < 4; ++j) {
    std::set<int> cells;
    for (const auto& p : points) cells.insert(static_cast<int>(std::floor(p[j] * 16)));
    EXPECT_EQ(cells.size(), 16u) << "dimension " << j;
  }
  // dimensions 1 and 2 are a (0, 4, 2)-net: one point in each elementary box of area 1/16 (4 x 4 and 2 x 8)
  std::set<int> boxes4x4, boxes2x8;
  for (const auto& p : points) {
    boxes4x4.insert(static_cast<int>(std::floor(p[0] * 4)) * 4 + static_cast<int>(std::floor(p[1] * 4)));
    boxes2x8.insert(static_cast<int>(std::floor(p[0] * 2)) * 8 + static_cast<int>(std::floor(p[1] * 8)));
  }
  EXPECT_EQ(boxes4x4.size(), 16u);
  EXPECT_EQ(boxes2x8.size(), 16u);
}

TEST(SobolPoints, AreDeterministicPerSeedAndRefuseTooManyDimensions) {
  EXPECT_EQ(SobolPoints(6, 2, 1), SobolPoints(6, 2, 1));
  EXPECT_NE(SobolPoints(6, 2, 1), SobolPoints(6, 2, 2));
  for (const auto& p : SobolPoints(32, kSobolMaxDimension, 3))
    for (double u : p) {
      EXPECT_GT(u, 0.0);
      EXPECT_LT(u, 1.0);
    }
  EXPECT_THROW(SobolPoints(4, kSobolMaxDimension + 1, 1), std::invalid_argument);
}

// ---- distributions

TEST(StandardNormal, QuantileMatchesKnownValuesAndInvertsTheCdf) {
  EXPECT_NEAR(StandardNormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(StandardNormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(StandardNormalQuantile(0.8413447460685429), 1.0, 1e-13);
  EXPECT_NEAR(StandardNormalQuantile(1e-10), -6.361340902404056, 1e-11);
  for (double p : {1e-12, 1e-4, 0.01, 0.2, 0.5, 0.7, 0.99, 1 - 1e-9})
    EXPECT_NEAR(StandardNormalCdf(StandardNormalQuantile(p)), p, 1e-13 * std::max(p, 1e-3)) << p;
  EXPECT_TRUE(std::isinf(StandardNormalQuantile(0.0)));
}

TEST(UncertainParameter, MapsTheUnitIntervalOntoItsDistribution) {
  UncertainParameter uniform;
  uniform.lower = 0.1;
  uniform.upper = 0.3;
  EXPECT_DOUBLE_EQ(uniform.ValueAt(0.25), 0.15);
  UncertainParameter normal;
  normal.distribution = Distribution::kNormal;
  normal.mean = 5e8;
  normal.std_dev = 1e8;
  EXPECT_NEAR(normal.ValueAt(0.975), 5e8 + 1.959963984540054e8, 1e-3);
  // truncated to [4e8, 8e8]: every value inside; u = 0 and 1 at the bounds; the median of the truncated mass
  normal.lower = 4e8;
  normal.upper = 8e8;
  for (double u : {1e-9, 0.1, 0.5, 0.9, 1 - 1e-9}) {
    EXPECT_GE(normal.ValueAt(u), 4e8);
    EXPECT_LE(normal.ValueAt(u), 8e8);
  }
  // Phi((x - m)/s) = (Phi(-1) + Phi(3)) / 2 at the median of the truncated normal
  const double median = normal.ValueAt(0.5);
  EXPECT_NEAR(StandardNormalCdf((median - 5e8) / 1e8), (StandardNormalCdf(-1) + StandardNormalCdf(3)) / 2, 1e-12);
}

// ---- quantiles and statistics

TEST(Quantile, InterpolatesBetweenOrderStatisticsAsHyndmanFanDefinition7) {
  const std::vector<double> v = {3, 1, 4, 1, 5, 9, 2, 6};  // sorted 1 1 2 3 4 5 6 9
  EXPECT_EQ(Quantile(v, 0), 1);
  EXPECT_EQ(Quantile(v, 1), 9);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 3.5);   // h = 3.5
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 6.9);   // h = 6.3: 6 + 0.3 (9 - 6); numpy.quantile gives 6.9
  EXPECT_DOUBLE_EQ(Quantile(v, 0.25), 1.75);  // h = 1.75
  EXPECT_EQ(Quantile({7}, 0.9), 7);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_TRUE(std::isnan(Quantile(v, 1.5)));
}

TEST(SampleAggregate, TakesTheWorstOrTheQuantileOnTheBadSide) {
  const std::vector<double> v = {30, 10, 50, 20, 40};
  SampleStatistic worst;
  EXPECT_EQ(SampleAggregate(worst, true, v), 50);   // e.g. a force: large is bad
  EXPECT_EQ(SampleAggregate(worst, false, v), 10);  // e.g. a safety factor: small is bad
  SampleStatistic q{SampleAggregation::kQuantile, 0.9};
  EXPECT_DOUBLE_EQ(SampleAggregate(q, true, v), 46);   // h = 3.6: 40 + 0.6 x 10
  EXPECT_DOUBLE_EQ(SampleAggregate(q, false, v), 14);  // the 0.1 quantile: h = 0.4
  EXPECT_DOUBLE_EQ(SampleAggregate({SampleAggregation::kMean, 0.9}, true, v), 30);
  EXPECT_TRUE(std::isnan(SampleAggregate(worst, true, {1, kNaN})));
}

// ---- the uncertainty of a problem

UncertainParameter Friction() {
  UncertainParameter p;
  p.name = "contact.friction";
  p.set = [](ModelParameters& m, double value) { m.contact.friction = value; };
  p.lower = 0.1;
  p.upper = 0.3;
  return p;
}

TEST(SampleValues, StratifyAUniformRangeAndRepeatPerSeed) {
  Uncertainty u;
  u.parameters = {Friction()};
  u.samples = 6;
  u.seed = 1;
  const auto values = SampleValues(u);
  ASSERT_EQ(values.size(), 6u);
  std::set<int> strata;
  for (const auto& v : values) strata.insert(static_cast<int>(std::floor((v[0] - 0.1) / (0.2 / 6))));
  EXPECT_EQ(strata, (std::set<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(SampleValues(u), values);
}

TEST(FindProblem, LocatesWhatIsWrongWithAnUncertainty) {
  Uncertainty u;
  u.parameters = {Friction()};
  EXPECT_FALSE(FindProblem(u));
  u.parameters[0].upper = 0.05;
  ASSERT_TRUE(FindProblem(u));
  EXPECT_EQ(FindProblem(u)->key, "uncertain.parameters[0].upper");
  u.parameters[0] = Friction();
  u.parameters[0].distribution = Distribution::kNormal;
  u.parameters[0].mean = 0.2;
  u.parameters[0].std_dev = 0;
  EXPECT_EQ(FindProblem(u)->key, "uncertain.parameters[0].std");
  u.parameters[0].std_dev = 0.01;
  u.parameters[0].lower = 0.5;  // 30 sigma above the mean: no mass left
  u.parameters[0].upper = 0.6;
  EXPECT_EQ(FindProblem(u)->key, "uncertain.parameters[0].lower");
  u.parameters = {Friction(), Friction()};
  EXPECT_EQ(FindProblem(u)->key, "uncertain.parameters[1].key");
}

// a problem of two scenarios whose metric values the test writes into the outcomes by hand
DesignProblem TwoScenarios() {
  DesignProblem p;
  DesignVariable v;
  v.name = "tdb.radial_clearance";
  v.set = [](ModelParameters& m, double value) { m.tdb.radial_clearance = value; };
  v.lower = 0.1e-3;
  v.upper = 0.5e-3;
  v.initial = 0.3e-3;
  p.variables = {v};
  p.scenarios = {{"slow", {}}, {"fast", {}}};
  p.objective.terms = {{"peak_radial_force_N", 1.0, 1000.0}};
  p.objective.aggregation = Aggregation::kMax;
  MetricConstraint safety;
  safety.metric = "min_static_safety";
  safety.sense = ConstraintSense::kAtLeast;
  safety.limit = 1;
  p.constraints = {safety};
  return p;
}

ScenarioOutcome Outcome(const std::string& name, double force, double safety) {
  ScenarioOutcome o;
  o.scenario = name;
  o.metrics = {{"peak_radial_force_N", force}, {"min_static_safety", safety}};
  return o;
}

TEST(RobustProblem, ExpandsTheScenariosAndScoresTheWorstSampleOfTheWorseScenario) {
  Uncertainty u;
  u.parameters = {Friction()};
  u.samples = 3;
  const DesignProblem robust = RobustProblem(TwoScenarios(), u);
  ASSERT_EQ(robust.scenarios.size(), 2u * (1 + 3));
  EXPECT_EQ(robust.scenarios[0].name, "slow");
  EXPECT_EQ(robust.scenarios[robust.samples.CaseOf(1, 2)].name, "fast@s3");
  EXPECT_FALSE(FindProblem(robust));
  // the sampled friction reaches the model of its case, after the scenario
  const double friction = robust.samples.values[1][0];
  EXPECT_EQ(robust.ModelAt({0.3e-3}, static_cast<int>(robust.samples.CaseOf(0, 1))).contact.friction, friction);
  EXPECT_EQ(robust.ModelAt({0.3e-3}, 0).contact.friction, ModelParameters{}.contact.friction);  // nominal case
  EXPECT_EQ(NominalProblem(robust).scenarios.size(), 2u);
  EXPECT_FALSE(NominalProblem(robust).samples.robust());

  // nominal cases 100 and 200 kN (not scored); samples (slow, fast): (1, 2), (5, 3), (2, 4) x 100 kN; safety
  // (slow, fast) per sample: (3, 2), (1.5, 2.5), (4, 1.2)
  std::vector<ScenarioOutcome> outcomes = {Outcome("slow", 1e5, 9), Outcome("fast", 2e5, 9)};
  const double force[2][3] = {{1e5, 5e5, 2e5}, {2e5, 3e5, 4e5}};
  const double safety[2][3] = {{3, 1.5, 4}, {2, 2.5, 1.2}};
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t k = 0; k < 3; ++k)
      outcomes.push_back(Outcome(robust.scenarios[robust.samples.CaseOf(s, k)].name, force[s][k], safety[s][k]));
  DesignEvaluator evaluator(robust, 1);
  ASSERT_FALSE(evaluator.SetReferences(outcomes));
  const PointEvaluation worst = evaluator.Score(outcomes);
  ASSERT_TRUE(worst.ok) << worst.message;
  // J_k = max over the scenarios / 1000 N: 200, 500, 400; the worst 500. Safety per sample min over the
  // scenarios: 2, 1.5, 1.2; the worst (smallest) 1.2, so g = 1 - 1.2
  EXPECT_DOUBLE_EQ(worst.objective, 500);
  EXPECT_DOUBLE_EQ(DetailsOf(worst)->constraint_values[0], 1.2);
  EXPECT_NEAR(worst.constraints[0], -0.2, 1e-15);
  EXPECT_EQ(SampleObjectives(robust, evaluator.references(), outcomes), (std::vector<double>{200, 500, 400}));

  // the 0.5 quantile: the median of the J_k (400) and, for a lower limit, the 0.5 quantile of 2, 1.5, 1.2 (1.5)
  DesignProblem median = robust;
  median.samples.objective = median.samples.constraints = {SampleAggregation::kQuantile, 0.5};
  DesignEvaluator median_evaluator(median, 1);
  ASSERT_FALSE(median_evaluator.SetReferences(outcomes));
  const PointEvaluation q = median_evaluator.Score(outcomes);
  EXPECT_DOUBLE_EQ(q.objective, 400);
  EXPECT_DOUBLE_EQ(DetailsOf(q)->constraint_values[0], 1.5);

  // the spread of a metric per scenario: nominal, min, median, max over the samples
  const auto spread = SpreadOverSamples(robust, outcomes, "peak_radial_force_N", 0.9);
  ASSERT_EQ(spread.size(), 2u);
  EXPECT_EQ(spread[1].scenario, "fast");
  EXPECT_EQ(spread[1].nominal, 2e5);
  EXPECT_EQ(spread[1].min, 2e5);
  EXPECT_EQ(spread[1].median, 3e5);
  EXPECT_EQ(spread[1].max, 4e5);
  EXPECT_DOUBLE_EQ(spread[1].quantile, 3.8e5);  // h = 1.8

  // a failed sample case fails the point, named
  outcomes[robust.samples.CaseOf(0, 2)].status = SimulationStatus::kIntegratorFailure;
  const PointEvaluation failed = evaluator.Score(outcomes);
  EXPECT_FALSE(failed.ok);
  EXPECT_NE(failed.message.find("slow@s3"), std::string::npos) << failed.message;
}

}  // namespace
}  // namespace tdb::optim
