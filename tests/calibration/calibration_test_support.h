// Shared set-up of the calibration tests: synthetic axial-bounce drops of the paper's rotor and the fitted
// parameters, so that every test states only what it varies.
#ifndef TDB_TESTS_CALIBRATION_CALIBRATION_TEST_SUPPORT_H_
#define TDB_TESTS_CALIBRATION_CALIBRATION_TEST_SUPPORT_H_

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "calibration/calibration.h"
#include "calibration/synthetic_data.h"

namespace tdb::calibration::testing {

// sensor noise of the synthetic rig: a proximity probe on z and a load cell under the bearing
inline constexpr double kSigmaZ = 1e-6;        // [m]
inline constexpr double kSigmaForce = 200.0;   // [N] ~0.2 % of the ~120 kN first impact
inline constexpr double kDuration = 0.045;     // [s] two axial impacts, before the rotor reaches radial contact
inline constexpr double kSampleRate = 10e3;    // [Hz]

inline SimulationOptions DropOptions(double duration = kDuration) {
  SimulationOptions options;
  options.duration = duration;
  options.output_interval = 1e-4;
  options.relative_tolerance = 1e-6;
  return options;
}

// A fitted parameter: the dotted key, its SI unit, how it is set, start and bounds.
inline FittedParameter MakeParameter(std::string name, std::string unit, std::function<void(ModelParameters*, double)> apply,
                                     double initial, double lower, double upper, bool log_scale) {
  FittedParameter p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.apply = std::move(apply);
  p.initial = initial;
  p.lower = lower;
  p.upper = upper;
  p.log_scale = log_scale;
  return p;
}

inline FittedParameter Kappa(double initial) {
  return MakeParameter("contact.kappa", "s/m", [](ModelParameters* m, double v) { m->contact.kappa = v; }, initial,
                       0.0, 2.0, false);
}

inline FittedParameter SupportAxialStiffness(double initial) {
  return MakeParameter("tdb.support.axial_stiffness", "N/m",
                       [](ModelParameters* m, double v) { m->tdb.support.axial_stiffness = v; }, initial, 1e7, 1e11,
                       true);
}

// The ball set's radial damping: an axial bounce before radial contact barely excites it (identifiability_test.cc)
inline FittedParameter BallRadialDamping() {
  return MakeParameter("tdb.balls.radial_damping", "N*s/m",
                       [](ModelParameters* m, double v) { m->tdb.balls.radial_damping = v; }, 3e3, 1.0, 1e7, true);
}

// A synthetic drop at axial clearance c_a from the default (true) model, sampled on z and axial_force.
inline MeasuredDrop SyntheticAxialDrop(double axial_clearance, std::uint32_t seed, double duration = kDuration,
                                       double bias_z = 0.0, double bias_force = 0.0) {
  ModelParameters truth;
  truth.tdb.axial_clearance = axial_clearance;
  SyntheticDropOptions synthetic;
  synthetic.sample_rate = kSampleRate;
  synthetic.channels = {{"z", kSigmaZ, bias_z}, {"axial_force", kSigmaForce, bias_force}};
  synthetic.seed = seed;
  SyntheticDropResult generated = GenerateSyntheticDrop(truth, DropOptions(duration), synthetic);
  if (!generated.ok) throw std::runtime_error("synthetic drop: " + generated.message);
  MeasuredDrop drop = std::move(generated.drop);
  drop.name = "c_a " + std::to_string(axial_clearance * 1e3).substr(0, 4) + " mm";
  drop.scenario = [axial_clearance](ModelParameters* m) { m->tdb.axial_clearance = axial_clearance; };
  return drop;
}

// z and axial_force time-series residuals on every drop.
inline void AddAxialResiduals(CalibrationProblem* problem) {
  TimeSeriesResidual z;
  z.channel = "z";
  z.sigma = kSigmaZ;
  TimeSeriesResidual force;
  force.channel = "axial_force";
  force.sigma = kSigmaForce;
  problem->time_series = {z, force};
}

}  // namespace tdb::calibration::testing

#endif  // TDB_TESTS_CALIBRATION_CALIBRATION_TEST_SUPPORT_H_
