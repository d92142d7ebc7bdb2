// What a calibration is asked to do: the measured drops, the fitted parameters, the residual terms and the
// options of the fit, all in SI. calibration/calibration.h runs it (Calibrate) and says what came out.
#ifndef TDB_CALIBRATION_PROBLEM_H_
#define TDB_CALIBRATION_PROBLEM_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "calibration/features.h"
#include "calibration/measured_drop.h"
#include "calibration/posterior.h"
#include "core/parameters.h"

namespace tdb::calibration {

struct IterationRecord;  // calibration/calibration.h
struct StartOutcome;     // calibration/multistart.h

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A residual term with `drop = kEveryDrop` applies to every drop that recorded its channel(s).
inline constexpr std::size_t kEveryDrop = static_cast<std::size_t>(-1);

// One parameter to fit. The fit works in "fitted coordinates": u = ln(value) when log-scaled, otherwise
// u = value / scale with scale = |initial| (1 when the initial value is 0), so that every coordinate moves by
// relative amounts of order one; bounds, difference steps and the Jacobian live in these coordinates.
struct FittedParameter {
  std::string name;  // the dotted study key, e.g. "contact.kappa", "tdb.support.axial_stiffness"; the notes on
                     // what the data constrain recognize these names
  std::string unit;  // SI unit for reports, e.g. "s/m", "N/m"
  // Writes the value [SI] into the model. Called on a fresh copy for every simulation, in the order of
  // CalibrationProblem::parameters, from several threads at once: it must not touch shared state. An exception
  // thrown here fails that one evaluation (caught inside the fit).
  std::function<void(ModelParameters*, double)> apply;
  double initial = 0;         // [SI] within [lower, upper]; > 0 when log_scale
  double lower = -kInfinity;  // [SI] bound; >= 0 when log_scale (0 = no bound on ln(value))
  double upper = kInfinity;   // [SI] bound, > lower
  bool log_scale = false;     // fit ln(value): for stiffnesses and other positive scale parameters
};

// Residuals (simulated - measured) / sigma at every measured sample of one channel inside a time window; the
// simulation is sampled at the measured times by linear interpolation of its output grid.
struct TimeSeriesResidual {
  std::size_t drop = kEveryDrop;  // index into CalibrationProblem::drops, or every drop that recorded `channel`
  std::string channel;            // measured channel = simulated channel, e.g. "z", "axial_force"
  double sigma = 0;               // [channel unit] > 0; sensor noise standard deviation (weight 1/sigma)
  double t_begin = 0;             // [s] window of the measured samples used
  double t_end = kInfinity;       // [s] > t_begin; clipped to the drop's duration
  // Fit a constant sensor offset b per drop as a nuisance parameter: r = (simulated + b - measured) / sigma.
  // Its derivative is analytic (no extra simulation). For a residual bias the offset removal missed.
  bool estimate_offset = false;
  // Fit a sensor gain g (the sensor reads g * simulated + b): r = (g simulated + b - measured) / sigma, with the
  // analytic derivative simulated / sigma. One gain per channel, shared by every drop and every term of that
  // channel (which must all set it): a gain error is the sensitivity of the transducer and its conditioning, the
  // same in every drop recorded with it; a gain per drop would also absorb the drop-to-drop changes of amplitude
  // (peak force against clearance) that identify the stiffnesses.
  bool estimate_gain = false;
  // Windows per drop: drop `drop` reads [t_begin, t_end] instead of the term's own window (the drops not listed
  // keep it). Each drop at most once; with a term of one drop (`drop` set) only that drop.
  struct DropWindow {
    std::size_t drop = 0;      // index into CalibrationProblem::drops
    double t_begin = 0;        // [s]
    double t_end = kInfinity;  // [s] > t_begin; clipped to the drop's duration
  };
  std::vector<DropWindow> windows;
};

// A feature of the drop (features.h for the definitions) against its measured value.
struct FeatureResidual {
  std::size_t drop = kEveryDrop;  // index into CalibrationProblem::drops, or every drop with the channels
  FeatureKind kind = FeatureKind::kFirstAxialImpactTime;
  double sigma = 0;  // [feature unit: s, N, rad/s, m] > 0; uncertainty of the measured value (each event time)
  // [s] window searched; default: the whole drop, and for the settled features the settle window
  // [duration (1 - settle_fraction), duration] of the drop's SimulationOptions
  std::optional<double> t_begin, t_end;
  // [N] >= 0; axial-force level that counts as contact (impact, bounce and spin-up features); separations at
  // half of it (hysteresis against noise). 0 = 2 % of the largest measured axial force of the drop; both
  // sides use the same level.
  double contact_threshold = 0;
  double peak_half_width = 0.5e-3;  // [s] > 0; window of the parabola refining peak_axial_force
  // bounce_times: how many events (onset, separation, onset, ...) are compared, from the first; 0 = every
  // event found in the measured data. A simulation with fewer events scores its missing ones at the window's end.
  int max_events = 0;
  // The measured value(s) given directly (e.g. from the rig's event log) instead of extracted from the drop's
  // channels; for bounce_times the event times in order.
  std::vector<double> measured;
};

struct CalibrationProblem {
  // The study's model [SI]. Each simulation starts from a copy, applies the drop's scenario, then the fitted
  // values (so a fitted key set by a scenario is overridden by the fit).
  ModelParameters model;
  std::vector<MeasuredDrop> drops;
  std::vector<FittedParameter> parameters;
  std::vector<TimeSeriesResidual> time_series;
  std::vector<FeatureResidual> features;
  // Checks everything that needs no simulation, in the order parameters, drops, time_series, features; the
  // message names the entry ("parameters[1] 'tdb.support.axial_stiffness': ..."), its value and the rule.
  bool IsValid(std::string* why) const;
};

enum class RobustLoss {
  kNone,    // plain least squares: right for Gaussian sensor noise
  kHuber,   // rho(s) = s for s <= a^2, 2 a sqrt(s) - a^2 beyond: linear in |r| past a sigmas
  kCauchy,  // rho(s) = a^2 ln(1 + s / a^2): strong outliers (dropouts, spikes) barely count
};
const char* RobustLossName(RobustLoss loss);  // "none", "huber", "cauchy"
std::optional<RobustLoss> RobustLossFromName(const std::string& name);

// How the residual Jacobian's columns of the model parameters are computed (CalibrationOptions::jacobian).
enum class JacobianMethod {
  // the simulator's forward sensitivities (core/sensitivity_probe.h): exact to the integrator tolerance, one
  // integration with p sensitivities per drop; drops with feature residuals or a channel that is not a function
  // of the state alone (StateChannelNames) take central differences
  kSensitivities,
  kCentralDifferences,  // 2 p extra simulations per drop at difference_step
  // central differences for the iterations (a secant over +-difference_step guides a far start better through
  // the strongly curved cost: on studies/paper_calibration.yaml 13 s against 64 s with the exact derivatives),
  // the sensitivities' exact Jacobian at the estimate, for the covariance (where the secant is off by tens of %)
  kSensitivitiesAtEstimate,
};
// "sensitivities", "central_differences", "sensitivities_at_estimate"
const char* JacobianMethodName(JacobianMethod method);
std::optional<JacobianMethod> JacobianMethodFromName(const std::string& name);

struct CalibrationOptions {
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 3.0;  // [-] > 0; a, in sigmas: normalized residuals beyond it are down-weighted
  int max_iterations = 50;  // [-] >= 1; Ceres trust-region (Levenberg-Marquardt) iterations
  // [-] >= 0 (0 = off); stop when the Gauss-Newton step from the current estimate to the minimum of the
  // linearized problem is shorter than this many standard errors (its Mahalanobis length
  // sqrt(2 decrement / s^2), decrement = 1/2 |J dx|^2). The integrator noise makes the cost rough at the level
  // of ~0.1-0.2 standard errors, where Ceres' relative tolerances would keep rejecting noise-sized steps.
  double standard_error_tolerance = 0.1;
  double function_tolerance = 1e-8;   // [-] > 0; Ceres: stop when the relative cost decrease falls below it
  double parameter_tolerance = 1e-6;  // [-] > 0; Ceres: stop when the step is below it relative to |u|
  double gradient_tolerance = 1e-10;  // [-] > 0; Ceres: max-norm of the projected gradient
  // [-] (0, 0.5]; central-difference step in fitted coordinates (0.05: 5 % of the value when log-scaled, 5 % of
  // |initial| otherwise; one-sided at a bound or when one side fails to simulate). Far larger than the
  // usual sqrt(eps): the simulation is smooth in the parameters only down to the integrator tolerance, and the
  // difference quotient of that noise falls as 1/step. Measured on a 30 ms axial bounce at rtol 1e-6: a
  // parameter without effect (tdb.balls.radial_damping) shows a spurious sensitivity that caps its relative
  // standard error at ~100 % with a step of 0.01 (on the edge of the identifiability limit) and ~450 % with 0.05.
  double difference_step = 0.05;
  // the Jacobian of the model parameters' columns (the offsets' are analytic either way)
  JacobianMethod jacobian = JacobianMethod::kCentralDifferences;
  // [-] [0, 1e-2]; CVODES relative tolerance for every simulation of the fit; 0 = each drop's own
  // SimulationOptions. Measured on a 45 ms axial bounce: at 1e-4 (the simulator's default) neighbouring
  // parameter values differ by integrator noise of ~200 N rms in axial_force, far more than the whole effect
  // of a 1 % change of kappa (1.35 N rms); at 1e-6 the noise is ~0.1 N rms, and a drop costs 2.5-4x more
  // (45 ms: 0.06-0.08 s, 1 s: 0.33 s on this machine).
  double relative_tolerance = 1e-6;
  int threads = 0;  // [-] >= 0; simulations run at once; 0 = std::thread::hardware_concurrency()
  // [-] (0, 1); Ceres Covariance (DENSE_SVD) rank test: the covariance is rank-deficient when
  // sigma_min^2 / sigma_max^2 of the Jacobian in fitted coordinates is below it. 1e-8 (sigma ratio 1e-4): the
  // integrator noise in the differences keeps an exact null direction at a sigma ratio of ~1e-6 to 1e-5
  // (measured: two parameters entering as a product), so a smaller limit could miss one.
  double min_reciprocal_condition_number = 1e-8;
  double correlation_limit = 0.95;  // [-] (0, 1); a larger |correlation| is reported as not identifiable
  // [-] > 0; a parameter whose relative standard error (of ln(value) when log-scaled, else SE / |value|)
  // exceeds it is reported as not identifiable: the data cannot tell it from zero or a factor e
  double max_relative_standard_error = 1.0;
  // called after every Ceres iteration (from the solver's thread; iteration 0 is the initial point), e.g. for a
  // progress line; empty: none. Not part of the result: the same record lands in CalibrationResult::history.
  std::function<void(const IterationRecord&)> on_iteration;
  // [-] >= 0; profile likelihood (profile.h): points per side of each parameter's profile, 0 = no profiles.
  // Each point is a re-optimization of the other parameters (a few iterations of 2 p + 1 simulations per drop),
  // so 6 points cost about as much as the fit once per parameter and side; the library's default is off.
  int profile_points = 0;
  int profile_max_iterations = 10;  // [-] >= 1; Ceres iterations per profile point (warm-started)
  // ---- multi-start (calibration/multistart.h) ----
  // [-] 1..64; fits from this many starts: the given initial values, and starts - 1 points of a seeded Latin
  // hypercube (maximin of a few) inside the bounds in fitted coordinates; run at once, sharing `threads`. Their
  // end points are clustered, and minima the data cannot tell from the best (delta chi^2 < 3.84) are reported.
  // 1 = the given start only (the library's default; a study's is calibrate.multistart).
  int starts = 1;
  std::uint32_t multistart_seed = 1;  // seed of the design's std::mt19937
  // called as each start's fit ends (from the fits' threads, one call at a time); empty: none. With starts > 1,
  // on_iteration follows the fit from the given start only.
  std::function<void(const StartOutcome&)> on_start;
  // Bayesian posterior by MCMC (posterior.h), off by default (steps = 0): walkers x steps simulations per drop
  PosteriorOptions posterior;
  bool IsValid(std::string* why) const;
};

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_PROBLEM_H_
