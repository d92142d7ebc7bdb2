// The fit converges to the truth from starting values a factor 3 off (both parameters at once, both ways).
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

TEST(FarStart, ConvergesToTheTruthFromAFactorThreeOff) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 31)};
  AddAxialResiduals(&problem);
  std::vector<CalibrationResult> results;
  for (double factor : {3.0, 1.0 / 3.0}) {
    problem.parameters = {Kappa(0.1 * factor), SupportAxialStiffness(1e9 * factor)};
    results.push_back(Calibrate(problem));
    const CalibrationResult& result = results.back();
    std::cout << "start at " << factor << " x truth:\n" << result.BriefReport();
    ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
    const ParameterEstimate& kappa = result.estimates[0];
    const ParameterEstimate& stiffness = result.estimates[1];
    // within two standard errors of the truth (kappa ~7 %, stiffness ~0.03 %)
    EXPECT_LT(std::abs(kappa.value - 0.1), 2 * kappa.standard_error);
    EXPECT_LT(std::abs(std::log(stiffness.value / 1e9)), 2 * stiffness.log_standard_error);
    // and at the minimum: the noise-level cost (N/2 = 451 for 902 residuals of unit variance)
    EXPECT_NEAR(result.final_cost / (0.5 * result.residual_count), 1.0, 0.15);
  }
  // both starts find the same minimum, to a fraction of a standard error: each stops within 0.1 standard
  // errors of its linearized minimum (standard_error_tolerance), and the integrator noise (rtol 1e-6) makes the
  // cost rough by ~0.02, the rise of a ~0.2 standard-error offset
  EXPECT_LT(std::abs(results[0].estimates[0].value - results[1].estimates[0].value),
            0.3 * results[0].estimates[0].standard_error);
  EXPECT_LT(std::abs(std::log(results[0].estimates[1].value / results[1].estimates[1].value)),
            0.3 * results[0].estimates[1].log_standard_error);
  std::cout << "wall time " << results[0].wall_time_s << " s (" << results[0].simulations << " simulations), "
            << results[1].wall_time_s << " s (" << results[1].simulations << " simulations)\n";
}

}  // namespace
}  // namespace tdb::calibration
