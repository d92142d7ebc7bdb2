// The paper's qualitative findings (its §3, docs/MODEL.md §10) on the default model, each as a test.
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "core/simulation.h"

namespace tdb {
namespace {

// One 1 s drop per speed, shared by the tests of this file.
const SimulationResult& DropAt(double rpm) {
  static std::map<double, SimulationResult> cache;
  auto found = cache.find(rpm);
  if (found == cache.end()) {
    ModelParameters p;
    p.rotor.drop_speed = rpm * kRpm;
    found = cache.emplace(rpm, Simulate(p, SimulationOptions{})).first;
  }
  return found->second;
}

// Time the end face first lets go of the rotor after the first impact.
double FirstAxialSeparation(const SimulationResult& result) {
  const std::vector<double>& t = result.series.Values("t");
  const std::vector<double>& force = result.series.Values("axial_force");
  std::size_t i = 0;
  while (i < force.size() && !(force[i] > 0)) ++i;
  while (i < force.size() && force[i] > 0) ++i;
  return i < t.size() ? t[i] : t.back();
}

TEST(PaperFindingsTest, LargestAxialForceIsAtTheFirstImpact) {
  for (double rpm : {3000.0, 6000.0}) {
    const SimulationResult& drop = DropAt(rpm);
    ASSERT_TRUE(drop.ok()) << drop.message;
    EXPECT_GT(drop.metrics.peak_axial_force_time_s, drop.metrics.first_axial_impact_s);
    EXPECT_LT(drop.metrics.peak_axial_force_time_s, FirstAxialSeparation(drop)) << rpm << " r/min";
  }
}

TEST(PaperFindingsTest, InnerRingReachesRotorSpeedWithinMillisecondsOfTheAxialImpact) {
  for (double rpm : {3000.0, 6000.0}) {
    const SimulationResult& drop = DropAt(rpm);
    ASSERT_TRUE(drop.ok()) << drop.message;
    EXPECT_GT(drop.metrics.ring_spinup_time_s, 0.0);
    EXPECT_LT(drop.metrics.ring_spinup_time_s, 10e-3) << rpm << " r/min";
  }
}

TEST(PaperFindingsTest, SynchronousForwardWhirlAt3000rpm) {
  const SimulationResult& drop = DropAt(3000);
  ASSERT_TRUE(drop.ok()) << drop.message;
  EXPECT_EQ(drop.metrics.whirl_state, WhirlState::kSynchronousWhirl);
  EXPECT_NEAR(drop.metrics.whirl_ratio, 1.0, 0.03);
  EXPECT_GT(drop.metrics.directivity_index, 0.9);  // forward
  EXPECT_GT(drop.metrics.radial_contact_fraction, 0.99);  // full rub
}

TEST(PaperFindingsTest, SubsynchronousForwardWhipAt6000rpmWithLargerOrbitAndForce) {
  const SimulationResult& slow = DropAt(3000);
  const SimulationResult& fast = DropAt(6000);
  ASSERT_TRUE(fast.ok()) << fast.message;
  EXPECT_EQ(fast.metrics.whirl_state, WhirlState::kSubsynchronousWhip);
  EXPECT_LT(fast.metrics.whirl_ratio, 0.97);
  EXPECT_GT(fast.metrics.directivity_index, 0.9);  // still forward
  EXPECT_GT(fast.metrics.orbit_radius_m, 1.2 * slow.metrics.orbit_radius_m);
  EXPECT_GT(fast.metrics.settled_radial_force_N, 1.3 * slow.metrics.settled_radial_force_N);
  EXPECT_GT(fast.metrics.peak_radial_force_N, 1.3 * slow.metrics.peak_radial_force_N);
}

TEST(PaperFindingsTest, LimitSpeedBetweenWhirlAndWhipIsNearTheCombinedNaturalFrequency) {
  // sqrt(K_eff / m_r) of the series contact, ball set and support: 4000 r/min (docs/MODEL.md §9)
  const ModelParameters p;
  const double k_eff = 1.0 / (1.0 / p.contact.radial.stiffness + 1.0 / p.tdb.balls.radial_stiffness +
                              1.0 / p.tdb.support.radial_stiffness);
  const double limit_rpm = std::sqrt(k_eff / p.rotor.mass) / kRpm;
  EXPECT_NEAR(limit_rpm, 4000.0, 10.0);
  // synchronous 15 % below it, whip 10 % above it
  EXPECT_EQ(DropAt(0.85 * limit_rpm).metrics.whirl_state, WhirlState::kSynchronousWhirl);
  EXPECT_EQ(DropAt(1.10 * limit_rpm).metrics.whirl_state, WhirlState::kSubsynchronousWhip);
}

TEST(PaperFindingsTest, WhipWhirlSpeedFollowsTheForceBalanceOfTheOrbit) {
  // in whip the orbit balances m w^2 rho = K_eff (rho - c_r): w = sqrt(K_eff/m) sqrt(1 - c_r/rho), which is
  // why our whip whirls below the natural frequency (the paper: ~400 rad/s at 6000 r/min)
  const ModelParameters p;
  const double k_eff = 1.0 / (1.0 / p.contact.radial.stiffness + 1.0 / p.tdb.balls.radial_stiffness +
                              1.0 / p.tdb.support.radial_stiffness);
  const DropMetrics& m = DropAt(6000).metrics;
  const double expected = std::sqrt(k_eff / p.rotor.mass * (1 - p.tdb.radial_clearance / m.orbit_radius_m));
  EXPECT_NEAR(m.whirl_speed_rad_s, expected, 0.01 * expected);
}

}  // namespace
}  // namespace tdb
