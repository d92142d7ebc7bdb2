// The nuisance parameters of a fit besides the sensor offsets (calibration/nuisance.h): a time offset per drop
// (the recording's trigger delay) and a gain per channel (a sensor sensitivity error), recovered from synthetic
// drops made with a known delay and gain while the model parameter is still recovered; their analytic Jacobian
// columns against differences of the cost; and the windows per drop of one time-series term.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"
#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

// A synthetic axial drop at clearance c_a (the default model as the truth), its recording started
// `trigger_delay` after the release and its load cell reading `force_gain` times the true force; the truth is
// simulated on an output grid of `truth_interval` and sampled from it by linear interpolation.
MeasuredDrop DelayedDrop(double axial_clearance, std::uint32_t seed, double trigger_delay, double force_gain,
                         double duration = 0.03, double truth_interval = 1e-4) {
  ModelParameters truth;
  truth.tdb.axial_clearance = axial_clearance;
  SyntheticDropOptions synthetic;
  synthetic.sample_rate = kSampleRate;
  synthetic.channels = {{"z", kSigmaZ, 0.0, 1.0}, {"axial_force", kSigmaForce, 0.0, force_gain}};
  synthetic.seed = seed;
  synthetic.trigger_delay = trigger_delay;
  // simulated past the recording's end by the delay, so that its last sample still has a truth
  SimulationOptions options = DropOptions(duration + std::max(trigger_delay, 0.0));
  options.output_interval = truth_interval;
  SyntheticDropResult generated = GenerateSyntheticDrop(truth, options, synthetic);
  if (!generated.ok) throw std::runtime_error("synthetic drop: " + generated.message);
  MeasuredDrop drop = std::move(generated.drop);
  drop.options.duration = duration;  // the recording's length; the fit adds the bound itself
  drop.options.output_interval = 1e-4;  // the fit's grid, as a study's drops have it (unless set finer)
  drop.name = "c_a " + std::to_string(axial_clearance * 1e3).substr(0, 4) + " mm";
  drop.scenario = [axial_clearance](ModelParameters* m) { m->tdb.axial_clearance = axial_clearance; };
  return drop;
}

double Sigmas(double estimate, double truth, double standard_error) {
  return std::abs(estimate - truth) / standard_error;
}

// Two drops recorded 0.5 ms and -0.3 ms off the release: each drop's time offset comes back within two
// standard errors, and the support stiffness (the true 1e9 N/m, started at 1.3e9) within two of its own. Without
// the offsets the same data are fitted to several sigma: the shift is what the residuals saw.
TEST(Nuisance, TimeOffsetPerDropIsRecovered) {
  CalibrationProblem problem;
  problem.drops = {DelayedDrop(0.3e-3, 71, 0.5e-3, 1.0), DelayedDrop(0.2e-3, 72, -0.3e-3, 1.0)};
  for (MeasuredDrop& drop : problem.drops) {
    drop.estimate_time_offset = true;
    drop.time_offset_bound = 2e-3;
  }
  problem.parameters = {SupportAxialStiffness(1.3e9)};
  AddAxialResiduals(&problem);
  const CalibrationResult result = Calibrate(problem);
  std::cout << result.BriefReport();
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  ASSERT_EQ(result.time_offsets.size(), 2u);
  const double truths[] = {0.5e-3, -0.3e-3};
  for (std::size_t d = 0; d < 2; ++d) {
    const TimeOffsetEstimate& t = result.time_offsets[d];
    EXPECT_EQ(t.drop, d);
    EXPECT_FALSE(t.at_bound);
    EXPECT_GT(t.standard_error, 0);
    EXPECT_LT(t.standard_error, 20e-6) << "a 0.5 ms shift of a 30 ms bounce is seen to a few microseconds";
    EXPECT_LT(Sigmas(t.value, truths[d], t.standard_error), 2.0) << "drop " << d << " " << t.value;
  }
  const ParameterEstimate& k = result.estimates[0];
  EXPECT_LT(std::abs(std::log(k.value / 1e9)), 2 * k.log_standard_error) << k.value;
  // the covariance includes them: one stiffness, two time offsets
  ASSERT_EQ(result.correlation_labels.size(), 3u);
  EXPECT_EQ(result.correlation_labels[1], "time offset (drop 0 'c_a 0.30 mm')");
  EXPECT_TRUE(std::isfinite(result.correlation(0, 2)));
  for (const auto& r : result.residuals) EXPECT_NEAR(r.normalized_rms, 1.0, 0.1) << r.name;
  // the fit started at zero shifts: there the residuals were far above the noise
  for (const auto& r : result.residuals) EXPECT_GT(r.initial_rms / (r.rms / r.normalized_rms), 3.0) << r.name;
}

// A delay between the simulation's output samples: the truth simulated on a 10 us grid, the recordings shifted by
// 0.537 and -0.323 ms. On the fit's default 0.1 ms grid the contact's ringing after the impact (~5 kN at ~10 kHz,
// 25 sigma) is not interpolated between the grid's samples: the fit is off by 12 us (8 standard errors) with
// s^2 = 5.3, and says so in s^2. On a 25 us grid the delays come back (1.0 and 2.6 standard errors of 0.3-0.4 us)
// with s^2 = 1.07. Started at the true stiffness: the cost in a shift is multimodal at the ringing's period
// (~65 us); the start from each drop's best shift at the initial values (StartTimeOffsets) finds the right one
// here, where Levenberg-Marquardt from zero stopped 63 us short on the second drop. From a stiffness 5-30 % off
// the fine grid's fit ends, depending on the noise, in the neighbouring minimum (63 us off, s^2 = 8-14):
// multi-start is the remedy there (README, "Time offsets and gains").
TEST(Nuisance, AShiftBetweenOutputSamplesNeedsAFineGrid) {
  const double delays[] = {0.537e-3, -0.323e-3};
  for (const double interval : {1e-4, 25e-6}) {
    CalibrationProblem problem;
    problem.drops = {DelayedDrop(0.3e-3, 81, delays[0], 1.0, 0.03, 1e-5),
                     DelayedDrop(0.2e-3, 82, delays[1], 1.0, 0.03, 1e-5)};
    for (MeasuredDrop& drop : problem.drops) {
      drop.estimate_time_offset = true;
      drop.options.output_interval = interval;
    }
    problem.parameters = {SupportAxialStiffness(1e9)};
    AddAxialResiduals(&problem);
    const CalibrationResult result = Calibrate(problem);
    std::cout << "output interval " << interval * 1e6 << " us:\n" << result.BriefReport();
    ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
    ASSERT_EQ(result.time_offsets.size(), 2u);
    for (std::size_t d = 0; d < 2; ++d) {
      const TimeOffsetEstimate& t = result.time_offsets[d];
      if (interval < 1e-4) {
        // three: the truth's own 10 us grid is interpolated linearly, the fit's 25 us one smoothly
        EXPECT_LT(Sigmas(t.value, delays[d], t.standard_error), 3.0) << d << " " << t.value;
      } else {
        EXPECT_GT(Sigmas(t.value, delays[d], t.standard_error), 3.0) << d << " " << t.value;  // biased, and
        EXPECT_LT(std::abs(t.value - delays[d]), 25e-6) << d;  // by less than a quarter of the grid
      }
    }
    if (interval < 1e-4)
      EXPECT_NEAR(result.residual_variance, 1.0, 0.15);
    else
      EXPECT_GT(result.residual_variance, 2.0);  // the misfit shows
  }
}

// A load cell reading 3 % high in both drops: one gain for the channel, shared by the drops, comes back within
// two standard errors; the z probe (gain 1) keeps the stiffness honest.
TEST(Nuisance, GainPerChannelIsRecovered) {
  CalibrationProblem problem;
  problem.drops = {DelayedDrop(0.3e-3, 73, 0.0, 1.03), DelayedDrop(0.2e-3, 74, 0.0, 1.03)};
  problem.parameters = {SupportAxialStiffness(1.3e9)};
  AddAxialResiduals(&problem);
  problem.time_series[1].estimate_gain = true;  // axial_force
  const CalibrationResult result = Calibrate(problem);
  std::cout << result.BriefReport();
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  ASSERT_EQ(result.gains.size(), 1u);
  const GainEstimate& g = result.gains[0];
  EXPECT_EQ(g.channel, "axial_force");
  EXPECT_GT(g.standard_error, 0);
  EXPECT_LT(g.standard_error, 0.005);
  EXPECT_LT(Sigmas(g.value, 1.03, g.standard_error), 2.0) << g.value;
  const ParameterEstimate& k = result.estimates[0];
  EXPECT_LT(std::abs(std::log(k.value / 1e9)), 2 * k.log_standard_error) << k.value;
  ASSERT_EQ(result.correlation_labels.size(), 2u);
  EXPECT_EQ(result.correlation_labels[1], "gain axial_force");
  for (const auto& r : result.residuals) EXPECT_NEAR(r.normalized_rms, 1.0, 0.1) << r.name;
}

// Everything at once on two drops: trigger delays of 0.5 and 0.2 ms, a load cell 3 % high, a 3 um residual bias
// on z, the first impact time as a feature (on the recording's clock, so it moves with the delay), and two model
// parameters (kappa, the true 0.1 s/m started at 0.2; the stiffness at 1.3e9): the delays, the gain, the
// stiffness and kappa within two standard errors of their truths, the z offsets within three.
TEST(Nuisance, DelaysGainOffsetAndFeatureTogether) {
  CalibrationProblem problem;
  problem.drops = {DelayedDrop(0.3e-3, 79, 0.5e-3, 1.03), DelayedDrop(0.2e-3, 80, 0.2e-3, 1.03)};
  for (MeasuredDrop& drop : problem.drops) {
    drop.estimate_time_offset = true;
    drop.time_offset_bound = 1.5e-3;
    for (MeasuredChannel& channel : drop.channels)
      if (channel.name == "z")
        for (double& value : channel.values) value += 3e-6;
  }
  problem.parameters = {Kappa(0.2), SupportAxialStiffness(1.3e9)};
  AddAxialResiduals(&problem);
  problem.time_series[0].estimate_offset = true;
  problem.time_series[1].estimate_gain = true;
  FeatureResidual impact;
  impact.kind = FeatureKind::kFirstAxialImpactTime;
  impact.sigma = 2e-5;
  problem.features = {impact};
  const CalibrationResult result = Calibrate(problem);
  std::cout << result.BriefReport();
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  ASSERT_EQ(result.time_offsets.size(), 2u);
  ASSERT_EQ(result.gains.size(), 1u);
  ASSERT_EQ(result.offsets.size(), 2u);
  const double delays[] = {0.5e-3, 0.2e-3};
  for (std::size_t d = 0; d < 2; ++d) {
    EXPECT_LT(Sigmas(result.time_offsets[d].value, delays[d], result.time_offsets[d].standard_error), 2.0) << d;
    // the offsets within three, as in residual_kinds_test.cc (over ten seeds their deviation reached 2.8)
    EXPECT_LT(Sigmas(result.offsets[d].value, 3e-6, result.offsets[d].standard_error), 3.0) << d;
  }
  EXPECT_LT(Sigmas(result.gains[0].value, 1.03, result.gains[0].standard_error), 2.0);
  const ParameterEstimate& k = result.estimates[1];
  EXPECT_LT(std::abs(std::log(k.value / 1e9)), 2 * k.log_standard_error) << k.value;
  EXPECT_LT(Sigmas(result.estimates[0].value, 0.1, result.estimates[0].standard_error), 2.0);
  // the measured impact time is the simulated one minus the delay: fitted, they agree to its sigma
  ASSERT_EQ(result.features.size(), 2u);
  for (const FeatureComparison& f : result.features)
    EXPECT_NEAR(f.simulated[0] - delays[f.drop], f.measured[0], 3 * impact.sigma) << f.drop;
  // 2 parameters + 2 offsets + 1 gain + 2 time offsets, all in the covariance
  EXPECT_EQ(result.correlation_labels.size(), 7u);
  EXPECT_EQ(result.fitted_count, 7u);
  for (const auto& r : result.residuals) {
    if (r.feature) continue;
    EXPECT_NEAR(r.normalized_rms, 1.0, 0.1) << r.name;
  }
}

// The analytic columns of the offset, the gain and the time offset against central differences of the cost
// function's residuals: exact for the offset and the gain (the residual is linear in them); for the time offset
// to the differences' own truncation error (O(step^2): 1.8 % at +-20 us, 1.8e-4 at +-2 us), so the slope of the
// smooth interpolation is the exact derivative of the residuals as evaluated.
TEST(Nuisance, AnalyticColumnsMatchDifferences) {
  CalibrationProblem problem;
  problem.drops = {DelayedDrop(0.3e-3, 75, 0.4e-3, 1.02, 0.02)};
  problem.drops[0].estimate_time_offset = true;
  problem.drops[0].time_offset_bound = 1e-3;
  problem.parameters = {SupportAxialStiffness(1.1e9)};
  AddAxialResiduals(&problem);
  problem.time_series[0].estimate_offset = true;
  problem.time_series[1].estimate_gain = true;
  const CalibrationOptions options;
  internal::Setup setup;
  std::string why;
  ASSERT_TRUE(internal::BuildSetup(problem, options, &setup, &why)) << why;
  ASSERT_EQ(setup.nuisances(), 3u);  // offset z, gain axial_force, time offset
  internal::Evaluator evaluator(problem, setup, 2);
  internal::DropsCostFunction cost(problem, setup, options, evaluator);
  const std::size_t P = 4, N = setup.residuals;
  std::vector<double> x = {std::log(1.1e9), 0.3 /* b = 0.3 sigma */, 0.01 /* g = 1.01 */, 0.35 /* 0.35 ms: mid-way between output samples */};
  std::vector<double> r(N);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(N, P);
  const double* blocks[] = {x.data()};
  double* jacobians[] = {J.data()};
  ASSERT_TRUE(cost.Evaluate(blocks, r.data(), jacobians));
  const double steps[] = {0, 1e-3, 1e-4, 0.002};  // the time offset's: 2 us of the 1 ms bound
  for (std::size_t j = 1; j < P; ++j) {
    std::vector<double> plus = x, minus = x, r_plus(N), r_minus(N);
    plus[j] += steps[j];
    minus[j] -= steps[j];
    const double* b_plus[] = {plus.data()};
    const double* b_minus[] = {minus.data()};
    ASSERT_TRUE(cost.Evaluate(b_plus, r_plus.data(), nullptr));
    ASSERT_TRUE(cost.Evaluate(b_minus, r_minus.data(), nullptr));
    double difference = 0, norm = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double numeric = (r_plus[i] - r_minus[i]) / (2 * steps[j]);
      difference += std::pow(numeric - J(i, j), 2);
      norm += numeric * numeric;
    }
    const double relative = std::sqrt(difference / norm);
    std::cout << "column " << j << ": |numeric| " << std::sqrt(norm)
              << ", relative difference " << relative << "\n";
    EXPECT_GT(norm, 0) << j;
    EXPECT_LT(relative, j == 3 ? 1e-3 : 1e-9) << "column " << j;
  }
}

// One term, its window per drop: drop 0 reads [0, 10 ms], drop 1 [5, 20 ms] (10 kHz samples: 101 and 151);
// and the rules: no window reversed, none for a drop that is not there or not the term's.
TEST(Nuisance, WindowsPerDropOfOneTerm) {
  CalibrationProblem problem;
  problem.drops = {DelayedDrop(0.3e-3, 76, 0.0, 1.0, 0.025), DelayedDrop(0.2e-3, 77, 0.0, 1.0, 0.025)};
  problem.parameters = {SupportAxialStiffness(1.1e9)};
  AddAxialResiduals(&problem);
  problem.time_series.resize(1);  // z
  problem.time_series[0].windows = {{0, 0.0, 10e-3}, {1, 5e-3, 20e-3}};
  std::string why;
  ASSERT_TRUE(problem.IsValid(&why)) << why;
  internal::Setup setup;
  ASSERT_TRUE(internal::BuildSetup(problem, CalibrationOptions{}, &setup, &why)) << why;
  ASSERT_EQ(setup.series.size(), 2u);
  EXPECT_EQ(setup.series[0].times.size(), 101u);
  EXPECT_EQ(setup.series[1].times.size(), 151u);
  EXPECT_NEAR(setup.series[1].times.front(), 5e-3, 1e-9);
  EXPECT_NEAR(setup.series[1].times.back(), 20e-3, 1e-9);
  // each drop simulated to what it reads (plus two output intervals), not the longest window of any drop
  EXPECT_NEAR(setup.drops[0].options.duration, 10.2e-3, 1e-9);
  EXPECT_NEAR(setup.drops[1].options.duration, 20.2e-3, 1e-9);

  CalibrationProblem reversed = problem;
  reversed.time_series[0].windows[1] = {1, 20e-3, 5e-3};
  EXPECT_FALSE(reversed.IsValid(&why));
  EXPECT_NE(why.find("time_series[0] 'z': windows: drop 1 'c_a 0.20 mm': [0.02, 0.005] s needs t_end > t_begin"),
            std::string::npos)
      << why;
  CalibrationProblem missing = problem;
  missing.time_series[0].windows[1].drop = 2;
  EXPECT_FALSE(missing.IsValid(&why));
  EXPECT_NE(why.find("windows: drop 2 does not exist (2 drops)"), std::string::npos) << why;
  CalibrationProblem other = problem;
  other.time_series[0].drop = 0;
  EXPECT_FALSE(other.IsValid(&why));
  EXPECT_NE(why.find("is not the term's drop 0"), std::string::npos) << why;
}

// A gain is the sensor's: two terms of one channel must agree on fitting it.
TEST(Nuisance, OneGainPerChannel) {
  CalibrationProblem problem;
  problem.drops = {DelayedDrop(0.3e-3, 78, 0.0, 1.0, 0.02)};
  problem.parameters = {SupportAxialStiffness(1.1e9)};
  AddAxialResiduals(&problem);
  TimeSeriesResidual again = problem.time_series[1];
  again.estimate_gain = true;
  problem.time_series.push_back(again);
  std::string why;
  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_NE(why.find("time_series[2] 'axial_force': estimate_gain true but time_series[1] of the same channel "
                     "says false"),
            std::string::npos)
      << why;
}

}  // namespace
}  // namespace tdb::calibration
