// The numerical choices must not show in the results (docs/MODEL.md §7): halving the integrator tolerance or the
// friction regularization width moves every headline metric of both paper cases by less than 0.5 %.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/simulation.h"
#include "core/thermal_network.h"

namespace tdb {
namespace {

std::vector<std::pair<std::string, double>> Headline(const DropMetrics& m) {
  return {{"first_axial_impact_s", m.first_axial_impact_s},
          {"peak_axial_force_N", m.peak_axial_force_N},
          {"peak_radial_force_N", m.peak_radial_force_N},
          {"settled_radial_force_N", m.settled_radial_force_N},
          {"orbit_radius_m", m.orbit_radius_m},
          {"whirl_speed_rad_s", m.whirl_speed_rad_s},
          {"ring_spinup_time_s", m.ring_spinup_time_s},
          {"temperature_rise_K.inner_ring", m.temperature_rise_K[kNodeInnerRing]},
          {"inner_ring_heating_rate_K_per_s", m.inner_ring_heating_rate_K_per_s}};
}

void ExpectSameHeadline(const SimulationResult& a, const SimulationResult& b, double tolerance,
                        const std::string& what) {
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_EQ(a.metrics.whirl_state, b.metrics.whirl_state) << what;
  const auto first = Headline(a.metrics), second = Headline(b.metrics);
  for (std::size_t i = 0; i < first.size(); ++i) {
    ASSERT_TRUE(std::isfinite(first[i].second)) << first[i].first;
    EXPECT_NEAR(second[i].second, first[i].second, tolerance * std::abs(first[i].second))
        << first[i].first << " (" << what << ")";
  }
}

ModelParameters At(double rpm) {
  ModelParameters p;
  p.rotor.drop_speed = rpm * kRpm;
  return p;
}

TEST(NumericalConvergenceTest, HalvingTheToleranceMovesHeadlineMetricsLessThanHalfAPercent) {
  for (double rpm : {3000.0, 6000.0}) {
    SimulationOptions halved;
    halved.relative_tolerance = 0.5 * SimulationOptions{}.relative_tolerance;
    ExpectSameHeadline(Simulate(At(rpm), SimulationOptions{}), Simulate(At(rpm), halved), 5e-3,
                       std::to_string(rpm) + " r/min, rtol halved");
  }
}

TEST(NumericalConvergenceTest, HalvingTheFrictionRegularizationMovesHeadlineMetricsLessThanHalfAPercent) {
  for (double rpm : {3000.0, 6000.0}) {
    ModelParameters narrow = At(rpm);
    narrow.contact.regularization_velocity *= 0.5;
    ExpectSameHeadline(Simulate(At(rpm), SimulationOptions{}), Simulate(narrow, SimulationOptions{}), 5e-3,
                       std::to_string(rpm) + " r/min, regularization halved");
  }
}

}  // namespace
}  // namespace tdb
