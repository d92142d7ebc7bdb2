// The MCMC posterior (calibration/posterior.h): its diagnostics on series whose answer is known, and the sample
// of a well-determined fit, whose posterior is Gaussian to the noise: its 95 % credible interval must match the
// profile's 95 % interval, and the walkers must agree (R-hat) with enough effective samples.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

std::vector<double> Ar1(double rho, std::size_t n, std::uint32_t seed, double mean = 0) {
  std::mt19937 engine(seed);
  std::normal_distribution<double> normal;
  std::vector<double> x(n);
  double v = 0;
  for (std::size_t t = 0; t < n; ++t) x[t] = mean + (v = rho * v + std::sqrt(1 - rho * rho) * normal(engine));
  return x;
}

TEST(PosteriorDiagnostics, AutocorrelationTimeOfAnAr1SeriesIsOnePlusRhoOverOneMinusRho) {
  for (double rho : {0.0, 0.5, 0.8}) {
    const double tau = internal::IntegratedAutocorrelationTime(Ar1(rho, 50000, 3));
    const double exact = (1 + rho) / (1 - rho);
    EXPECT_NEAR(tau, exact, 0.1 * exact) << "rho " << rho;
  }
}

TEST(PosteriorDiagnostics, SplitRhatIsOneForAgreeingChainsAndLargeForChainsApart) {
  std::vector<std::vector<double>> agree, apart;
  for (std::uint32_t c = 0; c < 4; ++c) {
    agree.push_back(Ar1(0.5, 2000, 10 + c));
    apart.push_back(Ar1(0.5, 2000, 20 + c, c < 2 ? 0.0 : 1.0));  // two pairs one standard deviation apart
  }
  EXPECT_LT(internal::SplitRhat(agree), 1.01);
  EXPECT_GT(internal::SplitRhat(apart), 1.1);
}

// The sample of a short fit (160 steps) already matches the profile; R-hat < 1.05 over the walkers' chains takes
// longer (each walker's half-chain must hold many autocorrelation times): 800 steps, about 5 min on the shared
// 2-core machine, behind TDB_LONG_TESTS.
void CheckWellDeterminedFit(int steps, bool expect_converged) {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 5, 0.02)};
  AddAxialResiduals(&problem);
  problem.parameters = {Kappa(0.12), SupportAxialStiffness(1.2e9)};
  CalibrationOptions options;
  options.profile_points = 4;
  options.posterior.steps = steps;
  options.posterior.walkers = 8;
  options.posterior.seed = 11;
  const CalibrationResult result = Calibrate(problem, options);
  std::cout << result.BriefReport() << result.profile.BriefReport() << result.posterior.BriefReport();
  ASSERT_TRUE(result.ok());
  const Posterior& posterior = result.posterior;
  ASSERT_TRUE(posterior.computed);
  ASSERT_EQ(posterior.parameters.size(), 2u);
  if (expect_converged) {
    EXPECT_TRUE(posterior.converged) << posterior.diagnosis;
  } else if (!posterior.converged) {
    // a short sample says why it is not converged, and warns
    EXPECT_FALSE(posterior.diagnosis.empty());
    EXPECT_NE(result.BriefReport().find("posterior sample has not converged"), std::string::npos);
  }
  // the stretch move's healthy range
  EXPECT_GT(posterior.acceptance_rate, 0.2);
  EXPECT_LT(posterior.acceptance_rate, 0.8);
  for (std::size_t j = 0; j < 2; ++j) {
    const PosteriorParameter& draw = posterior.parameters[j];
    const ParameterProfile& profile = result.profile.parameters[j];
    const double width = profile.upper - profile.lower;
    // a Gaussian posterior: the credible ends at the profile's ends, to the Monte Carlo error of a 2.5 % quantile
    // from ~200 effective samples (~15 % of the half-width) and the profile's refinement (~2 %)
    EXPECT_NEAR(draw.lower, profile.lower, 0.15 * width) << draw.name;
    EXPECT_NEAR(draw.upper, profile.upper, 0.15 * width) << draw.name;
    EXPECT_NEAR(draw.median, result.estimates[j].value, 0.15 * width) << draw.name;
  }
  // the draws are stored for the report, in SI
  EXPECT_EQ(posterior.draws.cols(), 2);
  EXPECT_GT(posterior.draws.rows(), 100);
  EXPECT_NEAR(posterior.draws.col(0).mean(), posterior.parameters[0].mean, 0.05 * posterior.parameters[0].mean);
}

TEST(Posterior, WellDeterminedFitHasACredibleIntervalMatchingTheProfile) { CheckWellDeterminedFit(160, false); }

TEST(Posterior, WellDeterminedFitConvergesInALongSample) {
  if (!std::getenv("TDB_LONG_TESTS")) GTEST_SKIP() << "set TDB_LONG_TESTS=1 to run (about 5 min)";
  CheckWellDeterminedFit(800, true);
}

TEST(Posterior, OffByDefaultAndValidated) {
  EXPECT_EQ(CalibrationOptions{}.posterior.steps, 0);
  PosteriorOptions options;
  options.walkers = 5;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("even"), std::string::npos) << why;
  options.walkers = 8;
  options.burn_in = 0.95;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("0.9"), std::string::npos) << why;
}

}  // namespace
}  // namespace tdb::calibration
