// The thermal model on whole drops (docs/MODEL.md §5, the thermal issue's checks).
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/simulation.h"
#include "core/thermal_network.h"

namespace tdb {
namespace {

const SimulationResult& DropAt(double rpm, bool expansion_load = true) {
  static std::map<std::pair<double, bool>, SimulationResult> cache;
  const auto key = std::make_pair(rpm, expansion_load);
  auto found = cache.find(key);
  if (found == cache.end()) {
    ModelParameters p;
    p.rotor.drop_speed = rpm * kRpm;
    p.thermal.expansion_load = expansion_load;
    found = cache.emplace(key, Simulate(p, SimulationOptions{})).first;
  }
  return found->second;
}

TEST(ThermalDropTest, HeatInTheNetworkEqualsTheDissipatedWorkWhenNothingLeaks) {
  // every path to ambient cut: sum of m c_p dT over the nodes must equal the audited dissipated work
  ModelParameters p;
  p.rotor.drop_speed = 6000 * kRpm;
  p.thermal.resistance.rotor_shaft = p.thermal.resistance.rotor_ambient = 1e30;
  p.thermal.resistance.ring_ambient = p.thermal.resistance.housing_ambient = 1e30;
  // the balance holds to the accuracy of the Newton iterations of the temperature states, so integrate tightly
  SimulationOptions options;
  options.duration = 0.5;
  options.relative_tolerance = 1e-6;
  const SimulationResult result = Simulate(p, options);
  ASSERT_TRUE(result.ok()) << result.message;
  const ThermalNetwork network(ResolveDerivedDefaults(p));
  double heat = 0;
  for (int node = 0; node < kThermalNodes; ++node) {
    const std::vector<double>& T = result.series.Values(std::string("T_") + ThermalNodeName(node));
    heat += network.capacity()[node] * (T.back() - T.front());
  }
  const double work = result.metrics.dissipated_energy.Total();
  EXPECT_GT(work, 1e4);
  EXPECT_NEAR(heat, work, 1e-6 * work);
}

TEST(ThermalDropTest, TemperaturesAndHeatingRateRiseWithDropSpeed) {
  const DropMetrics& slow = DropAt(3000).metrics;
  const DropMetrics& fast = DropAt(6000).metrics;
  for (int node = 0; node < kThermalNodes; ++node)
    EXPECT_GT(fast.temperature_rise_K[node], slow.temperature_rise_K[node]) << ThermalNodeName(node);
  EXPECT_GT(slow.inner_ring_heating_rate_K_per_s, 0.0);
  EXPECT_GT(fast.inner_ring_heating_rate_K_per_s, 2 * slow.inner_ring_heating_rate_K_per_s);
  // the rotor's rise is "not obvious due to its large mass" (paper §3)
  EXPECT_LT(slow.temperature_rise_K[kNodeRotor], 0.05 * slow.temperature_rise_K[kNodeInnerRing]);
}

TEST(ThermalDropTest, InnerRingHeatsFastestDuringTheAxialSpinUp) {
  // paper Figures 5(f), 6(f): the end-face rubbing of the spin-up goes into the ring (and the rotor)
  for (double rpm : {3000.0, 6000.0}) {
    const SimulationResult& drop = DropAt(rpm);
    ASSERT_TRUE(drop.ok()) << drop.message;
    const std::vector<double>& t = drop.series.Values("t");
    const double begin = drop.metrics.first_axial_impact_s;
    const double end = begin + drop.metrics.ring_spinup_time_s;
    std::size_t i0 = 0, i1 = 0;
    while (i0 < t.size() && t[i0] < begin) ++i0;
    while (i1 < t.size() && t[i1] < end) ++i1;
    ASSERT_LT(i1, t.size());
    double rates[kThermalNodes];
    for (int node = 0; node < kThermalNodes; ++node) {
      const std::vector<double>& T = drop.series.Values(std::string("T_") + ThermalNodeName(node));
      rates[node] = (T[i1] - T[i0]) / (t[i1] - t[i0]);
    }
    for (int node = 0; node < kThermalNodes; ++node) {
      if (node != kNodeInnerRing) {
        EXPECT_GT(rates[kNodeInnerRing], rates[node]) << rpm << " " << ThermalNodeName(node);
      }
    }
    EXPECT_GT(rates[kNodeInnerRing], 50.0);  // [K/s]
  }
}

TEST(ThermalDropTest, ExpansionFeedbackRaisesDragAndHeatingRate) {
  for (double rpm : {3000.0, 6000.0}) {
    const DropMetrics& on = DropAt(rpm, true).metrics;
    const DropMetrics& off = DropAt(rpm, false).metrics;
    EXPECT_GT(on.peak_thermal_load_N, 1e3);
    EXPECT_EQ(off.peak_thermal_load_N, 0.0);
    EXPECT_GT(on.dissipated_energy.bearing_drag, off.dissipated_energy.bearing_drag) << rpm;
    EXPECT_GT(on.inner_ring_heating_rate_K_per_s, off.inner_ring_heating_rate_K_per_s) << rpm;
  }
}

TEST(ThermalDropTest, RunawayIsReportedWhenANodeReachesTheLimit) {
  ModelParameters p;
  p.rotor.drop_speed = 6000 * kRpm;
  p.thermal.runaway_temperature = p.thermal.ambient_temperature + 20;  // the balls pass it
  const SimulationResult result = Simulate(p, SimulationOptions{});
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_TRUE(result.metrics.thermal_runaway);
  // reported at the first sample past the limit
  const std::vector<double>& t = result.series.Values("t");
  const std::vector<double>& balls = result.series.Values("T_balls");
  std::size_t i = 0;
  while (i < balls.size() && balls[i] < p.thermal.runaway_temperature) ++i;
  ASSERT_LT(i, t.size());
  EXPECT_DOUBLE_EQ(result.metrics.thermal_runaway_time_s, t[i]);
  // the default limit (150 degC) is not reached by the paper's drops
  EXPECT_FALSE(DropAt(3000).metrics.thermal_runaway);
}

TEST(ThermalDropTest, ThermalStatesOffLeaveTheMechanicsAndReportNoTemperatures) {
  ModelParameters p;
  p.thermal.enabled = false;
  const SimulationResult result = Simulate(p, SimulationOptions{});
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.series.Find("T_inner_ring"), nullptr);
  EXPECT_TRUE(std::isnan(result.metrics.temperature_rise_K[kNodeInnerRing]));
  EXPECT_EQ(result.metrics.whirl_state, WhirlState::kSynchronousWhirl);
}

}  // namespace
}  // namespace tdb
