// Study files -> structs: values and units, and every error path with its exact located message.
#include "cli/study_loader.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/effective_study.h"
#include "cli/embedded_study.h"
#include "tests/cli/study_text_support.h"

namespace tdb::cli {
namespace {

using tdb_test::ErrorOf;

Study Load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return tdb_test::LoadStudy(yaml, overrides);
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kRpm = 2 * kPi / 60;

// a study that sets no key (an empty file is refused): what the --set tests start from
constexpr char kNoKeys[] = "rotor:\n";



// an empty file is refused (tests/cli/input_refusal_test.cc); a study of empty sections is all defaults
TEST(StudyLoader, EmptySectionsAreAllDefaults) {
  const Study study = Load("study:\nrotor:\n");
  EXPECT_EQ(study.name, "s");
  EXPECT_EQ(study.kind, StudyKind::kSimulate);
  EXPECT_TRUE(SameParameters(study.parameters, StudyParameters{}));
}

TEST(StudyLoader, NumbersUnitsAndKinds) {
  const Study study = Load(
      "study: {name: case1, kind: simulate, description: a drop}\n"
      "rotor:\n"
      "  mass: 2500\n"
      "  drop_speed: 6000 rpm\n"
      "tdb:\n"
      "  radial_clearance: \"0.25 mm\"\n"
      "  balls: {count: 40, contact_angle: 15 deg}\n"
      "  drag.model: constant_friction\n"
      "tdb.inner_ring_inertia: 0.02\n"
      "contact: {law: flores, end_face_in_plane_friction: no}\n"
      "thermal: {ambient_temperature: 40 degC}\n"
      "materials.ring.elastic_modulus: 200 GPa\n"
      "simulation: {duration: 20 ms, max_steps: 1e6}\n");
  const ModelParameters& m = study.parameters.model;
  EXPECT_EQ(study.name, "case1");
  EXPECT_EQ(study.description, "a drop");
  EXPECT_EQ(m.rotor.mass, 2500);
  EXPECT_NEAR(m.rotor.drop_speed, 6000 * 2 * kPi / 60, 1e-12);
  EXPECT_NEAR(m.tdb.radial_clearance, 0.25e-3, 1e-18);
  EXPECT_EQ(m.tdb.balls.count, 40);
  EXPECT_NEAR(m.tdb.balls.contact_angle, 15 * kPi / 180, 1e-15);
  EXPECT_EQ(m.tdb.drag.model, DragModel::kConstantFriction);
  EXPECT_EQ(m.tdb.inner_ring_inertia.value(), 0.02);
  EXPECT_EQ(m.contact.law, ContactLaw::kFlores);
  EXPECT_FALSE(m.contact.end_face_in_plane_friction);
  EXPECT_NEAR(m.thermal.ambient_temperature, 313.15, 1e-12);
  EXPECT_EQ(m.materials.ring.elastic_modulus, 200e9);
  EXPECT_NEAR(study.parameters.options.duration, 0.02, 1e-15);
  EXPECT_EQ(study.parameters.options.max_steps, 1000000);
}

TEST(StudyLoader, SetOverridesTheFile) {
  const Study study = Load("tdb: {radial_clearance: 0.3 mm}\n",
                           {"tdb.radial_clearance=0.4 mm", "contact.law=linear", "study.name=other",
                            "tdb.inner_ring_inertia=derived", "thermal.enabled=true"});
  EXPECT_NEAR(study.parameters.model.tdb.radial_clearance, 0.4e-3, 1e-18);
  EXPECT_EQ(study.parameters.model.contact.law, ContactLaw::kLinear);
  EXPECT_EQ(study.name, "other");
  EXPECT_FALSE(study.parameters.model.tdb.inner_ring_inertia.has_value());
  EXPECT_TRUE(study.parameters.model.thermal.enabled);
}

// ---- syntax

TEST(StudyLoaderErrors, MalformedYaml) {
  EXPECT_EQ(ErrorOf("rotor:\n  mass: [1, 2\n"), "s.yaml:3:1: YAML syntax error: end of sequence flow not found");
  EXPECT_EQ(ErrorOf("rotor:\n  mass: 1\n bad\n"), "s.yaml:3:2: YAML syntax error: end of map not found");
  EXPECT_EQ(ErrorOf("rotor: {mass: 1\n"), "s.yaml:2:1: YAML syntax error: end of map flow not found");
}

// ---- keys

TEST(StudyLoaderErrors, UnknownKey) {
  EXPECT_EQ(ErrorOf("rotor:\n  mass: 1\n  colour: red\n"),
            "s.yaml:3:3: rotor.colour: unknown key; the keys of 'rotor' are: mass, polar_inertia, eccentricity, "
            "drop_speed, configuration, transverse_inertia, upper_tdb_height, lower_tdb_height, couple_unbalance, "
            "couple_unbalance_phase, release, release_orbit_upper, release_orbit_lower, release_orbit_phase (`tdb init` "
            "writes every key with its meaning)");
  EXPECT_EQ(ErrorOf("foo: 1\n"),
            "s.yaml:1:1: foo: unknown section; a study has: study, rotor, tdb, contact, materials, thermal, "
            "gaps, braking, environment, simulation, sweep, optimize, calibrate");
}

TEST(StudyLoaderErrors, MisspeltKeyWithSuggestion) {
  EXPECT_EQ(ErrorOf("tdb:\n  radial_clearence: 0.3 mm\n"),
            "s.yaml:2:3: tdb.radial_clearence: unknown key; did you mean 'tdb.radial_clearance'?");
  EXPECT_EQ(ErrorOf("contact:\n  law: flores\n  fricton: 0.1\n"),
            "s.yaml:3:3: contact.fricton: unknown key; did you mean 'contact.friction'?");
  EXPECT_EQ(ErrorOf("tdb.radial_clearence: 1\n"),
            "s.yaml:1:1: tdb.radial_clearence: unknown key; did you mean 'tdb.radial_clearance'?");
  EXPECT_EQ(ErrorOf("tbd:\n  width: 1\n"), "s.yaml:1:1: tbd: unknown key; did you mean 'tdb'?");
  EXPECT_EQ(ErrorOf("tdb:\n  ball:\n    count: 40\n"), "s.yaml:2:3: tdb.ball: unknown key; did you mean 'tdb.balls'?");
  EXPECT_EQ(ErrorOf("tdb:\n  friction: 0.1\n"),
            "s.yaml:2:3: tdb.friction: unknown key; did you mean 'tdb.drag.friction'?");
  EXPECT_EQ(SuggestKey("simulation.duraton"), "simulation.duration");
  EXPECT_EQ(SuggestKey("rotor.completely_different"), "");
}

TEST(StudyLoaderErrors, KeySetTwice) {
  EXPECT_EQ(ErrorOf("tdb:\n  width: 1\ntdb.width: 2\n"), "s.yaml:3:1: tdb.width: set twice (first at 2:3); keep one");
}

TEST(StudyLoaderErrors, EachKindHasItsSection) {
  // sweep: its section is checked (tests/cli/sweep_test.cc has the rest)
  EXPECT_EQ(ErrorOf("study:\n  kind: sweep\nsweep:\n  cases: 3\n"),
            "s.yaml:4:3: sweep.cases: unknown key; the keys of 'sweep' are: parameters, limit_speed_tolerance, "
            "spectrum_max_frequency");
  // optimize: it needs its section (tests/cli/optimize_cli_test.cc has the rest)
  EXPECT_EQ(ErrorOf("study: {kind: optimize}\n"),
            "s.yaml:1:15: optimize: a study of kind optimize needs an optimize section (`tdb init --kind optimize`)");
  EXPECT_EQ(ErrorOf("optimize: {}\n"),
            "s.yaml:1:1: optimize: the optimize section is for study.kind 'optimize', and this study is of kind "
            "'simulate'");
  // calibrate: it needs its section (tests/cli/calibrate_cli_test.cc has the rest)
  EXPECT_EQ(ErrorOf("study: {kind: calibrate}\n"),
            "s.yaml:1:15: calibrate: a study of kind calibrate needs a calibrate section (`tdb init --kind "
            "calibrate`)");
  EXPECT_EQ(ErrorOf("calibrate:\n  data: x.csv\n"),
            "s.yaml:1:1: calibrate: the calibrate section is for study.kind 'calibrate', and this study is of kind "
            "'simulate'");
  EXPECT_EQ(ErrorOf("study: {kind: simulat}\n"),
            "s.yaml:1:15: study.kind: must be one of simulate, sweep, optimize, calibrate; got 'simulat'");
}

// ---- types

TEST(StudyLoaderErrors, WrongType) {
  EXPECT_EQ(ErrorOf("rotor:\n  mass: {value: 3}\n"),
            "s.yaml:2:9: rotor.mass: expected a number in kg or a string '<number> <unit>' (kg, g); got a map");
  EXPECT_EQ(ErrorOf("rotor:\n  mass: abc\n"),
            "s.yaml:2:9: rotor.mass: expected a number in kg or a string '<number> <unit>' (kg, g); got 'abc'");
  EXPECT_EQ(ErrorOf("contact:\n  friction: true\n"),
            "s.yaml:2:13: contact.friction: expected a number; got the boolean 'true'");
  EXPECT_EQ(ErrorOf("contact:\n  law: 3\n"),
            "s.yaml:2:8: contact.law: expected one of hunt_crossley, lankarani_nikravesh, flores, linear; got the "
            "number 3");
  EXPECT_EQ(ErrorOf("contact:\n  law: hunt_crosley\n"),
            "s.yaml:2:8: contact.law: must be one of hunt_crossley, lankarani_nikravesh, flores, linear; got "
            "'hunt_crosley'; did you mean 'hunt_crossley'?");
  EXPECT_EQ(ErrorOf("thermal:\n  enabled: 1\n"), "s.yaml:2:12: thermal.enabled: expected true or false, got '1'");
  EXPECT_EQ(ErrorOf("tdb:\n  balls:\n    count: 4.5\n"), "s.yaml:3:12: tdb.balls.count: must be an integer, got 4.5");
  EXPECT_EQ(ErrorOf("rotor: 3\n"),
            "s.yaml:1:8: rotor: is a section: expected its keys beneath it (mass, polar_inertia, eccentricity, "
            "drop_speed, configuration, transverse_inertia, upper_tdb_height, lower_tdb_height, couple_unbalance, "
            "couple_unbalance_phase, release, release_orbit_upper, release_orbit_lower, release_orbit_phase), got '3'");
  EXPECT_EQ(ErrorOf("rotor:\n  mass:\n"),
            "s.yaml:2:3: rotor.mass: expected a number in kg or a string '<number> <unit>' (kg, g); got nothing");
  EXPECT_EQ(ErrorOf("- 1\n- 2\n"),
            "s.yaml:1:1: study file: a study is a map of sections (study, rotor, tdb, contact, ...), got a list");
}

// ---- units

TEST(StudyLoaderErrors, UnknownUnit) {
  EXPECT_EQ(ErrorOf("tdb:\n  radial_clearance: 0.3 mmm\n"),
            "s.yaml:2:21: tdb.radial_clearance: unknown unit 'mmm'; tdb.radial_clearance is a length: use m, mm, "
            "um (or a bare number in m)");
}

TEST(StudyLoaderErrors, UnitOfTheWrongDimension) {
  EXPECT_EQ(ErrorOf("tdb:\n  radial_clearance: 0.3 rpm\n"),
            "s.yaml:2:21: tdb.radial_clearance: unit 'rpm' is for an angular speed, but tdb.radial_clearance is a "
            "length: use m, mm, um");
  EXPECT_EQ(ErrorOf("contact:\n  friction: 0.1 mm\n"),
            "s.yaml:2:13: contact.friction: is a plain number: write it without a unit (got unit 'mm')");
}

TEST(StudyLoaderErrors, StiffnessUnitMustMatchTheExponent) {
  EXPECT_EQ(ErrorOf("contact:\n  axial:\n    stiffness: 2.5e12 N/m\n"),
            "s.yaml:3:16: contact.axial.stiffness: unit 'N/m' is for the exponent n = 1, but contact.axial.exponent "
            "is 1.5: write it in N/m^1.5 or N/mm^1.5");
  EXPECT_EQ(ErrorOf("contact:\n  radial:\n    stiffness: 5e9 N/m\n    exponent: 1.2\n"),
            "s.yaml:3:16: contact.radial.stiffness: unit 'N/m' is for the exponent n = 1, but "
            "contact.radial.exponent is 1.2: write it as a bare number in N/m^1.2");
  EXPECT_EQ(ErrorOf("contact:\n  axial:\n    stiffness: 7.9e7 N/mm^1.5\n"), "(accepted)");
}

// ---- ranges

TEST(StudyLoaderErrors, OutOfRange) {
  EXPECT_EQ(ErrorOf("rotor:\n  mass: -3\n"), "s.yaml:2:9: rotor.mass: must be > 0, got -3 kg");
  EXPECT_EQ(ErrorOf("tdb:\n  axial_clearance: -1 mm\n"),
            "s.yaml:2:20: tdb.axial_clearance: must be > 0, got -0.001 m (written as '-1 mm')");
  EXPECT_EQ(ErrorOf("contact:\n  restitution: 1.5\n"), "s.yaml:2:16: contact.restitution: must be in (0, 1], got 1.5");
  EXPECT_EQ(ErrorOf("tdb:\n  balls:\n    contact_angle: 95 deg\n"),
            "s.yaml:3:20: tdb.balls.contact_angle: must be in (0, pi/2) rad, i.e. (0, 90) deg, got "
            "1.6580627893946132 rad (written as '95 deg')");
  EXPECT_EQ(ErrorOf("tdb:\n  balls:\n    count: 2\n"), "s.yaml:3:12: tdb.balls.count: must be in [3, 2147483647], got 2");
  EXPECT_EQ(ErrorOf("study:\n  name: a/b\n"),
            "s.yaml:2:9: study.name: must be usable as a folder name (runs/<name>/): not empty, no '/', got 'a/b'");
}

// ---- contradictory values (the cross-field rules of the core)

TEST(StudyLoaderErrors, ClearanceNotPositive) {
  EXPECT_EQ(ErrorOf("tdb:\n  radial_clearance: 0\n"), "s.yaml:2:21: tdb.radial_clearance: must be > 0, got 0 m");
}

TEST(StudyLoaderErrors, FrictionNegative) {
  EXPECT_EQ(ErrorOf("contact:\n  friction: -0.1\n"), "s.yaml:2:13: contact.friction: must be >= 0, got -0.1");
}

TEST(StudyLoaderErrors, DurationNotPositive) {
  EXPECT_EQ(ErrorOf("simulation:\n  duration: 0 s\n"), "s.yaml:2:13: simulation.duration: must be > 0, got 0 s");
}

TEST(StudyLoaderErrors, EndFaceOuterDiameterNotAboveTheBore) {
  EXPECT_EQ(ErrorOf("tdb:\n  end_face_outer_diameter: 180 mm\n"),
            "s.yaml:2:28: tdb.end_face_outer_diameter: must be larger than tdb.bore_diameter and at most "
            "tdb.outer_diameter (0.19 .. 0.26 m), got 0.18 m");
  // the end-face diameter kept its default: the message points at the bore that contradicts it
  EXPECT_EQ(ErrorOf("tdb:\n  outer_diameter: 300 mm\n  pitch_diameter: 240 mm\n  bore_diameter: 220 mm\n"),
            "s.yaml:4:18: tdb.end_face_outer_diameter: must be larger than tdb.bore_diameter and at most "
            "tdb.outer_diameter (0.22 .. 0.3 m), got 0.21 m (the default; the conflict is with tdb.bore_diameter, "
            "set here)");
}

TEST(StudyLoaderErrors, OutputIntervalLongerThanTheDuration) {
  EXPECT_EQ(ErrorOf("simulation:\n  duration: 0.05 ms\n"),
            "s.yaml:2:13: simulation.output_interval: must be > 0 and at most simulation.duration (5e-05 s), got "
            "0.0001 s (the default; the conflict is with simulation.duration, set here)");
}

TEST(StudyLoaderErrors, RunawayTemperatureNotAboveTheAmbient) {
  EXPECT_EQ(ErrorOf("thermal:\n  ambient_temperature: 200 degC\n"),
            "s.yaml:2:24: thermal.runaway_temperature: must be above thermal.ambient_temperature (473.15 K), got "
            "423.15 K (the default; the conflict is with thermal.ambient_temperature, set here)");
}

// ---- --set

TEST(StudyLoaderErrors, BadSetKey) {
  EXPECT_EQ(ErrorOf(kNoKeys, {"tdb.radial_clearence=0.3 mm"}),
            "--set tdb.radial_clearence=0.3 mm: tdb.radial_clearence: unknown key; did you mean "
            "'tdb.radial_clearance'?");
  EXPECT_EQ(ErrorOf(kNoKeys, {"tdb"}), "--set tdb: expected KEY=VALUE, e.g. --set tdb.radial_clearance=\"0.3 mm\"");
  EXPECT_EQ(ErrorOf(kNoKeys, {"tdb.balls=3"}),
            "--set tdb.balls=3: tdb.balls: is a section, not a key; set one of its keys: radial_stiffness, "
            "radial_damping, axial_stiffness, axial_damping, count, diameter, contact_angle, static_load_rating, "
            "hertz_constant, inner_groove_curvature, outer_groove_curvature, dynamic_load_rating");
  EXPECT_EQ(ErrorOf(kNoKeys, {"sweep.cases=3"}),
            "--set sweep.cases=3: sweep.cases: unknown key; the keys of 'sweep' are: parameters, "
            "limit_speed_tolerance, spectrum_max_frequency");
}

TEST(StudyLoaderErrors, BadSetValue) {
  EXPECT_EQ(ErrorOf(kNoKeys, {"tdb.radial_clearance=-0.3 mm"}),
            "--set tdb.radial_clearance=-0.3 mm: tdb.radial_clearance: must be > 0, got -0.0003 m (written as "
            "'-0.3 mm')");
  EXPECT_EQ(ErrorOf(kNoKeys, {"rotor.drop_speed=fast"}),
            "--set rotor.drop_speed=fast: rotor.drop_speed: expected a number in rad/s or a string '<number> "
            "<unit>' (rad/s, rpm, r/min, Hz); got 'fast'");
  EXPECT_EQ(ErrorOf(kNoKeys, {"rotor.mass=[1"}),
            "--set rotor.mass=[1: rotor.mass: cannot read the value: end of sequence flow not found");
  EXPECT_EQ(ErrorOf(kNoKeys, {"study.kind=sweep"}),
            "--set study.kind=sweep: study.kind: a sweep needs a sweep section: the keys it varies, e.g. sweep: "
            "{parameters: [{key: rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, count: 15}]}");
  // the override wins over the file, and the cross-field rule points at it
  EXPECT_EQ(ErrorOf("tdb: {bore_diameter: 190 mm}\n", {"tdb.end_face_outer_diameter=0.15"}),
            "--set tdb.end_face_outer_diameter=0.15: tdb.end_face_outer_diameter: must be larger than "
            "tdb.bore_diameter and at most tdb.outer_diameter (0.19 .. 0.26 m), got 0.15 m");
}

TEST(StudyLoaderErrors, PassOrder) {
  // a key error is reported before a type error that comes earlier in the file
  EXPECT_EQ(ErrorOf("rotor: {mass: abc}\ntdb: {widht: 1}\n"),
            "s.yaml:2:7: tdb.widht: unknown key; did you mean 'tdb.width'?");
  // a unit error before a range error that comes earlier
  EXPECT_EQ(ErrorOf("rotor: {mass: -1}\ntdb: {width: 1 rpm}\n").substr(0, 22), "s.yaml:2:14: tdb.width");
}

TEST(StudyLoaderErrors, MissingFile) {
  try {
    LoadStudyFile("/nonexistent/study.yaml");
    FAIL() << "accepted a missing file";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "/nonexistent/study.yaml: cannot open: No such file or directory");
  }
}

// ---- the effective study

TEST(EffectiveStudy, RoundTripIsExact) {
  const std::string source =
      "study: {name: rt, description: \"two\\nlines \\\"quoted\\\"\"}\n"
      "rotor: {drop_speed: 4321 rpm, eccentricity: 0.013 mm}\n"
      "tdb: {radial_clearance: 0.27 mm, balls: {contact_angle: 27 deg, hertz_constant: 1.5e10}}\n"
      "contact: {law: linear, radial: {kappa: 0.05}}\n"
      "thermal: {ambient_temperature: 23.4 degC}\n"
      "simulation: {duration: 0.1, output_interval: 1e-4}\n";
  const Study first = Load(source);
  const std::string once = EffectiveStudyYaml(first);
  const Study second = Load(once);
  const std::string twice = EffectiveStudyYaml(second);
  EXPECT_EQ(once, twice);
  EXPECT_EQ(second.name, "rt");
  EXPECT_EQ(second.description, "two\nlines \"quoted\"");
  // the effective study holds the derived values the first parse left to derive
  const StudyParameters resolved{ResolveDerivedDefaults(first.parameters.model), first.parameters.options};
  EXPECT_TRUE(SameParameters(resolved, second.parameters));
  EXPECT_TRUE(SameParameters(resolved, Load(twice).parameters));
}

TEST(EffectiveStudy, EmbeddedDefaultStudyRoundTrips) {
  const Study study = LoadEmbeddedDefaultStudy();
  EXPECT_EQ(study.name, "default_design");
  EXPECT_EQ(study.kind, StudyKind::kOptimize);
  const std::string once = EffectiveStudyYaml(study);
  EXPECT_EQ(EffectiveStudyYaml(Load(once)), once);
}

TEST(EffectiveStudy, EveryKeyWithUnitAndDerivedMarks) {
  const std::string text = EffectiveStudyYaml(Load(kNoKeys));
  // a single-plane study leaves the rigid rotor's keys out; a rigid-rotor study writes them all
  const std::string rigid = EffectiveStudyYaml(Load("rotor:\n  configuration: rigid_rotor\n"));
  for (const KeySpec& spec : ModelKeys()) {
    const std::string last = spec.key.substr(spec.key.rfind('.') + 1);
    if (!RigidRotorOnlyKey(spec.key)) {
      EXPECT_NE(text.find(" " + last + ": "), std::string::npos) << spec.key;
    }
    EXPECT_NE(rigid.find(" " + last + ": "), std::string::npos) << spec.key;
  }
  EXPECT_EQ(text.find("transverse_inertia"), std::string::npos);
  EXPECT_EQ(text.find("  lower:"), std::string::npos);
  EXPECT_NE(rigid.find("\n  lower:"), std::string::npos);
  EXPECT_EQ(EffectiveStudyYaml(Load(rigid)), rigid);
  EXPECT_NE(text.find("  radial_clearance: 0.0003"), std::string::npos);
  EXPECT_NE(text.find("# [m] = 0.3 mm; radial drop clearance"), std::string::npos);
  EXPECT_NE(text.find("# [kg*m^2] inner-ring polar moment of inertia J_b; derived: thick ring"), std::string::npos);
  EXPECT_EQ(text.find("derived\n"), std::string::npos);  // every derived value is resolved
  // an explicit value that is not the derived one says so
  const std::string set = EffectiveStudyYaml(Load("tdb: {inner_ring_inertia: 0.5}\n"));
  EXPECT_NE(set.find("inner_ring_inertia: 0.5 "), std::string::npos);
  EXPECT_NE(set.find("; set (derived default "), std::string::npos);
}

TEST(EffectiveStudy, TemplateLoadsAsTheDefaults) {
  const std::string text = StudyTemplateYaml("mine");
  const Study study = Load(text);
  EXPECT_EQ(study.name, "mine");
  EXPECT_TRUE(SameParameters(study.parameters, StudyParameters{}));
  EXPECT_NE(text.find("inner_ring_inertia: derived"), std::string::npos);
  EXPECT_NE(text.find("(default 3000)"), std::string::npos);  // the rotor mass, in kg
}

// ---- engineering units where a person reads

std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// The template of `kind` as a study to load: the calibrate example names recordings that are not here, so its
// model sections are read as a simulate study (they are written by the same code as every kind's).
std::string LoadableTemplate(StudyKind kind) {
  std::string text = StudyTemplateYaml("t", kind);
  if (kind != StudyKind::kCalibrate) return text;
  text = text.substr(0, text.find("\n# The calibration"));
  text.replace(text.find("kind: calibrate"), std::string("kind: calibrate").size(), "kind: simulate");
  return text;
}

TEST(EngineeringUnits, TemplateWritesEngineeringUnits) {
  const std::string text = StudyTemplateYaml("t");
  for (const char* line : {"  drop_speed: 3000 rpm ", "  eccentricity: 0.02 mm ", "  bore_diameter: 190 mm ",
                           "  radial_clearance: 0.3 mm ", "    contact_angle: 25 deg ", "    viscosity: 20 mm^2/s ",
                           "    elastic_modulus: 219 GPa ", "  allowable_raceway_pressure: 4200 MPa ",
                           "  ambient_temperature: 20 degC ", "  runaway_temperature: 150 degC ",
                           // SI where it is shorter (1 rad/s = 9.549296585513721 rpm) or what a person reads
                           "    regularization_speed: 1 ", "  mass: 3000 "})
    EXPECT_NE(text.find(line), std::string::npos) << line;
  // the comment keeps the SI unit a bare number is read in, and the default as written
  EXPECT_NE(text.find("drop_speed: 3000 rpm                      # [rad/s] rotor spin"), std::string::npos);
  EXPECT_NE(text.find("(default 3000 rpm)"), std::string::npos);
}

// What every kind's template writes reads back to the defaults bit for bit, and draws no warning.
TEST(EngineeringUnits, EveryTemplateReadsBackBitForBit) {
  for (const StudyKind kind : AllStudyKinds()) {
    SCOPED_TRACE(StudyKindName(kind));
    std::vector<std::string> warnings;
    const Study study = LoadStudyText(LoadableTemplate(kind), "t.yaml", "t", {}, &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    for (const KeySpec& spec : ModelKeys()) {
      const KeyValue read = spec.get(study.parameters);
      const KeyValue fallback = spec.Default();
      ASSERT_EQ(read.has_value(), fallback.has_value()) << spec.key;
      if (read) {
        EXPECT_EQ(Bits(*read), Bits(*fallback)) << spec.key;
      }
    }
  }
  // the examples of the kinds' sections: the sweep's range and the optimization's scenarios and bounds
  const Study sweep = Load(StudyTemplateYaml("t", StudyKind::kSweep));
  ASSERT_EQ(sweep.sweep.parameters.size(), 1u);
  EXPECT_EQ(Bits(sweep.sweep.parameters[0].values.front()), Bits(1000 * kRpm));
  EXPECT_EQ(Bits(sweep.sweep.parameters[0].values.back()), Bits(8000 * kRpm));
  const Study optimize = Load(StudyTemplateYaml("t", StudyKind::kOptimize));
  ASSERT_EQ(optimize.optimize.scenarios.size(), 2u);
  EXPECT_EQ(Bits(optimize.optimize.scenarios[1].set.at(0).second), Bits(6000 * kRpm));
  ASSERT_EQ(optimize.optimize.variables.size(), 2u);
  const OptimizeVariableDef& clearance = optimize.optimize.variables[0];
  EXPECT_EQ(Bits(clearance.lower), Bits(0.15e-3));
  EXPECT_EQ(Bits(clearance.upper), Bits(0.5e-3));
  EXPECT_EQ(Bits(clearance.initial), Bits(0.3e-3));
  EXPECT_NE(StudyTemplateYaml("t", StudyKind::kOptimize).find("lower: 0.15 mm, upper: 0.5 mm, initial: 0.3 mm"),
            std::string::npos);
}

// `tdb check` prints SI with the engineering reading in the comment, and its text reads back to the same study.
TEST(EngineeringUnits, EffectiveStudyCommentsInEngineeringUnits) {
  const std::string source =
      "study: {kind: optimize}\n"
      "rotor: {drop_speed: 4321 rpm}\n"
      "tdb: {radial_clearance: 0.27 mm}\n"
      "thermal: {ambient_temperature: 23.4 degC}\n"
      "optimize:\n"
      "  scenarios: [{name: a, set: {rotor.drop_speed: 5000 rpm}}]\n"
      "  design_variables: [{key: tdb.radial_clearance, lower: 0.2 mm, upper: 0.4 mm}]\n"
      "  objective: {terms: [{metric: peak_radial_force_N}]}\n";
  const Study first = Load(source);
  const std::string text = EffectiveStudyYaml(first);
  EXPECT_NE(text.find("  drop_speed: 452.4940618720498 "), std::string::npos);
  EXPECT_NE(text.find("# [rad/s] = 4321 rpm; rotor spin"), std::string::npos);
  EXPECT_NE(text.find("(default 3000 rpm)"), std::string::npos);
  EXPECT_NE(text.find("# [m] = 0.27 mm; radial drop clearance"), std::string::npos);
  EXPECT_NE(text.find("# [K] = 23.4 degC; ambient"), std::string::npos);
  EXPECT_NE(text.find("# [Pa] = 210 GPa; rotor (carbon steel) elastic modulus"), std::string::npos);
  EXPECT_NE(text.find("# rotor.drop_speed 5000 rpm"), std::string::npos);
  EXPECT_NE(text.find("# lower, upper, initial: 0.2 mm, 0.4 mm, 0.27 mm"), std::string::npos);
  const Study second = Load(text);
  EXPECT_TRUE(SameParameters(StudyParameters{ResolveDerivedDefaults(first.parameters.model), first.parameters.options},
                             second.parameters));
  EXPECT_EQ(Bits(second.optimize.scenarios[0].set.at(0).second), Bits(5000 * kRpm));
  EXPECT_EQ(Bits(second.optimize.variables[0].lower), Bits(0.2e-3));
  EXPECT_EQ(Bits(second.optimize.variables[0].initial), Bits(0.27e-3));
  EXPECT_EQ(EffectiveStudyYaml(second), text);
}

std::vector<std::string> WarningsOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  std::vector<std::string> warnings;
  LoadStudyText(yaml, "s.yaml", "s", overrides, &warnings);
  return warnings;
}

TEST(BareNumberWarning, SaysWhereWhatItIsReadAsAndTheLikelyIntent) {
  const std::vector<std::string> warnings = WarningsOf(
      "study: {kind: simulate}\n"
      "rotor:\n"
      "  drop_speed: 3000\n"
      "thermal: {ambient_temperature: 20}\n"
      "materials.ring.elastic_modulus: 219\n");
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0],
            "s.yaml:3:15: rotor.drop_speed = 3000 is read as 3000 rad/s (28648 rpm); write \"3000 rpm\" if that is "
            "what you mean");
  EXPECT_EQ(warnings[1],
            "s.yaml:4:32: thermal.ambient_temperature = 20 is read as 20 K (-253.15 degC); write \"20 degC\" if that "
            "is what you mean");
  EXPECT_EQ(warnings[2],
            "s.yaml:5:33: materials.ring.elastic_modulus = 219 is read as 219 Pa (0.000219 MPa); write \"219 GPa\" if "
            "that is what you mean");
}

TEST(BareNumberWarning, NoneForAUnitOrAPlausibleSiValue) {
  EXPECT_TRUE(WarningsOf("rotor: {drop_speed: 3000 rpm}\n").empty());
  EXPECT_TRUE(WarningsOf("rotor: {drop_speed: \"3000 rad/s\"}\n").empty());  // SI said out loud
  EXPECT_TRUE(WarningsOf("rotor: {drop_speed: 314.1592653589793}\n").empty());
  EXPECT_TRUE(WarningsOf("rotor: {drop_speed: 1000}\n").empty());  // 9549 r/min
  EXPECT_TRUE(WarningsOf("tdb: {radial_clearance: 0.0004, bore_diameter: 0.2}\nthermal.ambient_temperature: 300\n")
                  .empty());
  EXPECT_TRUE(WarningsOf(StudyTemplateYaml("t", StudyKind::kSweep)).empty());
  // and a warning does not change what is read: the value is SI
  EXPECT_EQ(Load("rotor: {drop_speed: 3000}\n").parameters.model.rotor.drop_speed, 3000.0);
}

TEST(BareNumberWarning, EverySectionAndSet) {
  EXPECT_EQ(WarningsOf("rotor: {mass: 3000}\n", {"rotor.drop_speed=3000"}),
            std::vector<std::string>{"--set rotor.drop_speed=3000: rotor.drop_speed = 3000 is read as 3000 rad/s "
                                     "(28648 rpm); write \"3000 rpm\" if that is what you mean"});
  // the file's value that --set replaces is not used: only the --set is warned about
  EXPECT_EQ(WarningsOf("rotor: {drop_speed: 3000}\n", {"rotor.drop_speed=5000 rpm"}), std::vector<std::string>{});
  EXPECT_EQ(WarningsOf("rotor: {drop_speed: 3000}\n", {"rotor.drop_speed=4000"}).size(), 1u);
  const std::vector<std::string> sweep = WarningsOf(
      "study: {kind: sweep}\n"
      "sweep:\n"
      "  parameters:\n"
      "    - {key: rotor.drop_speed, values: [1000 rpm, 3000]}\n");
  ASSERT_EQ(sweep.size(), 1u);
  EXPECT_EQ(sweep[0].substr(0, sweep[0].find(" is read")), "s.yaml:4:50: rotor.drop_speed = 3000");
  const std::vector<std::string> optimize = WarningsOf(
      "study: {kind: optimize}\n"
      "optimize:\n"
      "  scenarios: [{name: a, set: {rotor.drop_speed: 6000}}]\n"
      "  design_variables: [{key: tdb.radial_clearance, lower: 0.2 mm, upper: 0.4 mm}]\n"
      "  objective: {terms: [{metric: peak_radial_force_N}]}\n");
  ASSERT_EQ(optimize.size(), 1u);
  EXPECT_EQ(optimize[0],
            "s.yaml:3:49: rotor.drop_speed = 6000 is read as 6000 rad/s (57296 rpm); write \"6000 rpm\" if that is "
            "what you mean");
}

// A bare number that breaks a rule says the unit it was likely meant in.
TEST(BareNumberWarning, AnErrorAboutABareNumberSaysTheLikelyUnit) {
  EXPECT_EQ(ErrorOf("tdb: {radial_clearance: 0.3}\n"),
            "s.yaml:1:25: tdb.radial_clearance: must be > 0 and below the bore radius (0.095 m), got 0.3 m (a bare "
            "number is SI; write \"0.3 mm\" if that is what you mean)");
  EXPECT_EQ(ErrorOf("tdb.balls.contact_angle: 25\n"),
            "s.yaml:1:26: tdb.balls.contact_angle: must be in (0, pi/2) rad, i.e. (0, 90) deg, got 25 rad (a bare "
            "number is SI; write \"25 deg\" if that is what you mean)");
  // a unit written: no guess
  EXPECT_EQ(ErrorOf("tdb.balls.contact_angle: 95 deg\n"),
            "s.yaml:1:26: tdb.balls.contact_angle: must be in (0, pi/2) rad, i.e. (0, 90) deg, got 1.6580627893946132 "
            "rad (written as '95 deg')");
}

}  // namespace
}  // namespace tdb::cli
