// Forward sensitivities of a drop (CVODES CVodeSens*, staggered corrector) with respect to model parameters: a
// measurement prototype for issue 16 item 5, "gradients worth their cost for Ipopt". It integrates the same drop
// as Simulate (BDF order <= 2, the structured Newton solve, the contact roots with a re-initialization at each
// event) and carries s_j = dy/dp_j along, with
//   s_j' = (df/dy) s_j + df/dp_j,
// both terms by central difference quotients of the right-hand side (the analytic Jacobian leaves out the heat
// sources' dependence on the mechanics, which the temperatures' sensitivities need), and at every contact event
// the jump condition of a hybrid system without a state reset (Hiskens and Pai 2000, eq. 12-14):
//   tau_p = -(g_y s^- + g_p) / (g_y f^-),   s^+ = s^- + (f^- - f^+) tau_p,
// f^-, f^+ the vector fields of the old and the new contact modes at the event state, g the root that fired; and
// the sensitivity of each new impact speed (a parameter of the velocity-scaled contact laws).
//
// The parameters are given as models at p_j +- h_j (the caller's coordinates, e.g. the optimizer's scaled design
// variables), so that every derivative is with respect to what the caller varies. Only what a gradient of the
// smooth metrics needs is recorded: the KS aggregates of the contact forces on the output grid (as Simulate
// computes them) and the largest temperature rise of each node, with their derivatives, and the growth of the
// sensitivities along the drop; and, when asked (SensitivityProbeOptions::channels), the output channels that are
// functions of the state (core/channel_sensitivities.h) with their derivatives on the output grid,
//   dc/dp_j = (dc/dy) s_j + dc/dp_j,
// the first term a directional difference quotient along s_j, the second one between the models at p_j +- h_j:
// the residual Jacobian of a calibration (calibration/fit_evaluation.cc). No multiscale speed-up, no end
// conditions but the duration: a probe, not a second simulator.
#ifndef TDB_CORE_SENSITIVITY_PROBE_H_
#define TDB_CORE_SENSITIVITY_PROBE_H_

#include <array>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "core/simulation.h"
#include "core/thermal_network.h"

namespace tdb {

// One parameter p_j: the model at p_j + step and at p_j - step (every other value the nominal one's).
struct ParameterPerturbation {
  std::string name;       // for messages, e.g. "tdb.radial_clearance (scaled)"
  ModelParameters plus;   // unresolved, as Simulate takes it
  ModelParameters minus;
  double step = 1e-6;     // [unit of p_j] > 0: half the distance between the two models
};

struct SensitivityProbeOptions {
  // apply the jump condition at each event (false: carry s across unchanged, to measure what ignoring it costs)
  bool jump_conditions = true;
  // include the sensitivities in CVODES's local error test (CVodeSetSensErrCon): accurate sensitivities at the
  // price of the steps they ask for; false: the state's steps, the sensitivities' accuracy unchecked
  bool error_control = true;
  // [-] relative size of the state perturbation of the directional difference (df/dy) s, against the state scales
  double directional_step = 1e-6;
  // central difference quotients for (df/dy) s and df/dp (2 right-hand sides each); false: forward ones from the
  // f(y) CVODES already has (1 each, first order: at a step of directional_step still ~1e-6 accurate)
  bool central_differences = true;
  // [s] the sensitivity norms are sampled this often (the growth curve)
  double norm_interval = 1e-3;
  // output channels to record with their derivatives on the output grid (StateChannelNames(); a name outside
  // them is refused as invalid input); empty: none
  std::vector<std::string> channels;
};

// One output channel on the output grid and its derivative by each parameter.
struct ChannelSensitivity {
  std::string name;
  std::vector<double> values;                    // [channel unit] at DropSensitivities::times
  std::vector<std::vector<double>> derivatives;  // [channel unit / parameter unit], one row per parameter
};

struct DropSensitivities {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;
  double end_time = 0;  // [s]
  // the metrics at the nominal parameters, as Simulate defines them (KsAggregate over the output grid)
  double ks_radial_force_N = 0, ks_axial_force_N = 0;
  std::array<double, kThermalNodes> temperature_rise_K{};  // [K] the largest rise on the output grid
  // their derivatives, one entry per parameter [metric unit / parameter unit]
  std::vector<double> ks_radial_gradient, ks_axial_gradient;
  std::vector<std::array<double, kThermalNodes>> temperature_rise_gradient;
  // the output grid as Simulate's (k output_interval, the last point at the duration) and the channels asked for
  std::vector<double> times;  // [s]; empty when no channel was asked for
  std::vector<ChannelSensitivity> channels;
  // growth of the sensitivities: at norm_times, the infinity norm of s_j over the state scales (one row per
  // parameter), [state scales / parameter unit]
  std::vector<double> norm_times;
  std::vector<std::vector<double>> norms;
  // events, and the largest relative jump |s^+ - s^-| / max(|s^-|, 1 scale) applied at one of them
  long events = 0;
  long repeated_roots = 0;  // roots found again, reversed, at the time of the event just handled (not events)
  double largest_jump = 0;
  // work: CVODES steps, right-hand-side evaluations of the state (CVODES's count) and in all (the difference
  // quotients of the sensitivities included), wall time
  long steps = 0, state_rhs_evaluations = 0, total_rhs_evaluations = 0;
  double wall_time_s = 0;
  bool ok() const { return status == SimulationStatus::kOk; }
};

DropSensitivities SimulateSensitivities(const ModelParameters& nominal,
                                        const std::vector<ParameterPerturbation>& parameters,
                                        const SimulationOptions& options,
                                        const SensitivityProbeOptions& probe = SensitivityProbeOptions{});

}  // namespace tdb

#endif  // TDB_CORE_SENSITIVITY_PROBE_H_
