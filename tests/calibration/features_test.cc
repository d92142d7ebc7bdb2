// The feature extractors on signals with known answers, the synthetic generator's noise, and the validation
// messages of the problem and options.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "calibration/calibration.h"
#include "calibration/features.h"
#include "calibration/synthetic_data.h"

namespace tdb::calibration {
namespace {

std::vector<double> Grid(double t0, double t1, double dt) {
  std::vector<double> t;
  for (long k = 0; t0 + k * dt <= t1 + 1e-12; ++k) t.push_back(t0 + k * dt);
  return t;
}

TEST(Features, NamesRoundTrip) {
  for (FeatureKind kind : {FeatureKind::kFirstAxialImpactTime, FeatureKind::kPeakAxialForce,
                           FeatureKind::kBounceTimes, FeatureKind::kRingSpinupTime,
                           FeatureKind::kSettledWhirlSpeed, FeatureKind::kSettledOrbitRadius}) {
    ASSERT_TRUE(FeatureKindFromName(FeatureKindName(kind)).has_value());
    EXPECT_EQ(*FeatureKindFromName(FeatureKindName(kind)), kind);
  }
  EXPECT_FALSE(FeatureKindFromName("peak_force").has_value());
  EXPECT_EQ(*RobustLossFromName("cauchy"), RobustLoss::kCauchy);
  EXPECT_FALSE(RobustLossFromName("tukey").has_value());
}

TEST(Features, InterpolationIsLinearAndHoldsTheEnds) {
  const std::vector<double> t{0.0, 1.0, 3.0}, v{0.0, 2.0, 6.0};
  EXPECT_DOUBLE_EQ(InterpolateLinear(t, v, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(InterpolateLinear(t, v, 2.0), 4.0);
  EXPECT_DOUBLE_EQ(InterpolateLinear(t, v, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(InterpolateLinear(t, v, 5.0), 6.0);
}

// a ramp F = 1e7 t crosses 1 kN at exactly 0.1 ms, between samples
TEST(Features, FirstRiseTimeInterpolatesTheCrossing) {
  const std::vector<double> t = Grid(0, 1e-3, 3e-5);
  std::vector<double> f;
  for (double time : t) f.push_back(1e7 * time);
  EXPECT_NEAR(FirstRiseTime(t, f, 1e3, 0, 1), 1e-4, 1e-12);
  EXPECT_TRUE(std::isnan(FirstRiseTime(t, f, 1e5, 0, 1)));
  EXPECT_TRUE(std::isnan(FirstRiseTime(t, f, 1e3, 2e-4, 1)));  // already above when the window opens
}

// two half-sine impacts with noise: onsets and separations at the analytic threshold crossings
TEST(Features, ContactEventsOfABouncingForceWithNoise) {
  const double f_max = 1e5, threshold = 2e3;
  struct Pulse {
    double start, duration;
  };
  const Pulse pulses[] = {{0.008, 0.010}, {0.031, 0.009}};
  const std::vector<double> t = Grid(0, 0.045, 1e-4);
  std::mt19937 engine(7);
  std::normal_distribution<double> noise(0.0, 200.0);
  std::vector<double> f;
  for (double time : t) {
    double value = 0;
    for (const auto& p : pulses)
      if (time > p.start && time < p.start + p.duration) value = f_max * std::sin(kPi * (time - p.start) / p.duration);
    f.push_back(value + noise(engine));
  }
  const std::vector<double> events = ContactEventTimes(t, f, threshold, 0.5 * threshold, 0, 1);
  ASSERT_EQ(events.size(), 4u);
  for (int k = 0; k < 2; ++k) {
    const auto& p = pulses[k];
    const double on = p.start + p.duration / kPi * std::asin(threshold / f_max);
    const double off = p.start + p.duration - p.duration / kPi * std::asin(0.5 * threshold / f_max);
    // noise 200 N over a slope of ~3e7 N/s near the crossing: ~10 us; the 100 us sampling adds the curvature
    EXPECT_NEAR(events[2 * k], on, 2e-5);
    EXPECT_NEAR(events[2 * k + 1], off, 2e-5);
  }
}

// the parabola refines the peak of a sampled half-sine between samples
TEST(Features, PeakValueBetweenSamples) {
  const std::vector<double> t = Grid(0, 0.01, 1e-4);
  std::vector<double> f;
  for (double time : t) f.push_back(1e5 * std::sin(kPi * (time - 0.00003) / 0.0095));
  const double peak = PeakValue(t, f, 0, 1, 0.5e-3);
  EXPECT_NEAR(peak, 1e5, 5.0);  // 5e-5 relative: the sine's quartic term over +-0.5 ms
  EXPECT_LT(*std::max_element(f.begin(), f.end()), peak);
}

// exponential spin-up w_ring = W (1 - exp(-(t - t0)/tau)) reaches 95 % after tau ln 20
TEST(Features, SpinupTimeOfAnExponentialApproach) {
  const double tau = 2e-3, t0 = 0.008, omega = 314.0;
  const std::vector<double> t = Grid(0, 0.05, 1e-5);
  std::vector<double> ring, rotor;
  for (double time : t) {
    ring.push_back(time > t0 ? omega * (1 - std::exp(-(time - t0) / tau)) : 0.0);
    rotor.push_back(omega);
  }
  EXPECT_NEAR(SpinupTime(t, ring, t, rotor, t0, 0.95, 1.0), tau * std::log(20.0), 1e-7);
}

// a circular orbit at 300 rad/s, radius 0.35 mm, with 1 um noise on x and y
TEST(Features, SettledOrbitRateAndRadius) {
  const double omega = 300.0, radius = 0.35e-3;
  const std::vector<double> t = Grid(0, 0.2, 1e-4);
  std::mt19937 engine(3);
  std::normal_distribution<double> noise(0.0, 1e-6);
  std::vector<double> x, y;
  for (double time : t) {
    x.push_back(radius * std::cos(omega * time) + noise(engine));
    y.push_back(radius * std::sin(omega * time) + noise(engine));
  }
  EXPECT_NEAR(MeanOrbitRate(t, x, t, y, 0.1, 0.2), omega, 1e-3 * omega);
  EXPECT_NEAR(MeanOrbitRadius(t, x, t, y, 0.1, 0.2), radius, 1e-3 * radius);
  // backward whirl has a negative rate
  for (auto& value : y) value = -value;
  EXPECT_NEAR(MeanOrbitRate(t, x, t, y, 0.1, 0.2), -omega, 1e-3 * omega);
}

// the generator: noise with the stated sigma and bias, reproducible from the seed, clean samples alongside
TEST(Synthetic, NoiseBiasAndSeed) {
  SimulationOptions options;
  options.duration = 0.02;
  options.output_interval = 1e-4;
  SyntheticDropOptions synthetic;
  synthetic.sample_rate = 20e3;
  synthetic.channels = {{"z", 1e-6, 2e-6}, {"axial_force", 200.0, 0.0}};
  synthetic.seed = 5;
  const SyntheticDropResult a = GenerateSyntheticDrop(ModelParameters{}, options, synthetic);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_EQ(a.drop.channels.size(), 2u);
  const MeasuredChannel& z = a.drop.channels[0];
  EXPECT_EQ(z.times.size(), 401u);  // 0 to 20 ms at 20 kHz
  EXPECT_NEAR(z.times[1] - z.times[0], 5e-5, 1e-15);
  // mean and standard deviation of measured - clean over 401 samples: bias +- 3 sigma/sqrt(n), sigma +- 10 %
  double mean = 0, square = 0;
  for (std::size_t i = 0; i < z.values.size(); ++i) {
    const double e = z.values[i] - a.clean[0].values[i];
    mean += e;
    square += e * e;
  }
  mean /= z.values.size();
  const double deviation = std::sqrt(square / z.values.size() - mean * mean);
  EXPECT_NEAR(mean, 2e-6, 3 * 1e-6 / std::sqrt(401.0));
  EXPECT_NEAR(deviation, 1e-6, 0.1e-6);
  // same seed, same data; another seed, other data
  const SyntheticDropResult b = GenerateSyntheticDrop(ModelParameters{}, options, synthetic);
  EXPECT_EQ(a.drop.channels[1].values, b.drop.channels[1].values);
  synthetic.seed = 6;
  const SyntheticDropResult c = GenerateSyntheticDrop(ModelParameters{}, options, synthetic);
  EXPECT_NE(a.drop.channels[1].values, c.drop.channels[1].values);
  // an unknown channel is an error
  synthetic.channels.push_back({"shaft_strain", 0.0, 0.0});
  const SyntheticDropResult d = GenerateSyntheticDrop(ModelParameters{}, options, synthetic);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.message, "'shaft_strain' is not a simulated channel");
}

TEST(Validation, DefaultOptionsAreValid) {
  std::string why;
  EXPECT_TRUE(CalibrationOptions{}.IsValid(&why)) << why;
  SyntheticDropOptions synthetic;
  synthetic.channels = {{"z", 0.0, 0.0}};
  EXPECT_TRUE(synthetic.IsValid(&why)) << why;
  CalibrationOptions options;
  options.difference_step = 0.0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why, "difference_step 0 must be in (0, 0.5]");
}

TEST(Validation, ProblemMessagesNameTheEntry) {
  CalibrationProblem problem;
  std::string why;
  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "parameters: nothing to fit");

  FittedParameter k;
  k.name = "tdb.support.axial_stiffness";
  k.apply = [](ModelParameters* m, double v) { m->tdb.support.axial_stiffness = v; };
  k.initial = 1e9;
  k.lower = -1.0;
  k.log_scale = true;
  problem.parameters = {k};
  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "parameters[0] 'tdb.support.axial_stiffness': log_scale needs lower >= 0 (0 = unbounded in ln), not -1");
  problem.parameters[0].lower = 0.0;

  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "drops: no measured drop");
  MeasuredDrop drop;
  drop.name = "rig_01.csv";
  drop.channels = {{"z", {0.0, 1e-3, 1e-3}, {0.0, 0.0, 0.0}}};
  problem.drops = {drop};
  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "drop 0 'rig_01.csv': channel 'z' sample 2: time 0.001 s does not increase (previous 0.001 s)");
  problem.drops[0].channels[0].times[2] = 2e-3;
  problem.drops[0].channels[0].values[1] = std::nan("");
  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "drop 0 'rig_01.csv': channel 'z' sample 1 (t = 0.001 s): value nan is not finite");
  problem.drops[0].channels[0].values[1] = 0.0;

  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "no residual term (time_series or features)");
  problem.time_series = {{0, "z", 0.0, 0.0, kInfinity, false, false, {}}};
  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "time_series[0] 'z': sigma 0 must be > 0 and finite");
  problem.time_series[0].sigma = 1e-6;
  problem.time_series[0].drop = 3;
  EXPECT_FALSE(problem.IsValid(&why));
  EXPECT_EQ(why, "time_series[0] 'z': drop 3 does not exist (1 drops)");
  problem.time_series[0].drop = kEveryDrop;
  EXPECT_TRUE(problem.IsValid(&why)) << why;
}

}  // namespace
}  // namespace tdb::calibration
