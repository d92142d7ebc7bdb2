// The other residual kinds and options on synthetic drops: features alone, a fitted sensor offset, and a
// robust loss against outliers.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

FittedParameter AxialClearance(double initial) {
  FittedParameter p;
  p.name = "tdb.axial_clearance";
  p.unit = "m";
  p.apply = [](ModelParameters* m, double v) { m->tdb.axial_clearance = v; };
  p.initial = initial;
  p.lower = 0.05e-3;
  p.upper = 1e-3;
  return p;
}

// The axial clearance and the support stiffness from features only: the first impact time (free fall through
// c_a: sqrt(2 c_a / g) = 7.82 ms), the peak axial force and the contact events of the bounce, all extracted
// from the noisy force trace by the same definitions as on the simulation.
TEST(ResidualKinds, FeaturesAloneRecoverClearanceAndStiffness) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 51)};
  problem.drops[0].scenario = nullptr;  // the clearance is fitted
  problem.parameters = {AxialClearance(0.4e-3), SupportAxialStiffness(1.5e9)};
  FeatureResidual impact, peak, bounces;
  impact.kind = FeatureKind::kFirstAxialImpactTime;
  impact.sigma = 2e-5;  // [s] 200 N noise over a ~3e7 N/s slope at the 2 % threshold: ~10 us
  peak.kind = FeatureKind::kPeakAxialForce;
  peak.sigma = 150.0;  // [N] parabola through 11 samples of 200 N noise
  bounces.kind = FeatureKind::kBounceTimes;
  bounces.sigma = 2e-5;  // [s]
  problem.features = {impact, peak, bounces};
  const CalibrationResult result = Calibrate(problem);
  std::cout << result.BriefReport();
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  ASSERT_EQ(result.features.size(), 3u);
  EXPECT_EQ(result.features[2].measured.size(), 4u);  // on, off, on, off within 45 ms
  for (const auto& feature : result.features)
    for (std::size_t i = 0; i < feature.measured.size(); ++i)
      std::cout << FeatureKindName(feature.kind) << "[" << i << "] measured " << feature.measured[i]
                << " simulated " << feature.simulated[i] << " " << feature.unit << "\n";
  // six feature values for two parameters: few degrees of freedom, so the tolerances are stated directly:
  // the clearance to 1 um (first impact time 20 us -> 0.25 % of c_a), the stiffness to 2 %
  EXPECT_NEAR(result.estimates[0].value, 0.3e-3, 1e-6);
  EXPECT_NEAR(result.estimates[1].value / 1e9, 1.0, 0.02);
  EXPECT_TRUE(result.identifiable) << result.BriefReport();
}

// A 5 um residual bias on the z probe (5 sigma): fitted as a nuisance offset, it comes back within three
// standard errors and the stiffness stays unbiased. (Over the seeds 52-61 the offset's deviation was -2.8 to
// +1.2 standard errors, spread 1.3; the stiffness's -1.6 to +1.6, spread 1.0.)
TEST(ResidualKinds, FittedSensorOffset) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 53, 0.03, /*bias_z=*/5e-6)};
  problem.parameters = {SupportAxialStiffness(1.2e9)};
  AddAxialResiduals(&problem);
  problem.time_series[0].estimate_offset = true;  // z
  const CalibrationResult result = Calibrate(problem);
  std::cout << result.BriefReport();
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  ASSERT_EQ(result.offsets.size(), 1u);
  EXPECT_EQ(result.offsets[0].channel, "z");
  // measured = simulated + bias, and the residual is simulated + b - measured: b = bias
  EXPECT_NEAR(result.offsets[0].value, 5e-6, 3 * result.offsets[0].standard_error);
  EXPECT_LT(result.offsets[0].standard_error, 0.2e-6);
  EXPECT_LT(std::abs(std::log(result.estimates[0].value / 1e9)), 2 * result.estimates[0].log_standard_error);
  EXPECT_EQ(result.correlation_labels.size(), 2u);
  for (const auto& r : result.residuals) EXPECT_NEAR(r.normalized_rms, 1.0, 0.1) << r.name;
}

// 2 % of the force samples replaced by +20 kN spikes (100 sigma): the Cauchy loss (scale 3 sigma) keeps the
// estimate within two standard errors of the truth; plain least squares is pulled off by the spikes.
TEST(ResidualKinds, RobustLossAgainstOutliers) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 53, 0.03)};
  MeasuredChannel& force = problem.drops[0].channels[1];
  ASSERT_EQ(force.name, "axial_force");
  for (std::size_t i = 7; i < force.values.size(); i += 50) force.values[i] += 2e4;
  problem.parameters = {SupportAxialStiffness(1.2e9)};
  AddAxialResiduals(&problem);
  CalibrationOptions options;
  const CalibrationResult plain = Calibrate(problem, options);
  options.loss = RobustLoss::kCauchy;
  options.loss_scale = 3.0;
  const CalibrationResult robust = Calibrate(problem, options);
  std::cout << "plain:\n" << plain.BriefReport() << "cauchy:\n" << robust.BriefReport();
  ASSERT_EQ(robust.status, CalibrationStatus::kConverged) << robust.BriefReport();
  const double robust_error = std::abs(std::log(robust.estimates[0].value / 1e9));
  const double plain_error = std::abs(std::log(plain.estimates[0].value / 1e9));
  EXPECT_LT(robust_error, 2 * robust.estimates[0].log_standard_error);
  EXPECT_GT(plain_error, robust_error);
  // the spikes inflate the plain fit's residual variance far above 1
  EXPECT_GT(plain.residual_variance, 5.0);
}

}  // namespace
}  // namespace tdb::calibration
