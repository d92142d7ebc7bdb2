// The settle-window analysis on synthetic orbits: whirl speed, ratio, directivity, contact fraction, the
// whirl state of docs/MODEL.md §8, and the full spectrum of the waterfall.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/metrics.h"
#include "core/whirl_spectrum.h"

namespace tdb {
namespace {

constexpr double kSpin = 300.0;  // [rad/s] rotor speed of every synthetic orbit

// 1 s sampled at 0.1 ms: an orbit of radius `radius` whirling at `whirl` [rad/s], in contact while
// contact(t) says so.
template <typename Contact>
TimeSeries Orbit(double radius, double whirl, Contact contact) {
  TimeSeries series;
  for (const char* name : {"t", "x", "y", "rotor_speed", "ring_speed", "radial_force"})
    series.channels.push_back(Channel{name, "", {}});
  for (int i = 0; i <= 10000; ++i) {
    const double t = 1e-4 * i;
    series.channels[0].values.push_back(t);
    series.channels[1].values.push_back(radius * std::cos(whirl * t));
    series.channels[2].values.push_back(radius * std::sin(whirl * t));
    series.channels[3].values.push_back(kSpin);
    series.channels[4].values.push_back(kSpin);
    series.channels[5].values.push_back(contact(t) ? 1e5 : 0.0);
  }
  return series;
}

TimeSeries FullRub(double radius, double whirl) {
  return Orbit(radius, whirl, [](double) { return true; });
}

DropMetrics Analyze(const TimeSeries& series) {
  DropMetrics m;
  ComputeSettledMetrics(series, 0.2, &m);
  return m;
}

TEST(WhirlClassificationTest, SynchronousCircleIsDryFrictionWhirl) {
  const DropMetrics m = Analyze(FullRub(0.7e-3, kSpin));
  EXPECT_NEAR(m.whirl_speed_rad_s, kSpin, 1e-6 * kSpin);
  EXPECT_NEAR(m.whirl_ratio, 1.0, 1e-6);
  EXPECT_NEAR(m.orbit_radius_m, 0.7e-3, 1e-12);
  EXPECT_GT(m.directivity_index, 0.99);
  EXPECT_DOUBLE_EQ(m.radial_contact_fraction, 1.0);
  EXPECT_EQ(m.whirl_state, WhirlState::kSynchronousWhirl);
}

TEST(WhirlClassificationTest, SlowerForwardWhirlIsDryFrictionWhip) {
  const DropMetrics m = Analyze(FullRub(1.1e-3, 0.6 * kSpin));
  EXPECT_NEAR(m.whirl_ratio, 0.6, 1e-6);
  EXPECT_GT(m.directivity_index, 0.99);
  EXPECT_EQ(m.whirl_state, WhirlState::kSubsynchronousWhip);
  // the band edges of docs/MODEL.md §8: 3 % off synchronous is still whirl, 4 % is whip
  EXPECT_EQ(Analyze(FullRub(1e-3, 0.975 * kSpin)).whirl_state, WhirlState::kSynchronousWhirl);
  EXPECT_EQ(Analyze(FullRub(1e-3, 0.96 * kSpin)).whirl_state, WhirlState::kSubsynchronousWhip);
  EXPECT_EQ(Analyze(FullRub(1e-3, 1.05 * kSpin)).whirl_state, WhirlState::kSupersynchronousWhirl);
}

TEST(WhirlClassificationTest, WhirlAgainstTheSpinIsBackward) {
  const DropMetrics m = Analyze(FullRub(0.5e-3, -2.0 * kSpin));
  EXPECT_NEAR(m.whirl_ratio, -2.0, 1e-6);
  EXPECT_LT(m.directivity_index, -0.99);
  EXPECT_EQ(m.whirl_state, WhirlState::kBackwardWhirl);
}

TEST(WhirlClassificationTest, IntermittentContactIsBouncing) {
  // in contact 60 % of every 10 ms
  const DropMetrics m = Analyze(Orbit(0.4e-3, kSpin, [](double t) { return std::fmod(t, 0.01) < 0.006; }));
  EXPECT_NEAR(m.radial_contact_fraction, 0.6, 0.01);
  EXPECT_EQ(m.whirl_state, WhirlState::kBouncing);
}

TEST(WhirlClassificationTest, NoForceIsNoContact) {
  const DropMetrics m = Analyze(Orbit(0.1e-3, kSpin, [](double) { return false; }));
  EXPECT_EQ(m.radial_contact_fraction, 0.0);
  EXPECT_EQ(m.whirl_state, WhirlState::kNoContact);
}

TEST(WhirlSpectrumTest, DominantLineIsTheWhirlSpeedWithTheOrbitRadius) {
  // a forward whip at 0.6 spin plus a small backward component at -spin: both lines where they belong
  TimeSeries series = FullRub(1.0e-3, 0.6 * kSpin);
  const TimeSeries backward = FullRub(0.1e-3, -kSpin);
  for (int i = 1; i <= 2; ++i)
    for (std::size_t k = 0; k < series.size(); ++k) series.channels[i].values[k] += backward.channels[i].values[k];
  const OrbitSpectrum spectrum = FullOrbitSpectrum(series, 0.2, 2000.0);
  ASSERT_FALSE(spectrum.frequency_rad_s.empty());
  EXPECT_NEAR(spectrum.resolution_rad_s, 2 * kPi / 0.2001, 1e-6);
  EXPECT_NEAR(spectrum.dominant_rad_s, 0.6 * kSpin, spectrum.resolution_rad_s);
  // the largest line near -spin carries ~0.1 mm (Hann scalloping loses at most 15 % between lines)
  double backward_peak = 0;
  for (std::size_t k = 0; k < spectrum.frequency_rad_s.size(); ++k)
    if (std::abs(spectrum.frequency_rad_s[k] + kSpin) < 2 * spectrum.resolution_rad_s)
      backward_peak = std::max(backward_peak, spectrum.amplitude_m[k]);
  EXPECT_NEAR(backward_peak, 0.1e-3, 0.016e-3);
  for (double f : spectrum.frequency_rad_s) EXPECT_LE(std::abs(f), 2000.0);
}

}  // namespace
}  // namespace tdb

namespace tdb {
namespace {

TEST(KsAggregateTest, IsASmoothUpperBoundOfThePeakWithinLnNOverRho) {
  std::vector<double> history;
  for (int i = 0; i < 10000; ++i) history.push_back(1e5 * (1.0 + 0.5 * std::sin(1e-3 * i)));
  const double peak = *std::max_element(history.begin(), history.end());
  double mean = 0;
  for (double v : history) mean += v / history.size();
  const double ks = KsAggregate(history);
  EXPECT_GE(ks, peak);
  EXPECT_LE(ks, peak + std::log(10000.0) * mean / kKsSharpness);
  // a single sample: the value itself; all zero: zero
  EXPECT_DOUBLE_EQ(KsAggregate({42.0}), 42.0 + std::log(1.0) * 42.0 / kKsSharpness);
  EXPECT_EQ(KsAggregate(std::vector<double>(5, 0.0)), 0.0);
  // smooth: a small change of one sample moves it by (at most) that change times its softmax weight
  std::vector<double> nudged = history;
  nudged[1234] += 1.0;
  EXPECT_GT(KsAggregate(nudged), ks);
  EXPECT_LT(KsAggregate(nudged) - ks, 1.0);
}

}  // namespace
}  // namespace tdb
