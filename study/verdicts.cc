#include "study/verdicts.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/thermal_network.h"

namespace tdb::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kZeroCelsius = 273.15;  // [K]
// the energy audit closes to this at the default tolerance (docs/MODEL.md §6); above it the numbers may be
// trusted only once a tighter tolerance confirms them
constexpr double kAuditClosed = 1e-6;
// a temperature has settled when its end rate, kept up for as long again as the run, would add less than this
// share of its rise so far (or of 1 K)
constexpr double kSettledShare = 0.05;

std::string Celsius(double kelvin) { return fmt::format("{:.1f} degC", kelvin - kZeroCelsius); }

// A run to standstill (or to a speed) that met its time limit first: the rest of the run-down is not known.
bool LimitBeforeEnd(const DropEnd& end) {
  return end.status == SimulationStatus::kOk && end.until != RunUntil::kDuration &&
         end.state == ::tdb::DropEnd::kTimeLimit;
}

// Whether the run computed the whole drop, and if not, the words for it.
bool Complete(const DropEnd& end) { return end.status == SimulationStatus::kOk && !LimitBeforeEnd(end); }

std::string Target(const DropEnd& end) { return end.until == RunUntil::kSpeed ? "its end speed" : "standstill"; }

std::string NotReached(const DropEnd& end) {
  if (LimitBeforeEnd(end))
    return fmt::format("the time limit simulation.duration = {:.4g} s came before {}: the rest of the run-down is "
                       "not known",
                       end.duration_s, Target(end));
  if (std::isfinite(end.end_time_s))
    return fmt::format("the run ended at t = {:.4g} s of {:.4g} s: the rest of the drop is not known",
                       end.end_time_s, end.duration_s);
  return "the run did not reach its end: the rest of the drop is not known";
}

Verdict RunVerdict(const DropEnd& end) {
  Verdict v;
  v.name = "run";
  v.title = "run completed";
  v.unit = "s";
  v.value = end.end_time_s;
  v.limit = end.duration_s;
  v.limit_text = fmt::format("the whole {:.4g} s", end.duration_s);
  const std::string reached =
      std::isfinite(end.end_time_s) ? fmt::format("{:.4g} s of {:.4g} s", end.end_time_s, end.duration_s) : "";
  if (end.until != RunUntil::kDuration)
    v.limit_text = fmt::format("to {} within {:.4g} s (simulation.until, simulation.duration)", Target(end),
                               end.duration_s);
  switch (end.status) {
    case SimulationStatus::kOk:
      v.state = VerdictState::kPass;
      v.value_text = reached.empty() ? "ok" : "ok, " + reached;
      if (end.state != ::tdb::DropEnd::kTimeLimit)
        v.value_text = end.description.empty()
                           ? fmt::format("{} at {:.4g} s", DropEndName(end.state), end.end_time_s)
                           : end.description;
      if (end.state == ::tdb::DropEnd::kThermalRunaway) {
        // the end state is a fact of the design review: the drop ended with the bearing seized
        v.state = VerdictState::kFail;
        // "ended in thermal runaway: <where and when>", whether or not the description names the runaway
        std::string what = v.value_text;
        for (const char* said : {"thermal runaway", "thermal_runaway"})
          if (what.rfind(said, 0) == 0) what = what.substr(std::string(said).size());
        what.erase(0, what.find_first_not_of(": "));
        v.value_text = "ended in thermal runaway" + (what.empty() ? "" : ": " + what);
        if (v.value_text.find("seized") == std::string::npos) v.value_text += "; the bearing is taken as seized";
        v.reason = "a ring or the balls reached thermal.runaway_temperature: the bearing seizes there (docs/MODEL.md "
                   "§14)";
      } else if (LimitBeforeEnd(end)) {
        v.state = VerdictState::kReview;
        v.value_text = "time limit, " + reached;
        v.reason = NotReached(end) + "; raise simulation.duration";
      } else if (std::isfinite(end.valid_until_s) &&
                 !(std::isfinite(end.end_time_s) && end.valid_until_s >= end.end_time_s)) {
        v.state = VerdictState::kReview;
        v.value_text += fmt::format("; valid only until {:.4g} s", end.valid_until_s);
        v.reason = fmt::format("every value past t = {:.4g} s is outside the model's validity{}", end.valid_until_s,
                               end.validity_limit.empty() ? "" : " (" + end.validity_limit + ")");
      }
      break;
    case SimulationStatus::kInterrupted:
      v.state = VerdictState::kNotJudged;
      v.value_text = "interrupted" + (reached.empty() ? "" : ", " + reached);
      v.reason = "interrupted: every other verdict covers only what was computed";
      break;
    case SimulationStatus::kInvalidInput:
    case SimulationStatus::kIntegratorFailure:
      v.state = VerdictState::kFail;
      v.value_text = std::string(SimulationStatusName(end.status)) + (reached.empty() ? "" : ", " + reached);
      v.reason = end.message.empty() ? "the run failed" : end.message;
      break;
  }
  return v;
}

// A peak (a maximum over the drop, or a minimum against a lower limit) against its limit: fail beyond it, not
// judged inside it when the run did not reach its end (the rest of the drop could pass it), pass otherwise.
void JudgePeak(Verdict* v, const DropEnd& end, const std::string& what, bool lower_limit = false,
               const std::string& beyond_why = "") {
  const bool beyond = lower_limit ? v->value < v->limit : v->value > v->limit;
  if (!std::isfinite(v->value)) {
    v->state = VerdictState::kNotJudged;
    v->reason = "not computed";
  } else if (beyond) {
    v->state = VerdictState::kFail;
    v->reason = what + beyond_why;
  } else if (!Complete(end)) {
    v->state = VerdictState::kNotJudged;
    v->reason = std::string(lower_limit ? "above" : "below") + " the limit so far; " + NotReached(end);
  } else {
    v->state = VerdictState::kPass;
    v->reason = what;
  }
}

Verdict ContactStressVerdict(const ModelParameters& model, const DropMetrics& m, const DropEnd& end) {
  Verdict v;
  v.name = "contact_stress";
  v.title = "peak contact stress";
  v.unit = "Pa";
  v.value = m.peak_contact_stress_Pa;
  v.limit = model.materials.allowable_contact_stress;
  v.margin = (v.limit - v.value) / v.limit;
  v.value_text = fmt::format("{:.4g} MPa", v.value / 1e6);
  v.limit_text = fmt::format("<= {:.4g} MPa (materials.allowable_contact_stress)", v.limit / 1e6);
  JudgePeak(&v, end,
            "journal-on-bore line contact at the peak radial force, or the end-face pressure at the peak axial force");
  return v;
}

Verdict StaticSafetyVerdict(const ModelParameters& model, const DropMetrics& m, const DropEnd& end) {
  Verdict v;
  v.name = "static_safety";
  v.title = "bearing static safety s0";
  v.unit = "-";
  v.limit = model.materials.min_static_safety;
  v.limit_text = fmt::format(">= {:.3g} (materials.min_static_safety; C0 = {:.4g} kN)", v.limit,
                             m.static_load_rating_N / 1e3);
  const std::string what = fmt::format("ISO 76: s0 = C0 / P0 at the largest static equivalent load P0 = {:.4g} kN of the "
                                       "bearing set",
                                       m.peak_static_equivalent_load_N / 1e3);
  if (!std::isfinite(m.static_load_rating_N)) {
    v.value_text = "n/a";
    v.reason = "not computed";
    return v;
  }
  if (!std::isfinite(m.min_static_safety)) {  // never loaded
    v.value_text = "unloaded";
    v.state = Complete(end) ? VerdictState::kPass : VerdictState::kNotJudged;
    v.reason = Complete(end) ? "the bearing set carried no load" : NotReached(end);
    return v;
  }
  v.value = m.min_static_safety;
  v.margin = (v.value - v.limit) / v.limit;
  v.value_text = fmt::format("{:.3g}", v.value);
  // the smallest s0 over the drop against a lower limit
  JudgePeak(&v, end, what, /*lower_limit=*/true, ": permanent deformation of the raceways (brinelling)");
  return v;
}

Verdict RacewayPressureVerdict(const ModelParameters& model, const DropMetrics& m, const DropEnd& end) {
  Verdict v;
  v.name = "raceway_pressure";
  v.title = "peak raceway pressure";
  v.unit = "Pa";
  v.value = m.peak_raceway_pressure_Pa;
  v.limit = model.materials.allowable_raceway_pressure;
  v.margin = (v.limit - v.value) / v.limit;
  v.value_text = fmt::format("{:.4g} MPa (ball load {:.4g} kN)", v.value / 1e6, m.peak_ball_load_N / 1e3);
  v.limit_text = fmt::format("<= {:.4g} MPa (materials.allowable_raceway_pressure)", v.limit / 1e6);
  if (!std::isfinite(m.static_load_rating_N)) {
    v.value = kNaN;
    v.value_text = "n/a";
  }
  JudgePeak(&v, end,
            "Hertz pressure of the most heavily loaded ball on its raceway (quasi-static load distribution, "
            "docs/MODEL.md §12)");
  return v;
}

// [s] how long the drop ran: to standstill or an end speed a run-down ends before its time limit
double RunLength(const DropEnd& end) {
  return std::isfinite(end.end_time_s) && end.end_time_s > 0 ? end.end_time_s : end.duration_s;
}

// The hottest node, and whether every node has settled (the first node that has not, with its rate).
struct Heat {
  int hottest = -1;
  int unsettled = -1;  // the node rising fastest relative to its settle threshold, -1 when all settled
};

// The nodes a temperature limit applies to: the bearing's rings and balls, where the raceways and the
// lubricant are (the rotor's journal and the housing are not bearing steel under rolling contact).
constexpr int kBearingNodes[] = {kNodeInnerRing, kNodeBalls, kNodeOuterRing};

Heat HeatOf(const DropMetrics& m, double duration) {
  Heat heat;
  double worst_excess = 0;
  for (int node : kBearingNodes) {
    const auto n = static_cast<std::size_t>(node);
    if (std::isfinite(m.max_temperature_K[n]) &&
        (heat.hottest < 0 || m.max_temperature_K[n] > m.max_temperature_K[static_cast<std::size_t>(heat.hottest)]))
      heat.hottest = node;
  }
  for (int node = 0; node < kThermalNodes; ++node) {  // settled: every node, as each feeds the others
    const auto n = static_cast<std::size_t>(node);
    const double rate = m.heating_rate_K_per_s[n];
    const double rise = std::isfinite(m.temperature_rise_K[n]) ? m.temperature_rise_K[n] : 0.0;
    if (!std::isfinite(rate)) continue;
    const double excess = rate * duration / (kSettledShare * std::max(rise, 1.0));
    if (excess > 1 && excess > worst_excess) worst_excess = excess, heat.unsettled = node;
  }
  return heat;
}

std::string Unsettled(const DropMetrics& m, const Heat& heat, double limit, const DropEnd& end) {
  const auto n = static_cast<std::size_t>(heat.unsettled);
  const double rate = m.heating_rate_K_per_s[n];
  std::string text = fmt::format("not settled: the {} still rise{} {:.3g} K/s at the end", ThermalNodeName(heat.unsettled),
                                 heat.unsettled == kNodeBalls ? "" : "s", rate);
  const double to_limit = (limit - m.max_temperature_K[n]) / rate;
  if (std::isfinite(to_limit) && to_limit > 0)
    text += fmt::format(" (at that rate {} reach{} the limit in {:.3g} s)",
                        heat.unsettled == kNodeBalls ? "they" : "it", heat.unsettled == kNodeBalls ? "" : "es",
                        to_limit);
  // at standstill the heat made no longer grows, but it still spreads from the hot nodes to the cold ones
  if (end.state == ::tdb::DropEnd::kStandstill)
    return text + "; the rotor is at rest: the heat still spreads, a cooler node's peak may come after the run";
  return text + "; run longer or to standstill";
}

// The hottest of the rings and balls against a temperature limit: fail above it, not judged where the run did
// not reach its end, review while the temperatures still change (not settled), pass otherwise.
Verdict TemperatureAgainst(const ModelParameters& model, const DropMetrics& m, const DropEnd& end, double limit,
                           const std::string& limit_key, const std::string& beyond) {
  Verdict v;
  v.unit = "K";
  v.limit = limit;
  v.limit_text = fmt::format("<= {} ({})", Celsius(v.limit), limit_key);
  if (!model.thermal.enabled) {
    v.value_text = "n/a";
    v.reason = "the thermal model is off (thermal.enabled: false)";
    return v;
  }
  const Heat heat = HeatOf(m, RunLength(end));
  if (heat.hottest < 0) {
    v.value_text = "n/a";
    v.reason = "not computed";
    return v;
  }
  v.value = m.max_temperature_K[static_cast<std::size_t>(heat.hottest)];
  v.margin = (v.limit - v.value) / (v.limit - model.thermal.ambient_temperature);
  v.value_text = fmt::format("{} ({})", Celsius(v.value), ThermalNodeName(heat.hottest));
  if (v.value > v.limit) {
    v.state = VerdictState::kFail;
    v.reason = beyond;
  } else if (!Complete(end)) {
    v.state = VerdictState::kNotJudged;
    v.reason = "below the limit so far; " + NotReached(end);
  } else if (heat.unsettled >= 0) {
    v.state = VerdictState::kReview;
    v.reason = Unsettled(m, heat, v.limit, end);
  } else {
    v.state = VerdictState::kPass;
    v.reason = "every node settled below the limit";
  }
  return v;
}

Verdict TemperatureVerdict(const ModelParameters& model, const DropMetrics& m, const DropEnd& end) {
  Verdict v = TemperatureAgainst(model, m, end, model.thermal.runaway_temperature, "thermal.runaway_temperature",
                                 "above the limit of dimensional stability of the ring steel");
  v.name = "temperature";
  v.title = "highest bearing temperature";
  // a drop that ended in runaway stopped with a node at the limit (not past it): that is the failure itself
  if (end.status == SimulationStatus::kOk && end.state == ::tdb::DropEnd::kThermalRunaway && model.thermal.enabled &&
      v.state != VerdictState::kFail) {
    v.state = VerdictState::kFail;
    v.reason = "at the limit: the drop ended in thermal runaway there, the bearing taken as seized";
  }
  return v;
}

Verdict LubricantVerdict(const ModelParameters& model, const DropMetrics& m, const DropEnd& end) {
  Verdict v = TemperatureAgainst(model, m, end, model.thermal.lubricant_max_temperature,
                                 "thermal.lubricant_max_temperature",
                                 "above the lubricant's limit: it degrades, and the next drop meets a dry bearing");
  v.name = "lubricant_temperature";
  v.title = "bearing temperature against the lubricant";
  return v;
}

// A limit the study may leave out (none by default): with it, the limit and the margin of an upper limit are
// set; without it, the verdict stays not judged and names the key to give.
bool TakeGivenLimit(Verdict* v, const std::string& key, const std::optional<double>& limit, const std::string& ask) {
  if (!limit) {
    v->limit_text = "not given (" + key + ")";
    v->reason = "give " + key + ask;
    return false;
  }
  v->limit = *limit;
  v->margin = (v->limit - v->value) / v->limit;
  return true;
}

// The rotor's largest excursion from the housing axis against a radial gap around it (docs/MODEL.md §13).
Verdict ExcursionVerdict(const std::string& name, const std::string& title, const std::string& key,
                         const std::optional<double>& gap, const DropMetrics& m, const DropEnd& end,
                         const std::string& where) {
  Verdict v;
  v.name = name;
  v.title = title;
  v.unit = "m";
  v.value = m.peak_excursion_m;
  v.value_text = fmt::format("{:.3f} mm", v.value * 1e3);
  if (std::isfinite(m.peak_excursion_time_s)) v.value_text += fmt::format(" at {:.4g} s", m.peak_excursion_time_s);
  if (!TakeGivenLimit(&v, key, gap, " to judge the excursion against it")) return v;
  v.limit_text = fmt::format("< {:.3f} mm ({})", v.limit * 1e3, key);
  // touching is closing: the gap must stay open
  if (std::isfinite(v.value) && v.value >= v.limit) {
    v.state = VerdictState::kFail;
    v.reason = "the rotor closes the gap: it touches the stator there (" + where + ")";
    return v;
  }
  JudgePeak(&v, end, where);
  return v;
}

// The end-face rub (docs/MODEL.md §13): pV or the friction power density against a limit the study gives.
Verdict RubVerdict(const std::string& name, const std::string& title, double value, const std::string& key,
                   const std::optional<double>& limit, const std::string& unit_text, double unit_scale,
                   const DropEnd& end) {
  Verdict v;
  v.name = name;
  v.title = title;
  v.unit = "W/m^2";
  v.value = value;
  v.value_text = fmt::format("{:.4g} {}", value / unit_scale, unit_text);
  if (!TakeGivenLimit(&v, key, limit, " (from the bearing maker or a rub test) to judge it")) return v;
  v.limit_text = fmt::format("<= {:.4g} {} ({})", v.limit / unit_scale, unit_text, key);
  JudgePeak(&v, end, "mean end-face pressure F_a / A times the area-mean sliding speed, at the worst output time",
            false, ": scuffing and wear of the end face");
  return v;
}

Verdict RunawayVerdict(const ModelParameters& model, const DropMetrics& m, const DropEnd& end) {
  Verdict v;
  v.name = "thermal_runaway";
  v.title = "thermal runaway";
  v.unit = "s";
  v.limit_text = "none";
  if (!model.thermal.enabled) {
    v.value_text = "n/a";
    v.reason = "the thermal model is off (thermal.enabled: false)";
    return v;
  }
  const bool ended_so = end.status == SimulationStatus::kOk && end.state == ::tdb::DropEnd::kThermalRunaway;
  if (m.thermal_runaway || ended_so) {
    v.value = std::isfinite(m.thermal_runaway_time_s) ? m.thermal_runaway_time_s : end.end_time_s;
    v.value_text = fmt::format("detected at {:.4g} s", v.value);
    v.state = VerdictState::kFail;
    v.reason = "a node at its limit, or the inner ring heating faster and faster while the thermally induced load "
               "carries >= 10 % of the bearing load";
    if (ended_so) {
      v.value_text += ": the drop ended there, the bearing taken as seized";
      if (!end.description.empty()) v.reason = end.description;
    }
    return v;
  }
  v.value_text = "none";
  const Heat heat = HeatOf(m, RunLength(end));
  if (!Complete(end)) {
    v.state = VerdictState::kNotJudged;
    v.reason = "none so far; " + NotReached(end);
  } else if (heat.unsettled >= 0) {
    v.state = VerdictState::kReview;
    v.reason = fmt::format("none within the {:.4g} s run, but the temperatures are {}", RunLength(end),
                           Unsettled(m, heat, model.thermal.runaway_temperature, end));
  } else {
    v.state = VerdictState::kPass;
    v.reason = "none, and the temperatures settled";
  }
  return v;
}

Verdict WhirlVerdict(const DropMetrics& m, const DropEnd& end) {
  Verdict v;
  v.name = "whirl_state";
  v.title = "settled whirl state";
  v.unit = "-";
  v.value_text = WhirlStateName(m.whirl_state);
  v.limit_text = "synchronous_whirl (or no radial contact)";
  if (!Complete(end)) {
    v.state = VerdictState::kNotJudged;
    v.reason = "the settle window (the end of the run) was not reached";
    return v;
  }
  switch (m.whirl_state) {
    case WhirlState::kSynchronousWhirl:
      v.state = VerdictState::kPass;
      v.reason = "the journal rolls in the bore";
      break;
    case WhirlState::kNoContact:
      v.state = VerdictState::kPass;
      v.reason = "no radial contact at the end of the run";
      break;
    case WhirlState::kSubsynchronousWhip:
    case WhirlState::kBackwardWhirl:
    case WhirlState::kSupersynchronousWhirl:
    case WhirlState::kBouncing:
      v.state = VerdictState::kReview;
      v.reason = "the journal slides or bounces: larger radial force and heat than rolling whirl (paper §3); the "
                 "force, stress and temperature verdicts say whether the bearing survives it";
      break;
  }
  return v;
}

Verdict AuditVerdict(const DropMetrics& m, const DropEnd& end, const SimulationOptions& options) {
  Verdict v;
  v.name = "energy_audit";
  v.title = "energy audit residual";
  v.unit = "-";
  v.value = m.energy_residual;
  v.limit = EnergyResidualLimit(options);
  v.margin = (v.limit - v.value) / v.limit;
  v.value_text = fmt::format("{:.2g}", v.value);
  v.limit_text = fmt::format("<= {:.2g} (closed: <= {:.0e})", v.limit, kAuditClosed);
  if (!std::isfinite(v.value)) {
    v.reason = "not computed";
  } else if (v.value > v.limit) {
    v.state = VerdictState::kFail;
    v.reason = "the integration no longer follows the equations (docs/MODEL.md §6)";
  } else if (!Complete(end)) {
    v.state = VerdictState::kNotJudged;
    v.reason = "closes so far; " + NotReached(end);
  } else if (v.value > kAuditClosed) {
    v.state = VerdictState::kReview;
    v.reason = "the energy balance closes less well than at the default tolerance: confirm with a smaller "
               "simulation.relative_tolerance";
  } else {
    v.state = VerdictState::kPass;
    v.reason = "E_kin + E_pot + E_elastic + dissipated work against E(0), over the energy the drop brings";
  }
  return v;
}

int Severity(VerdictState state) {
  switch (state) {
    case VerdictState::kPass: return 0;
    case VerdictState::kNotJudged: return 1;
    case VerdictState::kReview: return 2;
    case VerdictState::kFail: return 3;
  }
  return 3;
}

}  // namespace

const char* VerdictStateName(VerdictState state) {
  switch (state) {
    case VerdictState::kPass: return "pass";
    case VerdictState::kReview: return "review";
    case VerdictState::kFail: return "fail";
    case VerdictState::kNotJudged: return "not_judged";
  }
  return "not_judged";
}

std::optional<VerdictState> VerdictStateFromName(std::string_view name) {
  for (VerdictState state : {VerdictState::kPass, VerdictState::kReview, VerdictState::kFail, VerdictState::kNotJudged})
    if (name == VerdictStateName(state)) return state;
  return std::nullopt;
}

DropEnd DropEndOf(const SimulationResult& result, const SimulationOptions& options) {
  DropEnd end;
  end.status = result.status;
  end.end_time_s = result.end_time;
  end.duration_s = options.duration;
  end.message = result.message;
  end.until = options.until;
  end.state = result.end;
  end.description = result.end_description;
  end.valid_until_s = result.valid_until_s;
  end.validity_limit = result.validity_limit;
  return end;
}

std::vector<Verdict> JudgeDrop(const ModelParameters& unresolved, const DropMetrics& metrics, const DropEnd& end,
                               const SimulationOptions& options) {
  const ModelParameters model = ResolveDerivedDefaults(unresolved);
  const DropEnd& e = end;
  const DropMetrics& m = metrics;
  std::vector<Verdict> verdicts = {RunVerdict(e), ContactStressVerdict(model, m, e), StaticSafetyVerdict(model, m, e),
                                   RacewayPressureVerdict(model, m, e)};
  // the air gap is judged or says it is missing (every magnetic-bearing machine has one); seals and other
  // stators only where the study gives them
  const std::string where =
      model.rotor.configuration == RotorConfiguration::kRigidRotor
          ? "largest distance of the journal centre at this TDB's plane from the housing axis: the rigid rotor "
            "tilts, so at the magnetic bearings' and seals' planes it differs (their heights are not modelled yet)"
          : "largest distance of the journal centre from the housing axis (no tilt: the same at every plane)";
  verdicts.push_back(ExcursionVerdict("excursion_air_gap", "excursion against the magnetic-bearing air gap",
                                      "gaps.magnetic_bearing_air_gap", model.gaps.magnetic_bearing_air_gap, m, e, where));
  if (model.gaps.seal_clearance)
    verdicts.push_back(ExcursionVerdict("excursion_seal", "excursion against the seal clearance",
                                        "gaps.seal_clearance", model.gaps.seal_clearance, m, e, where));
  if (model.gaps.stator_clearance)
    verdicts.push_back(ExcursionVerdict("excursion_stator", "excursion against the stator clearance",
                                        "gaps.stator_clearance", model.gaps.stator_clearance, m, e, where));
  verdicts.push_back(RubVerdict("end_face_pv", "end-face pV while rubbing", m.peak_end_face_pv_Pa_m_s,
                                "materials.max_end_face_pv", model.materials.max_end_face_pv, "MPa*m/s", 1e6, e));
  verdicts.push_back(RubVerdict("end_face_power_density", "end-face friction power density",
                                m.peak_end_face_power_density_W_m2, "materials.max_end_face_power_density",
                                model.materials.max_end_face_power_density, "MW/m^2", 1e6, e));
  verdicts.push_back(TemperatureVerdict(model, m, e));
  verdicts.push_back(LubricantVerdict(model, m, e));
  verdicts.push_back(RunawayVerdict(model, m, e));
  verdicts.push_back(WhirlVerdict(m, e));
  verdicts.push_back(AuditVerdict(m, e, options));
  return verdicts;
}

VerdictState WorstState(const std::vector<Verdict>& verdicts) {
  if (verdicts.empty()) return VerdictState::kNotJudged;
  VerdictState worst = VerdictState::kPass;
  for (const Verdict& v : verdicts)
    if (Severity(v.state) > Severity(worst)) worst = v.state;
  return worst;
}

bool Trips(VerdictState state, VerdictState level) {
  if (level == VerdictState::kFail) return state == VerdictState::kFail;
  return state != VerdictState::kPass;
}

bool WorseVerdict(const Verdict& a, const Verdict& b) {
  if (Severity(a.state) != Severity(b.state)) return Severity(a.state) > Severity(b.state);
  return std::isfinite(a.margin) && !(a.margin >= b.margin);
}

std::vector<Verdict> WorstOf(const std::vector<std::pair<std::string, std::vector<Verdict>>>& sets) {
  std::vector<Verdict> worst;
  for (const auto& [source, verdicts] : sets) {
    for (const Verdict& v : verdicts) {
      Verdict sourced = v;
      sourced.reason = source + (v.reason.empty() ? "" : ": " + v.reason);
      auto it = std::find_if(worst.begin(), worst.end(), [&](const Verdict& w) { return w.name == v.name; });
      if (it == worst.end()) {
        worst.push_back(sourced);
        continue;
      }
      if (WorseVerdict(v, *it)) *it = sourced;
    }
  }
  return worst;
}

std::string VerdictLines(const std::vector<Verdict>& verdicts) {
  std::string text = fmt::format("verdicts: {}\n", VerdictStateName(WorstState(verdicts)));
  for (const Verdict& v : verdicts) {
    text += fmt::format("  {:<10} {:<22} {}, limit {}", VerdictStateName(v.state), v.title, v.value_text,
                        v.limit_text);
    if (v.state != VerdictState::kPass && !v.reason.empty()) text += ": " + v.reason;
    text += "\n";
  }
  return text;
}

}  // namespace tdb::study
