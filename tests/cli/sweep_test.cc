// kind: sweep, end to end: the sweep section and its located errors, the grid, a sweep against single drops,
// threads against one thread, resuming after a deleted case, a changed case and a killed run, a failed case,
// and the limit speed of the default model. Wall times are the only numbers allowed to differ between runs:
// every comparison takes them out first.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/cli/cli_test_support.h"
#include "tests/cli/study_text_support.h"
#include <nlohmann/json.hpp>

#include "cli/bench.h"
#include "cli/effective_study.h"
#include "cli/progress_bar.h"
#include "cli/study_loader.h"
#include "cli/fingerprint.h"
#include "cli/sweep_store.h"
#include "study/sweep.h"


namespace tdb::cli {
namespace {

using tdb_test::Spawn;

Study Load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return tdb_test::LoadStudy(yaml, overrides);
}

namespace fs = std::filesystem;
using tdb_test::kTdb;
using tdb_test::Outcome;
using tdb_test::Quote;
using tdb_test::Read;
using tdb_test::RunTdb;
using tdb_test::Write;
using Json = nlohmann::json;
using ::testing::HasSubstr;

// a JSON document with every wall_time_s set to null
Json WithoutWallTime(Json json) {
  if (json.is_object()) {
    // the wall times and the provenance (start date, command line) are the run's own
    for (auto& [key, value] : json.items())
      value = key == "wall_time_s" || key == "provenance" ? Json(nullptr) : WithoutWallTime(value);
  } else if (json.is_array()) {
    for (auto& value : json) value = WithoutWallTime(value);
  }
  return json;
}

Json ReadJson(const fs::path& path) { return Json::parse(Read(path)); }

// "(3 computed, 1 reused)" of the first line a sweep prints
struct Counts {
  int computed = -1, reused = -1;
};
Counts CasesCounts(const std::string& out) {
  std::smatch match;
  Counts counts;
  if (std::regex_search(out, match, std::regex(R"(cases \((\d+) computed, (\d+) reused\))")))
    counts = {std::stoi(match[1]), std::stoi(match[2])};
  return counts;
}

class Sweep : public tdb_test::FolderTest {
 protected:
  // writes `yaml` as NAME.yaml and runs it into `output`
  Outcome RunStudy(const std::string& name, const std::string& yaml, const std::string& output,
                   std::vector<std::string> extra = {}) {
    Write(dir_ / (name + ".yaml"), yaml);
    std::vector<std::string> args = {"run", name + ".yaml", "-o", output, "--no-report"};
    args.insert(args.end(), extra.begin(), extra.end());
    return Tdb(args);
  }

};

// ---- the study: grid, settings, effective study, errors


TEST(SweepStudy, RangesListsAndSettings) {
  const Study study = Load(
      "study: {kind: sweep}\n"
      "sweep:\n"
      "  parameters:\n"
      "    - {key: rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, count: 15}\n"
      "    - {key: tdb.radial_clearance, values: [0.2 mm, 0.3 mm]}\n"
      "  limit_speed_tolerance: 10 rpm\n");
  ASSERT_EQ(study.kind, StudyKind::kSweep);
  ASSERT_EQ(study.sweep.parameters.size(), 2u);
  const std::vector<double>& speeds = study.sweep.parameters[0].values;
  ASSERT_EQ(speeds.size(), 15u);
  EXPECT_DOUBLE_EQ(speeds.front(), 1000 * kRpm);
  EXPECT_EQ(speeds.back(), 8000 * kRpm);  // the end is exactly `to`
  EXPECT_NEAR(speeds[1], 1500 * kRpm, 1e-12);
  EXPECT_EQ(study.sweep.parameters[1].values, (std::vector<double>{0.2e-3, 0.3e-3}));
  EXPECT_EQ(study.sweep.CaseCount(), 30u);
  EXPECT_DOUBLE_EQ(study.sweep.limit_speed_tolerance, 10 * kRpm);
  EXPECT_DOUBLE_EQ(study.sweep.spectrum_max_frequency, 1.5 * 8000 * kRpm);  // the default

  // a step, and the defaults
  const Study stepped = Load("study: {kind: sweep}\nsweep: {parameters: [{key: rotor.mass, from: 1000, to: 3000, "
                             "step: 500 kg}]}\n");
  EXPECT_EQ(stepped.sweep.parameters[0].values, (std::vector<double>{1000, 1500, 2000, 2500, 3000}));
  EXPECT_DOUBLE_EQ(stepped.sweep.limit_speed_tolerance, 25 * kRpm);
  EXPECT_DOUBLE_EQ(stepped.sweep.spectrum_max_frequency, 1.5 * 3000 * kRpm);  // the base case's drop speed

  // --set reaches the sweep section too
  const Study set = Load("study: {kind: sweep}\nsweep: {parameters: [{key: rotor.mass, values: [1, 2]}]}\n",
                         {"sweep.limit_speed_tolerance=50 rpm", "sweep.spectrum_max_frequency=1000",
                          "sweep.parameters=[{key: tdb.width, values: [30 mm, 33 mm, 36 mm]}]"});
  EXPECT_DOUBLE_EQ(set.sweep.limit_speed_tolerance, 50 * kRpm);
  EXPECT_EQ(set.sweep.spectrum_max_frequency, 1000);
  EXPECT_EQ(set.sweep.parameters[0].key, "tdb.width");
  EXPECT_EQ(set.sweep.CaseCount(), 3u);
}

TEST(SweepStudy, EffectiveStudyRoundTrips) {
  const Study study = Load(
      "study: {name: grid, kind: sweep}\n"
      "sweep:\n"
      "  parameters:\n"
      "    - {key: rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, count: 15}\n"
      "    - {key: tdb.balls.count, values: [40, 45]}\n");
  const std::string once = EffectiveStudyYaml(study);
  EXPECT_THAT(once, HasSubstr("\nsweep:"));
  EXPECT_THAT(once, HasSubstr("    - key: tdb.balls.count"));
  EXPECT_THAT(once, HasSubstr("        - 45\n"));
  const Study again = Load(once);
  EXPECT_EQ(again.sweep.parameters[0].values, study.sweep.parameters[0].values);
  EXPECT_EQ(again.sweep.parameters[1].values, study.sweep.parameters[1].values);
  EXPECT_EQ(again.sweep.spectrum_max_frequency, study.sweep.spectrum_max_frequency);
  EXPECT_EQ(EffectiveStudyYaml(again), once);
}

TEST(SweepStudy, CasesInGridOrder) {
  const Study study = Load("study: {name: g, kind: sweep}\nsweep: {parameters: [{key: rotor.mass, values: [1, 2]}, "
                           "{key: tdb.width, values: [0.03, 0.04, 0.05]}]}\n");
  const std::vector<SweepCase> cases = SweepCases(study);
  ASSERT_EQ(cases.size(), 6u);
  // the first key varies slowest
  EXPECT_EQ(cases[4].overrides, (Overrides{{"rotor.mass", 2}, {"tdb.width", 0.04}}));
  EXPECT_EQ(cases[4].study.kind, StudyKind::kSimulate);
  EXPECT_EQ(cases[4].study.name, "g_case_004");
  EXPECT_EQ(cases[4].study.parameters.model.rotor.mass, 2);
  EXPECT_EQ(cases[4].study.parameters.model.tdb.width, 0.04);
  EXPECT_EQ(CaseNumber(7, 15), "007");
  EXPECT_EQ(CaseNumber(7, 10001), "00007");
  EXPECT_EQ(Fingerprint("a"), "af63dc4c8601ec8c");  // FNV-1a 64 test vector
}

struct BadSweep {
  const char* yaml;
  const char* message;
};

TEST_F(Sweep, SectionErrorsAreLocated) {
  const std::string head = "study: {kind: sweep}\nsweep:\n  parameters:\n    - key: rotor.drop_speed\n";
  const BadSweep cases[] = {
      {"      from: 8000 rpm\n      to: 1000 rpm\n      count: 3\n",
       "s.yaml:5:13: sweep.parameters[0].from: must be less than to; got from '8000 rpm' = 837.7580409572781 rad/s "
       "and to '1000 rpm' = 104.71975511965977 rad/s"},
      {"      from: 1000 rpm\n      to: 8000 rpm\n      step: -500 rpm\n",
       "s.yaml:7:13: sweep.parameters[0].step: must be > 0, got -52.35987755982988 rad/s (written as '-500 rpm')"},
      {"      from: 1000 rpm\n      to: 8000 rpm\n      step: 0 rpm\n",
       "s.yaml:7:13: sweep.parameters[0].step: must be > 0, got 0 rad/s (written as '0 rpm')"},
      {"      from: 1000 rpm\n      to: 8000 rpm\n      step: 300 rpm\n",
       "s.yaml:7:13: sweep.parameters[0].step: '300 rpm' does not divide to - from (733.0382858376183 rad/s): (to - "
       "from) / step = 23.333333333333332; choose a step that does, or use count"},
      {"      from: 1000 rpm\n      to: 8000 rpm\n      count: 1\n",
       "s.yaml:7:14: sweep.parameters[0].count: must be an integer >= 2 (the number of values from `from` to `to`, "
       "both included); got '1'"},
      {"      from: 1000 rpm\n      to: 8000 rpm\n      count: 3\n      step: 500 rpm\n",
       "s.yaml:7:7: sweep.parameters[0].count: give either step or count, not both"},
      {"      values: []\n", "s.yaml:5:15: sweep.parameters[0].values: expected at least one value; got an empty list"},
      {"      values: [1000 rpm, 2000 mm]\n",
       "s.yaml:5:26: rotor.drop_speed: unit 'mm' is for a length, but rotor.drop_speed is an angular speed: use "
       "rad/s, rpm, r/min, Hz"},
      {"      values: [1000 rpm, -5 rpm]\n",
       "s.yaml:5:26: rotor.drop_speed: must be >= 0, got -0.5235987755982988 rad/s (written as '-5 rpm')"},
      {"      values: [1000 rpm, 1000 rpm]\n",
       "s.yaml:5:26: sweep.parameters[0].values: 104.71975511965977 rad/s is listed twice (also at 5:16); keep one"},
      {"      valeus: [1]\n", "s.yaml:5:7: sweep.parameters[0].valeus: unknown key; did you mean "
                              "'sweep.parameters[0].values'?"},
      {"      values: [1]\n    - key: rotor.drop_speed\n      values: [2]\n",
       "s.yaml:6:12: sweep.parameters[1].key: 'rotor.drop_speed' is already varied by sweep.parameters[0]; a key "
       "varies once"},
      {"      values: [1]\n  limit_speed_tolerance: 0 rpm\n",
       "s.yaml:6:26: sweep.limit_speed_tolerance: must be > 0, got 0 rad/s (written as '0 rpm')"},
      {"      from: 1000 rpm\n      count: 2\n",
       "s.yaml:4:7: sweep.parameters[0]: a range needs from, to and one of step or count; to is missing"},
      {"      values: [1]\n      count: 2\n",
       "s.yaml:6:7: sweep.parameters[0].count: give either values or a range (from, to and step or count), not "
       "both"},
  };
  for (const BadSweep& c : cases) {
    SCOPED_TRACE(c.yaml);
    Write(dir_ / "s.yaml", head + c.yaml);
    const Outcome o = Tdb({"check", "s.yaml"});
    EXPECT_EQ(o.status, 2);
    EXPECT_EQ(o.err, std::string(c.message) + "\n");
    EXPECT_EQ(o.out, "");
  }
  const BadSweep whole[] = {
      {"study: {kind: sweep}\nsweep:\n  parameters:\n    - key: rotor.drop_sped\n      values: [1]\n",
       "s.yaml:4:12: sweep.parameters[0].key: unknown model key 'rotor.drop_sped'; did you mean 'rotor.drop_speed'?"},
      {"study: {kind: sweep}\nsweep:\n  parameters: [{key: contact.law, values: [1]}]\n",
       "s.yaml:3:22: sweep.parameters[0].key: 'contact.law' is not a numeric model key (it is one of hunt_crossley, "
       "lankarani_nikravesh, flores, linear): a sweep varies numbers"},
      {"study: {kind: sweep}\nsweep:\n  cases: 3\n",
       "s.yaml:3:3: sweep.cases: unknown key; the keys of 'sweep' are: parameters, limit_speed_tolerance, "
       "spectrum_max_frequency"},
      {"study: {kind: sweep}\nsweep:\n  paramters: []\n",
       "s.yaml:3:3: sweep.paramters: unknown key; did you mean 'sweep.parameters'?"},
      {"study: {kind: sweep}\nsweep:\n  parameters: [{key: rotor.mass, values: [1]}]\n  parameters: []\n",
       "s.yaml:4:3: sweep.parameters: set twice (first at 3:3); keep one"},
      {"study: {kind: sweep}\nsweep:\n  parameters: [{key: rotor.mass, values: [1]}, {key: tdb.width, values: [1]}, "
       "{key: rotor.drop_speed, values: [1]}]\n",
       "s.yaml:3:79: sweep.parameters[2]: at most two keys vary in a sweep (the grid is their product); got 3"},
      {"study: {kind: sweep}\n",
       "s.yaml:1:15: study.kind: a sweep needs a sweep section: the keys it varies, e.g. sweep: {parameters: [{key: "
       "rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, count: 15}]}"},
      {"sweep:\n  parameters: [{key: rotor.mass, values: [1]}]\n",
       "s.yaml:1:1: sweep: the sweep section is for study.kind 'sweep', and this study is of kind 'simulate' (set "
       "study.kind: sweep, or remove the section)"},
      {"study: {kind: sweep}\nsweep:\n  parameters: {key: rotor.drop_speed}\n",
       "s.yaml:3:15: sweep.parameters: expected a list of one or two parameters, e.g. [{key: rotor.drop_speed, "
       "values: [1000 rpm, 2000 rpm]}]; got a map"},
      {"study: {kind: sweep}\nsweep:\n  parameters: [{key: tdb.bore_diameter, values: [190 mm, 215 mm]}]\n",
       "s.yaml:3:58: tdb.end_face_outer_diameter: must be larger than tdb.bore_diameter and at most "
       "tdb.outer_diameter (0.215 .. 0.26 m), got 0.21 m (in sweep case 1 of 2: tdb.bore_diameter = 0.215 m)"},
      {"study: {kind: sweep}\nsweep:\n  parameters: [{key: tdb.balls.count, from: 40, to: 45, count: 4}]\n",
       "s.yaml:3:64: sweep.parameters[0].count: gives the value 41.666666666666664 for the integer key "
       "tdb.balls.count: choose one that gives whole numbers, or list the values"},
      {"study: {kind: sweep}\nsweep:\n  parameters: [{key: thermal.ambient_temperature, from: 20 degC, to: 40 degC, "
       "step: 10 degC}]\n",
       "s.yaml:3:85: sweep.parameters[0].step: a step is a difference: write it in K (got '10 degC')"},
  };
  for (const BadSweep& c : whole) {
    SCOPED_TRACE(c.yaml);
    Write(dir_ / "s.yaml", c.yaml);
    const Outcome o = Tdb({"check", "s.yaml"});
    EXPECT_EQ(o.status, 2);
    EXPECT_EQ(o.err, std::string(c.message) + "\n");
  }
  // --set: the same rules, located at the override
  Write(dir_ / "s.yaml", "study: {kind: sweep}\nsweep: {parameters: [{key: rotor.mass, values: [1]}]}\n");
  Outcome o = Tdb({"check", "s.yaml", "--set", "sweep.limit_speed_tolerance=-1 rpm"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err,
            "--set sweep.limit_speed_tolerance=-1 rpm: sweep.limit_speed_tolerance: must be > 0, got "
            "-0.10471975511965977 rad/s (written as '-1 rpm')\n");
  o = Tdb({"check", "s.yaml", "--set", "sweep.cases=3"});
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.err, HasSubstr("--set sweep.cases=3: sweep.cases: unknown key"));
}

TEST_F(Sweep, InitWritesASweepThatPassesCheck) {
  Outcome o = Tdb({"init", "w.yaml", "--kind", "sweep"});
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string text = Read(dir_ / "w.yaml");
  EXPECT_THAT(text, HasSubstr("  kind: sweep"));
  EXPECT_THAT(text, HasSubstr("    - key: rotor.drop_speed"));
  o = Tdb({"check", "w.yaml"});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("sweep:                                      # 15 cases"));
}

TEST(SweepProgressBar, Line) {
  EXPECT_EQ(ProgressBar::Line("sweep", "cases", 7, 14, 7, 3.5),
            "sweep [##########..........] 7/14 cases  2 cases/s  3.5 s left");
  EXPECT_EQ(ProgressBar::Line("sweep", "cases", 3, 15, 0, 1.25), "sweep [####................] 3/15 cases  1.2 s elapsed");
  EXPECT_EQ(ProgressBar::Duration(75), "1 min 15 s");
  EXPECT_EQ(ProgressBar::Duration(7322), "2 h 02 min");
  // disabled: writes nothing
  std::FILE* sink = std::tmpfile();
  {
    ProgressBar bar(sink, /*enabled=*/false, 0.0);
    bar.Start("sweep", "cases", 2);
    bar.Advance();
    bar.Finish();
  }
  EXPECT_EQ(std::ftell(sink), 0);
  // enabled: '\r'-redrawn lines ending in a newline
  {
    ProgressBar bar(sink, /*enabled=*/true, 0.0);
    bar.Start("sweep", "cases", 2);
    bar.Advance();
    bar.Advance();
    bar.Finish();
  }
  std::rewind(sink);
  std::string written(4096, '\0');
  written.resize(std::fread(written.data(), 1, written.size(), sink));
  std::fclose(sink);
  EXPECT_THAT(written, HasSubstr("\rsweep [##########..........] 1/2 cases"));
  EXPECT_THAT(written, HasSubstr("\rsweep: 2 cases in "));
  EXPECT_EQ(written.back(), '\n');
}

// ---- runs

constexpr char kShort[] = "simulation: {duration: 0.15 s}\n";

TEST_F(Sweep, ThreeSpeedSweepEqualsThreeSingleRuns) {
  const char* speeds[] = {"2000 rpm", "3000 rpm", "5000 rpm"};
  // a tolerance wider than the grid: no extra drops, three drops only
  const std::string sweep = std::string("study: {name: three, kind: sweep}\n") + kShort +
                            "sweep: {parameters: [{key: rotor.drop_speed, values: [2000 rpm, 3000 rpm, 5000 rpm]}], "
                            "limit_speed_tolerance: 5000 rpm}\n";
  Outcome o = RunStudy("three", sweep, "sweep", {"--threads", "2"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "");  // --no-report; not a terminal: no progress bar
  const Json summary = ReadJson(dir_ / "sweep" / "summary.json");
  EXPECT_EQ(summary["kind"], "sweep");
  EXPECT_EQ(summary["status"], "ok");
  ASSERT_EQ(summary["cases"].size(), 3u);
  Write(dir_ / "single.yaml", kShort);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(speeds[i]);
    const std::string single = "single" + std::to_string(i);
    o = Tdb({"run", "single.yaml", "--set", std::string("rotor.drop_speed=") + speeds[i], "-o", single, "--quiet",
             "--no-report"});
    ASSERT_EQ(o.status, 0) << o.err;
    const fs::path folder = dir_ / "sweep" / "cases" / CaseNumber(static_cast<std::size_t>(i), 3);
    const Json expected = WithoutWallTime(ReadJson(dir_ / single / "summary.json")["metrics"]);
    // every metric, in the sweep summary and in the case's own summary
    EXPECT_EQ(WithoutWallTime(summary["cases"][static_cast<std::size_t>(i)]["metrics"]), expected);
    EXPECT_EQ(WithoutWallTime(ReadJson(folder / "summary.json")["metrics"]), expected);
    EXPECT_EQ(Read(folder / "timeseries.csv"), Read(dir_ / single / "timeseries.csv"));
    EXPECT_EQ(summary["cases"][static_cast<std::size_t>(i)]["index"], i);
    EXPECT_EQ(summary["cases"][static_cast<std::size_t>(i)]["status"], "ok");
  }
  // a case's study.yaml repeats the case
  o = Tdb({"run", "sweep/cases/001/study.yaml", "-o", "again", "--quiet", "--no-report"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(WithoutWallTime(ReadJson(dir_ / "again" / "summary.json")["metrics"]),
            WithoutWallTime(summary["cases"][1]["metrics"]));
  EXPECT_EQ(Read(dir_ / "again" / "study.yaml"), Read(dir_ / "sweep" / "cases" / "001" / "study.yaml"));
}

// with a whirl -> whip step and a fine tolerance, so that the bisection runs (and, on two threads, computes
// ahead): the same summary and the same files on one thread and on two
TEST_F(Sweep, TwoThreadsGiveTheResultsOfOne) {
  const std::string sweep = std::string("study: {name: t, kind: sweep}\n") + kShort +
                            "sweep: {parameters: [{key: rotor.drop_speed, from: 2000 rpm, to: 6000 rpm, count: 5}], "
                            "limit_speed_tolerance: 100 rpm}\n";
  const Outcome one = RunStudy("t", sweep, "one", {"--threads", "1"});
  ASSERT_EQ(one.status, 0) << one.err;
  const Outcome two = RunStudy("t", sweep, "two", {"--threads", "2"});
  ASSERT_EQ(two.status, 0) << two.err;
  const Json a = ReadJson(dir_ / "one" / "summary.json");
  const Json b = ReadJson(dir_ / "two" / "summary.json");
  EXPECT_EQ(WithoutWallTime(a), WithoutWallTime(b));
  ASSERT_TRUE(a["sweep"]["limit_speed_rpm"].is_number()) << a["sweep"]["limit_speed_note"];
  EXPECT_GE(a["sweep"]["limit_speed_refinement"].size(), 3u);
  for (const char* sub : {"cases", "refinement"}) {
    for (const fs::directory_entry& entry : fs::directory_iterator(dir_ / "one" / sub)) {
      const fs::path twin = dir_ / "two" / sub / entry.path().filename();
      SCOPED_TRACE(twin.string());
      EXPECT_EQ(Read(entry.path() / "timeseries.csv"), Read(twin / "timeseries.csv"));
      EXPECT_EQ(Read(entry.path() / "study.yaml"), Read(twin / "study.yaml"));
      EXPECT_EQ(WithoutWallTime(ReadJson(entry.path() / "summary.json")), WithoutWallTime(ReadJson(twin / "summary.json")));
      EXPECT_EQ(WithoutWallTime(ReadJson(entry.path() / "case.json")), WithoutWallTime(ReadJson(twin / "case.json")));
    }
  }
}

TEST_F(Sweep, ResumeReusesFinishedCasesAndRecomputesChangedOnes) {
  const std::string values = "[2000 rpm, 3000 rpm, 4000 rpm, 5000 rpm]";
  auto study = [&](const std::string& list) {
    return std::string("study: {name: r, kind: sweep}\n") + kShort +
           "sweep: {parameters: [{key: rotor.drop_speed, values: " + list + "}], limit_speed_tolerance: 250 rpm}\n";
  };
  Outcome o = RunStudy("r", study(values), "out", {"--threads", "2"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(CasesCounts(o.out).computed, 4);
  const std::string first = Read(dir_ / "out" / "summary.json");
  // a case record, what a resume reads back: the whirl state by its name, and numbers that are written again as
  // they were read (shortest round-trip forms; that they are exact shows below, where the summary built from the
  // records read back equals the first one to the bit)
  const std::string record = Read(dir_ / "out" / "cases" / "001" / "case.json");
  const nlohmann::ordered_json parsed = nlohmann::ordered_json::parse(record);
  EXPECT_TRUE(WhirlStateFromName(parsed["metrics"]["whirl_state"].get<std::string>()).has_value())
      << parsed["metrics"]["whirl_state"];
  EXPECT_EQ(parsed.dump(2) + "\n", record);

  // an interruption that lost one case: only that one is computed again
  fs::remove_all(dir_ / "out" / "cases" / "002");
  o = RunStudy("r", study(values), "out", {"--threads", "2"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(CasesCounts(o.out).computed, 1);
  EXPECT_EQ(CasesCounts(o.out).reused, 3);
  EXPECT_THAT(o.out, ::testing::ContainsRegex("extra drops: [0-9]+ \\(0 computed, [1-9][0-9]* reused"));
  const std::string second = Read(dir_ / "out" / "summary.json");
  EXPECT_EQ(WithoutWallTime(Json::parse(second)), WithoutWallTime(Json::parse(first)));
  // the reused cases are the first run's, to the wall time
  for (std::size_t i : {0u, 1u, 3u})
    EXPECT_EQ(Json::parse(second)["cases"][i], Json::parse(first)["cases"][i]);

  // nothing left to do: the same summary, to the wall times (only the provenance is this run's)
  o = RunStudy("r", study(values), "out");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(CasesCounts(o.out).computed, 0);
  EXPECT_EQ(CasesCounts(o.out).reused, 4);
  Json third = Json::parse(Read(dir_ / "out" / "summary.json")), expected = Json::parse(second);
  third.erase("provenance");
  expected.erase("provenance");
  EXPECT_EQ(third, expected);

  // a case whose inputs changed is computed again, the others are not (a faster last case moves the default
  // spectrum limit too, which leaves the records valid)
  o = RunStudy("r", study("[2000 rpm, 3000 rpm, 4000 rpm, 5500 rpm]"), "out");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(CasesCounts(o.out).computed, 1);
  EXPECT_EQ(CasesCounts(o.out).reused, 3);
  o = RunStudy("r", study("[2000 rpm, 3000 rpm, 4000 rpm, 5500 rpm]"), "out", {"--set", "simulation.duration=0.16"});
  EXPECT_EQ(CasesCounts(o.out).computed, 4);
  // and a record that is not valid JSON is not trusted
  Write(dir_ / "out" / "cases" / "000" / "case.json", "{\"inputs\": ");
  o = RunStudy("r", study("[2000 rpm, 3000 rpm, 4000 rpm, 5500 rpm]"), "out", {"--set", "simulation.duration=0.16"});
  EXPECT_EQ(CasesCounts(o.out).computed, 1);
}


int FinishedCases(const fs::path& cases) {
  int finished = 0;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(cases, error))
    if (fs::exists(entry.path() / "case.json")) ++finished;
  return finished;
}

TEST_F(Sweep, ResumeAfterAKilledRun) {
  const std::string yaml =
      "study: {name: k, kind: sweep}\nsimulation: {duration: 0.5 s}\n"
      "sweep: {parameters: [{key: rotor.drop_speed, from: 1000 rpm, to: 2400 rpm, count: 8}]}\n";
  Write(dir_ / "k.yaml", yaml);
  const fs::path out = dir_ / "killed";
  const pid_t pid = Spawn({kTdb, "run", (dir_ / "k.yaml").string(), "-o", out.string(), "--threads", "1",
                           "--no-report"},
                          dir_ / "killed.stderr");
  ASSERT_GT(pid, 0);
  // once the first case is finished
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(out / "cases" / "000" / "case.json") && std::chrono::steady_clock::now() - start < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const int finished = FinishedCases(out / "cases");
  ASSERT_GE(finished, 1);
  EXPECT_LT(finished, 8) << "the run ended before it was killed: nothing left to resume";
  if (WIFSIGNALED(status)) {
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_THAT(Read(dir_ / "killed.stderr"), HasSubstr("tdb: interrupted; the finished cases are kept in"));
    EXPECT_FALSE(fs::exists(out / "summary.json"));
  }
  // every finished case's record is whole
  for (const fs::directory_entry& entry : fs::directory_iterator(out / "cases")) {
    if (fs::exists(entry.path() / "case.json")) {
      EXPECT_NO_THROW(ReadJson(entry.path() / "case.json"));
    }
  }

  // the rerun computes only what the killed run had not finished
  const Outcome o = Tdb({"run", "k.yaml", "-o", "killed", "--no-report"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(CasesCounts(o.out).reused, finished);
  EXPECT_EQ(CasesCounts(o.out).computed, 8 - finished);
  // no temporary file is left behind
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();

  // the same summary as a run that was never interrupted
  const Outcome fresh = Tdb({"run", "k.yaml", "-o", "fresh", "--no-report"});
  ASSERT_EQ(fresh.status, 0) << fresh.err;
  EXPECT_EQ(WithoutWallTime(ReadJson(out / "summary.json")), WithoutWallTime(ReadJson(dir_ / "fresh" / "summary.json")));
}

// Two identical sweeps started together into one folder (they used to fail with "cannot write: No such file or
// directory"): the second is refused while the first holds the folder (exit 5, naming it), or, when the first
// has already ended, resumes it and recomputes nothing. Either way the folder holds one whole sweep.
TEST_F(Sweep, TwoIdenticalSweepsIntoOneFolderLeaveOneWholeSweep) {
  const std::string yaml =
      "study: {name: twin, kind: sweep}\nsimulation: {duration: 0.2 s}\n"
      "sweep: {parameters: [{key: rotor.drop_speed, from: 1000 rpm, to: 2400 rpm, count: 6}]}\n";
  Write(dir_ / "twin.yaml", yaml);
  const fs::path out = dir_ / "both";
  const std::vector<std::string> command = {kTdb, "run", (dir_ / "twin.yaml").string(), "-o", out.string(),
                                            "--threads", "1", "--no-report"};
  const pid_t first = Spawn(command, dir_ / "first.stderr");
  const pid_t second = Spawn(command, dir_ / "second.stderr");
  ASSERT_GT(first, 0);
  ASSERT_GT(second, 0);
  int codes[2] = {-1, -1};
  for (int k = 0; k < 2; ++k) {
    int status = 0;
    ASSERT_EQ(waitpid(k == 0 ? first : second, &status, 0), k == 0 ? first : second);
    ASSERT_TRUE(WIFEXITED(status));
    codes[k] = WEXITSTATUS(status);
  }
  EXPECT_TRUE((codes[0] == 0 && (codes[1] == 0 || codes[1] == 5)) || (codes[1] == 0 && codes[0] == 5))
      << codes[0] << " " << codes[1] << "\n" << Read(dir_ / "first.stderr") << Read(dir_ / "second.stderr");
  for (int k = 0; k < 2; ++k) {
    if (codes[k] == 5) {
      EXPECT_THAT(Read(dir_ / (k == 0 ? "first.stderr" : "second.stderr")), HasSubstr("is being written by another tdb run (pid "));
    }
  }
  // the folder holds what one undisturbed run writes
  ASSERT_EQ(Tdb({"run", "twin.yaml", "-o", "alone", "--threads", "1", "--no-report", "-q"}).status, 0);
  EXPECT_EQ(WithoutWallTime(ReadJson(out / "summary.json")), WithoutWallTime(ReadJson(dir_ / "alone" / "summary.json")));
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  EXPECT_FALSE(fs::exists(out / ".tdb.lock"));
}

TEST_F(Sweep, AFailedCaseIsRecordedAndTheSweepGoesOn) {
  const Outcome o = RunStudy("f",
                             "study: {name: f, kind: sweep}\nsimulation: {duration: 0.05 s}\n"
                             "sweep: {parameters: [{key: simulation.max_steps, values: [50, 5000000, 60]}]}\n",
                             "out");
  EXPECT_EQ(o.status, 3);
  EXPECT_THAT(o.err, HasSubstr("tdb: the sweep ran with failures: 2 of 3 cases failed (000, 002)"));
  const Json summary = ReadJson(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_THAT(summary["message"].get<std::string>(), HasSubstr("simulation.max_steps = 50"));
  EXPECT_EQ(summary["cases"][0]["status"], "failed");
  EXPECT_THAT(summary["cases"][0]["message"].get<std::string>(), HasSubstr("step budget"));
  EXPECT_EQ(summary["cases"][1]["status"], "ok");
  EXPECT_EQ(summary["cases"][2]["status"], "failed");
  // the failed case's files are written as a failed simulate run writes them
  EXPECT_EQ(ReadJson(dir_ / "out" / "cases" / "000" / "summary.json")["status"], "failed");
  EXPECT_TRUE(fs::exists(dir_ / "out" / "cases" / "000" / "timeseries.csv"));
  // no drop-speed axis in this sweep
  EXPECT_TRUE(summary["sweep"]["limit_speed_rpm"].is_null());
  EXPECT_THAT(summary["sweep"]["limit_speed_note"].get<std::string>(), HasSubstr("rotor.drop_speed is not a key"));
  EXPECT_EQ(summary["sweep"]["figure8"]["index"], Json::array({1}));  // failed cases are left out
}

TEST_F(Sweep, TwoDimensionalGridGivesOneLinePerValueOfTheOtherKey) {
  const Outcome o = RunStudy("g",
                             std::string("study: {name: g, kind: sweep}\n") + kShort +
                                 "sweep: {parameters: [{key: tdb.radial_clearance, values: [0.25 mm, 0.3 mm]}, "
                                 "{key: rotor.drop_speed, values: [2000 rpm, 3000 rpm]}], "
                                 "limit_speed_tolerance: 500 rpm}\n",
                             "out");
  ASSERT_EQ(o.status, 0) << o.err;
  const Json sweep = ReadJson(dir_ / "out" / "summary.json")["sweep"];
  ASSERT_EQ(sweep["lines"].size(), 2u);
  for (std::size_t l = 0; l < 2; ++l) {
    const Json& line = sweep["lines"][l];
    EXPECT_EQ(line["key"], "tdb.radial_clearance");
    EXPECT_EQ(line["value"], l == 0 ? 0.25e-3 : 0.3e-3);
    ASSERT_EQ(line["waterfall"].size(), 2u);
    EXPECT_EQ(line["waterfall"][0]["index"], 2 * l);  // the drop speed varies fastest
    EXPECT_EQ(line["figure8"]["drop_speed_rpm"], Json::array({2000.0, 3000.0}));
    for (const Json& step : line["limit_speed_refinement"])
      EXPECT_TRUE(fs::exists(dir_ / "out" / step["folder"].get<std::string>() / "case.json"));
  }
}

TEST_F(Sweep, WaterfallBench) {
  Write(dir_ / "b.yaml", "study: {name: b, kind: sweep}\nsimulation: {duration: 0.02 s}\n"
                         "sweep: {parameters: [{key: rotor.drop_speed, values: [1000 rpm, 2000 rpm, 3000 rpm]}]}\n");
  const Outcome o = Tdb({"bench", "--waterfall", "--study", "b.yaml", "--repeat", "1"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("wall time, 1 thread [s]"));
  EXPECT_THAT(o.out, HasSubstr("wall time, 2 threads [s]"));
  EXPECT_THAT(o.out, HasSubstr("speed-up, 2 threads vs 1"));
  EXPECT_THAT(o.out, ::testing::ContainsRegex("summaries \\(wall times aside\\) +identical"));
}

// docs/MODEL.md §10 and the paper's §3: whirl below sqrt(K_eff/m_r), whip above, one change along the drop speed
TEST_F(Sweep, LimitSpeedOfTheDefaultModel) {
  const Outcome o = RunStudy("l",
                             "study: {name: l, kind: sweep}\nsimulation: {duration: 1 s}\n"
                             "sweep: {parameters: [{key: rotor.drop_speed, from: 2000 rpm, to: 6000 rpm, count: 5}]}\n",
                             "out");
  ASSERT_EQ(o.status, 0) << o.err;
  const Json sweep = ReadJson(dir_ / "out" / "summary.json")["sweep"];
  // K_eff: radial contact, ball set and support in series
  const ModelParameters m;
  const double k_eff =
      1 / (1 / m.contact.radial.stiffness + 1 / m.tdb.balls.radial_stiffness + 1 / m.tdb.support.radial_stiffness);
  const double natural_rpm = std::sqrt(k_eff / m.rotor.mass) / kRpm;
  EXPECT_NEAR(natural_rpm, 4000, 10);
  ASSERT_TRUE(sweep["limit_speed_rpm"].is_number()) << sweep["limit_speed_note"];
  const double limit = sweep["limit_speed_rpm"].get<double>();
  EXPECT_NEAR(limit, natural_rpm, 0.15 * natural_rpm);
  EXPECT_EQ(sweep["whirl_state_changes"], 1);
  const Json& bracket = sweep["limit_speed_bracket_rpm"];
  EXPECT_LE(bracket[1].get<double>() - bracket[0].get<double>(), 25.0 + 1e-9);
  EXPECT_LT(bracket[0].get<double>(), limit);
  EXPECT_GT(bracket[1].get<double>(), limit);
  EXPECT_GE(sweep["limit_speed_refinement"].size(), 5u);  // 1000 r/min halved to <= 25 r/min
  for (const Json& step : sweep["limit_speed_refinement"]) EXPECT_EQ(step["status"], "ok");
  // Figure 7: the whirl line at the rotor speed below the limit; Figure 8: more force above it
  ASSERT_EQ(sweep["waterfall"].size(), 5u);
  const Json& below = sweep["waterfall"][0];
  EXPECT_EQ(below["drop_speed_rpm"], 2000.0);
  EXPECT_EQ(below["frequency_rad_s"].size(), below["amplitude_m"].size());
  EXPECT_NEAR(below["dominant_rad_s"].get<double>(), 2000 * kRpm, 0.15 * 2000 * kRpm);
  const Json& figure8 = sweep["figure8"];
  EXPECT_EQ(figure8["whirl_state"][0], "synchronous_whirl");
  EXPECT_EQ(figure8["whirl_state"][4], "subsynchronous_whip");
  EXPECT_GT(figure8["peak_radial_force_N"][4].get<double>(), figure8["peak_radial_force_N"][0].get<double>());
  EXPECT_GT(figure8["inner_ring_heating_rate_K_per_s"][4].get<double>(),
            figure8["inner_ring_heating_rate_K_per_s"][0].get<double>());
}

}  // namespace
}  // namespace tdb::cli
