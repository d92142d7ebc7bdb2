// The `tdb` executable as a user meets it: exit codes, messages with their locations, and the files a run
// writes. Each test runs the binary in a fresh temporary folder.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/cli/cli_test_support.h"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using tdb_test::kTdb;
using tdb_test::Outcome;
using tdb_test::Quote;
using tdb_test::Read;
using tdb_test::RunTdb;
using tdb_test::Write;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const fs::path kStudies = fs::path(TDB_SOURCE_DIR) / "studies";

class TdbCommand : public tdb_test::FolderTest {
 protected:
  // writes `yaml` as s.yaml and checks it
  Outcome Check(const std::string& yaml, std::vector<std::string> sets = {}) {
    Write(dir_ / "s.yaml", yaml);
    std::vector<std::string> args = {"check", "s.yaml"};
    for (const std::string& set : sets) args.insert(args.end(), {"--set", set});
    return Tdb(args);
  }

};

// ---- the commands and their help

TEST_F(TdbCommand, Version) {
  const Outcome o = Tdb({"--version"});
  EXPECT_EQ(o.status, 0);
  EXPECT_THAT(o.out, StartsWith("tdb 0.1.0 (git "));
}

TEST_F(TdbCommand, HelpForEveryCommand) {
  const Outcome top = Tdb({"--help"});
  EXPECT_EQ(top.status, 0);
  for (const char* command : {"run", "check", "init", "report", "keys", "metrics", "bench"}) {
    EXPECT_THAT(top.out, HasSubstr(command));
    const Outcome o = Tdb({command, "--help"});
    EXPECT_EQ(o.status, 0) << command;
    EXPECT_THAT(o.out, HasSubstr(std::string("Usage: tdb ") + command)) << command;
  }
  EXPECT_THAT(Tdb({"run", "--help"}).out, HasSubstr("--no-report"));
  EXPECT_THAT(Tdb({"bench", "--help"}).out, HasSubstr("--repeat"));
}

// Every key and every metric is listed with its unit and meaning, so that neither needs the README.
TEST_F(TdbCommand, KeysAndMetricsListWhatTheyAre) {
  const Outcome all = Tdb({"keys"});
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_THAT(all.out, HasSubstr("rotor.drop_speed [rad/s]  default 314.1592653589793 (3000 rpm)  allowed >= 0\n"
                                 "    rotor spin when the magnetic bearings let go"));
  EXPECT_THAT(all.out, HasSubstr("contact.law [-]  default hunt_crossley  allowed hunt_crossley | lankarani_nikravesh"));
  EXPECT_THAT(all.out, HasSubstr("    usual 0 to 1 - (Coulomb coefficients of steel on steel"));
  EXPECT_THAT(all.out, HasSubstr("simulation.max_energy_residual [-]  default derived"));
  const Outcome some = Tdb({"keys", "tdb.support"});
  ASSERT_EQ(some.status, 0);
  int lines = 0;
  for (char c : some.out) lines += c == '\n';
  EXPECT_EQ(lines, 4 * 3) << some.out;  // four keys: a heading, the meaning and the usual span each
  const Outcome none = Tdb({"keys", "tdb.suport"});
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("tdb keys: no key contains 'tdb.suport'"));

  const Outcome metrics = Tdb({"metrics"});
  ASSERT_EQ(metrics.status, 0);
  EXPECT_THAT(metrics.out, HasSubstr("peak_radial_force_N [N]  largest radial contact force"));
  EXPECT_THAT(metrics.out, HasSubstr("heating_rate_K_per_s.balls [K/s]  least-squares slope of the balls node"));
  EXPECT_THAT(metrics.out, HasSubstr("is_subsynchronous_whip [-]  1 when the settled whirl state"));
}

// The verdicts decide the exit code only when asked: 50 ms of the paper's 3000 r/min drop puts 4209 MPa on a
// raceway (fail against 4200 MPa) and whips (review).
// The exit codes are a contract (README "Commands"): every one is in the help text a script reads.
TEST_F(TdbCommand, TheHelpListsEveryExitCode) {
  const Outcome help = Tdb({"run", "--help"});
  ASSERT_EQ(help.status, 0);
  for (const char* code : {"Exit codes: 0 success", "2 bad input", "3 the run failed", "4 results could not be written",
                           "5 the folder is being written by another tdb run", "6 the run ended but a verdict trips",
                           "130 (143)", "1 internal error"})
    EXPECT_THAT(help.out, HasSubstr(code)) << code;
  const std::string readme = Read(fs::path(TDB_SOURCE_DIR) / "README.md");
  for (const char* row : {"| 0 |", "| 1 |", "| 2 |", "| 3 |", "| 4 |", "| 5 |", "| 6 |", "| 130, 143 |"})
    EXPECT_THAT(readme, HasSubstr(row)) << "README's exit-code table: " << row;
}

TEST_F(TdbCommand, FailOnMakesTheVerdictTheExitCode) {
  const std::string study = (kStudies / "paper_3000rpm.yaml").string();
  const std::vector<std::string> run = {"run", study, "--no-report", "-q", "--set", "simulation.duration=0.05"};
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = run;
    args.insert(args.end(), {"-o", out});
    args.insert(args.end(), extra.begin(), extra.end());
    return Tdb(args);
  };
  EXPECT_EQ(with({}, "plain").status, 0);
  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "plain" / "summary.json"));
  EXPECT_EQ(summary["verdict"], "fail");
  bool raceway_fails = false;
  for (const auto& v : summary["verdicts"])
    raceway_fails = raceway_fails || (v["name"] == "raceway_pressure" && v["state"] == "fail" && v["margin"] < 0);
  EXPECT_TRUE(raceway_fails) << summary["verdicts"].dump(1);

  const Outcome failing = with({"--fail-on", "fail"}, "gated");
  EXPECT_EQ(failing.status, 6);
  EXPECT_THAT(failing.err, HasSubstr("tdb: the verdict is fail (--fail-on fail)"));
  EXPECT_TRUE(fs::exists(dir_ / "gated" / "summary.json")) << "everything is written";
  // a design whose bearing survives the drop (a 300 kg rotor on the same bearing): fail does not trip; review
  // still does (the temperatures are still rising at 50 ms, the end-face rub has no limit given)
  const std::vector<std::string> light = {"--set", "rotor.mass=300 kg", "--set", "rotor.polar_inertia=13 kg*m^2"};
  std::vector<std::string> args = light;
  args.insert(args.end(), {"--fail-on", "fail"});
  EXPECT_EQ(with(args, "light").status, 0);
  const nlohmann::json passing = nlohmann::json::parse(Read(dir_ / "light" / "summary.json"));
  for (const auto& v : passing["verdicts"]) EXPECT_NE(v["state"], "fail") << v.dump();
  args = light;
  args.insert(args.end(), {"--fail-on", "review"});
  EXPECT_EQ(with(args, "review").status, 6);
  EXPECT_EQ(with({"--fail-on", "maybe"}, "bad").status, 2);
}

TEST_F(TdbCommand, BadCommandLines) {
  Outcome o = Tdb({"frob"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "tdb: unknown command 'frob' (commands: run, check, init, report, compare, keys, metrics, bench; see tdb --help)\n");
  EXPECT_EQ(Tdb({}).status, 2);
  EXPECT_EQ(Tdb({"check"}).status, 2);  // STUDY is required
  o = Tdb({"run", "--threads", "0"});
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, HasSubstr("--threads: must be an integer >= 1, got '0'"));
  EXPECT_EQ(Tdb({"bench", "--repeat", "0"}).status, 2);
  EXPECT_EQ(Tdb({"bench", "--duration", "-1"}).status, 2);
  EXPECT_EQ(Tdb({"run", "--bogus"}).status, 2);
}

// ---- every error path: exit 2 and one located line on stderr

struct BadStudy {
  const char* what;
  const char* yaml;
  std::vector<std::string> sets;
  const char* message;
};

TEST_F(TdbCommand, BadStudiesAreLocated) {
  const BadStudy cases[] = {
      {"unknown key", "rotor:\n  mass: 1\n  colour: red\n", {},
       "s.yaml:3:3: rotor.colour: unknown key; the keys of 'rotor' are: mass, polar_inertia, eccentricity, "
       "drop_speed, configuration, transverse_inertia, upper_tdb_height, lower_tdb_height, couple_unbalance, "
       "couple_unbalance_phase, release, release_orbit_upper, release_orbit_lower, release_orbit_phase (`tdb init` "
            "writes every key with its meaning)"},
      {"misspelt key", "tdb:\n  radial_clearence: 0.3 mm\n", {},
       "s.yaml:2:3: tdb.radial_clearence: unknown key; did you mean 'tdb.radial_clearance'?"},
      {"misspelt key in section", "contact:\n  fricton: 0.1\n", {},
       "s.yaml:2:3: contact.fricton: unknown key; did you mean 'contact.friction'?"},
      {"map for a number", "rotor:\n  mass:\n    value: 3\n", {},
       "s.yaml:3:5: rotor.mass: expected a number in kg or a string '<number> <unit>' (kg, g); got a map"},
      {"text for a number", "rotor: {mass: abc}\n", {},
       "s.yaml:1:15: rotor.mass: expected a number in kg or a string '<number> <unit>' (kg, g); got 'abc'"},
      {"bool for a number", "contact: {friction: yes}\n", {},
       "s.yaml:1:21: contact.friction: expected a number; got the boolean 'yes'"},
      {"number for an enum", "contact: {law: 2}\n", {},
       "s.yaml:1:16: contact.law: expected one of hunt_crossley, lankarani_nikravesh, flores, linear; got the "
       "number 2"},
      {"unknown unit", "tdb:\n  radial_clearance: 0.3 mmm\n", {},
       "s.yaml:2:21: tdb.radial_clearance: unknown unit 'mmm'; tdb.radial_clearance is a length: use m, mm, um "
       "(or a bare number in m)"},
      {"unit of the wrong dimension", "rotor:\n  drop_speed: 3000 mm\n", {},
       "s.yaml:2:15: rotor.drop_speed: unit 'mm' is for a length, but rotor.drop_speed is an angular speed: use "
       "rad/s, rpm, r/min, Hz"},
      {"out of range", "tdb:\n  axial_clearance: -1 mm\n", {},
       "s.yaml:2:20: tdb.axial_clearance: must be > 0, got -0.001 m (written as '-1 mm')"},
      {"end-face OD <= bore", "tdb:\n  end_face_outer_diameter: 190 mm\n", {},
       "s.yaml:2:28: tdb.end_face_outer_diameter: must be larger than tdb.bore_diameter and at most "
       "tdb.outer_diameter (0.19 .. 0.26 m), got 0.19 m"},
      {"clearance <= 0", "tdb:\n  radial_clearance: 0 mm\n", {},
       "s.yaml:2:21: tdb.radial_clearance: must be > 0, got 0 m (written as '0 mm')"},
      {"friction < 0", "contact:\n  friction: -0.15\n", {},
       "s.yaml:2:13: contact.friction: must be >= 0, got -0.15"},
      {"duration <= 0", "simulation:\n  duration: -1 s\n", {},
       "s.yaml:2:13: simulation.duration: must be > 0, got -1 s"},
      {"clearance beyond the bore radius", "tdb:\n  radial_clearance: 100 mm\n", {},
       "s.yaml:2:21: tdb.radial_clearance: must be > 0 and below the bore radius (0.095 m), got 0.1 m"},
      {"malformed YAML", "rotor:\n  mass: [1, 2\n", {},
       "s.yaml:3:1: YAML syntax error: end of sequence flow not found"},
      {"sweep without its section", "study:\n  kind: sweep\n", {},
       "s.yaml:2:9: study.kind: a sweep needs a sweep section: the keys it varies, e.g. sweep: {parameters: [{key: "
       "rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, count: 15}]}"},
      {"empty study", "# nothing yet\n", {},
       "s.yaml:1:1: the study is empty: it sets no key (only comments, or an empty document); a study sets at least "
       "study.kind (`tdb init` writes one with every key)"},
      {"bad --set key", "rotor:\n", {"tdb.radial_clearence=0.3 mm"},
       "--set tdb.radial_clearence=0.3 mm: tdb.radial_clearence: unknown key; did you mean "
       "'tdb.radial_clearance'?"},
      {"bad --set value", "rotor:\n", {"tdb.radial_clearance=-0.3 mm"},
       "--set tdb.radial_clearance=-0.3 mm: tdb.radial_clearance: must be > 0, got -0.0003 m (written as "
       "'-0.3 mm')"},
      {"bad --set unit", "rotor:\n", {"rotor.drop_speed=3000 rpn"},
       "--set rotor.drop_speed=3000 rpn: rotor.drop_speed: unknown unit 'rpn'; rotor.drop_speed is an angular "
       "speed: use rad/s, rpm, r/min, Hz (or a bare number in rad/s)"},
      {"--set without =", "rotor:\n", {"rotor.mass"},
       "--set rotor.mass: expected KEY=VALUE, e.g. --set tdb.radial_clearance=\"0.3 mm\""},
  };
  for (const BadStudy& c : cases) {
    SCOPED_TRACE(c.what);
    const Outcome o = Check(c.yaml, c.sets);
    EXPECT_EQ(o.status, 2);
    EXPECT_EQ(o.err, std::string(c.message) + "\n");
    EXPECT_EQ(o.out, "");
  }
}

TEST_F(TdbCommand, MissingFile) {
  const Outcome o = Tdb({"check", "nothing.yaml"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "nothing.yaml: cannot open: No such file or directory\n");
  EXPECT_EQ(Tdb({"run", "nothing.yaml"}).status, 2);
}

// A rule broken between an override and the embedded study points into the embedded study.
TEST_F(TdbCommand, EmbeddedStudyLocations) {
  const std::string study = Read(kStudies / "default_design.yaml");
  const std::size_t at = study.find("end_face_outer_diameter:");
  ASSERT_NE(at, std::string::npos);
  const std::size_t line_start = study.rfind('\n', at) + 1;
  const int line = 1 + static_cast<int>(std::count(study.begin(), study.begin() + static_cast<long>(at), '\n'));
  const int column = static_cast<int>(at - line_start) + 1 + static_cast<int>(std::string("end_face_outer_diameter: ").size());
  const Outcome o = Tdb({"run", "--set", "tdb.bore_diameter=215 mm", "--no-report"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "<embedded default study>:" + std::to_string(line) + ":" + std::to_string(column) +
                       ": tdb.end_face_outer_diameter: must be larger than tdb.bore_diameter and at most "
                       "tdb.outer_diameter (0.215 .. 0.26 m), got 0.21 m\n");
  EXPECT_FALSE(fs::exists(dir_ / "runs"));  // nothing written for bad input
}

TEST_F(TdbCommand, OutputFolderThatCannotBeMade) {
  Write(dir_ / "taken", "a file");
  const Outcome o = Tdb({"run", "-o", "taken", "--set", "simulation.duration=1 ms", "--no-report"});
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, StartsWith("tdb: taken: cannot create the folder: "));
}

// ---- check, init

TEST_F(TdbCommand, EveryShippedStudyPassesCheckAndRoundTrips) {
  int studies = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(kStudies)) {
    if (entry.path().extension() != ".yaml") continue;
    ++studies;
    SCOPED_TRACE(entry.path().string());
    const Outcome once = Tdb({"check", entry.path().string()});
    EXPECT_EQ(once.status, 0);
    EXPECT_EQ(once.err, "");
    EXPECT_THAT(once.out, HasSubstr("name: \"" + entry.path().stem().string() + "\""));
    // the effective study of the effective study is the same text
    Write(dir_ / "effective.yaml", once.out);
    const Outcome twice = Tdb({"check", "effective.yaml"});
    EXPECT_EQ(twice.status, 0);
    EXPECT_EQ(twice.out, once.out);
  }
  EXPECT_GE(studies, 2);
}

TEST_F(TdbCommand, InitWritesAStudyThatPassesCheck) {
  Outcome o = Tdb({"init"});
  EXPECT_EQ(o.status, 0);
  ASSERT_TRUE(fs::exists(dir_ / "study.yaml"));
  o = Tdb({"check", "study.yaml"});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("name: \"study\""));

  // every model key is in the template with a unit and a default
  const std::string text = Read(dir_ / "study.yaml");
  // in engineering units, the SI unit of a bare number in the comment
  EXPECT_THAT(text, HasSubstr("  radial_clearance: 0.3 mm"));
  EXPECT_THAT(text, HasSubstr("# [m] radial drop clearance h_b,r between journal and bore; paper Table 1 (default 0.3 mm)"));

  o = Tdb({"init"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "tdb init: study.yaml: already exists (use --force to overwrite it)\n");
  EXPECT_EQ(Tdb({"init", "--force"}).status, 0);

  EXPECT_EQ(Tdb({"init", "mine.yaml"}).status, 0);
  EXPECT_THAT(Tdb({"check", "mine.yaml"}).out, HasSubstr("name: \"mine\""));

  EXPECT_EQ(Tdb({"init", "other.yaml", "--kind", "optimize"}).status, 0);
  o = Tdb({"check", "other.yaml"});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("kind: optimize"));
  EXPECT_THAT(o.out, HasSubstr("design_variables:"));
}

TEST_F(TdbCommand, ReportNeedsARunFolder) {
  fs::create_directory(dir_ / "run1");
  Outcome o = Tdb({"report", "run1"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "run1/study.yaml: cannot open: no run in this folder\n");
  o = Tdb({"report", "missing"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "tdb report: missing: cannot open: No such file or directory\n");
}

// ---- run (needs the simulator)

TEST_F(TdbCommand, RunWritesTheThreeFiles) {
  Write(dir_ / "short.yaml", "study: {name: short}\nsimulation: {duration: 20 ms}\n");
  const Outcome o = Tdb({"run", "short.yaml", "-o", "out", "--quiet"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.out, "");  // --quiet
  EXPECT_EQ(o.err, "");

  // exactly the three files and the report: no temporary file left behind
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_ / "out"))
    files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"report.html", "study.yaml", "summary.json", "timeseries.csv"}));
  // `tdb report` rebuilds it
  fs::remove(dir_ / "out" / "report.html");
  const Outcome again = Tdb({"report", "out"});
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report.html"));

  // study.yaml is the effective study, and running it repeats the run
  EXPECT_EQ(Read(dir_ / "out" / "study.yaml"), Tdb({"check", "short.yaml"}).out);

  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["study"], "short");
  EXPECT_EQ(summary["kind"], "simulate");
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_TRUE(summary["message"].is_string());
  EXPECT_THAT(summary["tool"]["version"].get<std::string>(), StartsWith("0.1.0"));
  EXPECT_TRUE(summary["tool"]["git"].is_string());
  const nlohmann::json& metrics = summary["metrics"];
  for (const char* name :
       {"first_axial_impact_s", "peak_axial_force_N", "peak_axial_force_time_s", "peak_radial_force_N",
        "peak_radial_force_time_s", "settled_radial_force_N", "orbit_radius_m", "whirl_speed_rad_s",
        "rotor_speed_rad_s", "ring_speed_rad_s", "whirl_ratio", "whirl_state", "directivity_index",
        "radial_contact_fraction", "ring_spinup_time_s", "peak_contact_stress_Pa", "dissipated_energy_J",
        "energy_residual", "solver"})
    EXPECT_TRUE(metrics.contains(name)) << name;
  EXPECT_TRUE(metrics["whirl_state"].is_string());
  EXPECT_TRUE(metrics["dissipated_energy_J"].is_object());
  for (const char* name : {"steps", "rhs_evaluations", "jacobian_evaluations", "events", "wall_time_s"})
    EXPECT_TRUE(metrics["solver"].contains(name)) << name;
  EXPECT_GT(metrics["solver"]["steps"].get<long>(), 0);
  // the rotor falls 0.3 mm onto the end face after sqrt(2 c_a / g) = 7.8 ms (docs/MODEL.md §10)
  EXPECT_NEAR(metrics["first_axial_impact_s"].get<double>(), 7.82e-3, 0.2e-3);

  const std::string csv = Read(dir_ / "out" / "timeseries.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_THAT(header, StartsWith("t [s],"));
  for (const char* column : {"x [m]", "y [m]", "z [m]", "rotor_speed [rad/s]", "ring_speed [rad/s]",
                             "whirl_speed [rad/s]", "radial_force [N]", "axial_force [N]"})
    EXPECT_THAT(header, HasSubstr(column));
  // 20 ms at 0.1 ms: 201 rows after the header
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 202);
}

// The embedded default study is the design optimization of studies/default_design.yaml (shortened drops here):
// it runs into runs/default_design/ and prints what improved.
TEST_F(TdbCommand, RunTheEmbeddedStudyIntoRunsName) {
  const Outcome o = Tdb({"run", "--set", "simulation.duration=0.1 s", "--no-report", "--quiet"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "");  // --quiet --no-report
  const fs::path run = dir_ / "runs" / "default_design";
  for (const char* file : {"study.yaml", "evaluations.csv", "summary.json", "best.yaml",
                           "scenarios/drop_6000rpm/optimum_timeseries.csv"})
    EXPECT_TRUE(fs::exists(run / file)) << file;
  const nlohmann::json o6 = nlohmann::json::parse(Read(run / "summary.json"))["optimize"];
  EXPECT_EQ(o6["algorithm"], "LN_COBYLA");
  EXPECT_LE(o6["optimum"]["objective"].get<double>(), o6["baseline"]["objective"].get<double>());
  // the embedded study is the shipped file
  EXPECT_EQ(Read(run / "study.yaml"),
            Tdb({"check", (kStudies / "default_design.yaml").string(), "--set", "simulation.duration=0.1 s"}).out);

  // without --quiet it says what improved
  const Outcome loud = Tdb({"run", "--set", "simulation.duration=0.1 s", "--no-report", "-o", "again"});
  ASSERT_EQ(loud.status, 0) << loud.err;
  EXPECT_THAT(loud.out, HasSubstr("objective: baseline 1 -> optimum"));
  EXPECT_THAT(loud.out, HasSubstr("drop_3000rpm: peak radial force"));
}

TEST_F(TdbCommand, BenchPrintsMedians) {
  const Outcome o = Tdb({"bench", "--repeat", "1", "--duration", "0.01"});
  ASSERT_EQ(o.status, 0) << o.err;
  for (const char* row : {"median", "wall time per simulated second [s]", "steps", "rhs evaluations",
                          "jacobian evaluations", "peak axial force [N]", "peak radial force [N]", "whirl state"})
    EXPECT_THAT(o.out, HasSubstr(row));
}

// the run-down beside the 1 s drop, from the same call: the run-down's times (its simulated time is the study's
// 0.05 s here, a drop that ends at its time limit), how it ended, and the drop's wall time per simulated second
TEST_F(TdbCommand, BenchRundownTimesTheWholeDropBesideTheOneSecondDrop) {
  Write(dir_ / "r.yaml", "study: {name: r, kind: simulate}\nsimulation: {duration: 0.05 s}\n");
  const Outcome o = Tdb({"bench", "--rundown", "--study", "r.yaml", "--repeat", "1"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("tdb bench --rundown: r to its end, 1 runs, alternating with paper_3000rpm (1 s)"));
  EXPECT_THAT(o.out, ::testing::ContainsRegex("  simulated time \\[s\\] +0\\.05 "));
  EXPECT_THAT(o.out, ::testing::ContainsRegex("1 s drop: wall time per simulated second \\[s\\] +0\\.[0-9]{4} "));
  EXPECT_THAT(o.out, ::testing::ContainsRegex("run-down ended +time_limit \\(1 of 1 runs\\)"));
  // one drop only, and not beside another benchmark
  Write(dir_ / "w.yaml", "study: {name: w, kind: sweep}\n"
                         "sweep: {parameters: [{key: rotor.drop_speed, values: [1000 rpm, 2000 rpm]}]}\n");
  const Outcome sweep = Tdb({"bench", "--rundown", "--study", "w.yaml"});
  EXPECT_EQ(sweep.status, 2);
  EXPECT_THAT(sweep.err, HasSubstr("w.yaml: study.kind: --rundown times one drop (kind 'simulate')"));
  EXPECT_EQ(Tdb({"bench", "--rundown", "--waterfall"}).status, 2);
  EXPECT_EQ(Tdb({"bench", "--rundown", "--duration", "2"}).status, 2);
}

// `tdb bench --jacobian` measures a calibrate study only; --steps and --tolerance belong to --gradient or --jacobian
TEST_F(TdbCommand, BenchJacobianRefusesAnotherKindAndStrayOptions) {
  Write(dir_ / "r.yaml", "study: {name: r, kind: simulate}\nsimulation: {duration: 0.05 s}\n");
  const Outcome other = Tdb({"bench", "--jacobian", "--study", "r.yaml"});
  EXPECT_EQ(other.status, 2);
  EXPECT_THAT(other.err, HasSubstr("r.yaml: study.kind: --jacobian measures a calibrate study's Jacobian"));
  const Outcome stray = Tdb({"bench", "--steps", "0.01,0.005"});
  EXPECT_EQ(stray.status, 2);
  EXPECT_THAT(stray.err, HasSubstr("--steps and --tolerance go with --gradient or --jacobian"));
  EXPECT_EQ(Tdb({"bench", "--jacobian", "--waterfall"}).status, 2);
  EXPECT_EQ(Tdb({"bench", "--no-fits"}).status, 2);
}

// rotor.configuration = rigid_rotor: one drop on both TDBs, each bearing judged and written; what the rigid rotor
// cannot run yet is refused where the study says it
TEST_F(TdbCommand, RunTheRigidRotorOnBothBearings) {
  Write(dir_ / "rig.yaml", "study: {name: rig}\nrotor: {configuration: rigid_rotor}\n"
                           "tdb: {lower: {radial_clearance: 0.25 mm}}\nsimulation: {duration: 50 ms}\n");
  const Outcome o = Tdb({"run", "rig.yaml", "-o", "rig", "--no-report"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("upper TDB: peak radial force"));
  EXPECT_THAT(o.out, HasSubstr("lower TDB: peak radial force"));
  EXPECT_THAT(o.out, HasSubstr("rotor: largest tilt"));
  for (const char* file : {"timeseries.csv", "timeseries_lower.csv", "rotor.csv", "summary.json", "study.yaml"})
    EXPECT_TRUE(fs::exists(dir_ / "rig" / file)) << file;
  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "rig" / "summary.json"));
  ASSERT_TRUE(summary.contains("bearings"));
  // the axial impact is the upper TDB's alone; both rings are in the drop
  EXPECT_GT(summary["bearings"]["upper"]["metrics"]["peak_axial_force_N"].get<double>(), 1e4);
  EXPECT_EQ(summary["bearings"]["lower"]["metrics"]["peak_axial_force_N"].get<double>(), 0.0);
  EXPECT_EQ(summary["metrics"], summary["bearings"]["upper"]["metrics"]);
  EXPECT_EQ(summary["rotor"]["configuration"], "rigid_rotor");
  EXPECT_EQ(summary["verdicts"][0]["name"].get<std::string>().rfind("upper.", 0), 0u);
  // the lower bearing's key went to the lower bearing only, and the effective study keeps it
  const std::string effective = Read(dir_ / "rig" / "study.yaml");
  EXPECT_THAT(effective, HasSubstr("configuration: rigid_rotor"));
  EXPECT_THAT(effective, ::testing::ContainsRegex("\n  lower:\n(.*\n)*    radial_clearance: 0.00025"));
  EXPECT_THAT(Read(dir_ / "rig" / "rotor.csv"), HasSubstr("tilt [rad]"));

  // a tdb.* key without its tdb.lower.* twin changes the upper bearing only: said, not refused
  Write(dir_ / "upper.yaml", "study: {name: u}\nrotor: {configuration: rigid_rotor}\n"
                             "tdb:\n  radial_clearance: 0.25 mm\n  width: 33 mm\n  lower: {width: 33 mm}\n");
  const Outcome upper = Tdb({"check", "upper.yaml"});
  EXPECT_EQ(upper.status, 0) << upper.err;
  EXPECT_THAT(upper.err, HasSubstr("upper.yaml: rotor.configuration = rigid_rotor: these keys set the upper TDB "
                                   "only, the lower one keeps its own value (tdb.lower.*, by default the paper's): "
                                   "tdb.radial_clearance (upper.yaml:4:3); give tdb.lower.* as well"));
  EXPECT_THAT(upper.err, ::testing::Not(HasSubstr("tdb.width (")));
  EXPECT_THAT(Tdb({"check", "rig.yaml"}).err, ::testing::Not(HasSubstr("set the upper TDB only")));

  Write(dir_ / "sweep.yaml", "study: {name: s, kind: sweep}\nrotor:\n  configuration: rigid_rotor\n"
                             "sweep: {parameters: [{key: rotor.drop_speed, values: [1000 rpm, 2000 rpm]}]}\n");
  const Outcome sweep = Tdb({"check", "sweep.yaml"});
  EXPECT_EQ(sweep.status, 2);
  EXPECT_THAT(sweep.err, HasSubstr("sweep.yaml:3:18: rotor.configuration: rigid_rotor runs in studies of kind simulate "
                                   "only, for now (this one is of kind 'sweep')"));
  Write(dir_ / "long.yaml", "study: {name: l}\nrotor: {configuration: rigid_rotor}\nsimulation: {until: standstill}\n");
  const Outcome standstill = Tdb({"check", "long.yaml"});
  EXPECT_EQ(standstill.status, 2);
  EXPECT_THAT(standstill.err, HasSubstr("rigid_rotor runs to simulation.duration (until: duration) only"));
  Write(dir_ / "bad.yaml", "study: {name: b}\nrotor: {configuration: rigid_rotor}\ntdb: {lower: {radial_clearance: 0 mm}}\n");
  const Outcome bad = Tdb({"check", "bad.yaml"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("tdb.lower.radial_clearance"));
}

}  // namespace
