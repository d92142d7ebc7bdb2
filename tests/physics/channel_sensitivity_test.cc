// The output channels the forward sensitivities record (core/channel_sensitivities.h, SensitivityProbeOptions::
// channels): their values are the ones Simulate writes under the same names, and their derivatives agree with
// central differences of Simulate's channels, on the first axial impact of the paper's rotor (15 ms, rtol 1e-9).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "core/channel_sensitivities.h"
#include "core/sensitivity_probe.h"
#include "core/simulation.h"

namespace tdb {
namespace {

SimulationOptions FirstImpact() {
  SimulationOptions options;
  options.duration = 0.015;  // the rotor meets the end face at ~8 ms: the impact and the rebound
  options.output_interval = 1e-4;
  options.relative_tolerance = 1e-9;
  return options;
}

// the support's axial stiffness, relative: k = k0 (1 + p)
ModelParameters WithStiffness(double p) {
  ModelParameters model;
  model.tdb.support.axial_stiffness *= 1 + p;
  return model;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

TEST(ChannelSensitivities, ValuesAreSimulatesAndDerivativesAgreeWithCentralDifferences) {
  const SimulationOptions options = FirstImpact();
  const double h = 1e-6;
  ParameterPerturbation stiffness{"tdb.support.axial_stiffness (relative)", WithStiffness(h), WithStiffness(-h), h};
  SensitivityProbeOptions probe;
  probe.channels = StateChannelNames();
  const DropSensitivities s = SimulateSensitivities(WithStiffness(0), {stiffness}, options, probe);
  ASSERT_TRUE(s.ok()) << s.message;
  const SimulationResult nominal = Simulate(WithStiffness(0), options);
  ASSERT_TRUE(nominal.ok()) << nominal.message;
  ASSERT_EQ(s.times.size(), nominal.series.Find("t")->values.size());
  EXPECT_GE(s.events, 1);  // the axial onset at least

  // the same channel as the recorder's: every sample within 1e-5 of the channel's range (the two integrations
  // take different steps: the probe's error test includes the sensitivities)
  for (const ChannelSensitivity& c : s.channels) {
    const Channel* written = nominal.series.Find(c.name);
    ASSERT_NE(written, nullptr) << c.name;
    const double scale = std::max(MaxAbs(written->values), 1e-300);
    double worst = 0;
    for (std::size_t i = 0; i < c.values.size(); ++i)
      worst = std::max(worst, std::abs(c.values[i] - written->values[i]) / scale);
    EXPECT_LT(worst, 1e-5) << c.name;
  }

  // derivatives of z and axial_force against Richardson-extrapolated central differences of Simulate (steps 2 %
  // and 1 % of the stiffness: the O(h^2) truncation ~1e-4 is removed, the noise rtol / h ~ 1e-7 stays small)
  auto difference = [&](double step, const std::string& name) {
    const SimulationResult plus = Simulate(WithStiffness(step), options);
    const SimulationResult minus = Simulate(WithStiffness(-step), options);
    const std::vector<double>& a = plus.series.Find(name)->values;
    const std::vector<double>& b = minus.series.Find(name)->values;
    std::vector<double> d(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) d[i] = (a[i] - b[i]) / (2 * step);
    return d;
  };
  for (const std::string name : {"z", "axial_force", "ring_z"}) {
    const std::vector<double> coarse = difference(0.02, name), fine = difference(0.01, name);
    const auto sensitivity = std::find_if(s.channels.begin(), s.channels.end(),
                                          [&](const ChannelSensitivity& c) { return c.name == name; });
    double error = 0, norm = 0;
    for (std::size_t i = 0; i < fine.size(); ++i) {
      const double reference = (4 * fine[i] - coarse[i]) / 3;
      error += std::pow(sensitivity->derivatives[0][i] - reference, 2);
      norm += reference * reference;
    }
    // measured: z 3.2e-7, axial_force 1.6e-5, ring_z 6.0e-7
    std::cout << name << ": relative error of the derivative " << std::sqrt(error / norm) << "\n";
    EXPECT_LT(std::sqrt(error / norm), 1e-4) << name;
  }
}

TEST(ChannelSensitivities, RefusesAChannelWithAHistory) {
  ParameterPerturbation stiffness{"stiffness", WithStiffness(1e-6), WithStiffness(-1e-6), 1e-6};
  SensitivityProbeOptions probe;
  probe.channels = {"z", "dissipated_energy"};  // an integral over the drop, not a function of the state
  SimulationOptions options = FirstImpact();
  options.duration = 0.001;
  const DropSensitivities s = SimulateSensitivities(WithStiffness(0), {stiffness}, options, probe);
  EXPECT_EQ(s.status, SimulationStatus::kInvalidInput);
  EXPECT_NE(s.message.find("dissipated_energy"), std::string::npos) << s.message;
  EXPECT_FALSE(StateChannelIndex("whirl_speed").has_value());
  EXPECT_TRUE(StateChannelIndex("axial_force").has_value());
}

}  // namespace
}  // namespace tdb
