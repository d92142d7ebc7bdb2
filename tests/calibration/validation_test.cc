// Leave-one-drop-out validation (calibration/validation.h) on short synthetic axial bounces where the answer is
// known: with the right model every held-out drop falls inside its prediction band at about the noise; a drop
// recorded at another clearance than its label says (its scenario is wrong) is predicted with its impact a
// millisecond off, far outside the band; and the normalized-RMS limit is the chi-square quantile it claims.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration/validation.h"
#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

constexpr double kShort = 0.02;  // [s] the first axial impact of each drop (7-9 ms) and its bounces

CalibrationOptions FastOptions() {
  CalibrationOptions options;
  options.max_iterations = 15;
  return options;
}

ValidationOptions FewSamples() {
  ValidationOptions v;
  v.samples = 12;
  return v;
}

std::string Describe(const ValidationResult& v) {
  std::string out;
  for (const HeldOutDrop& d : v.drops) {
    out += "drop " + std::to_string(d.drop) + " " + d.drop_name + ": " + d.reason + "\n";
    for (const ChannelPrediction& c : d.channels)
      out += "  " + c.channel + ": nrms " + std::to_string(c.normalized_rms) + " (limit " + std::to_string(c.rms_limit) +
             "), inside " + std::to_string(c.fraction_inside) + ", noise scale " + std::to_string(c.noise_scale) +
             ", offset " + std::to_string(c.offset) + "\n";
  }
  return out;
}

TEST(Validation, RightModelPredictsEveryHeldOutDropInsideItsBand) {
  CalibrationProblem problem;
  // a sensor bias on the last drop: its offset is fitted on the held-out recording alone
  problem.drops = {SyntheticAxialDrop(0.2e-3, 31, kShort), SyntheticAxialDrop(0.3e-3, 32, kShort),
                   SyntheticAxialDrop(0.4e-3, 33, kShort, 3e-6, 300.0)};
  problem.parameters = {Kappa(0.12), SupportAxialStiffness(1.3e9)};
  AddAxialResiduals(&problem);
  for (TimeSeriesResidual& term : problem.time_series) term.estimate_offset = true;
  const CalibrationOptions options = FastOptions();
  const CalibrationResult full = Calibrate(problem, options);
  ASSERT_TRUE(full.ok()) << full.BriefReport();
  const ValidationResult v = LeaveOneDropOut(problem, options, full, FewSamples());
  std::cout << Describe(v);
  ASSERT_TRUE(v.computed) << v.skipped;
  ASSERT_EQ(v.drops.size(), 3u);
  EXPECT_TRUE(v.all_predicted()) << Describe(v);
  for (const HeldOutDrop& d : v.drops) {
    EXPECT_TRUE(d.scored);
    EXPECT_EQ(d.samples, 12);
    EXPECT_EQ(d.failed_samples, 0);
    EXPECT_TRUE(d.sampled_over_range.empty());  // both parameters identified by two drops
    ASSERT_EQ(d.estimates.size(), 2u);
    // the sub-fit recovers the truth (kappa 0.1 s/m, 1e9 N/m) within 4 of its standard errors
    EXPECT_NEAR(d.estimates[0].value, ModelParameters{}.contact.kappa, 4 * d.estimates[0].standard_error);
    EXPECT_NEAR(std::log(d.estimates[1].value), std::log(ModelParameters{}.tdb.support.axial_stiffness),
                4 * d.estimates[1].log_standard_error);
    ASSERT_EQ(d.channels.size(), 2u);
    for (const ChannelPrediction& c : d.channels) {
      // white noise of the stated sigma, the parameter spread small against it: RMS / sd_total about 1, and about
      // 95 % of the samples inside the 95 % band (201 samples: +-3 % is 2 binomial standard errors)
      EXPECT_NEAR(c.normalized_rms, 1.0, 0.12) << c.channel;
      EXPECT_NEAR(c.fraction_inside, 0.95, 0.035) << c.channel;
      EXPECT_LE(c.normalized_rms, c.rms_limit);
      EXPECT_NEAR(c.noise_scale, 1.0, 0.1);
      ASSERT_EQ(c.low.size(), c.times.size());
      for (std::size_t i = 0; i < c.times.size(); ++i) {
        ASSERT_LE(c.low[i], c.predicted[i]);
        ASSERT_GE(c.high[i], c.predicted[i]);
        // at least the noise band +-1.96 sigma_eff, to the bisection's precision
        ASSERT_GE(c.high[i] - c.low[i], 2 * 1.959 * c.sigma * c.noise_scale);
      }
      EXPECT_TRUE(c.offset_fitted);
    }
  }
  // the biased drop's offsets found on its own recording: the bias itself (measured = simulated + bias, offset =
  // mean of measured - predicted), to a few standard errors of a mean over 201 samples (and the parameter spread)
  const HeldOutDrop& biased = v.drops[2];
  EXPECT_NEAR(biased.channels[0].offset, 3e-6, 0.5e-6);
  EXPECT_NEAR(biased.channels[1].offset, 300.0, 100.0);
}

TEST(Validation, DropWhoseScenarioDiffersFromItsLabelFailsItsBand) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.2e-3, 41, kShort), SyntheticAxialDrop(0.3e-3, 42, kShort),
                   SyntheticAxialDrop(0.4e-3, 43, kShort)};
  // the third drop was recorded at 0.4 mm but is labelled 0.35 mm: its impact comes ~0.6 ms later than the model's
  problem.drops[2].scenario = [](ModelParameters* m) { m->tdb.axial_clearance = 0.35e-3; };
  problem.parameters = {Kappa(0.1), SupportAxialStiffness(1e9)};
  AddAxialResiduals(&problem);
  const CalibrationOptions options = FastOptions();
  const CalibrationResult full = Calibrate(problem, options);
  ASSERT_TRUE(full.ok()) << full.BriefReport();
  const ValidationResult v = LeaveOneDropOut(problem, options, full, FewSamples());
  std::cout << Describe(v);
  ASSERT_TRUE(v.computed);
  ASSERT_EQ(v.drops.size(), 3u);
  EXPECT_FALSE(v.all_predicted());
  const HeldOutDrop& wrong = v.drops[2];
  ASSERT_TRUE(wrong.scored) << wrong.reason;
  EXPECT_FALSE(wrong.predicted);
  // both channels miss by many sigmas: the bounce is shifted by more than its rise time
  for (const ChannelPrediction& c : wrong.channels) {
    EXPECT_GT(c.normalized_rms, 3.0) << c.channel;
    EXPECT_LT(c.fraction_inside, 0.8) << c.channel;
  }
  EXPECT_NE(wrong.reason.find("not predicted within its band"), std::string::npos) << wrong.reason;
  // the other two: their sub-fit includes the mislabelled drop and misses it by tens of sigmas, so a band widened to
  // that scatter would pass anything; they are not predicted either, for that reason
  for (std::size_t d : {0u, 1u}) {
    EXPECT_FALSE(v.drops[d].predicted) << v.drops[d].reason;
    for (const ChannelPrediction& c : v.drops[d].channels) EXPECT_GT(c.noise_scale, 5.0) << c.channel;
    EXPECT_NE(v.drops[d].reason.find("its band is no test"), std::string::npos) << v.drops[d].reason;
  }
}

TEST(Validation, NotComputedForOneDropOrWhenOff) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 51, 0.012)};
  problem.parameters = {Kappa(0.1)};
  AddAxialResiduals(&problem);
  CalibrationResult full;
  full.status = CalibrationStatus::kConverged;
  full.estimates.resize(1);
  ValidationResult v = LeaveOneDropOut(problem, FastOptions(), full, ValidationOptions{});
  EXPECT_FALSE(v.computed);
  EXPECT_FALSE(v.applicable);
  EXPECT_NE(v.skipped.find("one drop"), std::string::npos);
  EXPECT_TRUE(v.all_predicted());
  problem.drops.push_back(problem.drops[0]);
  ValidationOptions off;
  off.mode = ValidationMode::kNone;
  v = LeaveOneDropOut(problem, FastOptions(), full, off);
  EXPECT_FALSE(v.computed);
  EXPECT_FALSE(v.applicable);
  full.status = CalibrationStatus::kSolverFailure;
  v = LeaveOneDropOut(problem, FastOptions(), full, ValidationOptions{});
  EXPECT_FALSE(v.computed);
  EXPECT_TRUE(v.applicable);  // asked for, two drops: the verdict says not_judged
  EXPECT_FALSE(v.all_predicted());
  EXPECT_NE(v.skipped.find("solver_failure"), std::string::npos) << v.skipped;
  std::string why;
  ValidationOptions bad;
  bad.samples = 1;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("samples"), std::string::npos);
  EXPECT_EQ(ValidationModeFromName("leave_one_drop_out"), ValidationMode::kLeaveOneDropOut);
  EXPECT_EQ(ValidationModeFromName("none"), ValidationMode::kNone);
  EXPECT_FALSE(ValidationModeFromName("loo").has_value());
}

TEST(Validation, RmsLimitIsTheChiSquareQuantile) {
  // chi2_{0.999}(k) from tables: k = 100: 149.449, k = 1000: 1143.917; Wilson-Hilferty is good to 0.1 % there
  EXPECT_NEAR(NormalizedRmsLimit(100, 1e-3), std::sqrt(149.449 / 100), 2e-3);
  EXPECT_NEAR(NormalizedRmsLimit(1000, 1e-3), std::sqrt(1143.917 / 1000), 1e-3);
  // chi2_{0.99}(10) = 23.209
  EXPECT_NEAR(NormalizedRmsLimit(10, 1e-2), std::sqrt(23.209 / 10), 5e-3);
}

}  // namespace
}  // namespace tdb::calibration
