// Parameters the data cannot see are flagged as not identifiable: one without effect on axial data, and two
// that enter only as a product. Synthetic 30 ms drops (the first axial impact, no radial contact yet).
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

bool AnyWarningMentions(const CalibrationResult& result, const std::string& text) {
  for (const auto& warning : result.warnings)
    if (warning.find(text) != std::string::npos) return true;
  return false;
}

// the radial damping of the ball set acts between the rings' radial motions, which an axial impact before any
// radial contact barely excites (a 1 % change moves axial_force by ~0.01 N rms at rtol 1e-8, against 200 N
// sensor noise)
TEST(Identifiability, BallRadialDampingIsNotSeenByAxialData) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 21, 0.03)};
  const FittedParameter damping = BallRadialDamping();
  problem.parameters = {SupportAxialStiffness(1.2e9), damping};
  AddAxialResiduals(&problem);
  const CalibrationResult result = Calibrate(problem);
  std::cout << result.BriefReport();
  ASSERT_TRUE(result.ok()) << result.BriefReport();
  EXPECT_FALSE(result.identifiable);
  EXPECT_TRUE(result.estimates[0].identifiable);
  EXPECT_FALSE(result.estimates[1].identifiable);
  EXPECT_TRUE(AnyWarningMentions(result, "tdb.balls.radial_damping")) << result.BriefReport();
  // its standard error exceeds the limit (relative 100 %) or is infinite (rank-deficient)
  EXPECT_GT(result.estimates[1].relative_standard_error, 1.0);
  // the stiffness the data do see is still recovered, within two standard errors of 1e9 N/m
  EXPECT_LT(std::abs(std::log(result.estimates[0].value / 1e9)), 2 * result.estimates[0].log_standard_error);
}

// the support stiffness and a factor on it enter only as their product: the Jacobian has an exact null
// direction, ln(K) - ln(factor), which Ceres' Covariance (DENSE_SVD) reports as rank-deficient
TEST(Identifiability, TwoParametersThatEnterAsAProductAreRankDeficient) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 22, 0.03)};
  FittedParameter factor;
  factor.name = "stiffness_factor";
  factor.unit = "-";
  factor.apply = [](ModelParameters* m, double v) { m->tdb.support.axial_stiffness *= v; };
  factor.initial = 1.0;
  factor.lower = 0.1;
  factor.upper = 10;
  factor.log_scale = true;
  problem.parameters = {SupportAxialStiffness(1.5e9), factor};  // applied in this order: K, then K *= factor
  AddAxialResiduals(&problem);
  const CalibrationResult result = Calibrate(problem);
  std::cout << result.BriefReport();
  ASSERT_TRUE(result.ok()) << result.BriefReport();
  EXPECT_FALSE(result.identifiable);
  EXPECT_TRUE(AnyWarningMentions(result, "rank-deficient")) << result.BriefReport();
  for (const auto& estimate : result.estimates) {
    EXPECT_FALSE(estimate.identifiable) << estimate.name;
    EXPECT_TRUE(std::isinf(estimate.standard_error)) << estimate.name;
  }
  // the singular values collapse: the second is zero up to the integrator noise in the differences
  // (measured sigma ratio 2e-6 to 7e-6; the rank test flags below 1e-4)
  ASSERT_EQ(result.singular_values.size(), 2);
  EXPECT_LT(result.singular_values(1), 1e-4 * result.singular_values(0));
  // the product, which the data do see, is the truth (SE of the stiffness alone is ~0.06 %)
  EXPECT_NEAR(result.fitted_model.tdb.support.axial_stiffness / 1e9, 1.0, 2e-3);
}

}  // namespace
}  // namespace tdb::calibration
