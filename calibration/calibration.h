// Calibration: fit model parameters (contact kappa, contact and support stiffnesses, ...) to measured drops with
// Ceres, and say how well the data determine them.
//
//   CalibrationProblem problem;            // base model, drops, fitted parameters, residual terms (all SI)
//   CalibrationResult result = Calibrate(problem, CalibrationOptions{});
//   result.BriefReport();                  // estimates +- standard errors, identifiability, notes
//
// The residuals are normalized by their sigmas, r = (simulated - measured) / sigma, and Ceres minimizes
// 1/2 sum rho(r^2) over all drops jointly. Each evaluation simulates every drop (core Simulate, in parallel
// threads); the Jacobian comes from central differences of those simulations, 2 p extra simulations per drop.
// Pure library: no files, no printing; a failed simulation makes that evaluation fail, and Ceres shortens the step.
#ifndef TDB_CALIBRATION_CALIBRATION_H_
#define TDB_CALIBRATION_CALIBRATION_H_

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/features.h"
#include "calibration/multistart.h"
#include "calibration/problem.h"
#include "calibration/posterior.h"
#include "calibration/profile.h"
#include "core/parameters.h"

namespace tdb::calibration {

enum class CalibrationStatus {
  kConverged,          // Ceres CONVERGENCE (function, gradient or parameter tolerance) or standard_error_tolerance
  kNoConvergence,      // iteration limit: the estimates are the best point found, not a verified minimum
  kInvalidInput,       // IsValid failed, a channel is not simulated, or a feature is not in the measured data
  kSimulationFailure,  // a drop failed to simulate at the initial values: nothing was fitted
  kSolverFailure,      // Ceres FAILURE (e.g. no evaluation succeeded around the current point)
};
const char* CalibrationStatusName(CalibrationStatus status);  // "converged", "no_convergence", ...

struct ParameterEstimate {
  std::string name;
  std::string unit;
  bool log_scale = false;
  double initial = 0;  // [SI]
  double value = 0;    // [SI] the estimate
  // [SI] from the covariance s^2 (J^T J)^-1 in fitted coordinates, mapped through the log (delta method:
  // value * SE(ln value)); +inf when the parameter lies in a rank-deficient direction; NaN without residual dof
  double standard_error = 0;
  double log_standard_error = 0;  // [-] SE of ln(value) when log-scaled (1-sigma band: value x/ exp(.)); else NaN
  double relative_standard_error = 0;  // [-] log_standard_error when log-scaled, else standard_error / |value|
  bool at_bound = false;     // the estimate sits on a bound: the standard error assumes an interior minimum
  bool identifiable = true;  // false: in a rank-deficient direction, relative SE above the limit, or correlated
};

// A fitted sensor offset (TimeSeriesResidual::estimate_offset).
struct OffsetEstimate {
  std::size_t drop = 0;
  std::string channel;
  std::string unit;
  double value = 0;           // [channel unit]
  double standard_error = 0;  // [channel unit]
};

// A fitted sensor gain (TimeSeriesResidual::estimate_gain): the channel's sensor reads value * simulated (+ offset),
// in every drop.
struct GainEstimate {
  std::string channel;
  double value = 1;           // [-]
  double standard_error = 0;  // [-]
};

// A fitted time offset of a drop's recording (MeasuredDrop::estimate_time_offset): its sample at recording time
// t is the simulation at t + value (a trigger delay > 0: the recording started after the release).
struct TimeOffsetEstimate {
  std::size_t drop = 0;
  std::string drop_name;
  double value = 0;           // [s]
  double standard_error = 0;  // [s]
  double bound = 0;           // [s] |value| <= bound
  bool at_bound = false;      // on the bound: the standard error assumes an interior minimum; widen the bound
};

// RMS of simulated - measured for one residual term of one drop.
struct ResidualSummary {
  std::size_t drop = 0;
  std::string drop_name;
  std::string name;  // channel (time series) or feature name
  std::string unit;
  bool feature = false;
  std::size_t count = 0;        // residuals in the term (samples, or feature values)
  double initial_rms = 0;       // [unit] at the initial values
  double rms = 0;               // [unit] at the estimate (the fitted offset included)
  double normalized_rms = 0;    // [-] rms / sigma: about 1 when the model explains the data to the noise
};

// A feature, measured against simulated.
struct FeatureComparison {
  std::size_t drop = 0;
  std::string drop_name;
  FeatureKind kind = FeatureKind::kFirstAxialImpactTime;
  std::string unit;
  std::vector<double> measured;           // [unit]
  std::vector<double> initial_simulated;  // [unit] at the initial values
  std::vector<double> simulated;          // [unit] at the estimate
};

// Measured against simulated for plotting: every measured channel of every drop, at the measured times up to the
// simulated duration.
struct Trace {
  std::size_t drop = 0;
  std::string drop_name;
  std::string channel;
  std::string unit;
  std::vector<double> times;              // [s]
  std::vector<double> measured;           // [unit]
  std::vector<double> initial_simulated;  // [unit] at the initial values
  std::vector<double> simulated;          // [unit] at the estimate (without fitted offsets)
};

// One Ceres iteration (iteration 0 is the initial point).
struct IterationRecord {
  int iteration = 0;
  double cost = 0;                // [-] 1/2 sum rho(r^2) at the step tried (a rejected step: its candidate)
  double gradient_max_norm = 0;   // [-] in fitted coordinates
  double step_norm = 0;           // [-] in fitted coordinates
  double trust_region_radius = 0;
  bool step_successful = true;    // false: the step was rejected (or its simulation failed) and shortened
  double wall_time_s = 0;         // [s] since the start of the fit
  long simulations = 0;           // [-] simulations so far
};

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::kConverged;
  std::string message;            // empty when converged; else what went wrong and where
  // "CONVERGENCE", "USER_SUCCESS" (standard_error_tolerance), "NO_CONVERGENCE", "FAILURE", "" (Ceres not run)
  std::string ceres_termination;
  std::string ceres_message;      // Ceres' own reason
  std::vector<ParameterEstimate> estimates;  // in the order of CalibrationProblem::parameters
  std::vector<OffsetEstimate> offsets;
  std::vector<GainEstimate> gains;
  std::vector<TimeOffsetEstimate> time_offsets;
  // [-] over the parameters, then the nuisance parameters: offsets, gains, time offsets (labels in
  // correlation_labels); NaN where not identifiable
  Eigen::MatrixXd correlation;
  std::vector<std::string> correlation_labels;
  // [SI] of the estimates (parameters, then offsets, gains, time offsets), through the log mapping
  Eigen::MatrixXd covariance;
  Eigen::VectorXd singular_values;  // [-] of the normalized Jacobian in fitted coordinates, descending
  bool identifiable = true;         // false when any warning below is about identifiability
  std::vector<std::string> warnings;  // identifiability, estimates on bounds, failed simulations, dof
  std::vector<std::string> notes;     // what the data constrain (e.g. kappa only through kappa * v_impact)
  double initial_cost = 0;  // [-]
  double final_cost = 0;    // [-]
  std::size_t residual_count = 0;
  std::size_t fitted_count = 0;    // parameters plus nuisance parameters (offsets, gains, time offsets)
  double residual_variance = 0;    // [-] s^2 = 2 cost / (N - p): the factor on (J^T J)^-1 (1 = sigmas match)
  std::vector<ResidualSummary> residuals;
  std::vector<FeatureComparison> features;
  std::vector<Trace> traces;
  std::vector<IterationRecord> history;
  ProfileLikelihood profile;  // computed when CalibrationOptions::profile_points > 0 and the fit gave estimates
  MultiStartResult multistart;  // computed when CalibrationOptions::starts > 1 (multistart.h)
  Posterior posterior;        // sampled when CalibrationOptions::posterior.steps > 0 and the fit gave estimates
  ModelParameters fitted_model;  // the base model with the estimates applied (no drop scenario)
  long simulations = 0;          // [-] drops simulated, including the differences
  long failed_simulations = 0;   // [-] of those, failed (or whose model setters threw)
  std::string last_failure;      // the latest failure: drop, parameter values and the simulator's message
  double wall_time_s = 0;        // [s]

  // Estimates exist (converged or stopped at the iteration limit).
  bool ok() const {
    return status == CalibrationStatus::kConverged || status == CalibrationStatus::kNoConvergence;
  }
  // For a terminal: status, estimates +- SE, identifiability, notes, residual RMS, cost and time.
  std::string BriefReport() const;
};

// A log-scaled estimate's 95 % band written plainly: "× / ÷ 1.8 (95 %: 1.2e+08 … 3.8e+08 N/m)"; the factor is
// exp(1.96 SE(ln value)).
std::string MultiplicativeInterval(double value, double log_standard_error, const std::string& unit);

CalibrationResult Calibrate(const CalibrationProblem& problem, const CalibrationOptions& options = {});

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_CALIBRATION_H_
