// Drag torque of the TDB ball bearing (docs/MODEL.md §4, core/bearing_drag.h): Palmgren M0 and M1 in SI against hand
// computations and the catalogue formula, and the constant-friction law.
#include "core/bearing_drag.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tdb {
namespace {

constexpr double kPitch = 0.225;  // [m] d_m of the 71938 (docs/MODEL.md §9)

DragParameters Palmgren() {
  DragParameters drag;  // defaults: Palmgren, f0 = 2, nu = 20 mm^2/s
  return drag;
}

TEST(BearingDrag, PalmgrenViscousTorqueAtAHandComputedSpeed) {
  // 3000 r/min: w = 314.159 rad/s, nu w = 6.28319e-3 m^2/s^2, (nu w)^(2/3) = 0.0340473;
  // M0 = 36008 * 2 * 0.1125^3 * 0.0340473 = 3.491455 N*m
  const double omega = 3000.0 * kRpm;
  EXPECT_NEAR(DragTorqueMagnitude(Palmgren(), kPitch, 1e5, omega, {}), 3.491455, 1e-6 * 3.49);
  // the catalogue form 1e-7 f0 (nu[mm^2/s] n[r/min])^(2/3) d_m[mm]^3 N*mm = 3.491497 N*m: the SI constant
  // 36008 is rounded, so the two agree to 1.2e-5
  const double catalogue = 1e-7 * 2.0 * std::pow(20.0 * 3000.0, 2.0 / 3.0) * std::pow(225.0, 3) * 1e-3;
  EXPECT_NEAR(DragTorqueMagnitude(Palmgren(), kPitch, 1e5, omega, {}), catalogue, 2e-5 * catalogue);
}

TEST(BearingDrag, PalmgrenBelowTheSwitchIsConstant) {
  // nu w < 2e-4 m^2/s^2 (w < 10 rad/s at 20 mm^2/s): M0 = 128 f0 r_m^3 = 128 * 2 * 0.1125^3 = 0.3645 N*m
  for (double omega : {0.0, 1.0, 9.99}) EXPECT_NEAR(DragTorqueMagnitude(Palmgren(), kPitch, 1e5, omega, {}), 0.3645, 1e-12);
}

TEST(BearingDrag, PalmgrenStepAtTheSwitchIsTheFourPercentOfModelSection4) {
  // the branches do not meet: 36008 (2e-4)^(2/3) = 123.15 against 128 (the formula of docs/MODEL.md §4, kept as is)
  const double below = DragTorqueMagnitude(Palmgren(), kPitch, 1e5, 10.0 * (1 - 1e-9), {});
  const double above = DragTorqueMagnitude(Palmgren(), kPitch, 1e5, 10.0 * (1 + 1e-9), {});
  EXPECT_NEAR(above / below, 123.1456 / 128.0, 1e-5);
}

TEST(BearingDrag, PalmgrenLoadTorqueForAGivenLoad) {
  // F_r = 10 kN, F_a = 30 kN, C0 = 200 kN: P0 = F_r + 0.76 F_a = 32.8 kN, f1 = 0.001 (0.164)^0.33 = 5.506789e-4,
  // P1 = max(1.4 F_a - 0.1 F_r, F_r) = 41 kN, M1 = f1 P1 d_m = 5.080013 N*m, on top of M0 at 3000 r/min
  const double omega = 3000.0 * kRpm;
  const double total = DragTorqueMagnitude(Palmgren(), kPitch, 2e5, omega, {1e4, 3e4});
  EXPECT_NEAR(total - 3.491455, 5.080013, 1e-5);
  // a radial-dominated load F_r = 20 kN, F_a = 6 kN: 1.4 F_a - 0.1 F_r = 6.4 kN < F_r, so P1 = F_r;
  // P0 = 20 + 0.76 * 6 = 24.56 kN
  const double f1 = 0.001 * std::pow(24560.0 / 2e5, 0.33);
  EXPECT_NEAR(DragTorqueMagnitude(Palmgren(), kPitch, 2e5, omega, {2e4, 0.6e4}) - 3.491455, f1 * 2e4 * kPitch,
              1e-5);
}

TEST(BearingDrag, ZeroLoadGivesTheViscousTorqueOnlyWithoutNaN) {
  const double m = DragTorqueMagnitude(Palmgren(), kPitch, 2e5, 100.0, {0.0, 0.0});
  EXPECT_TRUE(std::isfinite(m));
  EXPECT_NEAR(m, 36008.0 * 2 * std::pow(0.1125, 3) * std::cbrt(std::pow(20e-6 * 100.0, 2)), 1e-12);
}

TEST(BearingDrag, PalmgrenGrowsWithSpeedAndLoad) {
  double previous = 0;
  for (double omega = 11.0; omega < 2000.0; omega *= 1.5) {
    const double m = DragTorqueMagnitude(Palmgren(), kPitch, 2e5, omega, {1e3, 1e3});
    EXPECT_GT(m, previous);
    previous = m;
  }
  EXPECT_GT(DragTorqueMagnitude(Palmgren(), kPitch, 2e5, 300.0, {2e3, 5e3}),
            DragTorqueMagnitude(Palmgren(), kPitch, 2e5, 300.0, {1e3, 5e3}));
}

TEST(BearingDrag, ConstantFriction) {
  // M = mu_b (F_r + F_a) d_m / 2 = 0.0018 * 4e4 * 0.1125 = 8.1 N*m, independent of speed
  DragParameters drag;
  drag.model = DragModel::kConstantFriction;
  for (double omega : {0.0, 10.0, 600.0}) EXPECT_NEAR(DragTorqueMagnitude(drag, kPitch, 2e5, omega, {1e4, 3e4}), 8.1, 1e-12);
  EXPECT_EQ(DragTorqueMagnitude(drag, kPitch, 2e5, 600.0, {}), 0.0);
}

}  // namespace
}  // namespace tdb
