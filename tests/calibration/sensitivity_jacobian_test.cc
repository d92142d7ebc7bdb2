// The residual Jacobian of a calibration from the simulator's forward sensitivities (CalibrationOptions::jacobian
// = sensitivities, calibration/fit_evaluation.cc) against a Richardson extrapolation of central differences of
// the simulations, on a short axial bounce of the paper's rotor (the first impact and the rebound, 20 ms) at a
// tight integrator tolerance (rtol 1e-10). The reference needs care: the differences' truncation is O(h^2)
// (measured at the fit's step 0.05: 3e-3 for kappa, 4e-2 for the log-scaled stiffness, whose residuals are
// strongly curved), the integrator's noise in a quotient grows as 1/h (kappa's column: 1.2e-4 at h = 0.005,
// 2.4e-4 at 0.0025), so each column is extrapolated from two pairs of steps, (0.02, 0.01) and (0.01, 0.005), and
// the sensitivities must agree with one of them. Measured: kappa 3.6e-5 (first pair), the stiffness 2.9e-5
// (second pair), the damping 3.5e-5 and 5.6e-5.
#include <cmath>
#include <iostream>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"
#include "calibration/jacobian_check.h"
#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;
using internal::DropsCostFunction;
using internal::Evaluator;
using internal::Setup;

constexpr double kShortDrop = 0.02;  // [s] the first axial impact (at ~8 ms) and the rebound

CalibrationProblem ShortBounce() {
  CalibrationProblem problem;
  problem.drops.push_back(SyntheticAxialDrop(0.3e-3, 5, kShortDrop));
  // off the truth (0.1 s/m, 1e9 N/m): the residuals are not noise alone
  const FittedParameter damping =
      MakeParameter("tdb.support.axial_damping", "N*s/m",
                    [](ModelParameters* m, double v) { m->tdb.support.axial_damping = v; }, 2e5, 1e3, 1e7, true);
  problem.parameters = {Kappa(0.2), SupportAxialStiffness(2e9), damping};
  AddAxialResiduals(&problem);
  return problem;
}

// The raw residual Jacobian d r / d u (model coordinates) at the initial values by `method`.
Eigen::MatrixXd Jacobian(const CalibrationProblem& problem, CalibrationOptions options, JacobianMethod method,
                         double step = 0.05) {
  options.jacobian = method;
  options.difference_step = step;
  Setup setup;
  std::string why;
  if (!internal::BuildSetup(problem, options, &setup, &why)) throw std::runtime_error(why);
  Evaluator evaluator(problem, setup, 1);
  DropsCostFunction cost(problem, setup, options, evaluator);
  std::vector<double> u;
  for (const FittedParameter& p : problem.parameters) u.push_back(internal::ToFitted(p, p.initial));
  const internal::CachedPoint* point = cost.Point(u, true);
  if (!point) throw std::runtime_error("the Jacobian failed: " + evaluator.last_failure());
  return point->jacobian;
}

double ColumnError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& reference, Eigen::Index j) {
  return (a.col(j) - reference.col(j)).norm() / reference.col(j).norm();
}

// through the comparison `tdb bench --jacobian` prints (calibration/jacobian_check.h)
TEST(SensitivityJacobian, AgreesWithExtrapolatedCentralDifferences) {
  const CalibrationProblem problem = ShortBounce();
  CalibrationOptions options;
  options.relative_tolerance = 1e-10;
  options.threads = 2;
  // the fit's step 0.05 first, then the ladder of the extrapolations
  const JacobianAgreement a = CompareSensitivityJacobian(problem, options, {0.05, 0.02, 0.01, 0.005});
  ASSERT_EQ(a.columns.size(), 3u);
  EXPECT_EQ(a.drops_by_sensitivities, 1u);
  for (const JacobianColumnAgreement& c : a.columns) {
    std::cout << c.parameter << ": sensitivities against the extrapolations";
    for (double e : c.extrapolated) std::cout << " " << e;
    std::cout << ", twice " << c.twice_extrapolated << "; at rtol / 10 " << c.tighter_tolerance
              << "; central differences at the fit's step 0.05 " << c.differences[0] << "\n";
    EXPECT_LT(c.Best(), 1e-4) << c.parameter;
    // the sensitivities are converged in the tolerance
    EXPECT_LT(c.tighter_tolerance, 1e-4) << c.parameter;
    // the fit's step leaves a truncation error the sensitivities do not have
    EXPECT_GT(c.differences[0], 5 * c.Best()) << c.parameter;
    // and so does every residual term that carries a tenth of the column (the drop's z and axial force)
    ASSERT_EQ(c.by_term.size(), 2u);
    for (const JacobianColumnAgreement::Term& term : c.by_term) {
      std::cout << "  " << term.name << ": " << term.error << " (share " << term.share << ")\n";
      if (term.share >= 0.1) {
        EXPECT_LT(term.error, 1e-3) << c.parameter << " " << term.name;
      }
    }
  }
  EXPECT_THROW(CompareSensitivityJacobian(problem, options, {0.01, 0.02}), std::invalid_argument);
  EXPECT_THROW(CompareSensitivityJacobian(problem, options, {0.01}), std::invalid_argument);
}

// sensitivities_at_estimate: the iterations' Jacobians by differences, the estimate's by the sensitivities
TEST(SensitivityJacobian, AtEstimateSwitchesAfterTheIterations) {
  const CalibrationProblem problem = ShortBounce();
  CalibrationOptions options;
  options.threads = 2;
  const Eigen::MatrixXd differences = Jacobian(problem, options, JacobianMethod::kCentralDifferences);
  const Eigen::MatrixXd sensitivities = Jacobian(problem, options, JacobianMethod::kSensitivities);
  options.jacobian = JacobianMethod::kSensitivitiesAtEstimate;
  internal::Setup setup;
  std::string why;
  ASSERT_TRUE(internal::BuildSetup(problem, options, &setup, &why)) << why;
  Evaluator evaluator(problem, setup, options.threads);
  DropsCostFunction cost(problem, setup, options, evaluator);
  std::vector<double> u;
  for (const FittedParameter& p : problem.parameters) u.push_back(internal::ToFitted(p, p.initial));
  const internal::CachedPoint* iterating = cost.Point(u, true);
  ASSERT_NE(iterating, nullptr);
  const Eigen::MatrixXd during = iterating->jacobian;
  const long before = evaluator.simulations();
  cost.BeginEstimate();
  const internal::CachedPoint* estimate = cost.Point(u, true);
  ASSERT_NE(estimate, nullptr);
  // one sensitivity integration per drop, the centre kept
  EXPECT_EQ(evaluator.simulations() - before, static_cast<long>(problem.drops.size()));
  for (Eigen::Index j = 0; j < during.cols(); ++j) {
    EXPECT_LT(ColumnError(during, differences, j), 1e-12) << problem.parameters[j].name;
    EXPECT_LT(ColumnError(estimate->jacobian, sensitivities, j), 1e-12) << problem.parameters[j].name;
  }
  // and the two differ by the differences' truncation (the stiffness column: 4 % at this step)
  EXPECT_GT(ColumnError(during, estimate->jacobian, 1), 1e-2);
}

}  // namespace
}  // namespace tdb::calibration
