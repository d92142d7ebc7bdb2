// Multi-start (calibration/multistart.h): the design covers the bounds; starts a factor 3-5 off the truth of a
// well-posed fit all end in one minimum; two minima the data cannot tell apart are reported as such, the
// estimate kept at the lowest with a warning. Synthetic 45 ms axial bounces (calibration_test_support.h).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

// the truth of the synthetic drops: contact.kappa 0.1 s/m, tdb.support.axial_stiffness 1e9 N/m
constexpr double kKappa = 0.1, kStiffness = 1e9;

// four starts on the two cores of the test machine (two fits at once, one simulation thread each)
CalibrationOptions FourStarts(std::uint32_t seed) {
  CalibrationOptions options;
  options.starts = 4;
  options.multistart_seed = seed;
  options.threads = 2;
  return options;
}

bool AnyWarningMentions(const CalibrationResult& result, const std::string& text) {
  return std::any_of(result.warnings.begin(), result.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

TEST(MultiStartDesign, ALatinHypercubeInsideTheBoundsInFittedCoordinates) {
  const std::vector<FittedParameter> parameters = {Kappa(0.3), SupportAxialStiffness(3e9)};  // kappa linear
  const auto starts = DesignStarts(parameters, 9, 5);
  ASSERT_EQ(starts.size(), 9u);
  EXPECT_EQ(starts[0][0], 0.3);  // row 0: the given start
  EXPECT_EQ(starts[0][1], 3e9);
  // one start in each of the 8 strata of each coordinate: kappa linear in [0, 2], ln(stiffness) in
  // [ln 1e7, ln 1e11]
  std::vector<int> kappa_strata(8, 0), stiffness_strata(8, 0);
  for (std::size_t k = 1; k < starts.size(); ++k) {
    ASSERT_GT(starts[k][0], 0.0);
    ASSERT_LT(starts[k][0], 2.0);
    ASSERT_GT(starts[k][1], 1e7);
    ASSERT_LT(starts[k][1], 1e11);
    ++kappa_strata[static_cast<int>(starts[k][0] / 2.0 * 8)];
    ++stiffness_strata[static_cast<int>(std::log(starts[k][1] / 1e7) / std::log(1e4) * 8)];
  }
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(kappa_strata[i], 1) << "kappa stratum " << i;
    EXPECT_EQ(stiffness_strata[i], 1) << "stiffness stratum " << i;
  }
  // the same seed, the same starts; another seed, others
  EXPECT_EQ(DesignStarts(parameters, 9, 5), starts);
  EXPECT_NE(DesignStarts(parameters, 9, 6), starts);
}

// Bounds a factor 4 either side of the truth: the design's starts lie a factor 3-5 off in at least one
// parameter; every fit ends in the truth's minimum, within a standard error of the others.
TEST(MultiStart, StartsAFactorThreeToFiveOffEndInOneMinimum) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 41)};
  AddAxialResiduals(&problem);
  FittedParameter kappa = Kappa(3 * kKappa), stiffness = SupportAxialStiffness(3 * kStiffness);
  kappa.lower = kKappa / 4, kappa.upper = 4 * kKappa;
  stiffness.lower = kStiffness / 4, stiffness.upper = 4 * kStiffness;
  problem.parameters = {kappa, stiffness};
  CalibrationOptions options = FourStarts(3);
  int reported = 0;
  options.on_start = [&reported](const StartOutcome&) { ++reported; };
  const CalibrationResult result = Calibrate(problem, options);
  std::cout << result.BriefReport();
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  const MultiStartResult& ms = result.multistart;
  ASSERT_TRUE(ms.computed);
  EXPECT_EQ(reported, 4);
  ASSERT_EQ(ms.outcomes.size(), 4u);
  // the starts: the farthest a factor >= 3 off the truth (ln 3 = 1.1)
  double farthest = 0;
  for (const StartOutcome& o : ms.outcomes)
    farthest = std::max({farthest, std::abs(std::log(o.initial[0] / kKappa)), std::abs(std::log(o.initial[1] / kStiffness))});
  EXPECT_GT(farthest, std::log(3.0));
  EXPECT_EQ(ms.threads_per_fit * ms.fits_at_once, 2);  // the budget shared, not multiplied
  // one minimum, every start in it
  ASSERT_EQ(ms.minima.size(), 1u) << ms.BriefReport();
  EXPECT_TRUE(ms.decided);
  for (const StartOutcome& o : ms.outcomes) {
    EXPECT_EQ(o.status, "converged") << o.index;
    EXPECT_EQ(o.cluster, 0) << o.index;
    EXPECT_LT(o.distance, kSameMinimum) << o.index;
    // the same cost to the integrator noise: far below the 3.84 that would tell two minima apart
    EXPECT_LT(std::abs(o.delta_chi2), 0.5) << o.index;
    EXPECT_GE(o.delta_chi2, 0.0) << o.index;  // the estimate is the lowest
    // and the same estimates, to a fraction of a standard error (kappa ~7 %, stiffness ~0.03 %)
    EXPECT_LT(std::abs(o.values[0] - result.estimates[0].value), result.estimates[0].standard_error) << o.index;
    EXPECT_LT(std::abs(std::log(o.values[1] / result.estimates[1].value)), result.estimates[1].log_standard_error)
        << o.index;
  }
  // the estimate: the truth within two standard errors, identifiable, no multi-start warning
  EXPECT_LT(std::abs(result.estimates[0].value - kKappa), 2 * result.estimates[0].standard_error);
  EXPECT_LT(std::abs(std::log(result.estimates[1].value / kStiffness)), 2 * result.estimates[1].log_standard_error);
  EXPECT_TRUE(result.identifiable) << result.BriefReport();
  EXPECT_FALSE(AnyWarningMentions(result, "multi-start")) << result.BriefReport();
  // every fit's simulations counted
  long sum = 0;
  for (const StartOutcome& o : ms.outcomes) sum += o.simulations;
  EXPECT_GE(result.simulations, sum);
  std::cout << "multi-start wall time " << ms.wall_time_s << " s, " << ms.simulations << " simulations\n";
}

// kappa fitted through its square root s, kappa = 0.1 s/m * s^2 (as a channel gain fitted without its sign):
// s = +1 and s = -1 are the same model, two minima at the same cost that no data can tell apart. The starts
// span s in [-2, 2]; at least one reaches each sign's minimum, and the result says the data do not decide.
TEST(MultiStart, TwoMinimaAtTheSameCostAreReportedAsNotDecided) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 42)};
  AddAxialResiduals(&problem);
  FittedParameter root;
  root.name = "kappa_root";
  root.unit = "-";
  root.apply = [](ModelParameters* m, double s) { m->contact.kappa = kKappa * s * s; };
  root.initial = 0.6;
  root.lower = -2;
  root.upper = 2;
  FittedParameter stiffness = SupportAxialStiffness(1.5 * kStiffness);
  stiffness.lower = kStiffness / 3, stiffness.upper = 3 * kStiffness;
  problem.parameters = {root, stiffness};
  const CalibrationOptions options = FourStarts(1);
  const CalibrationResult result = Calibrate(problem, options);
  std::cout << result.BriefReport();
  ASSERT_TRUE(result.ok()) << result.BriefReport();
  const MultiStartResult& ms = result.multistart;
  ASSERT_GE(ms.minima.size(), 2u) << ms.BriefReport();
  EXPECT_FALSE(ms.decided);
  const DistinctMinimum& best = ms.minima[0];
  const DistinctMinimum* mirror = nullptr;
  for (const DistinctMinimum& m : ms.minima)
    if (m.undecided && m.values[0] * best.values[0] < 0) mirror = &m;
  ASSERT_NE(mirror, nullptr) << ms.BriefReport();
  // both at |s| = 1 (kappa = 0.1 s/m: its SE ~7 %, so |s| within ~4 %), the same stiffness, the same cost
  EXPECT_NEAR(std::abs(best.values[0]), 1.0, 0.08);
  EXPECT_NEAR(std::abs(mirror->values[0]), 1.0, 0.08);
  EXPECT_LT(std::abs(std::log(mirror->values[1] / best.values[1])), result.estimates[1].log_standard_error);
  EXPECT_LT(mirror->delta_chi2, 0.5);  // the same model: only the stopping rule and the integrator noise differ
  // many standard errors apart in s (its SE ~0.04): not one minimum
  EXPECT_GT(mirror->distance, 10.0);
  // the verdict: a warning in the words of the issue, not identifiable; s is the undecided parameter
  EXPECT_TRUE(AnyWarningMentions(result, "the data do not decide between")) << result.BriefReport();
  EXPECT_FALSE(result.identifiable);
  EXPECT_FALSE(result.estimates[0].identifiable);
  EXPECT_TRUE(result.estimates[1].identifiable);
  // the estimate is the lowest minimum's
  EXPECT_EQ(result.estimates[0].value, best.values[0]);
  EXPECT_EQ(ms.best_start, best.start);
  EXPECT_NE(result.BriefReport().find("the data do not decide between"), std::string::npos);
}

// A start whose model cannot be set (the parameter's setter throws above a value) fails at its initial values:
// it is listed with its status and reason, counted, and the others still find the minimum.
TEST(MultiStart, AFailedStartIsReportedNotDropped) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 43)};
  AddAxialResiduals(&problem);
  FittedParameter kappa = Kappa(2 * kKappa), stiffness = SupportAxialStiffness(2 * kStiffness);
  kappa.lower = kKappa / 4, kappa.upper = 4 * kKappa;
  stiffness.lower = kStiffness / 4, stiffness.upper = 4 * kStiffness;
  const CalibrationOptions options = FourStarts(5);
  // the design's start with the largest kappa, and a setter that refuses anything from just below it
  const auto design = DesignStarts({kappa, stiffness}, options.starts, options.multistart_seed);
  std::size_t refused = 1;
  for (std::size_t k = 1; k < design.size(); ++k)
    if (design[k][0] > design[refused][0]) refused = k;
  const double limit = 0.999 * design[refused][0];
  ASSERT_GT(limit, 2.5 * kKappa);  // far above the minimum
  kappa.apply = [limit](ModelParameters* m, double v) {
    if (v > limit) throw std::invalid_argument("kappa above the rig's limit");
    m->contact.kappa = v;
  };
  problem.parameters = {kappa, stiffness};
  const CalibrationResult result = Calibrate(problem, options);
  std::cout << result.BriefReport();
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  const MultiStartResult& ms = result.multistart;
  ASSERT_EQ(ms.outcomes.size(), 4u);
  EXPECT_EQ(ms.failed, 1);
  const StartOutcome& failed = ms.outcomes[refused];
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.status, "simulation_failure");
  EXPECT_NE(failed.message.find("kappa above the rig's limit"), std::string::npos) << failed.message;
  EXPECT_EQ(failed.cluster, -1);
  EXPECT_EQ(failed.initial, design[refused]);
  // reported on the console and in the notes, not dropped
  EXPECT_NE(result.BriefReport().find("simulation_failure"), std::string::npos);
  EXPECT_TRUE(std::any_of(result.notes.begin(), result.notes.end(), [&](const std::string& note) {
    return note.find("start " + std::to_string(refused) + " (from") != std::string::npos;
  }));
  // the others: the best minimum at the truth, reached from more than one start; a fit that ran into the
  // refused region stops at its edge (its evaluations fail there), far worse: clearly not the best
  EXPECT_TRUE(ms.decided) << ms.BriefReport();
  EXPECT_GE(ms.minima[0].starts.size(), 2u) << ms.BriefReport();
  for (std::size_t c = 1; c < ms.minima.size(); ++c) EXPECT_GT(ms.minima[c].delta_chi2, kProfileThreshold95);
  EXPECT_LT(std::abs(result.estimates[0].value - kKappa), 2 * result.estimates[0].standard_error);
}

}  // namespace
}  // namespace tdb::calibration
