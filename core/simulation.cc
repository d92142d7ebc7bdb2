// The one file that talks to SUNDIALS: CVODES (BDF, Newton, dense linear solver) over TouchdownModel, with
// root functions at contact onset, separation and clip (docs/MODEL.md §7) and at the drop's end conditions (§14),
// re-initialization at each event, the dissipated work as CVODES quadratures (docs/MODEL.md §6), the multiscale
// speed-up of a long drop (§14.3), and output on a fixed grid by dense output (CVodeGetDky).
#include "core/simulation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/bearing_capacity.h"
#include "core/drop_recorder.h"
#include "core/drop_summary.h"
#include "core/multiscale.h"
#include "core/serial_vector_ops.h"
#include "core/cvodes_common.h"
#include "core/touchdown_model.h"

namespace tdb {
namespace {

// What the CVODES callbacks see. No exception may cross a C callback: they are stored and the callback
// returns -1 (fatal), then rethrown as a failed status after CVode returns.
// The roots of the drop's end conditions, after the model's (TouchdownModel::RootFunctions): all watched falling.
enum EndRootIndex : int {
  kRootStandstill = kRootSize,  // |omega_r| - standstill_speed
  kRootEndSpeed,                // |omega_r| - end_speed (until: speed)
  kRootLubricantLimit,          // lubricant_max_temperature - the hottest ring or ball node
  kRootRunaway,                 // runaway_temperature - the hottest ring or ball node
  kAllRoots
};

struct CallbackData {
  const TouchdownModel* model = nullptr;
  ContactModes modes;
  NewtonSystem newton;
  std::string solver_messages;
  std::exception_ptr error;
  // the speed-up k of the slow states (docs/MODEL.md §14.3): their rates, and the dissipation's, are multiplied by it
  double speedup = 1;
  // thresholds of the end roots (NaN: silent), temperatures as rises above ambient [K]
  double standstill_speed = kNotApplicable, end_speed = kNotApplicable;
  double lubricant_rise = kNotApplicable, runaway_rise = kNotApplicable;
};

// The slow states whose rates the speed-up multiplies: the rotor spin and the temperatures.
void SpeedUpSlowRates(double speedup, double* ydot) {
  if (speedup == 1) return;
  ydot[kOmegaR] *= speedup;
  for (int node = 0; node < kThermalNodes; ++node) ydot[kFirstTemperature + node] *= speedup;
}

int RightHandSide(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    data->model->Derivatives(N_VGetArrayPointer(y), data->modes, N_VGetArrayPointer(ydot), nullptr);
    SpeedUpSlowRates(data->speedup, N_VGetArrayPointer(ydot));
    // a non-finite derivative is recoverable: CVODES retries with a smaller step
    const double* d = N_VGetArrayPointer(ydot);
    for (int i = 0; i < kStateSize; ++i)
      if (!std::isfinite(d[i])) return 1;
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

// CVODES asks for the Newton matrix: evaluate J unless it may be reused (jok), then factor the reduced system.
int NewtonLinearSystem(sunrealtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix /*unused*/, sunbooleantype jok,
                       sunbooleantype* jcur, sunrealtype gamma, void* user_data, N_Vector /*tmp1*/,
                       N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    NewtonSystem& n = data->newton;
    if (!jok) {
      data->model->Jacobian(N_VGetArrayPointer(y), data->modes, n.jacobian.data());
      if (data->speedup != 1) {
        n.jacobian.row(kOmegaR) *= data->speedup;
        n.jacobian.middleRows<kThermalNodes>(kFirstTemperature) *= data->speedup;
      }
      ++n.jacobian_evaluations;
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    return n.Factor(gamma) ? 0 : 1;  // singular: recoverable, CVODES retries with a smaller step (a smaller gamma)
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

int DissipationRates(sunrealtype /*t*/, N_Vector y, N_Vector q_dot, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    ForceEvaluation forces;
    data->model->Forces(N_VGetArrayPointer(y), data->modes, &forces);
    double* q = N_VGetArrayPointer(q_dot);
    for (int k = 0; k < kDissipationSize; ++k) q[k] = data->speedup * forces.dissipation[k];
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

int Roots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    const double* state = N_VGetArrayPointer(y);
    data->model->RootFunctions(state, data->modes, g);
    auto silent_or = [](double threshold, double value) { return std::isfinite(threshold) ? value : 1.0; };
    const double speed = std::abs(state[kOmegaR]);
    g[kRootStandstill] = silent_or(data->standstill_speed, speed - data->standstill_speed);
    g[kRootEndSpeed] = silent_or(data->end_speed, speed - data->end_speed);
    const double hottest =
        std::max({state[kFirstTemperature + kNodeInnerRing], state[kFirstTemperature + kNodeBalls],
                  state[kFirstTemperature + kNodeOuterRing]});
    g[kRootLubricantLimit] = silent_or(data->lubricant_rise, data->lubricant_rise - hottest);
    g[kRootRunaway] = silent_or(data->runaway_rise, data->runaway_rise - hottest);
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

void CollectSolverMessage(int error_code, const char* module, const char* function, char* message,
                          void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  std::ostringstream out;
  out << module << "." << function << " (" << error_code << "): " << message;
  if (!data->solver_messages.empty()) data->solver_messages += "; ";
  data->solver_messages += out.str();
}

// Whether the step budget can suffice, judged as the run goes (a hopeless run is stopped at a tenth of the
// budget instead of at its end). Every twentieth of the budget it takes the step rate of that stretch: when the
// rest of the drop, at that rate, needs more than twice the steps left, or when contact events come at every
// other step (chatter: the gap opens and closes faster than the motion it bounds) and the rest needs more than
// the steps left, the run cannot finish. The impact phase costs more steps than what follows, so a run is
// judged only after a tenth of the budget and with the margin of 2.
class StepBudgetWatch {
 public:
  StepBudgetWatch(long budget, double duration, bool run_down)
      : budget_(budget), duration_(duration), run_down_(run_down), window_(std::max(1000L, budget / 20)), next_(window_) {}

  // "" while the budget can suffice, else why not. `remaining` [s]: how much of the drop is left at most (the time
  // limit's rest, or less when the drop ends at a speed the run-down reaches sooner).
  std::string Hopeless(long steps, long events, double t, double remaining) {
    if (steps < next_) return "";
    const long window_steps = steps - window_start_steps_;
    const long window_events = events - window_start_events_;
    const double window_time = t - window_start_time_;
    window_start_steps_ = steps, window_start_events_ = events, window_start_time_ = t;
    next_ = steps + window_;
    if (steps < budget_ / 10 || !(window_time > 0) || t >= duration_) return "";
    const double rate = window_steps / window_time;  // [steps/s]
    const double needed = rate * std::min(duration_ - t, remaining);
    const double left = static_cast<double>(budget_ - steps);
    const bool chatter = 2 * window_events >= window_steps;
    if (needed <= 2 * left && !(chatter && needed > left)) return "";
    // a run-down's step rate falls as its whirl turns steady and the speed-up grows: only chatter is judged early
    // (a 2 h run-down judged at 5300 s on its rate then needed 1.5 million steps, not the 10 million foreseen)
    if (run_down_ && !chatter) return "";
    std::ostringstream out;
    out.precision(3);
    out << "the step budget cannot suffice: at t = " << t << " s of " << duration_ << " s the integrator takes "
        << rate << " steps per simulated second";
    if (chatter) out << " with a contact event every " << window_steps / std::max(1L, window_events) << " steps (chatter)";
    out << ", so the rest of the drop needs about " << needed << " steps against the " << left
        << " left of simulation.max_steps = " << budget_;
    if (run_down_)
      out << " (a long run-down: raise simulation.max_steps, or simulation.multiscale_tolerance to let the slow "
             "states be sped up more)";
    else
      out << " (a stiffness, friction or support value far outside its usual range makes the drop this stiff)";
    return out.str();
  }

 private:
  long budget_;
  double duration_;
  bool run_down_;  // the drop ends at a speed, not at its duration
  long window_;
  long next_;
  long window_start_steps_ = 0, window_start_events_ = 0;
  double window_start_time_ = 0;
};


std::string Format(double value, int precision = 4) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

// The name of the hottest of the rings and balls at a state.
const char* HottestBearingNode(const double* y) {
  int hottest = kNodeInnerRing;
  for (int node : {kNodeBalls, kNodeOuterRing})
    if (y[kFirstTemperature + node] > y[kFirstTemperature + hottest]) hottest = node;
  return ThermalNodeName(hottest);
}

}  // namespace

const char* DropEndName(DropEnd end) {
  switch (end) {
    case DropEnd::kTimeLimit:
      return "time_limit";
    case DropEnd::kStandstill:
      return "standstill";
    case DropEnd::kEndSpeed:
      return "end_speed";
    case DropEnd::kThermalRunaway:
      return "thermal_runaway";
  }
  return "unknown";
}

const char* SimulationStatusName(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kOk:
      return "ok";
    case SimulationStatus::kInvalidInput:
      return "invalid_input";
    case SimulationStatus::kIntegratorFailure:
      return "integrator_failure";
    case SimulationStatus::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}


SimulationResult Simulate(const ModelParameters& unresolved, const SimulationOptions& options,
                          const std::atomic<bool>* stop) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationResult result;
  const ModelParameters parameters = ResolveDerivedDefaults(unresolved);
  auto problem = FindProblem(parameters);
  if (!problem) problem = FindProblem(options);
  if (!problem) problem = FindRunProblem(parameters, options);
  if (problem) {
    result.status = SimulationStatus::kInvalidInput;
    result.message = problem->key + ": " + problem->message;
    return result;
  }

  const TouchdownModel model(parameters);
  CallbackData data;
  data.model = &model;
  State y0 = model.InitialState();
  data.modes = model.ModesAt(y0.data());
  const ThermalParameters& thermal = parameters.thermal;
  data.standstill_speed = options.standstill_speed;
  if (options.until == RunUntil::kSpeed) data.end_speed = *options.end_speed;
  if (thermal.enabled) {
    data.lubricant_rise = thermal.lubricant_max_temperature - thermal.ambient_temperature;
    data.runaway_rise = thermal.runaway_temperature - thermal.ambient_temperature;
  }

  // docs/MODEL.md §14.3: the multiscale integration for long drops; a drop of at most 2 s to its duration is the
  // impact phase alone, integrated in full by default
  const bool multiscale = options.integration == TimeIntegration::kMultiscale ||
                          (options.integration == TimeIntegration::kAuto &&
                           (options.until != RunUntil::kDuration || options.duration > 2.0));

  // energy reference of the audit: what the drop brings in (spin and fall height), never zero
  const RotorParameters& rotor = parameters.rotor;
  const double energy_reference =
      0.5 * rotor.polar_inertia * rotor.drop_speed * rotor.drop_speed +
      rotor.mass * std::max(parameters.environment.gravity, 1.0) * parameters.tdb.axial_clearance;
  const double dt = options.output_interval;
  RecorderSettings recorder_settings;
  recorder_settings.energy_reference = energy_reference;
  recorder_settings.multiscale_channels = multiscale;
  // a drop no longer than its full-resolution impact phase is written sample by sample, as it always was
  recorder_settings.decimate = options.duration > options.full_resolution_time;
  recorder_settings.envelope_interval =
      std::max(dt, options.envelope_interval.value_or(options.duration / 5000.0));
  recorder_settings.tail_samples = static_cast<std::size_t>(std::clamp(std::lround(0.2 / dt), 100L, 20000L));
  // full resolution: the impact phase and the tail, and at most 20 000 rows around transitions (about 18 MB; a
  // whirl flickering between whip and synchronous near the limit speed makes many)
  recorder_settings.max_full_resolution_rows = static_cast<std::size_t>(
      std::min(2e6, options.full_resolution_time / dt + 2.0 * recorder_settings.tail_samples + 20000.0));
  recorder_settings.expected_rows = static_cast<std::size_t>(
      recorder_settings.decimate
          ? std::min(2e6, options.full_resolution_time / dt + 5000.0 + 2.0 * recorder_settings.tail_samples)
          : std::min(2e6, options.duration / dt + 2.0));
  const double initial_energy = model.MechanicalEnergy(y0.data(), data.modes);
  DropRecorder recorder(model, recorder_settings);
  AuditSegment audit;
  audit.energy = initial_energy;
  audit.slow_energy = SlowEnergy(parameters, y0.data());
  PeakTracker peaks;
  DropMetrics& metrics = result.metrics;

  CvodesSession s;
  const double rtol = options.relative_tolerance;
  s.y_ = N_VNew_Serial(kStateSize, s.context_);
  s.scratch_ = N_VNew_Serial(kStateSize, s.context_);
  s.atol_ = N_VNew_Serial(kStateSize, s.context_);
  s.q_ = N_VNew_Serial(kDissipationSize, s.context_);
  s.scratch_q_ = N_VNew_Serial(kDissipationSize, s.context_);
  // compiled vector operations (core/serial_vector_ops.h): CVODES clones these, the tolerance vector included
  for (N_Vector v : {s.y_, s.scratch_, s.atol_, s.q_, s.scratch_q_}) UseCompiledSerialVectorOps(v);
  std::copy(y0.data(), y0.data() + kStateSize, N_VGetArrayPointer(s.y_));
  const State scales = model.StateScales();
  for (int i = 0; i < kStateSize; ++i) NV_Ith_S(s.atol_, i) = rtol * scales[i];
  N_VConst(0.0, s.q_);

  std::string setup_error;
  auto check = [&setup_error](int flag, const char* what) {
    if (flag < 0 && setup_error.empty()) setup_error = std::string(what) + " failed (" + std::to_string(flag) + ")";
  };
  s.memory_ = CVodeCreate(CV_BDF, s.context_);
  check(CVodeSetErrHandlerFn(s.memory_, CollectSolverMessage, &data), "CVodeSetErrHandlerFn");
  // the structured Newton solve and docs/MODEL.md §7's settings: BDF order <= 2, a fresh Jacobian every few steps
  InitDropIntegrator(s.memory_, s.context_, RightHandSide, &data, s.y_, rtol, s.atol_, &data.newton, NewtonLinearSystem,
                     options, &s.matrix_, &s.solver_, check);
  check(CVodeRootInit(s.memory_, kAllRoots, Roots), "CVodeRootInit");
  {
    int directions[kAllRoots];
    for (int k = 0; k < kAllRoots; ++k) directions[k] = k < kRootSize ? 0 : -1;
    check(CVodeSetRootDirection(s.memory_, directions), "CVodeSetRootDirection");
  }
  check(CVodeQuadInit(s.memory_, DissipationRates, s.q_), "CVodeQuadInit");
  if (!setup_error.empty()) {
    result.status = SimulationStatus::kIntegratorFailure;
    result.message = "integrator set-up: " + setup_error + (data.solver_messages.empty() ? "" : ": " + data.solver_messages);
    return result;
  }

  // Fast time tau is CVODES' time; real time t = segment_real + k (tau - segment_tau) within a stretch of
  // constant speed-up k (at k = 1 throughout, tau = t). The output grid tau_n = n dt, the last point exactly at
  // the stop time (the duration in real time).
  double segment_tau = 0, segment_real = 0, tau_stop = options.duration;
  auto real_time = [&](double tau) { return segment_real + data.speedup * (tau - segment_tau); };
  auto grid_tau = [&](long n) { return tau_stop - n * dt < 0.5 * dt ? tau_stop : n * dt; };

  // averaging windows and the speed-up controller (docs/MODEL.md §14.3)
  SpeedupSettings speedup_settings;
  speedup_settings.tolerance = options.multiscale_tolerance;
  speedup_settings.max_speedup = multiscale ? options.max_speedup : 1.0;
  speedup_settings.reference_load = rotor.mass * std::max(parameters.environment.gravity, 1.0);
  speedup_settings.radial_clearance = parameters.tdb.radial_clearance;
  speedup_settings.reference_speed = 0.1 * std::abs(rotor.drop_speed);
  SpeedupController controller(speedup_settings);
  WindowAccumulator window;
  double window_tau = 0, window_real = 0, window_length = AveragingWindow(rotor.drop_speed);
  double window_speed = y0[kOmegaR], previous_window_speed = y0[kOmegaR], window_thermal_load = 0;
  const int thermal_load_channel = thermal.enabled ? kChannelCount + kThermalNodes : -1;
  int whirl_state = -1;
  double deceleration = 0;  // [rad/s^2] of the rotor over the last window, real time
  double transition_until = -1;  // [s] real time to which a transition's windows stay at full resolution
  int transition_windows = 0;
  double pending_speedup = 1;
  constexpr int kMaxTransitionWindows = 20;
  constexpr double kTransitionSpan = 0.2;  // [s] real time kept at full resolution before and after a transition
  result.windows.push_back(TimeWindow{0.0, std::min(options.full_resolution_time, options.duration), "impact phase"});

  recorder.Sample(0.0, N_VGetArrayPointer(s.y_), N_VGetArrayPointer(s.q_), data.modes, audit, whirl_state);
  if (thermal_load_channel >= 0) window_thermal_load = recorder.last()[thermal_load_channel];
  long next_output = 1;

  long events = 0, steps_taken = 0;
  double tau = 0;
  bool ended = false;
  const double residual_limit = EnergyResidualLimit(options);
  StepBudgetWatch budget(options.max_steps, options.duration, options.until != RunUntil::kDuration);

  // one finished averaging window: the controller's judgement, the transitions, the output's resolution
  auto finish_window = [&](double tau_now) {
    const std::vector<double>& last = recorder.last();
    WindowSummary summary;
    summary.real_start_s = window_real;
    summary.real_end_s = real_time(tau_now);
    summary.fast_duration_s = tau_now - window_tau;
    summary.speedup = data.speedup;
    summary.rotor_speed_start = window_speed;
    summary.rotor_speed_end = last[kChRotorSpeed];
    summary.thermal_load_start = window_thermal_load;
    summary.thermal_load_end = thermal_load_channel >= 0 ? last[thermal_load_channel] : 0.0;
    summary.bearing_load = last[kChBearingLoad];
    summary.mean_radial_force = window.mean_radial_force();
    summary.mean_orbit_radius = window.mean_orbit_radius();
    summary.contact_fraction = window.contact_fraction();
    const double whirl_speed = window.WhirlSpeed(summary.fast_duration_s);
    const double mean_speed = window.mean_rotor_speed();
    summary.whirl_ratio = mean_speed != 0 ? whirl_speed / mean_speed : kNotApplicable;
    summary.state = ClassifyWhirl(summary.contact_fraction, summary.whirl_ratio, whirl_speed < 0 ? -1.0 : 1.0);
    const std::optional<WhirlState> before = controller.state();
    pending_speedup = controller.Next(summary);
    if (summary.real_end_s > summary.real_start_s)
      deceleration = (summary.rotor_speed_start - summary.rotor_speed_end) / (summary.real_end_s - summary.real_start_s);
    if (controller.state()) whirl_state = static_cast<int>(*controller.state());
    // a change of the whirl state is a transition: it is kept at full resolution around it (a whirl that only
    // lost its steadiness for a while sets the speed-up back, see SpeedupController, but is no transition)
    if (controller.state_changed()) {
      const double when = controller.state_change_time_s();
      WhirlTransition transition;
      transition.time_s = when;
      transition.rotor_speed_rad_s = previous_window_speed;  // at the start of the first window of the new state
      transition.from = *before;
      transition.to = *controller.state();
      result.transitions.push_back(transition);
      const bool from_whip = transition.from == WhirlState::kBackwardWhirl ||
                             transition.from == WhirlState::kSubsynchronousWhip;
      if (from_whip && transition.to == WhirlState::kSynchronousWhirl &&
          !std::isfinite(metrics.whip_to_synchronous_time_s)) {
        metrics.whip_to_synchronous_time_s = when;
        metrics.whip_to_synchronous_speed_rad_s = transition.rotor_speed_rad_s;
      }
      if (transition_windows < kMaxTransitionWindows && when > options.full_resolution_time) {
        ++transition_windows;
        recorder.KeepFullResolutionSince(when - kTransitionSpan);
        transition_until = summary.real_end_s + kTransitionSpan;
        result.windows.push_back(TimeWindow{when - kTransitionSpan, transition_until,
                                            std::string(WhirlStateName(transition.from)) + " -> " +
                                                WhirlStateName(transition.to)});
      }
    }
    const bool full = summary.real_start_s < options.full_resolution_time || summary.real_end_s <= transition_until;
    if (full && !result.windows.empty() && result.windows.back().what != "impact phase" &&
        summary.real_end_s > result.windows.back().end_s && summary.real_start_s <= result.windows.back().end_s)
      result.windows.back().end_s = summary.real_end_s;
    recorder.EndWindow(full);
    window.Reset();
    window_tau = tau_now;
    window_real = summary.real_end_s;
    previous_window_speed = summary.rotor_speed_start;
    window_speed = summary.rotor_speed_end;
    window_thermal_load = summary.thermal_load_end;
    window_length = AveragingWindow(window_speed, whirl_speed);
  };

  while (!ended && real_time(tau) < options.duration) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      result.status = SimulationStatus::kInterrupted;
      std::ostringstream out;
      out << "interrupted at t = " << real_time(tau) << " s of " << options.duration << " s";
      result.message = out.str();
      break;
    }
    // the step budget is for the whole run (CVodeSetMaxNumSteps counts within one CVode call only)
    if (steps_taken++ >= options.max_steps) {
      result.status = SimulationStatus::kIntegratorFailure;
      std::ostringstream out;
      out << "step budget simulation.max_steps = " << options.max_steps << " used up at t = " << real_time(tau)
          << " s";
      result.message = out.str();
      break;
    }
    const int flag = CVode(s.memory_, tau_stop, s.y_, &tau, CV_ONE_STEP);
    if (flag < 0) {
      result.status = SimulationStatus::kIntegratorFailure;
      std::ostringstream out;
      out << "CVODES stopped at t = " << real_time(tau) << " s: " << CVodeGetReturnFlagName(flag);
      if (data.error) {
        try {
          std::rethrow_exception(data.error);
        } catch (const std::exception& e) {
          out << ": " << e.what();
        } catch (...) {
          out << ": unknown exception in the right-hand side";
        }
      }
      if (!data.solver_messages.empty()) out << " (" << data.solver_messages << ")";
      result.message = out.str();
      break;
    }
    // dense output on the grid inside the step just taken
    std::string audit_failure;
    auto record = [&](double tk, const double* y, const double* q) {
      const double residual = recorder.Sample(real_time(tk), y, q, data.modes, audit, whirl_state);
      window.Add(y[kX], y[kY], recorder.last()[kChRadialForce], y[kOmegaR]);
      if (!(std::abs(residual) <= residual_limit)) {
        std::ostringstream out;
        out.precision(3);
        out << "the energy audit's residual reached " << residual << " at t = " << real_time(tk)
            << " s, above simulation.max_energy_residual = " << residual_limit
            << ": the integration no longer follows the equations (a contact, damping or friction value far "
               "outside its usual range makes the drop too stiff for the tolerance)";
        audit_failure = out.str();
      }
      if (tk - window_tau >= window_length) finish_window(tk);
    };
    while (grid_tau(next_output) <= tau) {
      const double tk = grid_tau(next_output);
      CVodeGetDky(s.memory_, tk, 0, s.scratch_);
      CVodeGetQuadDky(s.memory_, tk, 0, s.scratch_q_);
      ++next_output;
      record(tk, N_VGetArrayPointer(s.scratch_), N_VGetArrayPointer(s.scratch_q_));
      if (!audit_failure.empty()) break;
      if (tk >= tau_stop) break;
    }
    if (!audit_failure.empty()) {
      result.status = SimulationStatus::kIntegratorFailure;
      result.message = audit_failure;
      break;
    }
    const double t = real_time(tau);
    // what is left of a run-down at its present deceleration (the time limit's rest otherwise)
    double remaining = options.duration - t;
    if (options.until != RunUntil::kDuration && deceleration > 0) {
      const double end_speed = options.until == RunUntil::kSpeed ? *options.end_speed : options.standstill_speed;
      remaining = std::min(remaining, std::max(0.0, std::abs(N_VGetArrayPointer(s.y_)[kOmegaR]) - end_speed) /
                                          deceleration);
    }
    if (const std::string hopeless = budget.Hopeless(steps_taken, events, t, remaining); !hopeless.empty()) {
      result.status = SimulationStatus::kIntegratorFailure;
      result.message = hopeless;
      break;
    }
    peaks.Update(model, t, N_VGetArrayPointer(s.y_), data.modes);

    bool reinitialize = false;
    if (flag == CV_ROOT_RETURN) {
      int found[kAllRoots] = {0};
      CVodeGetRootInfo(s.memory_, found);
      const double* y = N_VGetArrayPointer(s.y_);
      bool mode_root = false;
      for (int k = 0; k < kRootSize; ++k) mode_root = mode_root || found[k] != 0;
      if (mode_root) ++events;
      data.modes = ModesAfterRoots(data.modes, found, y);
      if (found[kRootAxialGap] > 0 && !std::isfinite(metrics.first_axial_impact_s)) metrics.first_axial_impact_s = t;
      reinitialize = mode_root;
      // the end conditions (docs/MODEL.md §14): each root fires once, then falls silent
      if (found[kRootStandstill] != 0) {
        metrics.time_to_standstill_s = t;
        data.standstill_speed = kNotApplicable;
        if (options.until == RunUntil::kStandstill) {
          result.end = DropEnd::kStandstill;
          result.end_description = "standstill (" + Format(options.standstill_speed / kRpm) + " r/min) at " +
                                   Format(t) + " s";
          ended = true;
        }
      }
      if (found[kRootEndSpeed] != 0) {
        data.end_speed = kNotApplicable;
        result.end = DropEnd::kEndSpeed;
        result.end_description = "rotor speed down to " + Format(*options.end_speed / kRpm) + " r/min at " +
                                 Format(t) + " s";
        ended = true;
      }
      const char* const hottest_node = HottestBearingNode(y);
      if (found[kRootLubricantLimit] != 0) {
        data.lubricant_rise = kNotApplicable;
        if (!std::isfinite(result.valid_until_s)) {
          result.valid_until_s = t;
          result.validity_limit = std::string("thermal.lubricant_max_temperature = ") +
                                  Format(thermal.lubricant_max_temperature - 273.15) + " degC (" + hottest_node +
                                  ")";
        }
      }
      if (found[kRootRunaway] != 0) {
        data.runaway_rise = kNotApplicable;
        if (!std::isfinite(result.valid_until_s)) {
          result.valid_until_s = t;
          result.validity_limit = std::string("thermal.runaway_temperature = ") +
                                  Format(thermal.runaway_temperature - 273.15) + " degC (" + hottest_node + ")";
        }
        metrics.thermal_runaway = true;
        metrics.thermal_runaway_time_s = t;
        if (options.at_runaway == AtRunaway::kSeize) {
          result.end = DropEnd::kThermalRunaway;
          result.end_description = std::string("thermal runaway: the ") + hottest_node + " reached " +
                                   Format(thermal.runaway_temperature - 273.15) + " degC (thermal.runaway_temperature) at " +
                                   Format(t) + " s; the bearing is taken as seized";
          ended = true;
        }
      }
      // the drop ends at the root: its last sample there
      if (ended && recorder.last()[kChT] < t) record(tau, y, [&] {
        double tq = tau;
        CVodeGetQuad(s.memory_, &tq, s.q_);
        return N_VGetArrayPointer(s.q_);
      }());
    }
    if (ended) break;
    // a new speed-up from the last window: a new stretch of constant k (kept when it changes by less than 25 %)
    const bool new_speedup =
        pending_speedup != data.speedup &&
        (pending_speedup < data.speedup || pending_speedup > 1.25 * data.speedup || pending_speedup == 1.0);
    if (reinitialize || new_speedup) {
      AddSolverCounters(s.memory_, &metrics.solver);
      double tq = tau;
      CVodeGetQuad(s.memory_, &tq, s.q_);
      if (new_speedup) {
        const double* y = N_VGetArrayPointer(s.y_);
        const double* q = N_VGetArrayPointer(s.q_);
        double work = 0;
        for (int k = 0; k < kDissipationSize; ++k) work += q[k];
        const double energy = model.MechanicalEnergy(y, data.modes);
        const double k_old = data.speedup;
        audit.offset += ((energy - audit.energy) - (1.0 - 1.0 / k_old) * (SlowEnergy(parameters, y) - audit.slow_energy) +
                         (work - audit.work) / k_old) /
                        energy_reference;
        audit.energy = energy;
        audit.slow_energy = SlowEnergy(parameters, y);
        audit.work = work;
        audit.speedup = pending_speedup;
        segment_real = real_time(tau);
        segment_tau = tau;
        data.speedup = pending_speedup;
        metrics.max_speedup = std::max(metrics.max_speedup, data.speedup);
        tau_stop = segment_tau + (options.duration - segment_real) / data.speedup;
        // the grid continues from here in fast time
        next_output = static_cast<long>(std::floor(tau / dt + 1e-9)) + 1;
      }
      // restart the BDF history at the kink (the clip roots need nothing else), keeping the work done
      CVodeReInit(s.memory_, tau, s.y_);
      CVodeQuadReInit(s.memory_, s.q_);
      CVodeSetStopTime(s.memory_, tau_stop);
    }
  }
  double tq = tau;
  CVodeGetQuad(s.memory_, &tq, s.q_);  // the work up to the last step
  AddSolverCounters(s.memory_, &metrics.solver);
  if (result.ok() && !ended) {
    result.end = DropEnd::kTimeLimit;
    result.end_description = "time limit simulation.duration = " + Format(options.duration) + " s";
  }


  CompleteDropMetrics(parameters, model, options, peaks, N_VGetArrayPointer(s.q_), recorder, &result);

  SolverStatistics& stats = metrics.solver;
  stats.jacobian_evaluations = data.newton.jacobian_evaluations;
  stats.events = events;
  stats.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

std::string SimulationResult::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  const DropMetrics& m = metrics;
  out << "status: " << SimulationStatusName(status);
  if (!message.empty()) out << " (" << message << ")";
  out << "\n";
  out << "first axial impact: " << m.first_axial_impact_s * 1e3 << " ms; peak axial force: "
      << m.peak_axial_force_N / 1e3 << " kN at " << m.peak_axial_force_time_s * 1e3 << " ms\n";
  out << "peak radial force: " << m.peak_radial_force_N / 1e3 << " kN at " << m.peak_radial_force_time_s * 1e3
      << " ms; settled radial force: " << m.settled_radial_force_N / 1e3 << " kN\n";
  out << "whirl: " << WhirlStateName(m.whirl_state) << ", " << m.whirl_speed_rad_s << " rad/s = "
      << m.whirl_speed_rad_s / kRpm << " r/min (ratio " << m.whirl_ratio << "), orbit radius "
      << m.orbit_radius_m * 1e3 << " mm; largest excursion " << m.peak_excursion_m * 1e3 << " mm\n";
  out << "ring spin-up: " << m.ring_spinup_time_s * 1e3 << " ms; peak contact stress: "
      << m.peak_contact_stress_Pa / 1e6 << " MPa\n";
  out << "dissipated: " << m.dissipated_energy.Total() << " J; energy residual: " << m.energy_residual << "\n";
  if (std::isfinite(m.max_temperature_K[kNodeInnerRing])) {
    out << "temperature rise [K]:";
    for (int node = 0; node < kThermalNodes; ++node)
      out << " " << ThermalNodeName(node) << " " << m.temperature_rise_K[node];
    out << "; inner-ring heating " << m.inner_ring_heating_rate_K_per_s << " K/s; F_th peak "
        << m.peak_thermal_load_N / 1e3 << " kN" << (m.thermal_runaway ? "; THERMAL RUNAWAY" : "") << "\n";
  }
  out << "solver: " << m.solver.steps << " steps, " << m.solver.rhs_evaluations << " rhs, "
      << m.solver.events << " events, " << m.solver.wall_time_s << " s wall";
  return out.str();
}

}  // namespace tdb
