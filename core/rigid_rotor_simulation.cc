#include "core/rigid_rotor_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <exception>
#include <memory>
#include <sstream>
#include <vector>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "core/cvodes_common.h"
#include "core/drop_recorder.h"
#include "core/drop_summary.h"
#include "core/small_lu.h"

namespace tdb {
namespace {

constexpr int kQuadratures = kPlanes * kDissipationSize;  // each plane's dissipated work, upper plane first

// The Newton system of BDF, M = I - gamma J, solved through its structure as the single-plane drop's
// (core/cvodes_common.h): with the positions q (the rotor's 6, each plane's 6 ring positions) whose rates are
// states, q' = P v, eliminating dq leaves (I - gamma B - gamma^2 A P) dv = r_v + gamma A r_q over the 20 rates
// (the rotor's 6, each plane's 7 with the ring spin), and the 10 temperatures their own block (the Jacobian leaves
// out the weak couplings between heat and mechanics). Two LUs of 20 and 10 instead of the dense 48 x 48 (which
// took 60 % of a drop's time).
constexpr int kRigidPositions = 6 + kPlanes * 6;
constexpr int kRigidRates = 6 + kPlanes * 7;
constexpr int kRigidTemperatures = kPlanes * kThermalNodes;
static_assert(kRigidPositions + kRigidRates + kRigidTemperatures == kRigidStateSize, "every state in one block");

struct RigidStructure {
  std::array<int, kRigidPositions> position{};     // state index of each position
  std::array<int, kRigidPositions> rate_of{};      // index into the rates of its rate
  std::array<int, kRigidRates> rate{};             // state index of each rate
  std::array<int, kRigidTemperatures> temperature{};
  RigidStructure() {
    const int rotor_positions[] = {kRigidX, kRigidY, kRigidTiltX, kRigidTiltY, kRigidZ, kRigidTheta};
    const int rotor_rates[] = {kRigidVx, kRigidVy, kRigidTiltRateX, kRigidTiltRateY, kRigidVz, kRigidOmega};
    for (int i = 0; i < 6; ++i) position[i] = rotor_positions[i], rate[i] = rotor_rates[i], rate_of[i] = i;
    for (int k = 0; k < kPlanes; ++k) {
      const int block = kRigidRotorStates + k * kPlaneStateSize;  // kPlaneStates: 6 positions, 7 rates, 5 nodes
      for (int j = 0; j < 6; ++j) {
        position[6 + 6 * k + j] = block + j;
        rate_of[6 + 6 * k + j] = 6 + 7 * k + (j <= 2 ? j : j + 1);  // the ring spin sits after the inner ring's
      }
      for (int j = 0; j < 7; ++j) rate[6 + 7 * k + j] = block + 6 + j;
      for (int j = 0; j < kThermalNodes; ++j) temperature[kThermalNodes * k + j] = block + 13 + j;
    }
  }
};

struct RigidNewtonSystem {
  RigidStructure structure;
  Eigen::Matrix<double, kRigidStateSize, kRigidStateSize> jacobian;
  SmallLu<kRigidRates> lu;
  SmallLu<kRigidTemperatures> thermal_lu;
  double gamma = 0;
  long jacobian_evaluations = 0;

  bool Factor(double new_gamma) {
    const RigidStructure& st = structure;
    Eigen::Matrix<double, kRigidRates, kRigidRates> reduced;
    for (int i = 0; i < kRigidRates; ++i)
      for (int j = 0; j < kRigidRates; ++j)
        reduced(i, j) = (i == j ? 1.0 : 0.0) - new_gamma * jacobian(st.rate[i], st.rate[j]);
    for (int i = 0; i < kRigidRates; ++i)
      for (int p = 0; p < kRigidPositions; ++p)
        reduced(i, st.rate_of[p]) -= new_gamma * new_gamma * jacobian(st.rate[i], st.position[p]);
    Eigen::Matrix<double, kRigidTemperatures, kRigidTemperatures> thermal;
    for (int i = 0; i < kRigidTemperatures; ++i)
      for (int j = 0; j < kRigidTemperatures; ++j)
        thermal(i, j) = (i == j ? 1.0 : 0.0) - new_gamma * jacobian(st.temperature[i], st.temperature[j]);
    gamma = new_gamma;
    return lu.Compute(reduced) && thermal_lu.Compute(thermal);
  }

  void Solve(const double* rhs, double* out) const {
    const RigidStructure& st = structure;
    std::array<double, kRigidRates> dv;
    for (int i = 0; i < kRigidRates; ++i) {
      double sum = 0;
      for (int p = 0; p < kRigidPositions; ++p) sum += jacobian(st.rate[i], st.position[p]) * rhs[st.position[p]];
      dv[i] = rhs[st.rate[i]] + gamma * sum;
    }
    lu.SolveInPlace(dv.data());
    for (int p = 0; p < kRigidPositions; ++p) out[st.position[p]] = rhs[st.position[p]] + gamma * dv[st.rate_of[p]];
    for (int i = 0; i < kRigidRates; ++i) out[st.rate[i]] = dv[i];
    std::array<double, kRigidTemperatures> dt;
    for (int i = 0; i < kRigidTemperatures; ++i) dt[i] = rhs[st.temperature[i]];
    thermal_lu.SolveInPlace(dt.data());
    for (int i = 0; i < kRigidTemperatures; ++i) out[st.temperature[i]] = dt[i];
  }
};

SUNLinearSolver_Type RigidSolverType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID RigidSolverId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int RigidSolverSetup(SUNLinearSolver, SUNMatrix) { return SUNLS_SUCCESS; }
int RigidSolverSolve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  static_cast<const RigidNewtonSystem*>(solver->content)->Solve(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
  return SUNLS_SUCCESS;
}
int RigidSolverFree(SUNLinearSolver solver) {
  solver->content = nullptr;  // the system belongs to the caller
  SUNLinSolFreeEmpty(solver);
  return SUNLS_SUCCESS;
}

struct RigidCallbackData {
  const RigidRotorModel* model = nullptr;
  RigidContactModes modes;
  RigidNewtonSystem newton;
  std::exception_ptr error;
};

// CVODES asks for the Newton matrix: evaluate J unless it may be reused (jok), then factor the reduced system.
int RigidLinearSystem(sunrealtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix /*unused*/, sunbooleantype jok,
                      sunbooleantype* jcur, sunrealtype gamma, void* user_data, N_Vector, N_Vector, N_Vector) {
  auto* data = static_cast<RigidCallbackData*>(user_data);
  try {
    RigidNewtonSystem& n = data->newton;
    if (!jok) {
      data->model->Jacobian(N_VGetArrayPointer(y), data->modes, n.jacobian.data());
      ++n.jacobian_evaluations;
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    return n.Factor(gamma) ? 0 : 1;  // singular: recoverable, CVODES retries with a smaller step
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

int RigidRightHandSide(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<RigidCallbackData*>(user_data);
  try {
    data->model->Derivatives(N_VGetArrayPointer(y), data->modes, N_VGetArrayPointer(ydot), nullptr);
    const double* d = N_VGetArrayPointer(ydot);
    for (int i = 0; i < kRigidStateSize; ++i)
      if (!std::isfinite(d[i])) return 1;  // recoverable: CVODES retries with a smaller step
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

int RigidDissipationRates(sunrealtype /*t*/, N_Vector y, N_Vector q_dot, void* user_data) {
  auto* data = static_cast<RigidCallbackData*>(user_data);
  try {
    data->model->Dissipation(N_VGetArrayPointer(y), data->modes, N_VGetArrayPointer(q_dot));
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

int RigidRoots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* user_data) {
  auto* data = static_cast<RigidCallbackData*>(user_data);
  try {
    data->model->RootFunctions(N_VGetArrayPointer(y), data->modes, g);
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

const char* const kRotorChannels[][2] = {
    {"t", "s"},           {"x", "m"},          {"y", "m"},           {"tilt_x", "rad"},
    {"tilt_y", "rad"},    {"tilt", "rad"},     {"tilt_rate_x", "rad/s"}, {"tilt_rate_y", "rad/s"},
    {"z", "m"},           {"rotor_speed", "rad/s"}, {"energy_residual", "-"}};

}  // namespace

const char* WhirlShapeName(WhirlShape shape) {
  switch (shape) {
    case WhirlShape::kNone: return "none";
    case WhirlShape::kCylindrical: return "cylindrical";
    case WhirlShape::kConical: return "conical";
    case WhirlShape::kMixed: return "mixed";
  }
  return "none";
}

double WhirlInPhaseIndex(const std::vector<double>& xu, const std::vector<double>& yu, const std::vector<double>& xl,
                         const std::vector<double>& yl) {
  std::complex<double> cross = 0;
  double upper = 0, lower = 0;
  for (std::size_t i = 0; i < xu.size() && i < xl.size(); ++i) {
    const std::complex<double> u(xu[i], yu[i]), l(xl[i], yl[i]);
    cross += u * std::conj(l);
    upper += std::norm(u);
    lower += std::norm(l);
  }
  return upper > 0 && lower > 0 ? cross.real() / std::sqrt(upper * lower) : kNotApplicable;
}

RigidRotorResult SimulateRigidRotor(const ModelParameters& unresolved, const SimulationOptions& options,
                                    const std::optional<RigidState>& initial, const std::atomic<bool>* stop) {
  const auto wall_start = std::chrono::steady_clock::now();
  RigidRotorResult result;
  ModelParameters resolved = ResolveDerivedDefaults(unresolved);
  resolved.rotor.configuration = RotorConfiguration::kRigidRotor;  // its checks apply
  const ModelParameters& upper = resolved;
  const ModelParameters lower = LowerBearingModel(resolved);
  std::optional<ParameterProblem> problem = FindProblem(resolved);
  if (!problem) problem = FindProblem(options);
  if (!problem && options.until != RunUntil::kDuration)
    problem = ParameterProblem{"simulation.until", "the rigid rotor runs to simulation.duration only (for now)"};
  if (!problem && options.integration == TimeIntegration::kMultiscale)
    problem = ParameterProblem{"simulation.integration", "the rigid rotor is integrated in full only (for now)"};
  if (problem) {
    result.status = SimulationStatus::kInvalidInput;
    result.message = problem->key + ": " + problem->message;
    return result;
  }

  const RigidRotorModel model(resolved);
  RigidCallbackData data;
  data.model = &model;
  const RigidState y0 = initial ? *initial : model.InitialState();
  data.modes = model.ModesAt(y0.data());

  const RotorParameters& rotor = upper.rotor;
  const double energy_reference = 0.5 * rotor.polar_inertia * rotor.drop_speed * rotor.drop_speed +
                                  rotor.mass * std::max(upper.environment.gravity, 1.0) * upper.tdb.axial_clearance;
  const double dt = options.output_interval;
  RecorderSettings recorder_settings;
  recorder_settings.energy_reference = energy_reference;
  recorder_settings.expected_rows = static_cast<std::size_t>(std::min(2e6, options.duration / dt + 2.0));
  std::array<std::unique_ptr<DropRecorder>, kPlanes> recorders;
  for (int k = 0; k < kPlanes; ++k)
    recorders[static_cast<std::size_t>(k)] = std::make_unique<DropRecorder>(model.plane(k), recorder_settings);
  std::array<PeakTracker, kPlanes> peaks;
  std::vector<std::vector<double>> rotor_rows(std::size(kRotorChannels));
  const double initial_energy = model.MechanicalEnergy(y0.data(), data.modes);

  CvodesSession s;
  const double rtol = options.relative_tolerance;
  s.y_ = N_VNew_Serial(kRigidStateSize, s.context_);
  s.scratch_ = N_VNew_Serial(kRigidStateSize, s.context_);
  s.atol_ = N_VNew_Serial(kRigidStateSize, s.context_);
  s.q_ = N_VNew_Serial(kQuadratures, s.context_);
  s.scratch_q_ = N_VNew_Serial(kQuadratures, s.context_);
  std::copy(y0.data(), y0.data() + kRigidStateSize, N_VGetArrayPointer(s.y_));
  const RigidState scales = model.StateScales();
  for (int i = 0; i < kRigidStateSize; ++i) NV_Ith_S(s.atol_, i) = rtol * scales[i];
  N_VConst(0.0, s.q_);

  std::string setup_error;
  auto check = [&setup_error](int flag, const char* what) {
    if (flag < 0 && setup_error.empty()) setup_error = std::string(what) + " failed (" + std::to_string(flag) + ")";
  };
  s.memory_ = CVodeCreate(CV_BDF, s.context_);
  check(CVodeInit(s.memory_, RigidRightHandSide, 0.0, s.y_), "CVodeInit");
  check(CVodeSetUserData(s.memory_, &data), "CVodeSetUserData");
  check(CVodeSVtolerances(s.memory_, rtol, s.atol_), "CVodeSVtolerances");
  s.matrix_ = SUNDenseMatrix(kRigidStateSize, kRigidStateSize, s.context_);  // unused; CVODES wants one
  s.solver_ = SUNLinSolNewEmpty(s.context_);
  if (s.solver_) {
    s.solver_->content = &data.newton;
    s.solver_->ops->gettype = RigidSolverType;
    s.solver_->ops->getid = RigidSolverId;
    s.solver_->ops->setup = RigidSolverSetup;
    s.solver_->ops->solve = RigidSolverSolve;
    s.solver_->ops->free = RigidSolverFree;
  }
  check(CVodeSetLinearSolver(s.memory_, s.solver_, s.matrix_), "CVodeSetLinearSolver");
  check(CVodeSetLinSysFn(s.memory_, RigidLinearSystem), "CVodeSetLinSysFn");
  SetDropIntegratorOptions(s.memory_, options, check);
  check(CVodeRootInit(s.memory_, kRigidRootSize, RigidRoots), "CVodeRootInit");
  check(CVodeQuadInit(s.memory_, RigidDissipationRates, s.q_), "CVodeQuadInit");
  if (!setup_error.empty()) {
    result.status = SimulationStatus::kIntegratorFailure;
    result.message = "integrator set-up: " + setup_error;
    return result;
  }

  std::vector<double> residuals;  // the whole rotor's audit at each output time
  auto record = [&](double t, const double* y, const double* q) {
    double work = 0;
    for (int m = 0; m < kQuadratures; ++m) work += q[m];
    const double residual = (model.MechanicalEnergy(y, data.modes) + work - initial_energy) / energy_reference;
    residuals.push_back(residual);
    result.energy_residual = std::max(result.energy_residual, std::abs(residual));
    for (int k = 0; k < kPlanes; ++k) {
      State plane_y;
      model.PlaneState(k, y, plane_y.data());
      // the plane's own audit means nothing (the rotor's energy is not a plane's): its channel is replaced by the
      // rotor's below, so no energy is computed for it
      const AuditSegment audit{};
      recorders[static_cast<std::size_t>(k)]->Sample(t, plane_y.data(), q + k * kDissipationSize,
                                                     data.modes.plane[static_cast<std::size_t>(k)], audit, -1);
    }
    const double tilt = RigidRotorModel::TiltAngle(y);
    result.max_tilt_rad = std::max(result.max_tilt_rad, tilt);
    const double row[] = {t, y[kRigidX], y[kRigidY], y[kRigidTiltX], y[kRigidTiltY], tilt, y[kRigidTiltRateX],
                          y[kRigidTiltRateY], y[kRigidZ], y[kRigidOmega], residual};
    for (std::size_t c = 0; c < rotor_rows.size(); ++c) rotor_rows[c].push_back(row[c]);
  };
  record(0.0, N_VGetArrayPointer(s.y_), N_VGetArrayPointer(s.q_));

  const double residual_limit = EnergyResidualLimit(options);
  long next_output = 1, steps_taken = 0, events = 0;
  auto grid = [&](long n) { return options.duration - n * dt < 0.5 * dt ? options.duration : n * dt; };
  double t = 0;
  while (t < options.duration) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      result.status = SimulationStatus::kInterrupted;
      result.message = "interrupted at t = " + std::to_string(t) + " s";
      break;
    }
    if (steps_taken++ >= options.max_steps) {
      result.status = SimulationStatus::kIntegratorFailure;
      result.message = "step budget simulation.max_steps = " + std::to_string(options.max_steps) +
                       " used up at t = " + std::to_string(t) + " s";
      break;
    }
    const int flag = CVode(s.memory_, options.duration, s.y_, &t, CV_ONE_STEP);
    if (flag < 0) {
      std::ostringstream out;
      out << "CVODES stopped at t = " << t << " s: " << CVodeGetReturnFlagName(flag);
      if (data.error) {
        try {
          std::rethrow_exception(data.error);
        } catch (const std::exception& e) {
          out << ": " << e.what();
        } catch (...) {
          out << ": unknown exception in the right-hand side";
        }
      }
      result.status = SimulationStatus::kIntegratorFailure;
      result.message = out.str();
      break;
    }
    bool audit_failed = false;
    while (grid(next_output) <= t) {
      const double tk = grid(next_output++);
      CVodeGetDky(s.memory_, tk, 0, s.scratch_);
      CVodeGetQuadDky(s.memory_, tk, 0, s.scratch_q_);
      record(tk, N_VGetArrayPointer(s.scratch_), N_VGetArrayPointer(s.scratch_q_));
      if (!(std::abs(residuals.back()) <= residual_limit)) {
        std::ostringstream out;
        out.precision(3);
        out << "the energy audit's residual reached " << residuals.back() << " at t = " << tk
            << " s, above simulation.max_energy_residual = " << residual_limit;
        result.status = SimulationStatus::kIntegratorFailure;
        result.message = out.str();
        audit_failed = true;
        break;
      }
      if (tk >= options.duration) break;
    }
    if (audit_failed) break;
    const double* y = N_VGetArrayPointer(s.y_);
    for (int k = 0; k < kPlanes; ++k) {
      State plane_y;
      model.PlaneState(k, y, plane_y.data());
      peaks[static_cast<std::size_t>(k)].Update(model.plane(k), t, plane_y.data(), data.modes.plane[static_cast<std::size_t>(k)]);
    }
    if (flag == CV_ROOT_RETURN) {
      int found[kRigidRootSize] = {0};
      CVodeGetRootInfo(s.memory_, found);
      bool mode_root = false;
      for (int k = 0; k < kPlanes; ++k) {
        State plane_y;
        model.PlaneState(k, y, plane_y.data());
        const int* plane_found = found + k * kRootSize;
        mode_root = mode_root || plane_found[kRootRadialGap] != 0 || plane_found[kRootAxialGap] != 0 ||
                    plane_found[kRootRadialClip] != 0 || plane_found[kRootAxialClip] != 0 ||
                    plane_found[kRootDragLaw] != 0;
        ContactModes& modes = data.modes.plane[static_cast<std::size_t>(k)];
        modes = ModesAfterRoots(modes, plane_found, plane_y.data());
        SimulationResult& plane = result.planes[static_cast<std::size_t>(k)];
        if (plane_found[kRootAxialGap] > 0 && !std::isfinite(plane.metrics.first_axial_impact_s))
          plane.metrics.first_axial_impact_s = t;
      }
      data.modes.plane[1].axial = false;
      if (mode_root) {
        ++events;
        AddSolverCounters(s.memory_, &result.solver);
        double tq = t;
        CVodeGetQuad(s.memory_, &tq, s.q_);
        CVodeReInit(s.memory_, t, s.y_);
        CVodeQuadReInit(s.memory_, s.q_);
      }
    }
  }
  double tq = t;
  CVodeGetQuad(s.memory_, &tq, s.q_);
  AddSolverCounters(s.memory_, &result.solver);
  result.end_time = rotor_rows[0].back();

  for (int k = 0; k < kPlanes; ++k) {
    SimulationResult& plane = result.planes[static_cast<std::size_t>(k)];
    plane.status = result.status;
    plane.message = result.message;
    plane.end = DropEnd::kTimeLimit;
    plane.end_description = result.ok() ? "time limit simulation.duration" : result.message;
    plane.windows.push_back(TimeWindow{0.0, options.duration, "impact phase"});
    const ModelParameters& parameters = k == 0 ? upper : lower;
    CompleteDropMetrics(parameters, model.plane(k), options, peaks[static_cast<std::size_t>(k)],
                        N_VGetArrayPointer(s.q_) + k * kDissipationSize, *recorders[static_cast<std::size_t>(k)], &plane);
    // the audit is the whole rotor's, not a plane's
    for (Channel& channel : plane.series.channels)
      if (channel.name == "energy_residual" && channel.values.size() == residuals.size()) channel.values = residuals;
    plane.metrics.energy_residual = result.energy_residual;
    plane.metrics.solver = result.solver;
  }
  for (std::size_t c = 0; c < rotor_rows.size(); ++c)
    result.rotor.channels.push_back(Channel{kRotorChannels[c][0], kRotorChannels[c][1], std::move(rotor_rows[c])});

  // the whirl's shape over the settle window, from the journals at the two planes
  const TimeSeries& su = result.planes[0].series;
  const TimeSeries& sl = result.planes[1].series;
  if (su.size() > 1 && su.size() == sl.size()) {
    const std::vector<double>& time = su.Values("t");
    const double start = time.back() - options.settle_fraction * (time.back() - time.front());
    std::size_t first = 0;
    while (first + 1 < time.size() && time[first] < start) ++first;
    auto tail = [first](const std::vector<double>& v) { return std::vector<double>(v.begin() + static_cast<long>(first), v.end()); };
    result.whirl_in_phase = WhirlInPhaseIndex(tail(su.Values("x")), tail(su.Values("y")), tail(sl.Values("x")),
                                              tail(sl.Values("y")));
    const bool touching = result.planes[0].metrics.radial_contact_fraction > 0 ||
                          result.planes[1].metrics.radial_contact_fraction > 0;
    result.whirl_shape = !touching || !std::isfinite(result.whirl_in_phase) ? WhirlShape::kNone
                         : result.whirl_in_phase > 0.5                       ? WhirlShape::kCylindrical
                         : result.whirl_in_phase < -0.5                      ? WhirlShape::kConical
                                                                             : WhirlShape::kMixed;
  }
  result.solver.events = events;
  result.solver.jacobian_evaluations = data.newton.jacobian_evaluations;
  result.solver.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (SimulationResult& plane : result.planes) plane.metrics.solver = result.solver;
  return result;
}

}  // namespace tdb
