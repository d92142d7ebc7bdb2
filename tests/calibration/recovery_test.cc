// Recovery of kappa and the axial support stiffness from synthetic axial-bounce drops with sensor noise
// (z: 1 um, axial_force: 200 N, 10 kHz, 45 ms = the first two axial impacts), truth = the default model
// (contact.kappa 0.1 s/m, tdb.support.axial_stiffness 1e9 N/m).
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

constexpr double kTrueKappa = 0.1;      // [s/m] ContactParameters default
constexpr double kTrueStiffness = 1e9;  // [N/m] SupportParameters::axial_stiffness default

CalibrationResult FitDrops(const std::vector<double>& clearances) {
  CalibrationProblem problem;
  std::uint32_t seed = 11;
  for (double c : clearances) problem.drops.push_back(SyntheticAxialDrop(c, seed++));
  problem.parameters = {Kappa(0.12), SupportAxialStiffness(1.2e9)};  // near the truth: the far start is far_start_test
  AddAxialResiduals(&problem);
  return Calibrate(problem);
}

void ExpectWithinTwoStandardErrors(const CalibrationResult& result) {
  ASSERT_EQ(result.estimates.size(), 2u);
  const ParameterEstimate& kappa = result.estimates[0];
  const ParameterEstimate& stiffness = result.estimates[1];
  EXPECT_TRUE(std::isfinite(kappa.standard_error));
  EXPECT_TRUE(std::isfinite(stiffness.standard_error));
  EXPECT_LT(std::abs(kappa.value - kTrueKappa), 2 * kappa.standard_error) << result.BriefReport();
  // the stiffness is log-scaled: compare on ln
  EXPECT_LT(std::abs(std::log(stiffness.value / kTrueStiffness)), 2 * stiffness.log_standard_error)
      << result.BriefReport();
  // the noise model is right, so the residual variance is ~1 (N ~ 900: 1 +- 0.05)
  EXPECT_NEAR(result.residual_variance, 1.0, 0.15);
  EXPECT_TRUE(result.identifiable) << result.BriefReport();
  EXPECT_LT(std::abs(result.correlation(0, 1)), 0.95);
}

TEST(Recovery, KappaAndSupportStiffnessWithinTwoStandardErrorsAndShrinkingWithMoreDrops) {
  const CalibrationResult one = FitDrops({0.3e-3});
  std::cout << "one drop (c_a 0.3 mm):\n" << one.BriefReport();
  ASSERT_EQ(one.status, CalibrationStatus::kConverged) << one.BriefReport();
  ExpectWithinTwoStandardErrors(one);

  // three drop heights: impact speeds sqrt(2 g c_a) = 0.063, 0.077, 0.089 m/s
  const CalibrationResult three = FitDrops({0.2e-3, 0.3e-3, 0.4e-3});
  std::cout << "three drops (c_a 0.2, 0.3, 0.4 mm):\n" << three.BriefReport();
  ASSERT_EQ(three.status, CalibrationStatus::kConverged) << three.BriefReport();
  ExpectWithinTwoStandardErrors(three);

  // three times the data: standard errors shrink, by ~1/sqrt(3) = 0.58 if the drops were alike
  EXPECT_LT(three.estimates[0].standard_error, 0.8 * one.estimates[0].standard_error);
  EXPECT_LT(three.estimates[1].standard_error, 0.8 * one.estimates[1].standard_error);

  // the output says what the data constrain: kappa only through kappa * v_impact
  bool kappa_note = false;
  for (const auto& note : three.notes) kappa_note |= note.find("kappa * v") != std::string::npos;
  EXPECT_TRUE(kappa_note) << three.BriefReport();

  // outputs for plotting and tables: traces per drop and channel, residual RMS per term, iteration history
  EXPECT_EQ(three.traces.size(), 6u);
  EXPECT_EQ(three.residuals.size(), 6u);
  for (const auto& r : three.residuals) EXPECT_NEAR(r.normalized_rms, 1.0, 0.1) << r.name;
  ASSERT_GE(three.history.size(), 2u);
  EXPECT_LT(three.history.back().cost, three.history.front().cost);
  std::cout << "wall time: one drop " << one.wall_time_s << " s (" << one.simulations << " simulations), three "
            << three.wall_time_s << " s (" << three.simulations << " simulations)\n";
}

}  // namespace
}  // namespace tdb::calibration
