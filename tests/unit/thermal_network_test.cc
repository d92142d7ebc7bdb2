// The heat network by hand: a single heated node relaxes to T_amb + Q R with time constant C R, the thermally
// induced load of the paper's §2.3 at a hand-computed state, the heat split, and the capacities from masses.
#include <cmath>

#include <gtest/gtest.h>

#include "core/thermal_network.h"

namespace tdb {
namespace {

constexpr double kCut = 1e30;  // [K/W] a resistance that cuts a path

TEST(ThermalNetworkTest, HeatedHousingRelaxesToAmbientPlusHeatTimesResistance) {
  ModelParameters p;
  p.thermal.resistance.outer_housing = kCut;  // isolate the housing: only its path to ambient is left
  p.thermal.resistance.housing_ambient = 0.5;  // [K/W]
  const ThermalNetwork network(ResolveDerivedDefaults(p));
  const double capacity = network.capacity()[kNodeHousing];
  EXPECT_NEAR(capacity, 20.0 * 480.0, 1e-9);  // 20 kg of steel
  HeatSources heat;
  heat.support_damping = 200.0;  // [W], all into the housing
  const double ambient = p.thermal.ambient_temperature, tau = capacity * 0.5;
  // classical RK4 with 2000 steps per time constant, to five time constants
  double temperature[kThermalNodes] = {ambient, ambient, ambient, ambient, ambient};
  const double h = tau / 2000;
  auto rate_of = [&](const double* T) {
    double rate[kThermalNodes];
    network.TemperatureRates(T, heat, 0.0, 0.0, rate);
    return rate[kNodeHousing];
  };
  double t = 0;
  for (int step = 0; step < 10000; ++step, t += h) {
    double T[kThermalNodes];
    std::copy(temperature, temperature + kThermalNodes, T);
    const double k1 = rate_of(T);
    T[kNodeHousing] = temperature[kNodeHousing] + 0.5 * h * k1;
    const double k2 = rate_of(T);
    T[kNodeHousing] = temperature[kNodeHousing] + 0.5 * h * k2;
    const double k3 = rate_of(T);
    T[kNodeHousing] = temperature[kNodeHousing] + h * k3;
    const double k4 = rate_of(T);
    temperature[kNodeHousing] += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (step + 1 == 2000) {  // one time constant: 1 - 1/e of the way
      EXPECT_NEAR(temperature[kNodeHousing] - ambient, 100.0 * (1 - std::exp(-1.0)), 1e-6);
    }
  }
  EXPECT_NEAR(temperature[kNodeHousing] - ambient, 100.0 * (1 - std::exp(-5.0)), 1e-6);
  // the other nodes saw nothing
  EXPECT_EQ(temperature[kNodeOuterRing], ambient);
}

TEST(ThermalNetworkTest, ThermallyInducedLoadMatchesAHandComputation) {
  ModelParameters p;
  p.tdb.balls.hertz_constant = 2e11;  // [N/m^1.5]
  const ThermalNetwork network(ResolveDerivedDefaults(p));
  const double ambient = p.thermal.ambient_temperature;
  // inner ring 30 K above the rest: eps_i = 11.5e-6 /K * (225 - 12) mm * 30 K = 7.3485e-5 m; half of it times
  // cos(25 deg) = 0.906308 is 3.33000e-5 m of interference; F_th = 2e11 * (3.33000e-5)^1.5 = 38.432 kN
  const double hot_ring[kThermalNodes] = {ambient, ambient + 30, ambient, ambient, ambient};
  EXPECT_NEAR(network.ThermalLoad(hot_ring), 38432.3, 0.1);
  // uniform heating opens the bearing (outer raceway grows more, balls less): no load
  const double uniform[kThermalNodes] = {ambient + 40, ambient + 40, ambient + 40, ambient + 40, ambient + 40};
  EXPECT_EQ(network.ThermalLoad(uniform), 0.0);
}

TEST(ThermalNetworkTest, HeatSplitPutsEveryWattSomewhereAndFollowsEffusivity) {
  const ModelParameters p = ResolveDerivedDefaults(ModelParameters{});
  const ThermalNetwork network(p);
  // effusivity sqrt(k rho c): GCr15 sqrt(40 * 7830 * 450) = 11871, carbon steel sqrt(50 * 7850 * 480) = 13726,
  // Si3N4 sqrt(3.5 * 3200 * 800) = 2993
  EXPECT_NEAR(network.rubbing_heat_to_ring(), 11871.0 / (11871.0 + 13726.0), 1e-4);
  EXPECT_NEAR(network.bearing_heat_to_balls(), 2993.0 / (2993.0 + 11871.0), 1e-4);
  HeatSources heat;
  heat.rubbing = 1000, heat.bearing_drag = 300, heat.ball_damping = 20, heat.support_damping = 7;
  double total = 0;
  for (double q : network.NodeHeat(heat)) total += q;
  EXPECT_NEAR(total, 1327.0, 1e-9);
}

TEST(ThermalNetworkTest, CapacitiesComeFromTheMassesAndTable2) {
  const ThermalNetwork network(ResolveDerivedDefaults(ModelParameters{}));
  EXPECT_NEAR(network.capacity()[kNodeInnerRing], 1.19 * 450, 1e-9);  // Table 1 mass, Table 2 c_p
  EXPECT_NEAR(network.capacity()[kNodeOuterRing], 1.52 * 450, 1e-9);
  // 45 balls of 12 mm Si3N4: 45 * 3200 * pi * 0.012^3 / 6 * 800 = 104.2 J/K
  EXPECT_NEAR(network.capacity()[kNodeBalls], 104.2, 0.1);
}

TEST(ThermalNetworkTest, JacobianIsTheNetworksLinearMap) {
  const ThermalNetwork network(ResolveDerivedDefaults(ModelParameters{}));
  double jacobian[kThermalNodes * kThermalNodes];
  network.TemperatureJacobian(300.0, 280.0, jacobian);
  const HeatSources none;
  double base[kThermalNodes] = {300, 310, 330, 305, 295}, rate0[kThermalNodes];
  network.TemperatureRates(base, none, 300.0, 280.0, rate0);
  for (int j = 0; j < kThermalNodes; ++j) {
    double T[kThermalNodes];
    std::copy(base, base + kThermalNodes, T);
    T[j] += 1.0;
    double rate[kThermalNodes];
    network.TemperatureRates(T, none, 300.0, 280.0, rate);
    for (int i = 0; i < kThermalNodes; ++i)
      EXPECT_NEAR(rate[i] - rate0[i], jacobian[i * kThermalNodes + j], 1e-9 * (1 + std::abs(jacobian[i * kThermalNodes + j])));
  }
}

}  // namespace
}  // namespace tdb
