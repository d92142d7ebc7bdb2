// The rigid rotor with tilt on two touchdown bearings (core/rigid_rotor_model.h, issue 18): its collapse onto the
// single-plane model, the gyroscopic terms against the free rigid body, and the whirl's shape from a static and a
// couple unbalance.
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "core/rigid_rotor_model.h"
#include "core/rigid_rotor_simulation.h"
#include "core/simulation.h"

namespace tdb {
namespace {

// The paper's rotor as a rigid rotor with the mass centre in the upper TDB's plane (the upper plane's forces exert
// no tilting moment) and the lower bearing out of reach of any excursion of these drops (the journal stays within
// ~0.8 mm)
ModelParameters CentreInTheUpperPlane() {
  ModelParameters p;
  p.rotor.configuration = RotorConfiguration::kRigidRotor;
  p.rotor.upper_tdb_height = 0;
  p.rotor.lower_tdb_height = -0.7;
  p.lower_tdb.radial_clearance = 20e-3;
  return p;
}

double Relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// At a state in radial and axial contact, with the mass centre in the upper plane, the rigid rotor's rates of the
// translation, spin and the upper rings are the single-plane model's (the same force laws on the same state)
TEST(RigidRotorModel, CollapsesOntoTheSinglePlaneRatesWithTheCentreInTheUpperPlane) {
  const ModelParameters p = ResolveDerivedDefaults(CentreInTheUpperPlane());
  const TouchdownModel single(p);
  const RigidRotorModel rigid(p);
  State y = single.InitialState();
  // the journal 0.322 mm from the ring's centre: 22 um radial penetration
  y[kX] = 0.25e-3, y[kY] = 0.12e-3;
  y[kXi] = -0.04e-3, y[kYi] = -0.02e-3;
  y[kZ] = y[kZi] - p.tdb.axial_clearance - 4e-6;  // 4 um axial penetration
  y[kVx] = 0.05, y[kVy] = -0.08, y[kVz] = -0.1, y[kVzi] = -0.02;
  y[kOmegaB] = 120;
  y[kTInnerRing] = 12;
  ContactModes modes = single.ModesAt(y.data());
  ASSERT_TRUE(modes.radial && modes.axial);
  RigidState r = rigid.InitialState();
  r[kRigidX] = y[kX], r[kRigidY] = y[kY], r[kRigidZ] = y[kZ], r[kRigidTheta] = y[kThetaR];
  r[kRigidVx] = y[kVx], r[kRigidVy] = y[kVy], r[kRigidVz] = y[kVz], r[kRigidOmega] = y[kOmegaR];
  for (int i = 0; i < kPlaneStateSize; ++i) r[kRigidRotorStates + i] = y[kPlaneStates[static_cast<std::size_t>(i)]];
  RigidContactModes rigid_modes = rigid.ModesAt(r.data());
  ASSERT_TRUE(rigid_modes.plane[0].radial && rigid_modes.plane[0].axial);
  ASSERT_FALSE(rigid_modes.plane[1].radial || rigid_modes.plane[1].axial);

  State expected;
  single.Derivatives(y.data(), modes, expected.data(), nullptr);
  RigidState rates;
  rigid.Derivatives(r.data(), rigid_modes, rates.data(), nullptr);
  const std::pair<int, int> rotor[] = {{kRigidVx, kVx}, {kRigidVy, kVy}, {kRigidVz, kVz}, {kRigidOmega, kOmegaR}};
  for (const auto& [a, b] : rotor) EXPECT_LT(Relative(rates[a], expected[b]), 1e-12) << "rotor state " << b;
  for (int i = 0; i < kPlaneStateSize; ++i) {
    const int b = kPlaneStates[static_cast<std::size_t>(i)];
    EXPECT_NEAR(rates[kRigidRotorStates + i], expected[b], 1e-12 * std::max(1.0, std::abs(expected[b]))) << "state " << b;
  }
  // no moment tilts the rotor: the upper plane's forces act at the mass centre, the lower plane is not touched
  EXPECT_EQ(rates[kRigidTiltRateX], 0.0);
  EXPECT_EQ(rates[kRigidTiltRateY], 0.0);
  // and the energies agree up to the lower plane's own (its rings hanging at rest on their springs)
  RigidState resting = rigid.InitialState();
  State lower_y;
  rigid.PlaneState(1, resting.data(), lower_y.data());
  const double lower_energy = rigid.plane(1).BearingEnergy(lower_y.data(), rigid_modes.plane[1]);
  EXPECT_NEAR(rigid.MechanicalEnergy(r.data(), rigid_modes) - lower_energy, single.MechanicalEnergy(y.data(), modes),
              1e-9 * single.MechanicalEnergy(y.data(), modes));
}

// The analytic Jacobian's rotor rows against central differences of the rates, at a state in contact at both
// planes, tilted and tilting, with a static and a couple unbalance and a braking torque (the rings' rows are the
// plane models' own Jacobians, checked there, with what they leave out)
TEST(RigidRotorModel, TheRotorRowsOfTheJacobianAreTheDerivativesOfItsRates) {
  ModelParameters p;
  p.rotor.configuration = RotorConfiguration::kRigidRotor;
  p.rotor.eccentricity = 0.1e-3;
  p.rotor.couple_unbalance = 2e-4;
  p.rotor.couple_unbalance_phase = 0.7;
  p.braking.viscous_coefficient = 2.0;
  p.braking.windage_coefficient = 1e-3;
  const RigidRotorModel model(ResolveDerivedDefaults(p));
  RigidState y = model.InitialState();
  // the journal 0.337 mm off the axis at the upper plane, 0.323 mm at the lower: both in radial contact
  y[kRigidX] = 0.33e-3, y[kRigidY] = 0.05e-3, y[kRigidTiltX] = -1e-5, y[kRigidTiltY] = 1e-5;
  y[kRigidZ] -= 0.305e-3;  // 5 um into the upper end face
  y[kRigidVx] = 0.02, y[kRigidVy] = -0.03, y[kRigidTiltRateX] = 0.01, y[kRigidTiltRateY] = -0.02;
  y[kRigidVz] = -0.05, y[kRigidTheta] = 1.1;
  RigidContactModes modes = model.ModesAt(y.data());
  ASSERT_TRUE(modes.plane[0].radial && modes.plane[0].axial && modes.plane[1].radial);
  Eigen::Matrix<double, kRigidStateSize, kRigidStateSize> jacobian;
  model.Jacobian(y.data(), modes, jacobian.data());
  const RigidState scales = model.StateScales();
  for (int j = 0; j < kRigidStateSize; ++j) {
    const double h = 1e-6 * scales[j];
    RigidState plus = y, minus = y, f_plus, f_minus;
    plus[j] += h, minus[j] -= h;
    model.Derivatives(plus.data(), modes, f_plus.data(), nullptr);
    model.Derivatives(minus.data(), modes, f_minus.data(), nullptr);
    const RigidState column = (f_plus - f_minus) / (2 * h);
    for (int i = 0; i < kRigidRotorStates; ++i) {
      const double size = jacobian.row(i).cwiseProduct(scales.transpose()).cwiseAbs().maxCoeff() + 1e-300;
      EXPECT_NEAR(jacobian(i, j) * scales[j], column[i] * scales[j], 1e-5 * size) << "row " << i << ", column " << j;
    }
  }
}

// Released from the orbit the magnetic bearings held: the journals start on it at both planes, moving forward at
// the drop speed; in phase the rotor whirls on cylindrically, in antiphase conically
TEST(RigidRotorModel, ReleasedFromAnOrbitTheJournalsStartOnIt) {
  ModelParameters p;
  p.rotor.configuration = RotorConfiguration::kRigidRotor;
  p.rotor.release = RotorRelease::kOrbit;
  p.rotor.release_orbit_upper = 0.1e-3;
  p.rotor.release_orbit_lower = 0.2e-3;
  p.rotor.release_orbit_phase = kPi / 2;
  const RigidRotorModel model(ResolveDerivedDefaults(p));
  const RigidState y = model.InitialState();
  const double w = p.rotor.drop_speed;
  State upper, lower;
  model.PlaneState(0, y.data(), upper.data());
  model.PlaneState(1, y.data(), lower.data());
  EXPECT_NEAR(upper[kX], 0.1e-3, 1e-15);
  EXPECT_NEAR(upper[kY], 0.0, 1e-15);
  EXPECT_NEAR(upper[kVx], 0.0, 1e-12);
  EXPECT_NEAR(upper[kVy], 0.1e-3 * w, 1e-12);
  EXPECT_NEAR(lower[kX], 0.0, 1e-15);
  EXPECT_NEAR(lower[kY], 0.2e-3, 1e-15);
  EXPECT_NEAR(lower[kVx], -0.2e-3 * w, 1e-12);
  EXPECT_NEAR(lower[kVy], 0.0, 1e-12);
  // the orbit must lie inside the clearance, and the single plane is released at rest only
  p.rotor.release_orbit_lower = 0.3e-3;
  ASSERT_TRUE(FindProblem(p));
  EXPECT_EQ(FindProblem(p)->key, "rotor.release_orbit_lower");
  p.rotor.configuration = RotorConfiguration::kSinglePlane;
  ASSERT_TRUE(FindProblem(p));
  EXPECT_EQ(FindProblem(p)->key, "rotor.release");
}

TEST(RigidRotorSimulation, AnOrbitInPhaseWhirlsOnCylindricallyInAntiphaseConically) {
  for (const double phase : {0.0, kPi}) {
    ModelParameters p;
    p.rotor.configuration = RotorConfiguration::kRigidRotor;
    p.environment.gravity = 0;  // no axial contact: the two planes alike
    p.rotor.release = RotorRelease::kOrbit;
    p.rotor.release_orbit_upper = p.rotor.release_orbit_lower = 0.25e-3;
    p.rotor.release_orbit_phase = phase;
    SimulationOptions options;
    options.duration = 0.1;
    const RigidRotorResult r = SimulateRigidRotor(p, options);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_GT(r.planes[0].metrics.peak_excursion_m, 0.25e-3);
    EXPECT_EQ(r.whirl_shape, phase == 0 ? WhirlShape::kCylindrical : WhirlShape::kConical) << r.whirl_in_phase;
  }
}

TEST(RigidRotorModel, ItsProblemsAreNamedByTheirKeys) {
  ModelParameters p;
  p.lower_tdb.radial_clearance = -1e-3;
  EXPECT_FALSE(FindProblem(p)) << "a single-plane model has no lower bearing to judge";
  p.rotor.configuration = RotorConfiguration::kRigidRotor;
  ASSERT_TRUE(FindProblem(p));
  EXPECT_EQ(FindProblem(p)->key, "tdb.lower.radial_clearance");
  p.lower_tdb.radial_clearance = 0.3e-3;
  p.rotor.lower_tdb_height = 0.8;
  ASSERT_TRUE(FindProblem(p));
  EXPECT_EQ(FindProblem(p)->key, "rotor.lower_tdb_height");
  EXPECT_NE(FindProblem(p)->message.find("below rotor.upper_tdb_height"), std::string::npos);
}

// The paper's 3000 r/min drop (its first 0.3 s: the impact, the ring's spin-up and the whirl) on the rigid rotor
// with the lower bearing out of reach and the mass centre in the upper plane: the single-plane drop's metrics
TEST(RigidRotorSimulation, ReproducesTheSinglePlaneDropWithTheLowerBearingOutOfReach) {
  const ModelParameters p = CentreInTheUpperPlane();
  SimulationOptions options;
  options.duration = 0.3;
  const SimulationResult single = Simulate(p, options);
  ASSERT_TRUE(single.ok()) << single.message;
  const RigidRotorResult rigid = SimulateRigidRotor(p, options);
  ASSERT_TRUE(rigid.ok()) << rigid.message;
  const DropMetrics& a = rigid.planes[0].metrics;
  const DropMetrics& b = single.metrics;
  std::cout << "rigid rotor / single plane: peak axial force " << a.peak_axial_force_N << " / " << b.peak_axial_force_N
            << " N, peak radial force " << a.peak_radial_force_N << " / " << b.peak_radial_force_N
            << " N, peak excursion " << a.peak_excursion_m << " / " << b.peak_excursion_m << " m, ring speed "
            << a.ring_speed_rad_s << " / " << b.ring_speed_rad_s << " rad/s, inner-ring rise "
            << a.temperature_rise_K[kNodeInnerRing] << " / " << b.temperature_rise_K[kNodeInnerRing]
            << " K, whirl " << WhirlStateName(a.whirl_state) << " / " << WhirlStateName(b.whirl_state)
            << ", energy residual " << rigid.energy_residual << " / " << b.energy_residual << ", wall time "
            << rigid.solver.wall_time_s << " / " << b.solver.wall_time_s << " s\n";
  EXPECT_LT(Relative(a.peak_axial_force_N, b.peak_axial_force_N), 5e-3);
  EXPECT_LT(Relative(a.peak_radial_force_N, b.peak_radial_force_N), 5e-3);
  EXPECT_LT(Relative(a.peak_excursion_m, b.peak_excursion_m), 5e-3);
  EXPECT_LT(Relative(a.ring_speed_rad_s, b.ring_speed_rad_s), 5e-3);
  EXPECT_LT(Relative(a.rotor_speed_rad_s, b.rotor_speed_rad_s), 5e-3);
  EXPECT_LT(Relative(a.temperature_rise_K[kNodeInnerRing], b.temperature_rise_K[kNodeInnerRing]), 5e-3);
  EXPECT_LT(Relative(a.dissipated_energy.TdbTotal(), b.dissipated_energy.TdbTotal()), 5e-3);
  EXPECT_EQ(a.whirl_state, b.whirl_state);
  // the energy audit closes to the single-plane model's limit
  EXPECT_LT(rigid.energy_residual, std::max(5e-3, 2 * b.energy_residual));
  // the tilt stays held (no moment acts on it) and the lower bearing untouched
  EXPECT_LT(rigid.max_tilt_rad, 1e-9);
  EXPECT_EQ(rigid.planes[1].metrics.peak_radial_force_N, 0.0);
}

// A spinning rigid body in free flight (no gravity, no contact): its axis cones forward at the nutation frequency
// I_p Omega / I_t, the tilt rate keeping its magnitude, the angular momentum fixed.
TEST(RigidRotorSimulation, FreeFlightNutatesAtIpOmegaOverIt) {
  ModelParameters p;
  p.rotor.configuration = RotorConfiguration::kRigidRotor;
  p.environment.gravity = 0;
  p.rotor.eccentricity = 0;
  p.tdb.radial_clearance = p.lower_tdb.radial_clearance = 20e-3;
  // [rad/s] a tilt of at most 2 w0 / w_n = 0.7 mrad: 0.5 mm at the planes, far inside the clearance
  constexpr double kTiltRate = 2e-2;
  const RigidRotorModel model(ResolveDerivedDefaults(p));
  RigidState y0 = model.InitialState();
  y0[kRigidTiltRateX] = kTiltRate;
  SimulationOptions options;
  options.duration = 0.2;
  options.relative_tolerance = 1e-9;
  const RigidRotorResult r = SimulateRigidRotor(p, options, y0);
  ASSERT_TRUE(r.ok()) << r.message;
  const std::vector<double>& t = r.rotor.Values("t");
  const std::vector<double>& wx = r.rotor.Values("tilt_rate_x");
  const std::vector<double>& wy = r.rotor.Values("tilt_rate_y");
  // the unwrapped angle of the tilt-rate vector over time
  double angle = 0, previous = std::atan2(wy[0], wx[0]);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double a = std::atan2(wy[i], wx[i]);
    angle += std::remainder(a - previous, 2 * kPi);
    previous = a;
    EXPECT_NEAR(std::hypot(wx[i], wy[i]), kTiltRate, kTiltRate * 1e-5);
  }
  const double expected = p.rotor.polar_inertia * p.rotor.drop_speed / p.rotor.transverse_inertia;  // 58.3 rad/s
  EXPECT_NEAR(angle / (t.back() - t.front()), expected, 1e-4 * expected);
  EXPECT_LT(r.energy_residual, 1e-8);
  // the axis cones about a fixed direction: the tilt returns to its start every nutation period
  // (theta(t) = (w0 / w_n) R(w_n t) e_perp + const); its largest value is 2 |w0| / w_n
  EXPECT_NEAR(r.max_tilt_rad, 2 * kTiltRate / expected, 1e-3 * 2 * kTiltRate / expected);
}

// A symmetric rotor (mass centre midway, equal bearings, no gravity: no axial contact) with a static unbalance
// larger than the clearance whirls cylindrically; with a couple unbalance that reaches the clearance at the
// planes, conically.
RigidRotorResult SymmetricDrop(double eccentricity, double couple) {
  ModelParameters p;
  p.rotor.configuration = RotorConfiguration::kRigidRotor;
  p.environment.gravity = 0;
  p.rotor.eccentricity = eccentricity;
  p.rotor.couple_unbalance = couple;
  SimulationOptions options;
  options.duration = 0.15;
  return SimulateRigidRotor(p, options);
}

TEST(RigidRotorSimulation, StaticUnbalanceWhirlsCylindricallyCoupleUnbalanceConically) {
  const RigidRotorResult cylindrical = SymmetricDrop(0.5e-3, 0);
  ASSERT_TRUE(cylindrical.ok()) << cylindrical.message;
  EXPECT_GT(cylindrical.planes[0].metrics.radial_contact_fraction, 0.5);
  std::cout << "static unbalance: in-phase index " << cylindrical.whirl_in_phase << ", whirl "
            << WhirlStateName(cylindrical.planes[0].metrics.whirl_state) << ", contact fraction "
            << cylindrical.planes[0].metrics.radial_contact_fraction << "\n";
  EXPECT_GT(cylindrical.whirl_in_phase, 0.95);
  EXPECT_EQ(cylindrical.whirl_shape, WhirlShape::kCylindrical);
  EXPECT_LT(cylindrical.max_tilt_rad, 1e-6);
  const RigidRotorResult conical = SymmetricDrop(0, 1e-3);
  ASSERT_TRUE(conical.ok()) << conical.message;
  EXPECT_GT(conical.planes[1].metrics.radial_contact_fraction, 0.5);
  std::cout << "couple unbalance: in-phase index " << conical.whirl_in_phase << ", whirl "
            << WhirlStateName(conical.planes[0].metrics.whirl_state) << ", max tilt " << conical.max_tilt_rad
            << " rad, energy residual " << conical.energy_residual << "\n";
  EXPECT_LT(conical.whirl_in_phase, -0.95);
  EXPECT_EQ(conical.whirl_shape, WhirlShape::kConical);
  // both bearings take the same load, in antiphase
  EXPECT_LT(Relative(conical.planes[0].metrics.peak_radial_force_N, conical.planes[1].metrics.peak_radial_force_N), 1e-2);
  EXPECT_LT(conical.energy_residual, 1e-2);
}

}  // namespace
}  // namespace tdb
