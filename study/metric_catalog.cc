#include "study/metric_catalog.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/metrics.h"
#include "core/thermal_network.h"
#include "optim/design_problem.h"

namespace tdb::study {
namespace {

std::vector<MetricInfo> BuildCatalog() {
  // the scalar metrics of docs/MODEL.md §8, by name
  const std::vector<MetricInfo> scalars = {
      {"first_axial_impact_s", "s", "time of the first axial contact onset (the free fall: sqrt(2 c_a / g))"},
      {"peak_axial_force_N", "N", "largest axial contact force, checked at every integrator step"},
      {"peak_axial_force_time_s", "s", "when the axial force peaked"},
      {"peak_radial_force_N", "N", "largest radial contact force, checked at every integrator step"},
      {"peak_radial_force_time_s", "s", "when the radial force peaked"},
      {"settled_radial_force_N", "N", "mean radial contact force over the settle window (the last settle_fraction)"},
      {"settled_radial_force_min_N", "N", "lowest radial contact force over the settle window"},
      {"settled_radial_force_max_N", "N", "highest radial contact force over the settle window"},
      {"orbit_radius_m", "m", "mean distance of the journal centre from the housing axis over the settle window"},
      {"whirl_speed_rad_s", "rad/s", "mean rate of the journal's orbit angle over the settle window"},
      {"rotor_speed_rad_s", "rad/s", "mean rotor spin over the settle window"},
      {"ring_speed_rad_s", "rad/s", "mean inner-ring spin over the settle window"},
      {"whirl_ratio", "-", "whirl speed / rotor speed over the settle window (1: rolling, < 1: whip)"},
      {"whirl_state", "-",
       "the settled orbit's class as its index: 0 no_contact, 1 bouncing, 2 synchronous_whirl, 3 subsynchronous_whip, "
       "4 supersynchronous_whirl, 5 backward_whirl (docs/MODEL.md §8)"},
      {"directivity_index", "-", "(forward - backward) / (forward + backward) power of the orbit spectrum"},
      {"radial_contact_fraction", "-", "share of the settle window in radial contact"},
      {"ring_spinup_time_s", "s", "from the first axial impact until the inner ring reaches 95 % of the rotor speed"},
      {"peak_radial_contact_stress_Pa", "Pa", "Hertz line-contact pressure of the journal in the bore at the peak "
                                              "radial force"},
      {"peak_axial_contact_pressure_Pa", "Pa", "mean end-face pressure at the peak axial force"},
      {"peak_contact_stress_Pa", "Pa", "the larger of the two contact stresses above"},
      {"ks_radial_force_N", "N", "Kreisselmeier-Steinhauser smooth upper bound of the peak radial force, for "
                                 "gradient-based optimizers"},
      {"ks_axial_force_N", "N", "Kreisselmeier-Steinhauser smooth upper bound of the peak axial force"},
      {"energy_residual", "-", "largest |E + W - E(0)| / E_ref of the energy audit (docs/MODEL.md §6)"},
      {"inner_ring_heating_rate_K_per_s", "K/s", "least-squares slope of the inner-ring temperature over the "
                                                 "settle window"},
      {"peak_thermal_load_N", "N", "largest thermally induced bearing load F_th (paper §2.3)"},
      {"peak_ball_load_N", "N", "largest ball load of the bearing set over the drop (docs/MODEL.md §12)"},
      {"peak_raceway_pressure_Pa", "Pa", "largest Hertz pressure of a ball on either raceway (elliptical contact)"},
      {"peak_static_equivalent_load_N", "N", "largest static equivalent load P0 = X0 F_r + Y0 F_a of the set (ISO 76)"},
      {"static_load_rating_N", "N", "basic static load rating C0 of the set (ISO 76)"},
      {"min_static_safety", "-", "static safety factor s0 = C0 / max P0 (ISO 76)"},
      {"rolling_damage", "-", "Miner sum of revolutions over the ISO 281 rating life: an indicator, not a life"},
      {"peak_excursion_m", "m", "largest distance of the journal centre from the housing axis, where the magnetic "
                                "bearings and seals are centred (docs/MODEL.md §13)"},
      {"peak_excursion_time_s", "s", "when the largest excursion occurred"},
      {"peak_bore_excursion_m", "m", "largest distance of the journal centre from the inner ring's centre (the "
                                     "clearance plus the contact's approach)"},
      {"peak_end_face_pv_Pa_m_s", "Pa*m/s", "largest mean end-face pressure times area-mean sliding speed while the "
                                            "shoulder rubs (docs/MODEL.md §13)"},
      {"peak_end_face_power_density_W_m2", "W/m^2", "largest end-face friction power per area, mu p v"},
      {"thermal_runaway", "-", "1 when thermal runaway was detected (docs/MODEL.md §5.5), else 0"},
      {"thermal_runaway_time_s", "s", "when thermal runaway was detected"},
      {"time_to_standstill_s", "s", "when the rotor spin fell to simulation.standstill_speed (null: it did not within "
                                    "the run) (docs/MODEL.md §14)"},
      {"end_rotor_speed_rad_s", "rad/s", "rotor spin at the end of the run (standstill, end speed, runaway or the "
                                         "time limit)"},
      {"whip_to_synchronous_time_s", "s", "first change from whip (backward or subsynchronous) to synchronous whirl "
                                          "along the run-down (null: none)"},
      {"whip_to_synchronous_speed_rad_s", "rad/s", "rotor spin at that change: the limit speed met on the way down"},
      {"max_speedup", "-", "largest speed-up of the slow states the multiscale integration used (1: fully "
                           "resolved; docs/MODEL.md §14.3)"},
      {"solver.steps", "-", "integrator steps"},
      {"solver.rhs_evaluations", "-", "right-hand-side evaluations"},
      {"solver.events", "-", "contact events (root returns)"},
      {"solver.wall_time_s", "s", "wall time of the integration"},
  };
  const char* const mechanisms[][2] = {
      {"contact_damping_radial", "Hunt-Crossley damping of the radial contact"},
      {"contact_damping_axial", "Hunt-Crossley damping of the axial contact"},
      {"friction_radial", "Coulomb friction of the journal on the bore"},
      {"friction_end_face", "friction on the end face"},
      {"bearing_drag", "the bearing's drag torque"},
      {"ball_damping", "the ball set's damping"},
      {"support_damping", "the support's damping"},
      {"braking", "the run-down braking (drive, air, process; not heat of the TDB)"}};

  std::vector<MetricInfo> catalog;
  for (const std::string& name : optim::DesignMetricNames()) {
    MetricInfo info;
    info.name = name;
    for (const MetricInfo& s : scalars)
      if (s.name == name) info = s;
    const std::size_t dot = name.find('.');
    const std::string group = name.substr(0, dot), member = dot == std::string::npos ? "" : name.substr(dot + 1);
    if (group == "dissipated_energy") {
      info.unit = "J";
      for (const auto& [mechanism, what] : mechanisms)
        if (member == mechanism) info.meaning = std::string("work dissipated by ") + what + " over the run";
    } else if (group == "temperature_rise_K") {
      info.unit = "K";
      info.meaning = "largest rise of the " + member + " node's temperature above ambient (docs/MODEL.md §5)";
    } else if (group == "max_temperature_K") {
      info.unit = "K";
      info.meaning = "highest temperature of the " + member + " node over the whole run";
    } else if (group == "max_temperature_time_s") {
      info.unit = "s";
      info.meaning = "when the " + member + " node reached its highest temperature";
    } else if (group == "heating_rate_K_per_s") {
      info.unit = "K/s";
      info.meaning = "least-squares slope of the " + member + " node's temperature over the settle window";
    } else if (name.rfind("is_", 0) == 0) {
      info.unit = "-";
      info.meaning = "1 when the settled whirl state is " + name.substr(3) + ", else 0 (a constraint, not an objective)";
    }
    if (info.meaning.empty() || info.unit.empty())
      throw std::logic_error("metric '" + name + "' has no entry in study/metric_catalog.cc");
    catalog.push_back(info);
  }
  return catalog;
}

}  // namespace

const std::vector<MetricInfo>& MetricCatalog() {
  static const std::vector<MetricInfo> catalog = BuildCatalog();
  return catalog;
}

const MetricInfo* FindMetricInfo(std::string_view name) {
  for (const MetricInfo& info : MetricCatalog())
    if (info.name == name) return &info;
  return nullptr;
}

std::string ReadableMetricValue(std::string_view name, double si) {
  if (!std::isfinite(si)) return "n/a";
  const MetricInfo* info = FindMetricInfo(name);
  const std::string unit = info ? info->unit : "-";
  if (unit == "m") return fmt::format("{:.4g} mm", si * 1e3);
  if (unit == "N") return fmt::format("{:.4g} kN", si * 1e-3);
  if (unit == "Pa") return fmt::format("{:.4g} MPa", si * 1e-6);
  if (unit == "K" && name.rfind("max_temperature_K", 0) == 0) return fmt::format("{:.4g} degC", si - 273.15);
  return unit == "-" ? fmt::format("{:.4g}", si) : fmt::format("{:.4g} {}", si, unit);
}

}  // namespace tdb::study
