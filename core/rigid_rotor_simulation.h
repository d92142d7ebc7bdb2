// A drop of the rigid rotor on its two touchdown bearings (core/rigid_rotor_model.h; docs/MODEL.md §17),
// integrated with CVODES like the single-plane drop (BDF of order <= 2, roots at every contact onset, separation
// and clip of either plane, the dissipated work as quadratures), each bearing plane summarized as a drop of its
// own: its history in the single-plane model's channels (the journal where the axis crosses the plane) and every
// single-plane metric (forces, stresses, capacity, excursion, whirl, temperatures) of that bearing.
//
// For now: the full integration of a drop to simulation.duration (no multiscale speed-up, no run-down end
// conditions; those options are refused), the Newton matrix from the analytic Jacobian,
// solved through its structure as the single-plane drop's.
#ifndef TDB_CORE_RIGID_ROTOR_SIMULATION_H_
#define TDB_CORE_RIGID_ROTOR_SIMULATION_H_

#include <array>
#include <atomic>
#include <optional>
#include <string>

#include "core/rigid_rotor_model.h"
#include "core/simulation.h"

namespace tdb {

// The shape of the rotor's settled whirl, from the journals' orbits at the two bearing planes.
enum class WhirlShape {
  kNone,         // neither plane touched its bearing radially in the settle window
  kCylindrical,  // the two planes whirl in phase (the axis moves parallel to itself)
  kConical,      // in antiphase (the axis tilts about a point between the planes)
  kMixed,        // neither
};
const char* WhirlShapeName(WhirlShape shape);  // "none", "cylindrical", "conical", "mixed"

// In-phase index of two orbits z_u, z_l (complex x + i y over the same times): Re(sum z_u conj(z_l)) /
// sqrt(sum |z_u|^2 sum |z_l|^2), +1 for identical orbits, -1 for opposite ones. Above 0.5 cylindrical, below -0.5
// conical.
double WhirlInPhaseIndex(const std::vector<double>& xu, const std::vector<double>& yu, const std::vector<double>& xl,
                         const std::vector<double>& yl);

struct RigidRotorResult {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;  // empty when ok; otherwise what went wrong and when
  double end_time = 0;  // [s]
  // per bearing plane (0: upper, 1: lower): the plane's history in the single-plane channels and its metrics;
  // each plane's energy_residual channel and metric are the whole rotor's audit
  std::array<SimulationResult, kPlanes> planes;
  // the rotor: t, x, y (the axis at the mass centre's height), tilt_x, tilt_y, tilt, tilt_rate_x, tilt_rate_y,
  // z, rotor_speed, energy_residual
  TimeSeries rotor;
  double max_tilt_rad = 0;      // [rad] largest tilt of the axis over the output times
  double energy_residual = 0;   // [-] max over output times of |E + W - E(0)| / E_ref
  double whirl_in_phase = kNotApplicable;  // [-] WhirlInPhaseIndex over the settle window
  WhirlShape whirl_shape = WhirlShape::kNone;
  SolverStatistics solver;
  bool ok() const { return status == SimulationStatus::kOk; }
};

// `model`: the rotor with its two bearings (RigidRotorModel; unresolved: the derived defaults are resolved here;
// its rotor.configuration is not read); `initial`: the state at release (empty: RigidRotorModel::InitialState).
// `stop` as in Simulate.
RigidRotorResult SimulateRigidRotor(const ModelParameters& model, const SimulationOptions& options,
                                    const std::optional<RigidState>& initial = std::nullopt,
                                    const std::atomic<bool>* stop = nullptr);

}  // namespace tdb

#endif  // TDB_CORE_RIGID_ROTOR_SIMULATION_H_
