// The key registry: every contract key is there, with the right kind, and its accessor reaches its own field.
#include "study/model_keys.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tdb::study {
namespace {

// the model keys of the README and of the first study files, verbatim: the names users write
const char* const kContractKeys[] = {
    "rotor.mass", "rotor.polar_inertia", "rotor.eccentricity", "rotor.drop_speed",
    "tdb.bore_diameter", "tdb.outer_diameter", "tdb.width", "tdb.pitch_diameter", "tdb.end_face_outer_diameter",
    "tdb.radial_clearance", "tdb.axial_clearance", "tdb.inner_ring_mass", "tdb.outer_ring_mass",
    "tdb.inner_ring_inertia",
    "tdb.balls.radial_stiffness", "tdb.balls.radial_damping", "tdb.balls.axial_stiffness",
    "tdb.balls.axial_damping",
    "tdb.support.radial_stiffness", "tdb.support.radial_damping", "tdb.support.axial_stiffness",
    "tdb.support.axial_damping",
    "tdb.drag.model", "tdb.drag.friction", "tdb.drag.f0", "tdb.drag.viscosity",
    "contact.law", "contact.friction", "contact.kappa", "contact.radial.stiffness", "contact.radial.exponent",
    "contact.axial.stiffness", "contact.axial.exponent", "contact.slip_velocity",
    "contact.end_face_in_plane_friction", "contact.regularization_velocity",
    "thermal.enabled", "thermal.ambient_temperature", "thermal.expansion_load", "thermal.rubbing_heat_to_ring",
    "environment.gravity",
    "simulation.duration", "simulation.output_interval", "simulation.relative_tolerance",
    "simulation.settle_fraction",
};

// the other fields of core/parameters.h
const char* const kExtraKeys[] = {
    "tdb.balls.count", "tdb.balls.diameter", "tdb.balls.contact_angle", "tdb.balls.static_load_rating",
    "tdb.balls.hertz_constant", "tdb.drag.regularization_speed", "contact.restitution", "contact.radial.kappa",
    "contact.radial.damping", "contact.axial.kappa", "contact.axial.damping",
    "materials.rotor.elastic_modulus", "materials.rotor.poisson_ratio", "materials.rotor.thermal_conductivity",
    "materials.rotor.specific_heat", "materials.rotor.density", "materials.rotor.thermal_expansion",
    "materials.ring.elastic_modulus", "materials.ring.poisson_ratio", "materials.ring.thermal_conductivity",
    "materials.ring.specific_heat", "materials.ring.density", "materials.ring.thermal_expansion",
    "materials.ball.elastic_modulus", "materials.ball.poisson_ratio", "materials.ball.thermal_conductivity",
    "materials.ball.specific_heat", "materials.ball.density", "materials.ball.thermal_expansion",
    "materials.allowable_contact_stress", "materials.allowable_raceway_pressure", "materials.min_static_safety",
    "simulation.max_steps", "simulation.max_energy_residual",
    // the bearing set as a catalogue gives it, the gaps and the heat limits (docs/MODEL.md §12, §13)
    "tdb.bearing_count", "tdb.arrangement", "tdb.axial_preload", "tdb.balls.inner_groove_curvature",
    "tdb.balls.outer_groove_curvature", "tdb.balls.dynamic_load_rating", "gaps.magnetic_bearing_air_gap",
    "gaps.seal_clearance", "gaps.stator_clearance", "materials.max_end_face_pv",
    "materials.max_end_face_power_density", "thermal.lubricant_max_temperature",
    // the thermal network (docs/MODEL.md §5)
    "thermal.bearing_heat_to_balls", "thermal.rotor_node_length", "thermal.housing_mass", "thermal.housing_area",
    "thermal.housing_convection", "thermal.contact_conductance", "thermal.ball_contact_radius",
    "thermal.runaway_temperature", "thermal.resistance.rotor_ring", "thermal.resistance.ring_balls",
    "thermal.resistance.balls_outer", "thermal.resistance.outer_housing", "thermal.resistance.housing_ambient",
    "thermal.resistance.rotor_shaft", "thermal.resistance.rotor_ambient", "thermal.resistance.ring_ambient",
    // the whole drop (docs/MODEL.md §14)
    "braking.constant_torque", "braking.viscous_coefficient", "braking.windage_coefficient", "simulation.until",
    "simulation.standstill_speed", "simulation.end_speed", "simulation.at_runaway", "simulation.integration",
    "simulation.multiscale_tolerance", "simulation.max_speedup", "simulation.full_resolution_time",
    "simulation.envelope_interval",
    // the rigid rotor with tilt on two TDBs (docs/MODEL.md §17); and every tdb.* key again as tdb.lower.*
    "rotor.configuration", "rotor.transverse_inertia", "rotor.upper_tdb_height", "rotor.lower_tdb_height",
    "rotor.couple_unbalance", "rotor.couple_unbalance_phase", "rotor.release", "rotor.release_orbit_upper",
    "rotor.release_orbit_lower", "rotor.release_orbit_phase",
};

TEST(StudySchema, EveryContractKeyIsRegistered) {
  for (const char* key : kContractKeys) EXPECT_NE(FindKey(key), nullptr) << key;
  for (const char* key : kExtraKeys) EXPECT_NE(FindKey(key), nullptr) << key;
}

TEST(StudySchema, NothingElseIsRegisteredAndNothingTwice) {
  std::set<std::string> expected(std::begin(kContractKeys), std::end(kContractKeys));
  expected.insert(std::begin(kExtraKeys), std::end(kExtraKeys));
  std::set<std::string> lower;
  for (const std::string& key : expected)
    if (key.rfind("tdb.", 0) == 0) lower.insert("tdb.lower." + key.substr(4));
  expected.insert(lower.begin(), lower.end());
  std::set<std::string> registered;
  for (const KeySpec& spec : ModelKeys()) EXPECT_TRUE(registered.insert(spec.key).second) << spec.key;
  EXPECT_EQ(registered, expected);
}

TEST(StudySchema, KindsAndUnits) {
  EXPECT_EQ(FindKey("tdb.balls.count")->kind, ValueKind::kInteger);
  EXPECT_EQ(FindKey("simulation.max_steps")->kind, ValueKind::kInteger);
  EXPECT_EQ(FindKey("thermal.enabled")->kind, ValueKind::kBool);
  EXPECT_EQ(FindKey("contact.end_face_in_plane_friction")->kind, ValueKind::kBool);
  EXPECT_EQ(FindKey("tdb.inner_ring_inertia")->kind, ValueKind::kDerivedNumber);
  EXPECT_EQ(FindKey("thermal.rubbing_heat_to_ring")->kind, ValueKind::kDerivedNumber);
  EXPECT_EQ(FindKey("tdb.radial_clearance")->kind, ValueKind::kNumber);
  EXPECT_EQ(FindKey("tdb.radial_clearance")->SiUnit(), "m");
  EXPECT_EQ(FindKey("rotor.drop_speed")->SiUnit(), "rad/s");
  EXPECT_EQ(FindKey("tdb.balls.hertz_constant")->SiUnit(), "N/m^1.5");
  EXPECT_EQ(FindKey("contact.friction")->SiUnit(), "");
  const std::vector<std::string> laws = {"hunt_crossley", "lankarani_nikravesh", "flores", "linear"};
  EXPECT_EQ(FindKey("contact.law")->enum_names, laws);
  const std::vector<std::string> slip = {"contact_point", "paper_literal"};
  EXPECT_EQ(FindKey("contact.slip_velocity")->enum_names, slip);
  const std::vector<std::string> drag = {"palmgren", "constant_friction"};
  EXPECT_EQ(FindKey("tdb.drag.model")->enum_names, drag);
  for (const KeySpec& spec : ModelKeys()) EXPECT_FALSE(spec.meaning.empty()) << spec.key;
}

TEST(StudySchema, DefaultsComeFromTheStructs) {
  const StudyParameters defaults;
  EXPECT_EQ(FindKey("rotor.mass")->Default(), defaults.model.rotor.mass);
  EXPECT_EQ(FindKey("tdb.radial_clearance")->Default(), 0.3e-3);
  EXPECT_EQ(FindKey("tdb.balls.count")->Default(), 45.0);
  EXPECT_EQ(FindKey("contact.axial.stiffness")->Default(), 2.5e12);
  EXPECT_EQ(FindKey("materials.ball.elastic_modulus")->Default(), 310e9);
  EXPECT_EQ(FindKey("simulation.duration")->Default(), 1.0);
  EXPECT_FALSE(FindKey("tdb.inner_ring_inertia")->Default().has_value());
  EXPECT_EQ(FormatValue(*FindKey("contact.law"), FindKey("contact.law")->Default()), "hunt_crossley");
  EXPECT_EQ(FormatValue(*FindKey("thermal.enabled"), FindKey("thermal.enabled")->Default()),
            defaults.model.thermal.enabled ? "true" : "false");
  EXPECT_EQ(FormatValue(*FindKey("tdb.inner_ring_inertia"), std::nullopt), "derived");
}

TEST(StudySchema, DefaultsAreInsideTheirRanges) {
  for (const KeySpec& spec : ModelKeys()) {
    const KeyValue value = spec.Default();
    if (value && (spec.kind == ValueKind::kNumber || spec.kind == ValueKind::kInteger)) {
      EXPECT_TRUE(spec.range.Contains(*value)) << spec.key;
    }
  }
}

// The usual spans hold the sourced defaults, and the paper's designs are never warned about.
TEST(StudySchema, DefaultsAreInsideTheirUsualSpans) {
  int spans = 0;
  for (const KeySpec& spec : ModelKeys()) {
    if (!std::isfinite(spec.usual_low)) continue;
    ++spans;
    EXPECT_LT(spec.usual_low, spec.usual_high) << spec.key;
    EXPECT_FALSE(spec.usual_why.empty()) << spec.key;
    const KeyValue value = spec.Default();
    if (value) {
      EXPECT_TRUE(*value >= spec.usual_low && *value <= spec.usual_high) << spec.key;
    }
  }
  EXPECT_GE(spans, 15);
  EXPECT_TRUE(UnusualValues(StudyParameters{}).empty());
}

TEST(StudySchema, AValueOutsideItsUsualSpanIsNamedWithTheSpan) {
  StudyParameters p;
  p.model.contact.friction = 1e23;
  p.model.tdb.support.radial_stiffness = 1e-30;
  p.model.contact.radial.kappa = 50;  // the per-surface value when given
  const std::vector<UnusualValue> unusual = UnusualValues(p);
  ASSERT_EQ(unusual.size(), 3u);
  EXPECT_EQ(unusual[0].spec->key, "tdb.support.radial_stiffness");  // in the order of the keys
  EXPECT_EQ(unusual[0].Describe(),
            "tdb.support.radial_stiffness = 1e-30 N/m is outside its usual 1e+05 to 1e+11 N/m (from an elastomer "
            "mount (about 1e6 N/m) to a rigid steel housing (about 1e10 N/m))");
  EXPECT_EQ(unusual[1].spec->key, "contact.friction");
  EXPECT_EQ(unusual[2].spec->key, "contact.radial.kappa");
  EXPECT_DOUBLE_EQ(unusual[2].value, 50);
}

// Each accessor writes its own field and no other: set every key to a value unlike its default, one at a time.
TEST(StudySchema, AccessorsReachTheirOwnField) {
  const StudyParameters defaults;
  for (const KeySpec& spec : ModelKeys()) {
    SCOPED_TRACE(spec.key);
    StudyParameters changed;
    KeyValue value;
    switch (spec.kind) {
      case ValueKind::kBool: value = spec.Default().value() != 0 ? 0.0 : 1.0; break;
      case ValueKind::kEnum: value = spec.Default().value() == 0 ? 1.0 : 0.0; break;
      case ValueKind::kDerivedNumber:
      case ValueKind::kOptionalNumber: value = 0.123; break;
      default: value = spec.Default().value() + 1.0; break;
    }
    spec.set(changed, value);
    EXPECT_EQ(spec.get(changed), value);
    for (const KeySpec& other : ModelKeys()) {
      if (&other == &spec) continue;
      EXPECT_EQ(other.get(changed), other.get(defaults)) << "also changed " << other.key;
    }
    if (!RigidRotorOnlyKey(spec.key)) {
      EXPECT_FALSE(SameParameters(changed, defaults));
    } else {
      // a rigid-rotor key counts where the rigid rotor reads it
      StudyParameters rigid = defaults;
      rigid.model.rotor.configuration = RotorConfiguration::kRigidRotor;
      StudyParameters rigid_changed = changed;
      rigid_changed.model.rotor.configuration = RotorConfiguration::kRigidRotor;
      EXPECT_TRUE(SameParameters(changed, defaults));
      EXPECT_FALSE(SameParameters(rigid_changed, rigid));
    }
  }
}

TEST(StudySchema, EnumIndicesFollowTheEnumerators) {
  StudyParameters p;
  FindKey("contact.law")->set(p, 2.0);
  EXPECT_EQ(p.model.contact.law, ContactLaw::kFlores);
  FindKey("contact.law")->set(p, 3.0);
  EXPECT_EQ(p.model.contact.law, ContactLaw::kLinear);
  FindKey("contact.slip_velocity")->set(p, 1.0);
  EXPECT_EQ(p.model.contact.slip_velocity, SlipVelocityModel::kPaperLiteral);
  FindKey("tdb.drag.model")->set(p, 1.0);
  EXPECT_EQ(p.model.tdb.drag.model, DragModel::kConstantFriction);
}

TEST(StudySchema, SectionsAreContiguous) {
  // the YAML writer opens each section once: the keys of a section must not be interleaved with others
  std::set<std::string> closed;
  std::string previous;
  for (const KeySpec& spec : ModelKeys()) {
    std::vector<std::string> prefixes;
    for (std::size_t dot = spec.key.find('.'); dot != std::string::npos; dot = spec.key.find('.', dot + 1))
      prefixes.push_back(spec.key.substr(0, dot));
    for (const std::string& prefix : prefixes) EXPECT_EQ(closed.count(prefix), 0u) << spec.key << " reopens " << prefix;
    // every section of the previous key that this key is not in is now closed
    for (std::size_t dot = previous.find('.'); dot != std::string::npos; dot = previous.find('.', dot + 1)) {
      const std::string prefix = previous.substr(0, dot);
      if (spec.key.compare(0, prefix.size() + 1, prefix + ".") != 0) closed.insert(prefix);
    }
    previous = spec.key;
  }
}

TEST(StudySchema, RangeDescriptions) {
  EXPECT_EQ(FindKey("tdb.radial_clearance")->range.Describe("m"), "> 0");
  EXPECT_EQ(FindKey("contact.friction")->range.Describe(""), ">= 0");
  EXPECT_EQ(FindKey("contact.restitution")->range.Describe(""), "in (0, 1]");
  EXPECT_EQ(FindKey("materials.ring.poisson_ratio")->range.Describe(""), "in [0, 0.5)");
  EXPECT_EQ(FindKey("tdb.balls.count")->range.Describe(""), "in [3, 2147483647]");
}

TEST(StudySchema, NumbersRoundTrip) {
  for (double v : {0.3e-3, 8.335e8, 2.5e12, 1.0 / 3.0, 3000 * 2 * 3.14159265358979323846 / 60, 1e-300, 1e300})
    EXPECT_EQ(std::stod(FormatNumber(v)), v) << FormatNumber(v);
  EXPECT_EQ(FormatNumber(0.0003), "0.0003");
  EXPECT_EQ(FormatNumber(3000), "3000");
}

}  // namespace
}  // namespace tdb::study

namespace tdb::study {
namespace {

// ---- the whole drop (docs/MODEL.md §14): the braking keys, the run-until options and the torque table

TEST(WholeDropKeys, KindsUnitsAndDefaultsAreTodaysBehaviour) {
  // new keys default to what a run did before them: no braking, to the duration, seize (runaway did not end a
  // run, but nothing ran past it either in the paper's 1 s drops), auto integration (full for drops <= 2 s)
  EXPECT_EQ(FindKey("braking.constant_torque")->SiUnit(), "N*m");
  EXPECT_EQ(FindKey("braking.viscous_coefficient")->SiUnit(), "N*m*s/rad");
  EXPECT_EQ(FindKey("braking.windage_coefficient")->SiUnit(), "N*m*s^2/rad^2");
  for (const char* key : {"braking.constant_torque", "braking.viscous_coefficient", "braking.windage_coefficient"}) {
    EXPECT_EQ(FindKey(key)->Default(), 0.0) << key;
    EXPECT_EQ(FindKey(key)->range.Describe(""), ">= 0") << key;
  }
  const std::vector<std::string> until = {"duration", "standstill", "speed"};
  EXPECT_EQ(FindKey("simulation.until")->enum_names, until);
  EXPECT_EQ(FormatValue(*FindKey("simulation.until"), FindKey("simulation.until")->Default()), "duration");
  const std::vector<std::string> runaway = {"seize", "continue"};
  EXPECT_EQ(FindKey("simulation.at_runaway")->enum_names, runaway);
  const std::vector<std::string> integration = {"auto", "full", "multiscale"};
  EXPECT_EQ(FindKey("simulation.integration")->enum_names, integration);
  EXPECT_EQ(FindKey("simulation.end_speed")->kind, ValueKind::kOptionalNumber);
  EXPECT_EQ(FormatValue(*FindKey("simulation.end_speed"), std::nullopt), "none");
  EXPECT_EQ(FindKey("simulation.envelope_interval")->kind, ValueKind::kDerivedNumber);
  EXPECT_NEAR(*FindKey("simulation.standstill_speed")->Default(), 10 * kRpm, 1e-15);
  EXPECT_EQ(FindKey("simulation.multiscale_tolerance")->range.Describe(""), "in (0, 0.1]");
  // the enum indices follow the enumerators
  StudyParameters p;
  FindKey("simulation.until")->set(p, 1.0);
  FindKey("simulation.at_runaway")->set(p, 1.0);
  FindKey("simulation.integration")->set(p, 2.0);
  EXPECT_EQ(p.options.until, RunUntil::kStandstill);
  EXPECT_EQ(p.options.at_runaway, AtRunaway::kContinue);
  EXPECT_EQ(p.options.integration, TimeIntegration::kMultiscale);
}

TEST(WholeDropKeys, TheTorqueTableIsATableKeyOfTheBrakingSection) {
  ASSERT_EQ(TableKeys().size(), 1u);
  const TableKeySpec* table = FindTableKey("braking.torque_table");
  ASSERT_NE(table, nullptr);
  EXPECT_EQ(FindKey("braking.torque_table"), nullptr);  // not a number key
  EXPECT_TRUE(table->Default().empty());
  EXPECT_FALSE(table->meaning.empty());
  EXPECT_EQ(SiUnitName(table->x.dimension), "rad/s");
  EXPECT_EQ(SiUnitName(table->y.dimension), "N*m");
  // the effective-study writer puts it after the number keys of its section: there must be some
  const std::string section = table->key.substr(0, table->key.rfind('.') + 1);
  int in_section = 0;
  for (const KeySpec& spec : ModelKeys()) in_section += spec.key.rfind(section, 0) == 0;
  EXPECT_GE(in_section, 1);
  // its accessor reaches the model's table and nothing else
  StudyParameters changed;
  table->set(changed, {{0.0, 0.0}, {314.0, 120.0}});
  EXPECT_EQ(changed.model.braking.torque_table.size(), 2u);
  EXPECT_DOUBLE_EQ(changed.model.braking.torque_table[1].second, 120.0);
  const StudyParameters defaults;
  for (const KeySpec& spec : ModelKeys()) EXPECT_EQ(spec.get(changed), spec.get(defaults)) << spec.key;
  EXPECT_FALSE(SameParameters(changed, defaults));
  StudyParameters same = defaults;
  table->set(same, {{0.0, 0.0}, {314.0, 120.0}});
  EXPECT_TRUE(SameParameters(changed, same));
}

TEST(WholeDropKeys, TableRowsAreJudgedRowByRow) {
  const TableKeySpec& table = *FindTableKey("braking.torque_table");
  EXPECT_FALSE(FindTableProblem(table, {}));
  EXPECT_FALSE(FindTableProblem(table, {{0, 0}, {314.159, 120}, {628.3, 400}}));
  // a negative torque: the row and the column
  const auto negative = FindTableProblem(table, {{0, 0}, {314.159, -5}});
  ASSERT_TRUE(negative);
  EXPECT_EQ(negative->row, 1u);
  EXPECT_FALSE(negative->in_x);
  EXPECT_EQ(negative->message, "torque must be >= 0, got -5 N*m");
  // speeds not ascending, equal speeds too (a step is not a function of the speed)
  const auto descending = FindTableProblem(table, {{100 * kRpm, 0}, {3000 * kRpm, 1}, {1000 * kRpm, 2}});
  ASSERT_TRUE(descending);
  EXPECT_EQ(descending->row, 2u);
  EXPECT_TRUE(descending->in_x);
  EXPECT_NE(descending->message.find("speeds must be strictly ascending"), std::string::npos);
  EXPECT_NE(descending->message.find("(1000 rpm) after 314.1592653589793 rad/s (3000 rpm)"), std::string::npos)
      << descending->message;
  EXPECT_TRUE(FindTableProblem(table, {{10, 0}, {10, 1}}));
  const auto speed = FindTableProblem(table, {{-1, 0}});
  ASSERT_TRUE(speed);
  EXPECT_EQ(speed->message, "speed must be >= 0, got -1 rad/s (-9.5493 rpm)");
}

TEST(WholeDropKeys, TableTextInSiAndForAPerson) {
  const TableKeySpec& table = *FindTableKey("braking.torque_table");
  EXPECT_EQ(FormatTable(table, {}), "[]");
  const TableRows rows = {{0, 0}, {3000 * kRpm, 120}, {6000 * kRpm, 400.5}};
  EXPECT_EQ(FormatTable(table, rows), "[[0, 0], [314.1592653589793, 120], [628.3185307179587, 400.5]]");
  EXPECT_EQ(FormatTable(table, rows, /*readable=*/true),
            "[[0 rpm, 0 N*m], [3000 rpm, 120 N*m], [6000 rpm, 400.5 N*m]]");
}

// the braking coefficients as drive makers quote them, per r/min, convert exactly enough to SI
TEST(WholeDropKeys, BrakingUnits) {
  EXPECT_EQ(JoinedUnitNamesFor(Dimension::kTorque), "N*m, kN*m");
  EXPECT_EQ(JoinedUnitNamesFor(Dimension::kRotaryDamping), "N*m*s/rad, N*m/rpm");
  EXPECT_EQ(JoinedUnitNamesFor(Dimension::kWindage), "N*m*s^2/rad^2, N*m/rpm^2");
  EXPECT_EQ(ToSi(*FindUnit("kN*m"), std::string_view("5.4")), 5400.0);
  // 1 N*m per r/min is 60 / (2 pi) N*m per rad/s
  EXPECT_NEAR(ToSi(*FindUnit("N*m/rpm"), 1.0), 60 / (2 * kPi), 1e-12);
  // a windage torque of 50 N*m at 6000 r/min: c_w = 50 / 6000^2 N*m/rpm^2 = 50 / 628.3^2 N*m*s^2/rad^2
  EXPECT_NEAR(ToSi(*FindUnit("N*m/rpm^2"), 50.0 / (6000.0 * 6000.0)), 50.0 / std::pow(6000 * kRpm, 2), 1e-15);
}

// a run-down study's time limit of an hour is no slip of the unit, while a week is unusual
TEST(WholeDropKeys, AnHourLongDropIsUsual) {
  StudyParameters p;
  p.options.duration = 3600;
  EXPECT_TRUE(UnusualValues(p).empty());
  EXPECT_EQ(LikelyMeantUnit(*FindKey("simulation.duration"), 3600), nullptr);
  p.options.duration = 7 * 86400;
  ASSERT_EQ(UnusualValues(p).size(), 1u);
  EXPECT_EQ(UnusualValues(p)[0].spec->key, "simulation.duration");
}

}  // namespace
}  // namespace tdb::study
