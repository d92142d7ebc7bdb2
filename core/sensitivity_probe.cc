// The forward-sensitivity probe (core/sensitivity_probe.h): CVODES with CVodeSensInit1 (CV_STAGGERED) over
// TouchdownModel, with the jump conditions of the contact events. It shares the structured Newton solve with
// core/simulation.cc (core/cvodes_common.h) and repeats only the integrator settings and the contact roots.
#include "core/sensitivity_probe.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <sstream>

#include <Eigen/Core>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "core/channel_sensitivities.h"
#include "core/cvodes_common.h"
#include "core/metrics.h"
#include "core/serial_vector_ops.h"
#include "core/touchdown_model.h"

namespace tdb {
namespace {

struct ProbeData {
  const TouchdownModel* model = nullptr;
  std::vector<std::unique_ptr<TouchdownModel>> plus, minus;  // the models at p_j +- h_j
  std::vector<double> steps;                                 // h_j
  ContactModes modes;
  // d(impact speed)/dp_j of the last radial and axial onsets (the velocity-scaled laws read the impact speed)
  std::vector<double> d_radial_impact, d_axial_impact;
  NewtonSystem newton;
  State scales;
  double directional_step = 1e-6;
  bool central = true;  // central quotients (SensitivityProbeOptions::central_differences), else forward ones
  // df/dp_j at one state, reused by the staggered corrector's iterations at that state
  State cached_state;
  bool cache_valid = false;
  std::vector<State> parameter_rates;
  long rhs_evaluations = 0;
  std::exception_ptr error;

  ContactModes PerturbedModes(std::size_t j, double sign) const {
    ContactModes m = modes;
    m.radial_impact_speed += sign * steps[j] * d_radial_impact[j];
    m.axial_impact_speed += sign * steps[j] * d_axial_impact[j];
    return m;
  }
  State Rates(const TouchdownModel& m, const double* y, const ContactModes& with) {
    State out;
    m.Derivatives(y, with, out.data(), nullptr);
    ++rhs_evaluations;
    return out;
  }
  // Whether a state lies where the contact modes' force laws act: a penetration of an active contact > 0. A
  // difference quotient must not reach past a gap's zero inside a mode: the laws give no force there (F = 0 for
  // delta <= 0), so a central quotient across it sees a step instead of the mode's smooth law. Right after an
  // onset (delta ~ 0) that step, of size c delta' for the linear law and divided by the quotient's step, acts
  // over a time proportional to that step: an impulse of half the event's jump, whatever the step (measured:
  // the sensitivity off by the half-jump, 1.7 %, on a 50 ms linear-law drop). Such a side is replaced by the
  // state itself (a one-sided quotient).
  static bool InMode(const TouchdownModel& m, const double* x, const ContactModes& with) {
    double radial = 0, axial = 0;
    m.Penetrations(x, &radial, &axial);
    return !(with.radial && radial <= 0) && !(with.axial && axial <= 0);
  }
  // (v(+) - v(-)) / 2 step, or one-sided with v(0) = `center()` where one side leaves the mode
  template <typename Vector, typename Center>
  static Vector Quotient(const Vector& plus, bool plus_in, const Vector& minus, bool minus_in, Center&& center,
                         double step) {
    if (plus_in == minus_in) return (plus - minus) / (2 * step);
    return plus_in ? Vector((plus - center()) / step) : Vector((center() - minus) / step);
  }
  // the directional derivative of a function of the state along s, by central differences with a step of
  // directional_step state scales in the largest component of s (with `at_y`, the function's value at y, given:
  // forward differences); `modes`: the quotient stays inside them
  template <int N, typename Function>
  Eigen::Matrix<double, N, 1> Directional(const double* y, const double* s, Function&& function,
                                          const ContactModes& with,
                                          const Eigen::Matrix<double, N, 1>* at_y = nullptr) const {
    using Vector = Eigen::Matrix<double, N, 1>;
    double norm = 0;
    for (int i = 0; i < kStateSize; ++i) norm = std::max(norm, std::abs(s[i]) / scales[i]);
    if (!(norm > 0)) return Vector::Zero();
    const double sigma = directional_step / norm;
    State a, b;
    for (int i = 0; i < kStateSize; ++i) a[i] = y[i] + sigma * s[i], b[i] = y[i] - sigma * s[i];
    const bool a_in = InMode(*model, a.data(), with);
    if (at_y && a_in) return (function(a.data()) - *at_y) / sigma;
    const bool b_in = InMode(*model, b.data(), with);
    auto center = [&]() -> Vector { return at_y ? *at_y : Vector(function(y)); };
    return Quotient<Vector>(a_in ? Vector(function(a.data())) : Vector::Zero(), a_in,
                            b_in ? Vector(function(b.data())) : Vector::Zero(), b_in, center, sigma);
  }
  // df/dp_j at y (`f`: f(y) of the nominal model, for forward differences; null: central)
  void UpdateParameterRates(const double* y, const double* f) {
    if (cache_valid && std::equal(y, y + kStateSize, cached_state.data())) return;
    std::copy(y, y + kStateSize, cached_state.data());
    parameter_rates.resize(steps.size());
    State nominal = State::Zero();
    bool have_nominal = f != nullptr;
    if (f) nominal = Eigen::Map<const State>(f);
    auto center = [&]() -> State {
      if (!have_nominal) nominal = Rates(*model, y, modes), have_nominal = true;
      return nominal;
    };
    for (std::size_t j = 0; j < steps.size(); ++j) {
      const ContactModes up = PerturbedModes(j, 1), down = PerturbedModes(j, -1);
      const bool plus_in = InMode(*plus[j], y, up);
      if (f && plus_in) {
        parameter_rates[j] = (Rates(*plus[j], y, up) - nominal) / steps[j];
        continue;
      }
      const bool minus_in = InMode(*minus[j], y, down);
      parameter_rates[j] = Quotient<State>(plus_in ? Rates(*plus[j], y, up) : State::Zero(), plus_in,
                                           minus_in ? Rates(*minus[j], y, down) : State::Zero(), minus_in, center,
                                           steps[j]);
    }
    cache_valid = true;
  }
};

int ProbeRhs(sunrealtype, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<ProbeData*>(user_data);
  try {
    data->model->Derivatives(N_VGetArrayPointer(y), data->modes, N_VGetArrayPointer(ydot), nullptr);
    ++data->rhs_evaluations;
    const double* d = N_VGetArrayPointer(ydot);
    for (int i = 0; i < kStateSize; ++i)
      if (!std::isfinite(d[i])) return 1;
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

// s_j' = (df/dy) s_j + df/dp_j
int ProbeSensitivityRhs(int, sunrealtype, N_Vector y, N_Vector y_dot, int j, N_Vector s, N_Vector s_dot,
                        void* user_data, N_Vector, N_Vector) {
  auto* data = static_cast<ProbeData*>(user_data);
  try {
    const double* state = N_VGetArrayPointer(y);
    const double* f = data->central ? nullptr : N_VGetArrayPointer(y_dot);
    data->UpdateParameterRates(state, f);
    const State f_y = f ? State(Eigen::Map<const State>(f)) : State::Zero();
    const State jv = data->Directional<kStateSize>(
        state, N_VGetArrayPointer(s), [&](const double* x) { return data->Rates(*data->model, x, data->modes); },
        data->modes, f ? &f_y : nullptr);
    const State total = jv + data->parameter_rates[static_cast<std::size_t>(j)];
    std::copy(total.data(), total.data() + kStateSize, N_VGetArrayPointer(s_dot));
    for (int i = 0; i < kStateSize; ++i)
      if (!std::isfinite(total[i])) return 1;
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

int ProbeLinearSystem(sunrealtype, N_Vector y, N_Vector, SUNMatrix, sunbooleantype jok, sunbooleantype* jcur,
                      sunrealtype gamma, void* user_data, N_Vector, N_Vector, N_Vector) {
  auto* data = static_cast<ProbeData*>(user_data);
  try {
    NewtonSystem& n = data->newton;
    if (!jok) {
      data->model->Jacobian(N_VGetArrayPointer(y), data->modes, n.jacobian.data());
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    return n.Factor(gamma) ? 0 : 1;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

int ProbeRoots(sunrealtype, N_Vector y, sunrealtype* g, void* user_data) {
  auto* data = static_cast<ProbeData*>(user_data);
  try {
    data->model->RootFunctions(N_VGetArrayPointer(y), data->modes, g);
    return 0;
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
}

class ProbeSession {
 public:
  ProbeSession() { SUNContext_Create(nullptr, &context); }
  ~ProbeSession() {
    if (memory) CVodeFree(&memory);
    if (solver) SUNLinSolFree(solver);
    if (matrix) SUNMatDestroy(matrix);
    for (N_Vector v : {y, atol, scratch})
      if (v) N_VDestroy(v);
    if (s) N_VDestroyVectorArray(s, count);
    if (s_out) N_VDestroyVectorArray(s_out, count);
    if (s_atol) N_VDestroyVectorArray(s_atol, count);
    SUNContext_Free(&context);
  }
  ProbeSession(const ProbeSession&) = delete;
  ProbeSession& operator=(const ProbeSession&) = delete;
  SUNContext context = nullptr;
  void* memory = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  N_Vector y = nullptr, atol = nullptr, scratch = nullptr;
  N_Vector *s = nullptr, *s_out = nullptr, *s_atol = nullptr;
  int count = 0;
};


// KS aggregate of Simulate (KsAggregate) and its derivative along the sample derivatives dv (one row per
// parameter): dKS = sum_i w_i dv_i - (sum_i w_i v_i - KS) / mean * d(mean), w_i = exp(rho (v_i - peak)) / S,
// because rho = kKsSharpness / mean moves with the samples too.
void KsWithGradient(const std::vector<double>& v, const std::vector<std::vector<double>>& dv, double* ks,
                    std::vector<double>* gradient) {
  *ks = KsAggregate(v);
  gradient->assign(dv.size(), 0.0);
  if (v.empty()) return;
  double mean = 0, peak = v.front();
  std::size_t argmax = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    mean += v[i];
    if (v[i] > peak) peak = v[i], argmax = i;
  }
  mean /= static_cast<double>(v.size());
  if (!(mean > 0)) {
    for (std::size_t j = 0; j < dv.size(); ++j) (*gradient)[j] = dv[j][argmax];
    return;
  }
  const double rho = kKsSharpness / mean;
  std::vector<double> w(v.size());
  double sum = 0, weighted = 0;
  for (std::size_t i = 0; i < v.size(); ++i) sum += (w[i] = std::exp(rho * (v[i] - peak)));
  for (std::size_t i = 0; i < v.size(); ++i) weighted += (w[i] /= sum) * v[i];
  for (std::size_t j = 0; j < dv.size(); ++j) {
    double dot = 0, dmean = 0;
    for (std::size_t i = 0; i < v.size(); ++i) dot += w[i] * dv[j][i], dmean += dv[j][i];
    dmean /= static_cast<double>(v.size());
    (*gradient)[j] = dot - (weighted - *ks) / mean * dmean;
  }
}

}  // namespace

DropSensitivities SimulateSensitivities(const ModelParameters& nominal,
                                        const std::vector<ParameterPerturbation>& parameters,
                                        const SimulationOptions& options, const SensitivityProbeOptions& probe) {
  const auto wall_start = std::chrono::steady_clock::now();
  DropSensitivities result;
  const std::size_t n = parameters.size();
  const int count = static_cast<int>(n);
  std::vector<ModelParameters> resolved{ResolveDerivedDefaults(nominal)};
  for (const ParameterPerturbation& p : parameters) {
    resolved.push_back(ResolveDerivedDefaults(p.plus));
    resolved.push_back(ResolveDerivedDefaults(p.minus));
  }
  for (const ModelParameters& m : resolved) {
    auto problem = FindProblem(m);
    if (!problem) problem = FindProblem(options);
    if (problem) {
      result.status = SimulationStatus::kInvalidInput;
      result.message = problem->key + ": " + problem->message;
      return result;
    }
  }
  auto refuse = [&result](const std::string& why) {
    result.status = SimulationStatus::kInvalidInput;
    result.message = why;
    return result;
  };
  if (n == 0) return refuse("no parameters to differentiate by");
  std::vector<int> channel_index;
  for (const std::string& name : probe.channels) {
    const std::optional<int> index = StateChannelIndex(name);
    if (!index) return refuse("'" + name + "' is not a channel the sensitivities record (a function of the state alone)");
    channel_index.push_back(*index);
    ChannelSensitivity channel;
    channel.name = name;
    channel.derivatives.assign(n, {});
    result.channels.push_back(std::move(channel));
  }
  for (const ParameterPerturbation& p : parameters)
    if (!(p.step > 0)) return refuse(p.name + ": the difference step must be > 0");
  // the probe integrates in full, as Simulate does up to 2 s (docs/MODEL.md §14.3)
  if (options.integration == TimeIntegration::kMultiscale ||
      (options.integration == TimeIntegration::kAuto &&
       (options.until != RunUntil::kDuration || options.duration > 2.0)))
    return refuse("simulation.integration: the sensitivity probe integrates a drop in full; a drop Simulate "
                  "integrates by the multiscale scheme (longer than 2 s, or to standstill or a speed) is not one");
  const TouchdownModel model(resolved[0]);
  ProbeData data;
  data.model = &model;
  for (std::size_t j = 0; j < n; ++j) {
    data.plus.push_back(std::make_unique<TouchdownModel>(resolved[1 + 2 * j]));
    data.minus.push_back(std::make_unique<TouchdownModel>(resolved[2 + 2 * j]));
    data.steps.push_back(parameters[j].step);
  }
  data.d_radial_impact.assign(n, 0.0);
  data.d_axial_impact.assign(n, 0.0);
  data.scales = model.StateScales();
  data.directional_step = probe.directional_step;
  data.central = probe.central_differences;
  const State y0 = model.InitialState();
  data.modes = model.ModesAt(y0.data());

  ProbeSession s;
  s.count = count;
  const double rtol = options.relative_tolerance;
  s.y = N_VNew_Serial(kStateSize, s.context);
  s.atol = N_VNew_Serial(kStateSize, s.context);
  s.scratch = N_VNew_Serial(kStateSize, s.context);
  for (N_Vector v : {s.y, s.atol, s.scratch}) UseCompiledSerialVectorOps(v);
  std::copy(y0.data(), y0.data() + kStateSize, N_VGetArrayPointer(s.y));
  for (int i = 0; i < kStateSize; ++i) NV_Ith_S(s.atol, i) = rtol * data.scales[i];
  s.s = N_VCloneVectorArray(count, s.y);
  s.s_out = N_VCloneVectorArray(count, s.y);
  s.s_atol = N_VCloneVectorArray(count, s.y);
  // s_j(0) = dy0/dp_j (the rings' static sag moves with the support stiffness, say)
  for (std::size_t j = 0; j < n; ++j) {
    const State d = (data.plus[j]->InitialState() - data.minus[j]->InitialState()) / (2 * data.steps[j]);
    std::copy(d.data(), d.data() + kStateSize, N_VGetArrayPointer(s.s[j]));
    N_VScale(1.0, s.atol, s.s_atol[j]);  // a sensitivity per unit of p_j on the state's scale
  }

  std::string setup_error;
  auto check = [&setup_error](int flag, const char* what) {
    if (flag < 0 && setup_error.empty()) setup_error = std::string(what) + " failed (" + std::to_string(flag) + ")";
  };
  s.memory = CVodeCreate(CV_BDF, s.context);
  // as Simulate integrates (docs/MODEL.md §7)
  InitDropIntegrator(s.memory, s.context, ProbeRhs, &data, s.y, rtol, s.atol, &data.newton, ProbeLinearSystem, options,
                     &s.matrix, &s.solver, check);
  check(CVodeRootInit(s.memory, kRootSize, ProbeRoots), "CVodeRootInit");
  check(CVodeSensInit1(s.memory, count, CV_STAGGERED, ProbeSensitivityRhs, s.s), "CVodeSensInit1");
  check(CVodeSensSVtolerances(s.memory, rtol, s.s_atol), "CVodeSensSVtolerances");
  check(CVodeSetSensErrCon(s.memory, probe.error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon");
  if (!setup_error.empty()) {
    result.status = SimulationStatus::kIntegratorFailure;
    result.message = "integrator set-up: " + setup_error;
    return result;
  }

  // the output grid's contact forces and their derivatives, and the temperatures' peaks with theirs
  const double dt = options.output_interval;
  std::vector<double> radial, axial;
  std::vector<std::vector<double>> d_radial(n), d_axial(n);
  result.temperature_rise_K.fill(-1e300);
  result.temperature_rise_gradient.assign(n, {});
  result.norms.assign(n, {});
  double next_norm = 0;
  auto sample = [&](double t, const double* y, N_Vector* sens) {
    double fr = 0, fa = 0;
    model.ContactForces(y, data.modes, &fr, &fa);
    radial.push_back(fr);
    axial.push_back(fa);
    for (std::size_t j = 0; j < n; ++j) {
      const double* sj = N_VGetArrayPointer(sens[j]);
      auto forces = [&](const TouchdownModel& m, const double* x, const ContactModes& with) {
        Eigen::Vector2d f;
        m.ContactForces(x, with, &f[0], &f[1]);
        return f;
      };
      const Eigen::Vector2d along = data.Directional<2>(
          y, sj, [&](const double* x) { return forces(model, x, data.modes); }, data.modes);
      const ContactModes up = data.PerturbedModes(j, 1), down = data.PerturbedModes(j, -1);
      const bool plus_in = ProbeData::InMode(*data.plus[j], y, up), minus_in = ProbeData::InMode(*data.minus[j], y, down);
      const Eigen::Vector2d by_parameter = ProbeData::Quotient<Eigen::Vector2d>(
          forces(*data.plus[j], y, up), plus_in, forces(*data.minus[j], y, down), minus_in,
          [&] { return forces(model, y, data.modes); }, data.steps[j]);
      const Eigen::Vector2d d = along + by_parameter;
      d_radial[j].push_back(d[0]);
      d_axial[j].push_back(d[1]);
    }
    if (!channel_index.empty()) {
      // the channels and (dc/dy) s_j + dc/dp_j, each quotient kept inside the contact modes (ProbeData::InMode)
      auto channels = [](const TouchdownModel& m, const double* x, const ContactModes& with) {
        return EvaluateStateChannels(m, x, with);
      };
      const StateChannelValues value = channels(model, y, data.modes);
      result.times.push_back(t);
      for (std::size_t c = 0; c < channel_index.size(); ++c) result.channels[c].values.push_back(value[channel_index[c]]);
      for (std::size_t j = 0; j < n; ++j) {
        const StateChannelValues along = data.Directional<kStateChannelCount>(
            y, N_VGetArrayPointer(sens[j]), [&](const double* x) { return channels(model, x, data.modes); },
            data.modes);
        const ContactModes up = data.PerturbedModes(j, 1), down = data.PerturbedModes(j, -1);
        const bool plus_in = ProbeData::InMode(*data.plus[j], y, up);
        const bool minus_in = ProbeData::InMode(*data.minus[j], y, down);
        const StateChannelValues by_parameter = ProbeData::Quotient<StateChannelValues>(
            channels(*data.plus[j], y, up), plus_in, channels(*data.minus[j], y, down), minus_in,
            [&] { return value; }, data.steps[j]);
        for (std::size_t c = 0; c < channel_index.size(); ++c)
          result.channels[c].derivatives[j].push_back(along[channel_index[c]] + by_parameter[channel_index[c]]);
      }
    }
    for (int node = 0; node < kThermalNodes; ++node) {
      const double rise = y[kFirstTemperature + node];
      if (rise > result.temperature_rise_K[node]) {
        result.temperature_rise_K[node] = rise;
        for (std::size_t j = 0; j < n; ++j)
          result.temperature_rise_gradient[j][node] = N_VGetArrayPointer(sens[j])[kFirstTemperature + node];
      }
    }
    if (t >= next_norm) {
      result.norm_times.push_back(t);
      for (std::size_t j = 0; j < n; ++j) {
        const double* sj = N_VGetArrayPointer(sens[j]);
        double norm = 0;
        for (int i = 0; i < kStateSize; ++i) norm = std::max(norm, std::abs(sj[i]) / data.scales[i]);
        result.norms[j].push_back(norm);
      }
      next_norm += probe.norm_interval;
    }
  };
  sample(0.0, N_VGetArrayPointer(s.y), s.s);

  const double t_stop = options.duration;
  auto grid = [&](long k) { return t_stop - k * dt < 0.5 * dt ? t_stop : k * dt; };
  long next_output = 1, steps = 0, state_rhs = 0;
  double last_event_time = -1;
  int last_event_root = -1, last_event_direction = 0;
  double t = 0;
  auto add_counters = [&] {
    long nst = 0, nfe = 0, nfels = 0;
    CVodeGetNumSteps(s.memory, &nst);
    CVodeGetNumRhsEvals(s.memory, &nfe);
    CVodeGetNumLinRhsEvals(s.memory, &nfels);
    steps += nst;
    state_rhs += nfe + nfels;
  };
  while (t < t_stop) {
    const int flag = CVode(s.memory, t_stop, s.y, &t, CV_ONE_STEP);
    if (flag < 0) {
      result.status = SimulationStatus::kIntegratorFailure;
      std::ostringstream out;
      out << "CVODES stopped at t = " << t << " s: " << CVodeGetReturnFlagName(flag);
      if (data.error) {
        try {
          std::rethrow_exception(data.error);
        } catch (const std::exception& e) {
          out << ": " << e.what();
        } catch (...) {
          out << ": unknown exception";
        }
      }
      result.message = out.str();
      break;
    }
    while (next_output <= std::lround(t_stop / dt) && grid(next_output) <= t) {
      const double tk = grid(next_output++);
      CVodeGetDky(s.memory, tk, 0, s.scratch);
      CVodeGetSensDky(s.memory, tk, 0, s.s_out);
      sample(tk, N_VGetArrayPointer(s.scratch), s.s_out);
    }
    if (flag != CV_ROOT_RETURN) continue;

    // an event: the new contact modes (as Simulate switches them) and the jump of the sensitivities
    int found[kRootSize] = {0};
    CVodeGetRootInfo(s.memory, found);
    int root = -1;
    for (int k = 0; k < kRootSize && root < 0; ++k)
      if (found[k] != 0) root = k;
    if (root < 0) continue;
    // a gap located at exactly zero is found again at the restart, reversed, at the same time: CVODES sees g = 0
    // at its new initial point and then the sign of the new mode's motion. Not an event: the mode stays.
    if (t == last_event_time && root == last_event_root && found[root] == -last_event_direction) {
      ++result.repeated_roots;
      continue;
    }
    last_event_time = t, last_event_root = root, last_event_direction = found[root];
    ++result.events;
    double t_sens = t;
    CVodeGetSens(s.memory, &t_sens, s.s);
    const double* y = N_VGetArrayPointer(s.y);
    const ContactModes before = data.modes;
    const ContactModes after = ModesAfterRoots(before, found, y);
    if (probe.jump_conditions) {
      // the one-sided limits of the two vector fields: at the located root a gap may be exactly zero, where the
      // new mode's force (c delta' of the linear law) is not switched on yet, so each is taken a hair along the
      // flow on its own side (a billionth of the state scales)
      const State f_event = data.Rates(model, y, before);
      double speed = 0;
      for (int i = 0; i < kStateSize; ++i) speed = std::max(speed, std::abs(f_event[i]) / data.scales[i]);
      const double eta = speed > 0 ? 1e-9 / speed : 0.0;
      State behind, ahead;
      for (int i = 0; i < kStateSize; ++i) behind[i] = y[i] - eta * f_event[i], ahead[i] = y[i] + eta * f_event[i];
      const State f_minus = data.Rates(model, behind.data(), before);
      const State f_plus = data.Rates(model, ahead.data(), after);
      auto g = [&](const TouchdownModel& m, const double* x, const ContactModes& with) {
        double values[kRootSize];
        m.RootFunctions(x, with, values);
        return Eigen::Matrix<double, 1, 1>(values[root]);
      };
      // dg/dt = g_y f^- (the root is crossed transversally unless the contact grazes)
      const double g_dot =
          data.Directional<1>(y, f_minus.data(), [&](const double* x) { return g(model, x, before); }, before)[0];
      for (std::size_t j = 0; j < n; ++j) {
        double* sj = N_VGetArrayPointer(s.s[j]);
        const double g_s = data.Directional<1>(y, sj, [&](const double* x) { return g(model, x, before); }, before)[0];
        const double g_p =
            (g(*data.plus[j], y, data.PerturbedModes(j, 1))[0] - g(*data.minus[j], y, data.PerturbedModes(j, -1))[0]) /
            (2 * data.steps[j]);
        const double tau_p = std::abs(g_dot) > 0 ? -(g_s + g_p) / g_dot : 0.0;
        // the state's total derivative at the event, for the new impact speed
        State dy_event;
        for (int i = 0; i < kStateSize; ++i) dy_event[i] = sj[i] + f_minus[i] * tau_p;
        if (found[kRootRadialGap] > 0)
          data.d_radial_impact[j] = data.Directional<1>(y, dy_event.data(), [&](const double* x) {
            return Eigen::Matrix<double, 1, 1>(RadialImpactSpeed(x));
          }, before)[0];
        if (found[kRootAxialGap] > 0)
          data.d_axial_impact[j] = data.Directional<1>(y, dy_event.data(), [&](const double* x) {
            return Eigen::Matrix<double, 1, 1>(AxialImpactSpeed(x));
          }, before)[0];
        double jump = 0, size = 1;
        for (int i = 0; i < kStateSize; ++i) {
          const double change = (f_minus[i] - f_plus[i]) * tau_p;
          sj[i] += change;
          jump = std::max(jump, std::abs(change) / data.scales[i]);
          size = std::max(size, std::abs(sj[i]) / data.scales[i]);
        }
        result.largest_jump = std::max(result.largest_jump, jump / size);
      }
    }
    data.modes = after;
    data.cache_valid = false;
    add_counters();
    CVodeReInit(s.memory, t, s.y);
    CVodeSensReInit(s.memory, CV_STAGGERED, s.s);
    CVodeSetStopTime(s.memory, t_stop);
  }
  add_counters();
  result.end_time = t;
  KsWithGradient(radial, d_radial, &result.ks_radial_force_N, &result.ks_radial_gradient);
  KsWithGradient(axial, d_axial, &result.ks_axial_force_N, &result.ks_axial_gradient);
  result.steps = steps;
  result.state_rhs_evaluations = state_rhs;
  result.total_rhs_evaluations = data.rhs_evaluations;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace tdb
