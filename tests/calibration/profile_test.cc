// Profile likelihood (calibration/profile.h) on a short synthetic drop where the answer is known: kappa is well
// determined by a 30 ms axial bounce, so its profile is a parabola and its interval must match the covariance
// one; tdb.balls.radial_damping does not enter an axial bounce before radial contact (identifiability_test.cc),
// so its profile must stay flat up to both bounds and it must be reported "not identifiable from these data".
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

TEST(Profile, WellDeterminedKappaMatchesCovarianceAndUnseenDampingIsFlatToTheBounds) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 21, 0.03)};
  const FittedParameter damping = BallRadialDamping();
  problem.parameters = {Kappa(0.13), damping};
  AddAxialResiduals(&problem);
  CalibrationOptions options;
  options.profile_points = 4;  // short: the flat profile walks to both bounds
  const CalibrationResult result = Calibrate(problem, options);
  std::cout << result.BriefReport();
  ASSERT_TRUE(result.ok()) << result.BriefReport();
  ASSERT_TRUE(result.profile.computed);
  ASSERT_EQ(result.profile.parameters.size(), 2u);
  EXPECT_DOUBLE_EQ(result.profile.threshold, kProfileThreshold95);

  // kappa: the cost is quadratic in it over +-2 SE (a linear effect of a 2-3 % change), so the profile's
  // half-widths are the covariance's 1.96 SE, to the integrator noise in both (20 %)
  const ParameterProfile& kappa = result.profile.parameters[0];
  const ParameterEstimate& kappa_estimate = result.estimates[0];
  EXPECT_EQ(kappa.kind, ProfileIntervalKind::kTwoSided);
  EXPECT_TRUE(kappa.identifiable);
  EXPECT_TRUE(kappa.agrees) << kappa.disagreement;
  const double half = 1.959964 * kappa_estimate.standard_error;
  EXPECT_NEAR(kappa.estimate - kappa.lower, half, 0.2 * half);
  EXPECT_NEAR(kappa.upper - kappa.estimate, half, 0.2 * half);
  // the truth (the default model's kappa) inside the interval
  EXPECT_LT(kappa.lower, ModelParameters{}.contact.kappa);
  EXPECT_GT(kappa.upper, ModelParameters{}.contact.kappa);
  // every profile point at or above the minimum (the fit found it), to the noise
  EXPECT_GT(kappa.lowest_delta_chi2, -0.5);

  // radial damping: flat (well under the threshold) at every point out to both bounds
  const ParameterProfile& flat = result.profile.parameters[1];
  EXPECT_EQ(flat.kind, ProfileIntervalKind::kUnbounded);
  EXPECT_FALSE(flat.identifiable);
  EXPECT_DOUBLE_EQ(flat.lower, damping.lower);
  EXPECT_DOUBLE_EQ(flat.upper, damping.upper);
  ASSERT_GE(flat.points.size(), 5u);  // the estimate and points on both sides
  for (const ProfilePoint& point : flat.points) {
    EXPECT_TRUE(point.ok);
    EXPECT_LT(std::abs(point.delta_chi2), 0.5 * kProfileThreshold95) << "at " << point.value;
  }
  EXPECT_FALSE(result.estimates[1].identifiable);
  EXPECT_FALSE(result.identifiable);
  bool said = false;
  for (const std::string& warning : result.warnings)
    said = said || (warning.find("not identifiable from these data: tdb.balls.radial_damping") != std::string::npos &&
                    warning.find("the data allow") != std::string::npos);
  EXPECT_TRUE(said) << result.BriefReport();
  EXPECT_NE(result.BriefReport().find("not identifiable from these data"), std::string::npos);
}

TEST(Profile, OffByDefaultAndValidated) {
  CalibrationOptions options;
  EXPECT_EQ(options.profile_points, 0);
  std::string why;
  options.profile_points = -1;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("profile_points"), std::string::npos);
  options.profile_points = 6;
  options.profile_max_iterations = 0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("profile_max_iterations"), std::string::npos);
}

}  // namespace
}  // namespace tdb::calibration
