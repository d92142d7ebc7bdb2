#include "core/parameters.h"

#include "core/bearing_capacity.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace tdb {
namespace {

// "KEY: must be RULE, got VALUE UNIT" in SI; the edge adds the file location.
ParameterProblem Problem(const std::string& key, const std::string& rule, double value, const char* unit) {
  std::ostringstream out;
  out.precision(6);
  out << "must be " << rule << ", got " << value << (unit[0] ? " " : "") << unit;
  return {key, out.str()};
}

std::string Fmt(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

#define TDB_REQUIRE(cond, key, rule, value, unit) \
  if (!(cond)) return Problem(key, rule, value, unit)

std::optional<ParameterProblem> FindMaterialProblem(const std::string& prefix, const MaterialParameters& m) {
  TDB_REQUIRE(m.elastic_modulus > 0, prefix + ".elastic_modulus", "> 0", m.elastic_modulus, "Pa");
  TDB_REQUIRE(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5, prefix + ".poisson_ratio", "in [0, 0.5)",
              m.poisson_ratio, "");
  TDB_REQUIRE(m.thermal_conductivity > 0, prefix + ".thermal_conductivity", "> 0", m.thermal_conductivity,
              "W/(m*K)");
  TDB_REQUIRE(m.specific_heat > 0, prefix + ".specific_heat", "> 0", m.specific_heat, "J/(kg*K)");
  TDB_REQUIRE(m.density > 0, prefix + ".density", "> 0", m.density, "kg/m^3");
  TDB_REQUIRE(m.thermal_expansion >= 0, prefix + ".thermal_expansion", ">= 0", m.thermal_expansion, "1/K");
  return std::nullopt;
}

std::optional<ParameterProblem> FindSurfaceProblem(const std::string& prefix, const ContactSurfaceParameters& s) {
  TDB_REQUIRE(s.stiffness > 0, prefix + ".stiffness", "> 0", s.stiffness, "N/m^n");
  TDB_REQUIRE(s.exponent >= 1.0 && s.exponent <= 3.0, prefix + ".exponent", "in [1, 3]", s.exponent, "");
  if (s.kappa) TDB_REQUIRE(*s.kappa >= 0, prefix + ".kappa", ">= 0", *s.kappa, "s/m");
  TDB_REQUIRE(s.damping >= 0, prefix + ".damping", ">= 0", s.damping, "N*s/m");
  return std::nullopt;
}

}  // namespace

double JournalRadius(const TdbParameters& tdb) { return 0.5 * tdb.bore_diameter - tdb.radial_clearance; }
double EndFaceInnerRadius(const TdbParameters& tdb) { return 0.5 * tdb.bore_diameter; }
double EndFaceOuterRadius(const TdbParameters& tdb) { return 0.5 * tdb.end_face_outer_diameter; }

std::optional<ParameterProblem> FindProblem(const ModelParameters& p) {
  const RotorParameters& r = p.rotor;
  TDB_REQUIRE(r.mass > 0, "rotor.mass", "> 0", r.mass, "kg");
  TDB_REQUIRE(r.polar_inertia > 0, "rotor.polar_inertia", "> 0", r.polar_inertia, "kg*m^2");
  TDB_REQUIRE(r.eccentricity >= 0, "rotor.eccentricity", ">= 0", r.eccentricity, "m");
  TDB_REQUIRE(r.drop_speed >= 0, "rotor.drop_speed", ">= 0", r.drop_speed, "rad/s");

  const TdbParameters& t = p.tdb;
  TDB_REQUIRE(t.bore_diameter > 0, "tdb.bore_diameter", "> 0", t.bore_diameter, "m");
  TDB_REQUIRE(t.outer_diameter > t.bore_diameter, "tdb.outer_diameter",
              "larger than tdb.bore_diameter (" + Fmt(t.bore_diameter) + " m)", t.outer_diameter, "m");
  TDB_REQUIRE(t.pitch_diameter > t.bore_diameter && t.pitch_diameter < t.outer_diameter, "tdb.pitch_diameter",
              "between tdb.bore_diameter and tdb.outer_diameter (" + Fmt(t.bore_diameter) + " .. " +
                  Fmt(t.outer_diameter) + " m)",
              t.pitch_diameter, "m");
  TDB_REQUIRE(t.end_face_outer_diameter > t.bore_diameter && t.end_face_outer_diameter <= t.outer_diameter,
              "tdb.end_face_outer_diameter",
              "larger than tdb.bore_diameter and at most tdb.outer_diameter (" + Fmt(t.bore_diameter) + " .. " +
                  Fmt(t.outer_diameter) + " m)",
              t.end_face_outer_diameter, "m");
  TDB_REQUIRE(t.width > 0, "tdb.width", "> 0", t.width, "m");
  TDB_REQUIRE(t.radial_clearance > 0 && t.radial_clearance < 0.5 * t.bore_diameter, "tdb.radial_clearance",
              "> 0 and below the bore radius (" + Fmt(0.5 * t.bore_diameter) + " m)", t.radial_clearance, "m");
  TDB_REQUIRE(t.axial_clearance > 0, "tdb.axial_clearance", "> 0", t.axial_clearance, "m");
  TDB_REQUIRE(t.inner_ring_mass > 0, "tdb.inner_ring_mass", "> 0", t.inner_ring_mass, "kg");
  TDB_REQUIRE(t.outer_ring_mass > 0, "tdb.outer_ring_mass", "> 0", t.outer_ring_mass, "kg");
  if (t.inner_ring_inertia)
    TDB_REQUIRE(*t.inner_ring_inertia > 0, "tdb.inner_ring_inertia", "> 0", *t.inner_ring_inertia, "kg*m^2");

  const BallSetParameters& b = t.balls;
  TDB_REQUIRE(b.radial_stiffness > 0, "tdb.balls.radial_stiffness", "> 0", b.radial_stiffness, "N/m");
  TDB_REQUIRE(b.radial_damping >= 0, "tdb.balls.radial_damping", ">= 0", b.radial_damping, "N*s/m");
  TDB_REQUIRE(b.axial_stiffness > 0, "tdb.balls.axial_stiffness", "> 0", b.axial_stiffness, "N/m");
  TDB_REQUIRE(b.axial_damping >= 0, "tdb.balls.axial_damping", ">= 0", b.axial_damping, "N*s/m");
  TDB_REQUIRE(b.count >= 3, "tdb.balls.count", ">= 3", b.count, "");
  TDB_REQUIRE(b.diameter > 0 && b.diameter < 0.5 * (t.outer_diameter - t.bore_diameter), "tdb.balls.diameter",
              "> 0 and below the ring section (" + Fmt(0.5 * (t.outer_diameter - t.bore_diameter)) + " m)",
              b.diameter, "m");
  TDB_REQUIRE(b.contact_angle > 0 && b.contact_angle < 0.5 * kPi, "tdb.balls.contact_angle", "in (0, pi/2)",
              b.contact_angle, "rad");
  if (b.static_load_rating)
    TDB_REQUIRE(*b.static_load_rating > 0, "tdb.balls.static_load_rating", "> 0", *b.static_load_rating, "N");
  if (b.hertz_constant)
    TDB_REQUIRE(*b.hertz_constant > 0, "tdb.balls.hertz_constant", "> 0", *b.hertz_constant, "N/m^1.5");
  TDB_REQUIRE(b.inner_groove_curvature > 0.5 && b.inner_groove_curvature <= 1, "tdb.balls.inner_groove_curvature",
              "in (0.5, 1] (groove radius over ball diameter)", b.inner_groove_curvature, "");
  TDB_REQUIRE(b.outer_groove_curvature > 0.5 && b.outer_groove_curvature <= 1, "tdb.balls.outer_groove_curvature",
              "in (0.5, 1] (groove radius over ball diameter)", b.outer_groove_curvature, "");
  if (b.dynamic_load_rating)
    TDB_REQUIRE(*b.dynamic_load_rating > 0, "tdb.balls.dynamic_load_rating", "> 0", *b.dynamic_load_rating, "N");
  TDB_REQUIRE(t.bearing_count == 1 || t.bearing_count == 2, "tdb.bearing_count", "1 or 2", t.bearing_count, "");
  TDB_REQUIRE(t.axial_preload >= 0, "tdb.axial_preload", ">= 0", t.axial_preload, "N");

  const SupportParameters& s = t.support;
  TDB_REQUIRE(s.radial_stiffness > 0, "tdb.support.radial_stiffness", "> 0", s.radial_stiffness, "N/m");
  TDB_REQUIRE(s.radial_damping >= 0, "tdb.support.radial_damping", ">= 0", s.radial_damping, "N*s/m");
  TDB_REQUIRE(s.axial_stiffness > 0, "tdb.support.axial_stiffness", "> 0", s.axial_stiffness, "N/m");
  TDB_REQUIRE(s.axial_damping >= 0, "tdb.support.axial_damping", ">= 0", s.axial_damping, "N*s/m");

  const DragParameters& d = t.drag;
  TDB_REQUIRE(d.friction >= 0, "tdb.drag.friction", ">= 0", d.friction, "");
  TDB_REQUIRE(d.f0 >= 0, "tdb.drag.f0", ">= 0", d.f0, "");
  TDB_REQUIRE(d.viscosity >= 0, "tdb.drag.viscosity", ">= 0", d.viscosity, "m^2/s");
  TDB_REQUIRE(d.regularization_speed > 0, "tdb.drag.regularization_speed", "> 0", d.regularization_speed,
              "rad/s");

  const ContactParameters& c = p.contact;
  TDB_REQUIRE(c.friction >= 0, "contact.friction", ">= 0", c.friction, "");
  TDB_REQUIRE(c.kappa >= 0, "contact.kappa", ">= 0", c.kappa, "s/m");
  TDB_REQUIRE(c.restitution > 0 && c.restitution <= 1, "contact.restitution", "in (0, 1]", c.restitution, "");
  TDB_REQUIRE(c.regularization_velocity > 0, "contact.regularization_velocity", "> 0", c.regularization_velocity,
              "m/s");
  if (auto problem = FindSurfaceProblem("contact.radial", c.radial)) return problem;
  if (auto problem = FindSurfaceProblem("contact.axial", c.axial)) return problem;

  if (auto problem = FindMaterialProblem("materials.rotor", p.materials.rotor)) return problem;
  if (auto problem = FindMaterialProblem("materials.ring", p.materials.ring)) return problem;
  if (auto problem = FindMaterialProblem("materials.ball", p.materials.ball)) return problem;
  TDB_REQUIRE(p.materials.allowable_contact_stress > 0, "materials.allowable_contact_stress", "> 0",
              p.materials.allowable_contact_stress, "Pa");
  TDB_REQUIRE(p.materials.allowable_raceway_pressure > 0, "materials.allowable_raceway_pressure", "> 0",
              p.materials.allowable_raceway_pressure, "Pa");
  TDB_REQUIRE(p.materials.min_static_safety > 0, "materials.min_static_safety", "> 0", p.materials.min_static_safety,
              "");

  const ThermalParameters& th = p.thermal;
  TDB_REQUIRE(th.ambient_temperature > 0, "thermal.ambient_temperature", "> 0 K", th.ambient_temperature, "K");
  if (th.rubbing_heat_to_ring)
    TDB_REQUIRE(*th.rubbing_heat_to_ring >= 0 && *th.rubbing_heat_to_ring <= 1, "thermal.rubbing_heat_to_ring",
                "in [0, 1]", *th.rubbing_heat_to_ring, "");
  if (th.bearing_heat_to_balls)
    TDB_REQUIRE(*th.bearing_heat_to_balls >= 0 && *th.bearing_heat_to_balls <= 1, "thermal.bearing_heat_to_balls",
                "in [0, 1]", *th.bearing_heat_to_balls, "");
  TDB_REQUIRE(th.rotor_node_length > 0, "thermal.rotor_node_length", "> 0", th.rotor_node_length, "m");
  TDB_REQUIRE(th.housing_mass > 0, "thermal.housing_mass", "> 0", th.housing_mass, "kg");
  TDB_REQUIRE(th.housing_area > 0, "thermal.housing_area", "> 0", th.housing_area, "m^2");
  TDB_REQUIRE(th.housing_convection >= 0, "thermal.housing_convection", ">= 0", th.housing_convection, "W/(m^2*K)");
  TDB_REQUIRE(th.contact_conductance > 0, "thermal.contact_conductance", "> 0", th.contact_conductance, "W/(m^2*K)");
  TDB_REQUIRE(th.ball_contact_radius > 0, "thermal.ball_contact_radius", "> 0", th.ball_contact_radius, "m");
  TDB_REQUIRE(th.runaway_temperature > th.ambient_temperature, "thermal.runaway_temperature",
              "above thermal.ambient_temperature (" + Fmt(th.ambient_temperature) + " K)", th.runaway_temperature, "K");
  {
    const ThermalResistanceOverrides& r = th.resistance;
    const std::pair<const char*, const std::optional<double>*> paths[] = {
        {"thermal.resistance.rotor_ring", &r.rotor_ring},       {"thermal.resistance.ring_balls", &r.ring_balls},
        {"thermal.resistance.balls_outer", &r.balls_outer},     {"thermal.resistance.outer_housing", &r.outer_housing},
        {"thermal.resistance.housing_ambient", &r.housing_ambient}, {"thermal.resistance.rotor_shaft", &r.rotor_shaft},
        {"thermal.resistance.rotor_ambient", &r.rotor_ambient}, {"thermal.resistance.ring_ambient", &r.ring_ambient}};
    for (const auto& [key, value] : paths)
      if (*value) TDB_REQUIRE(**value > 0, key, "> 0 (use a large value to cut a path)", **value, "K/W");
  }

  TDB_REQUIRE(th.lubricant_max_temperature > th.ambient_temperature, "thermal.lubricant_max_temperature",
              "above thermal.ambient_temperature (" + Fmt(th.ambient_temperature) + " K)",
              th.lubricant_max_temperature, "K");
  const MaterialsParameters& mat = p.materials;
  if (mat.max_end_face_pv)
    TDB_REQUIRE(*mat.max_end_face_pv > 0, "materials.max_end_face_pv", "> 0", *mat.max_end_face_pv, "Pa*m/s");
  if (mat.max_end_face_power_density)
    TDB_REQUIRE(*mat.max_end_face_power_density > 0, "materials.max_end_face_power_density", "> 0",
                *mat.max_end_face_power_density, "W/m^2");
  {
    const GapParameters& g = p.gaps;
    const std::pair<const char*, const std::optional<double>*> gaps[] = {
        {"gaps.magnetic_bearing_air_gap", &g.magnetic_bearing_air_gap},
        {"gaps.seal_clearance", &g.seal_clearance},
        {"gaps.stator_clearance", &g.stator_clearance}};
    for (const auto& [key, value] : gaps)
      if (*value) TDB_REQUIRE(**value > 0, key, "> 0", **value, "m");
  }

  {
    const BrakingParameters& b = p.braking;
    TDB_REQUIRE(b.constant_torque >= 0, "braking.constant_torque", ">= 0", b.constant_torque, "N*m");
    TDB_REQUIRE(b.viscous_coefficient >= 0, "braking.viscous_coefficient", ">= 0", b.viscous_coefficient,
                "N*m*s/rad");
    TDB_REQUIRE(b.windage_coefficient >= 0, "braking.windage_coefficient", ">= 0", b.windage_coefficient,
                "N*m*s^2/rad^2");
    for (std::size_t i = 0; i < b.torque_table.size(); ++i) {
      const auto& [speed, torque] = b.torque_table[i];
      TDB_REQUIRE(std::isfinite(speed) && speed >= 0, "braking.torque_table",
                  "a speed >= 0 in row " + std::to_string(i + 1), speed, "rad/s");
      TDB_REQUIRE(std::isfinite(torque) && torque >= 0, "braking.torque_table",
                  "a torque >= 0 in row " + std::to_string(i + 1), torque, "N*m");
      if (i > 0)
        TDB_REQUIRE(speed > b.torque_table[i - 1].first, "braking.torque_table",
                    "speeds strictly ascending (row " + std::to_string(i + 1) + " after " +
                        Fmt(b.torque_table[i - 1].first) + " rad/s)",
                    speed, "rad/s");
    }
  }

  TDB_REQUIRE(p.environment.gravity >= 0, "environment.gravity", ">= 0", p.environment.gravity, "m/s^2");
  if (r.configuration == RotorConfiguration::kSinglePlane && r.release != RotorRelease::kAtRest)
    return ParameterProblem{"rotor.release", "orbit is the rigid rotor's release (rotor.configuration: "
                                             "rigid_rotor) only, for now; the single plane is released at rest"};

  // the rigid rotor's geometry and its lower bearing (docs/MODEL.md §17)
  if (r.configuration == RotorConfiguration::kRigidRotor) {
    TDB_REQUIRE(r.transverse_inertia > 0 && std::isfinite(r.transverse_inertia), "rotor.transverse_inertia", "> 0",
                r.transverse_inertia, "kg*m^2");
    TDB_REQUIRE(std::isfinite(r.upper_tdb_height), "rotor.upper_tdb_height", "a finite height", r.upper_tdb_height,
                "m");
    TDB_REQUIRE(std::isfinite(r.lower_tdb_height) && r.lower_tdb_height < r.upper_tdb_height,
                "rotor.lower_tdb_height", "below rotor.upper_tdb_height (" + Fmt(r.upper_tdb_height) + " m)",
                r.lower_tdb_height, "m");
    TDB_REQUIRE(r.couple_unbalance >= 0 && r.couple_unbalance < 0.1, "rotor.couple_unbalance",
                "in [0, 0.1) rad (a small tilt of the principal axis)", r.couple_unbalance, "rad");
    TDB_REQUIRE(std::isfinite(r.couple_unbalance_phase), "rotor.couple_unbalance_phase", "a finite angle",
                r.couple_unbalance_phase, "rad");
    ModelParameters lower = LowerBearingModel(p);
    lower.rotor.configuration = RotorConfiguration::kSinglePlane;
    lower.rotor.release = RotorRelease::kAtRest;
    if (std::optional<ParameterProblem> problem = FindProblem(lower)) {
      if (problem->key.rfind("tdb.", 0) == 0) problem->key = "tdb.lower." + problem->key.substr(4);
      return problem;
    }
    TDB_REQUIRE(r.release_orbit_upper >= 0 && r.release_orbit_upper < p.tdb.radial_clearance,
                "rotor.release_orbit_upper", "in [0, tdb.radial_clearance) (" + Fmt(p.tdb.radial_clearance) + " m)",
                r.release_orbit_upper, "m");
    TDB_REQUIRE(r.release_orbit_lower >= 0 && r.release_orbit_lower < p.lower_tdb.radial_clearance,
                "rotor.release_orbit_lower",
                "in [0, tdb.lower.radial_clearance) (" + Fmt(p.lower_tdb.radial_clearance) + " m)",
                r.release_orbit_lower, "m");
    TDB_REQUIRE(std::isfinite(r.release_orbit_phase), "rotor.release_orbit_phase", "a finite angle",
                r.release_orbit_phase, "rad");
  }
  return std::nullopt;
}

double BrakingTorqueMagnitude(const BrakingParameters& b, double speed, double* derivative) {
  const double w = std::abs(speed);
  double torque = b.constant_torque + b.viscous_coefficient * w + b.windage_coefficient * w * w;
  double slope = b.viscous_coefficient + 2 * b.windage_coefficient * w;
  const auto& table = b.torque_table;
  if (!table.empty()) {
    if (w <= table.front().first) {
      torque += table.front().second;
    } else if (w >= table.back().first) {
      torque += table.back().second;
    } else {
      const auto upper = std::upper_bound(table.begin(), table.end(), w,
                                          [](double v, const std::pair<double, double>& row) { return v < row.first; });
      const auto lower = upper - 1;
      const double s = (upper->second - lower->second) / (upper->first - lower->first);
      torque += lower->second + s * (w - lower->first);
      slope += s;
    }
  }
  if (derivative) *derivative = slope;
  return torque;
}

std::optional<ParameterProblem> FindProblem(const SimulationOptions& o) {
  TDB_REQUIRE(o.duration > 0, "simulation.duration", "> 0", o.duration, "s");
  TDB_REQUIRE(o.output_interval > 0 && o.output_interval <= o.duration, "simulation.output_interval",
              "> 0 and at most simulation.duration (" + Fmt(o.duration) + " s)", o.output_interval, "s");
  TDB_REQUIRE(o.relative_tolerance > 0 && o.relative_tolerance <= 1e-2, "simulation.relative_tolerance",
              "in (0, 1e-2]", o.relative_tolerance, "");
  TDB_REQUIRE(o.settle_fraction > 0 && o.settle_fraction <= 1, "simulation.settle_fraction", "in (0, 1]",
              o.settle_fraction, "");
  TDB_REQUIRE(o.max_steps > 0, "simulation.max_steps", "> 0", static_cast<double>(o.max_steps), "");
  if (o.max_energy_residual)
    TDB_REQUIRE(*o.max_energy_residual > 0 && *o.max_energy_residual <= 1, "simulation.max_energy_residual",
                "in (0, 1]", *o.max_energy_residual, "");
  TDB_REQUIRE(o.standstill_speed > 0, "simulation.standstill_speed", "> 0", o.standstill_speed, "rad/s");
  if (o.until == RunUntil::kSpeed) {
    if (!o.end_speed) return ParameterProblem{"simulation.end_speed", "is required with simulation.until: speed "
                                                                      "(the rotor speed at which the drop ends)"};
  }
  if (o.end_speed) TDB_REQUIRE(*o.end_speed > 0, "simulation.end_speed", "> 0", *o.end_speed, "rad/s");
  TDB_REQUIRE(o.multiscale_tolerance > 0 && o.multiscale_tolerance <= 0.1, "simulation.multiscale_tolerance",
              "in (0, 0.1]", o.multiscale_tolerance, "");
  TDB_REQUIRE(o.max_speedup >= 1, "simulation.max_speedup", ">= 1", o.max_speedup, "");
  TDB_REQUIRE(o.full_resolution_time > 0, "simulation.full_resolution_time", "> 0", o.full_resolution_time, "s");
  if (o.envelope_interval)
    TDB_REQUIRE(*o.envelope_interval >= o.output_interval, "simulation.envelope_interval",
                ">= simulation.output_interval (" + Fmt(o.output_interval) + " s)", *o.envelope_interval, "s");
  return std::nullopt;
}

std::optional<ParameterProblem> FindRunProblem(const ModelParameters& model, const SimulationOptions& o) {
  const double drop = std::abs(model.rotor.drop_speed);
  if (o.until == RunUntil::kStandstill && !(drop > o.standstill_speed))
    return ParameterProblem{"simulation.until", "standstill needs rotor.drop_speed (" + Fmt(drop / kRpm) +
                                                    " r/min) above simulation.standstill_speed (" +
                                                    Fmt(o.standstill_speed / kRpm) + " r/min)"};
  if (o.until == RunUntil::kSpeed && o.end_speed && !(drop > *o.end_speed))
    return ParameterProblem{"simulation.end_speed", "must be below rotor.drop_speed (" + Fmt(drop / kRpm) +
                                                        " r/min), got " + Fmt(*o.end_speed / kRpm) + " r/min"};
  // the rigid rotor's drop (core/rigid_rotor_simulation.h) is integrated in full to its duration, for now
  if (model.rotor.configuration == RotorConfiguration::kRigidRotor && o.until != RunUntil::kDuration)
    return ParameterProblem{"simulation.until",
                            "rotor.configuration = rigid_rotor runs to simulation.duration (until: duration) only, "
                            "for now"};
  if (model.rotor.configuration == RotorConfiguration::kRigidRotor && o.integration == TimeIntegration::kMultiscale)
    return ParameterProblem{"simulation.integration",
                            "rotor.configuration = rigid_rotor is integrated in full (integration: full or auto) "
                            "only, for now"};
  return std::nullopt;
}

double EnergyResidualLimit(const SimulationOptions& options) {
  return options.max_energy_residual.value_or(std::max(1e-4, 0.1 * options.relative_tolerance));
}

#undef TDB_REQUIRE

namespace {

// Combined contact modulus E* of two bodies: 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
double CombinedModulus(const MaterialParameters& a, const MaterialParameters& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.elastic_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.elastic_modulus);
}

// Thermal effusivity sqrt(k rho c_p) [W s^0.5/(m^2 K)]: how two bodies in sliding contact share its heat.
double Effusivity(const MaterialParameters& m) {
  return std::sqrt(m.thermal_conductivity * m.density * m.specific_heat);
}

}  // namespace

double Iso76F0(double gamma) {
  // ISO 76:2006, f0 of radial and angular contact groove ball bearings at gamma = 0, 0.01, ..., 0.40
  constexpr int kPoints = 41;
  constexpr double kF0[kPoints] = {14.7, 14.9, 15.1, 15.3, 15.5, 15.7, 15.9, 16.1, 16.3, 16.5, 16.4, 16.1, 15.9, 15.6,
                                   15.4, 15.2, 14.9, 14.7, 14.4, 14.2, 14.0, 13.7, 13.5, 13.2, 13.0, 12.8, 12.5, 12.3,
                                   12.1, 11.8, 11.6, 11.4, 11.2, 10.9, 10.7, 10.5, 10.3, 10.0, 9.8,  9.6,  9.4};
  if (!(gamma > 0)) return kF0[0];
  const double position = gamma / 0.01;
  if (position >= kPoints - 1) return kF0[kPoints - 1];
  const int i = static_cast<int>(position);
  return kF0[i] + (position - i) * (kF0[i + 1] - kF0[i]);
}

namespace {

// The derived defaults of one bearing plane's model (its tdb, the contact, the heat network's partitions).
ModelParameters ResolvePlaneDefaults(const ModelParameters& model) {
  ModelParameters p = model;
  TdbParameters& t = p.tdb;
  const double r1 = EndFaceInnerRadius(t);
  const double r2 = EndFaceOuterRadius(t);

  // thick ring between bore and end-face (shoulder) radius: J = m (R_1^2 + R_2^2) / 2
  if (!t.inner_ring_inertia) t.inner_ring_inertia = 0.5 * t.inner_ring_mass * (r1 * r1 + r2 * r2);

  BallSetParameters& b = t.balls;
  const double dw_mm = b.diameter * 1e3;
  if (!b.static_load_rating) {
    // ISO 76: C0 = f0 i Z Dw^2 cos(alpha) [N, mm], one row (i = 1), f0 from ISO 76's table (Iso76F0)
    const double gamma = b.diameter * std::cos(b.contact_angle) / t.pitch_diameter;
    b.static_load_rating = Iso76F0(gamma) * 1.0 * b.count * dw_mm * dw_mm * std::cos(b.contact_angle);
  }
  if (!b.hertz_constant) {
    // Palmgren's point-contact approach for steel on steel, delta = 4.36e-4 Q^(2/3) Dw^(-1/3) [mm, N], i.e.
    // Q = 1.099e5 Dw^(1/2) delta^(3/2) per contact; inner and outer contact in series halve the approach
    // (factor 2^-1.5); scaled by E* of the hybrid pair (ring steel on Si3N4) over E* of steel on steel
    // (114 GPa); summed over the Z balls. Converted from N/mm^1.5 to N/m^1.5 (factor 1e4.5).
    const double per_contact = 1.099e5 * std::sqrt(dw_mm);
    const double series = per_contact / std::pow(2.0, 1.5);
    const double steel = 208e9 / (2.0 * (1 - 0.3 * 0.3));
    const double hybrid = CombinedModulus(p.materials.ring, p.materials.ball);
    b.hertz_constant = b.count * series * (hybrid / steel) * std::pow(10.0, 4.5);
  }

  if (!b.dynamic_load_rating) {
    // ISO 281: C = b_m f_c (i cos alpha)^0.7 Z^(2/3) D_w^1.8 from the complement and groove curvatures
    const BearingSet set = BearingSetOf(p);
    if (set.IsValid()) b.dynamic_load_rating = Iso281DynamicLoadRating(set);
  }

  if (!p.contact.radial.kappa) p.contact.radial.kappa = p.contact.kappa;
  if (!p.contact.axial.kappa) p.contact.axial.kappa = p.contact.kappa;

  if (!p.thermal.rubbing_heat_to_ring) {
    // rubbing heat partition by thermal effusivity sqrt(k rho c_p) of the two bodies (Blok's partition for
    // two semi-infinite bodies in contact)
    const double ring = Effusivity(p.materials.ring);
    const double rotor = Effusivity(p.materials.rotor);
    p.thermal.rubbing_heat_to_ring = ring / (ring + rotor);
  }
  if (!p.thermal.bearing_heat_to_balls) {
    // drag heat is made at the ball/raceway contacts: the same partition between Si3N4 ball and GCr15 race
    const double ball = Effusivity(p.materials.ball);
    const double race = Effusivity(p.materials.ring);
    p.thermal.bearing_heat_to_balls = ball / (ball + race);
  }
  return p;
}

}  // namespace

ModelParameters ResolveDerivedDefaults(const ModelParameters& model) {
  ModelParameters p = ResolvePlaneDefaults(model);
  p.lower_tdb = ResolvePlaneDefaults(LowerBearingModel(model)).tdb;
  return p;
}

ModelParameters LowerBearingModel(const ModelParameters& model) {
  ModelParameters lower = model;
  lower.tdb = model.lower_tdb;
  return lower;
}

}  // namespace tdb
