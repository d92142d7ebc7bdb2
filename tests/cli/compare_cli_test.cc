// `tdb compare` through the executable: two simulate runs that differ in one key (the differing input listed with
// both values, the metric differences computed from the runs' own summaries), a run against its copy (all inputs
// equal), one optimize run alone (its baseline against its optimum per scenario, from its summary), its optimum
// against a simulate run of its best.yaml (the same drop: equal inputs, equal metrics), and the refusals: a missing
// folder, a folder without summary.json, a sweep, a single simulate run, an output folder that is a compared run
// or holds another run (exit 2, nothing written).
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using tdb_test::Outcome;
using tdb_test::Read;
using tdb_test::RunTdb;
using tdb_test::Write;
using Json = nlohmann::json;
using ::testing::HasSubstr;

// the optimize section appended to the paper's 3000 r/min drop (run with study.kind=optimize): the clearance and
// the friction over two drop speeds, a few designs
const char kSmallOptimization[] = R"(
optimize:
  scenarios:
    - {name: slow, set: {rotor.drop_speed: 3000 rpm}}
    - {name: fast, set: {rotor.drop_speed: 6000 rpm}}
  design_variables:
    - {key: tdb.radial_clearance, lower: 0.2 mm, upper: 0.4 mm, initial: 0.3 mm}
    - {key: contact.friction, lower: 0.05, upper: 0.3, initial: 0.15}
  objective: {terms: [{metric: peak_radial_force_N, weight: 1}], aggregate: max}
  optimizer: {algorithm: LN_COBYLA, max_evaluations: 8}
)";

// The runs every test compares, made once: the paper's drop at 0.3 and 0.2 mm clearance (0.05 s each), a copy of
// the first, the small optimization and a simulate run of its best.yaml at the slow scenario's drop speed.
class CompareCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/tdb_compare_cli_test.XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    const std::string paper = TDB_SOURCE_DIR "/studies/paper_3000rpm.yaml";
    for (const auto& [folder, clearance] : {std::pair{"a", "0.3 mm"}, std::pair{"b", "0.2 mm"}}) {
      const Outcome run = RunTdb(dir_, {"run", paper, "-o", folder, "--no-report", "--quiet", "--set",
                                        "simulation.duration=0.05 s", "--set", std::string("tdb.radial_clearance=") + clearance});
      ASSERT_EQ(run.status, 0) << run.err;
    }
    fs::copy(dir_ / "a", dir_ / "a_copy", fs::copy_options::recursive);
    // larger balls: the bearing's static load rating, derived from them, follows
    const Outcome balls = RunTdb(dir_, {"run", paper, "-o", "balls", "--no-report", "--quiet", "--set",
                                        "simulation.duration=0.05 s", "--set", "tdb.balls.diameter=14 mm"});
    ASSERT_EQ(balls.status, 0) << balls.err;
    Write(dir_ / "small.yaml", Read(paper) + kSmallOptimization);
    const Outcome optimize = RunTdb(dir_, {"run", "small.yaml", "-o", "opt", "--no-report", "--quiet", "--set",
                                           "study.kind=optimize", "--set", "study.name=small_design", "--set",
                                           "simulation.duration=0.05 s"});
    ASSERT_EQ(optimize.status, 0) << optimize.err;
    // best.yaml leaves the scenarios' overrides out: the slow scenario's drop speed set again
    const Outcome best = RunTdb(dir_, {"run", "opt/best.yaml", "-o", "best_slow", "--no-report", "--quiet", "--set",
                                       "rotor.drop_speed=3000 rpm"});
    ASSERT_EQ(best.status, 0) << best.err;
    fs::copy(dir_ / "opt", dir_ / "opt_copy", fs::copy_options::recursive);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static Outcome Compare(const std::vector<std::string>& args) {
    std::vector<std::string> all = {"compare"};
    all.insert(all.end(), args.begin(), args.end());
    return RunTdb(dir_, all);
  }
  static Json CompareJson(const std::string& out) { return Json::parse(Read(dir_ / out / "compare.json")); }
  static Json Summary(const std::string& run) { return Json::parse(Read(dir_ / run / "summary.json")); }

  // the entry of `name` in a list of objects
  static Json Named(const Json& list, const std::string& field, const std::string& name) {
    for (const Json& item : list)
      if (item.value(field, std::string()) == name) return item;
    ADD_FAILURE() << "no " << name;
    return Json::object();
  }

  static fs::path dir_;
};
fs::path CompareCliTest::dir_;

TEST_F(CompareCliTest, ListsTheInputThatDiffersWithBothValuesAndNothingElse) {
  const Outcome out = Compare({"a", "b", "-o", "cmp_ab"});
  ASSERT_EQ(out.status, 0) << out.err;
  const Json group = CompareJson("cmp_ab")["groups"][0];
  EXPECT_FALSE(group["inputs_equal"].get<bool>());
  ASSERT_EQ(group["inputs"].size(), 1u) << group["inputs"].dump();
  const Json clearance = group["inputs"][0];
  EXPECT_EQ(clearance["key"], "tdb.radial_clearance");
  EXPECT_EQ(clearance["values"], Json({"0.3 mm", "0.2 mm"}));
  EXPECT_DOUBLE_EQ(std::stod(clearance["si"][0].get<std::string>()), 0.3e-3);
  EXPECT_DOUBLE_EQ(std::stod(clearance["si"][1].get<std::string>()), 0.2e-3);
  // the terminal's row: the key and both values in engineering units
  EXPECT_TRUE(std::regex_search(out.out, std::regex(R"(tdb\.radial_clearance +0\.3 mm +0\.2 mm)"))) << out.out;
  EXPECT_THAT(out.out, HasSubstr("report: cmp_ab/report.html"));
  EXPECT_TRUE(fs::exists(dir_ / "cmp_ab" / "report.html"));
}

TEST_F(CompareCliTest, MetricDifferencesAreThoseOfTheRunsSummaries) {
  ASSERT_EQ(Compare({"a", "b", "-o", "cmp_ab2"}).status, 0);
  const Json metrics = CompareJson("cmp_ab2")["groups"][0]["metrics"];
  const double fa = Summary("a")["metrics"]["peak_radial_force_N"], fb = Summary("b")["metrics"]["peak_radial_force_N"];
  ASSERT_GT(std::fabs(fb - fa), 1.0) << "the clearances should give different peak forces";
  const Json force = Named(metrics, "name", "peak_radial_force_N");
  EXPECT_EQ(force["unit"], "kN");
  EXPECT_NEAR(force["shown"][0].get<double>(), fa * 1e-3, 1e-9 * fa);
  EXPECT_NEAR(force["difference"][1].get<double>(), (fb - fa) * 1e-3, 1e-9 * fa);
  EXPECT_NEAR(force["percent"][1].get<double>(), 100.0 * (fb - fa) / fa, 1e-9);
  EXPECT_TRUE(force["differs"].get<bool>());
  // a peak temperature in degC, its difference in K, and no percentage of degrees Celsius
  const Json balls = Named(metrics, "name", "max_temperature_K.balls");
  const double ta = Summary("a")["metrics"]["max_temperature_K"]["balls"], tb = Summary("b")["metrics"]["max_temperature_K"]["balls"];
  EXPECT_EQ(balls["unit"], "degC");
  EXPECT_NEAR(balls["shown"][0].get<double>(), ta - 273.15, 1e-9);
  EXPECT_NEAR(balls["difference"][1].get<double>(), tb - ta, 1e-9);
  EXPECT_TRUE(balls["percent"][1].is_null());
  // the verdicts side by side, as each run wrote them
  const Json stress = Named(CompareJson("cmp_ab2")["groups"][0]["verdicts"], "name", "contact_stress");
  EXPECT_EQ(stress["states"][0], Named(Summary("a")["verdicts"], "name", "contact_stress")["state"]);
  EXPECT_EQ(stress["states"][1], Named(Summary("b")["verdicts"], "name", "contact_stress")["state"]);
}

TEST_F(CompareCliTest, ARunAndItsCopyHaveAllInputsAndMetricsEqual) {
  const Outcome out = Compare({"a", "a_copy", "-o", "cmp_copy"});
  ASSERT_EQ(out.status, 0) << out.err;
  const Json group = CompareJson("cmp_copy")["groups"][0];
  EXPECT_TRUE(group["inputs_equal"].get<bool>());
  EXPECT_TRUE(group["inputs"].empty());
  for (const Json& m : group["metrics"]) EXPECT_FALSE(m["differs"].get<bool>()) << m["name"];
  EXPECT_THAT(out.out, HasSubstr("inputs: all equal"));
}

TEST_F(CompareCliTest, AnOptimizeRunAloneComparesItsBaselineAgainstItsOptimumPerScenario) {
  const Outcome out = Compare({"opt", "-o", "cmp_opt"});
  ASSERT_EQ(out.status, 0) << out.err;
  const Json c = CompareJson("cmp_opt");
  const Json o = Summary("opt")["optimize"];
  ASSERT_EQ(c["groups"].size(), 2u);
  EXPECT_THAT(out.out, HasSubstr("its baseline against its optimum"));
  for (std::size_t s = 0; s < 2; ++s) {
    const std::string scenario = s == 0 ? "slow" : "fast";
    const Json group = c["groups"][s];
    EXPECT_THAT(group["title"].get<std::string>(), HasSubstr(scenario));
    EXPECT_EQ(group["drops"][0]["label"], "baseline");
    EXPECT_EQ(group["drops"][1]["label"], "optimum");
    // each design variable that moved is listed, its values those of the summary's baseline and optimum
    int moved = 0;
    for (const auto& [key, value] : o["optimum"]["x"].items()) {
      const double before = o["baseline"]["x"][key], after = value;
      if (before == after) continue;
      ++moved;
      const Json input = Named(group["inputs"], "key", key);
      EXPECT_DOUBLE_EQ(std::stod(input["si"][0].get<std::string>()), before) << key;
      EXPECT_DOUBLE_EQ(std::stod(input["si"][1].get<std::string>()), after) << key;
    }
    EXPECT_GE(moved, 1) << "the optimizer moved no design variable";
    EXPECT_EQ(group["inputs"].size(), static_cast<std::size_t>(moved)) << "only the design variables differ";
    // the scenario's metrics, baseline and optimum, as the optimization computed them
    const Json force = Named(group["metrics"], "name", "peak_radial_force_N");
    const double base = o["baseline"]["scenarios"][scenario]["metrics"]["peak_radial_force_N"];
    const double best = o["optimum"]["scenarios"][scenario]["metrics"]["peak_radial_force_N"];
    EXPECT_DOUBLE_EQ(force["si"][0].get<double>(), base);
    EXPECT_DOUBLE_EQ(force["si"][1].get<double>(), best);
    EXPECT_NEAR(force["percent"][1].get<double>(), 100.0 * (best - base) / base, 1e-9);
    // and its traces
    EXPECT_THAT(group["drops"][1]["timeseries"].get<std::string>(), HasSubstr("scenarios/" + scenario + "/optimum_timeseries.csv"));
  }
}

TEST_F(CompareCliTest, TheOptimumAgainstASimulateRunOfBestYamlIsTheSameDrop) {
  const Outcome out = Compare({"best_slow", "opt", "-o", "cmp_best"});
  ASSERT_EQ(out.status, 0) << out.err;
  const Json c = CompareJson("cmp_best");
  ASSERT_EQ(c["groups"].size(), 1u);
  const Json group = c["groups"][0];
  ASSERT_EQ(group["drops"].size(), 3u);  // best_slow, the optimum in slow and in fast
  EXPECT_THAT(group["drops"][1]["label"].get<std::string>(), HasSubstr("optimum, slow"));
  // the only input that differs is the fast scenario's drop speed: best.yaml is the optimum's design
  ASSERT_EQ(group["inputs"].size(), 1u) << group["inputs"].dump();
  EXPECT_EQ(group["inputs"][0]["key"], "rotor.drop_speed");
  EXPECT_EQ(group["inputs"][0]["values"], Json({"3000 r/min", "3000 r/min", "6000 r/min"}));
  // the same drop simulated again gives the same metrics
  for (const char* name : {"peak_radial_force_N", "peak_axial_force_N", "temperature_rise_K.inner_ring"}) {
    const Json m = Named(group["metrics"], "name", name);
    EXPECT_NEAR(m["si"][1].get<double>(), m["si"][0].get<double>(), 1e-6 * std::fabs(m["si"][0].get<double>())) << name;
  }
  EXPECT_THAT(out.out, HasSubstr("note: an optimize run is compared by its optimum"));
}

TEST_F(CompareCliTest, ADerivedDefaultThatFollowsADifferingKeyIsMarkedDerived) {
  ASSERT_EQ(Compare({"a", "balls", "-o", "cmp_balls"}).status, 0);
  const Json inputs = CompareJson("cmp_balls")["groups"][0]["inputs"];
  const Json diameter = Named(inputs, "key", "tdb.balls.diameter");
  EXPECT_FALSE(diameter["derived"].get<bool>());
  EXPECT_EQ(diameter["values"][1], "14 mm");
  const Json rating = Named(inputs, "key", "tdb.balls.static_load_rating");
  EXPECT_TRUE(rating["derived"].get<bool>());
  // C0 = f0 Z Dw^2 cos(alpha) (ISO 76): the same balls, 14/12 mm larger, carry (14/12)^2 as much
  EXPECT_NEAR(std::stod(rating["si"][1].get<std::string>()) / std::stod(rating["si"][0].get<std::string>()),
              14.0 * 14.0 / (12.0 * 12.0), 0.02);
}

TEST_F(CompareCliTest, TwoOptimizeRunsAreComparedByTheirOptimaScenarioByScenario) {
  const Outcome out = Compare({"opt", "opt_copy", "-o", "cmp_two_opt"});
  ASSERT_EQ(out.status, 0) << out.err;
  const Json c = CompareJson("cmp_two_opt");
  ASSERT_EQ(c["groups"].size(), 2u);
  EXPECT_EQ(c["groups"][0]["title"], "scenario slow");
  EXPECT_EQ(c["groups"][1]["title"], "scenario fast");
  for (const Json& group : c["groups"]) {
    EXPECT_EQ(group["drops"][0]["label"], "opt optimum");
    EXPECT_EQ(group["drops"][1]["label"], "opt_copy optimum");
    EXPECT_TRUE(group["inputs_equal"].get<bool>());  // the same optimum
  }
  EXPECT_THAT(out.out, HasSubstr("note: each optimize run is compared by its optimum, scenario by scenario"));
}

TEST_F(CompareCliTest, AMissingFolderExits2WithItsPathAndWritesNothing) {
  const Outcome out = Compare({"a", "no_such_run", "-o", "cmp_missing"});
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.err, HasSubstr("tdb compare: no_such_run: cannot open: No such file or directory"));
  EXPECT_FALSE(fs::exists(dir_ / "cmp_missing"));
}

TEST_F(CompareCliTest, AFolderWithoutSummaryIsNotAFinishedRun) {
  fs::create_directories(dir_ / "unfinished");
  fs::copy_file(dir_ / "a" / "study.yaml", dir_ / "unfinished" / "study.yaml", fs::copy_options::overwrite_existing);
  const Outcome out = Compare({"a", "unfinished", "-o", "cmp_unfinished"});
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.err, HasSubstr("unfinished/summary.json: cannot open: no finished run in unfinished"));
}

TEST_F(CompareCliTest, ASweepIsRefusedWithWhatToCompareInstead) {
  fs::create_directories(dir_ / "sweep");
  Write(dir_ / "sweep" / "summary.json", R"({"kind": "sweep", "status": "ok"})");
  const Outcome out = Compare({"a", "sweep", "-o", "cmp_sweep"});
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.err, HasSubstr("sweep: a sweep run"));
  EXPECT_THAT(out.err, HasSubstr("tdb compare sweep/cases/000 sweep/cases/001"));
}

TEST_F(CompareCliTest, OneSimulateRunIsComparedWithNothing) {
  const Outcome out = Compare({"a", "-o", "cmp_one"});
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.err, HasSubstr("a: one simulate run is compared with nothing"));
}

TEST_F(CompareCliTest, TheOutputIsNeverAComparedRunAndARunsFolderOnlyWithForce) {
  Outcome out = Compare({"a", "b", "-o", "a", "--force"});
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.err, HasSubstr("is the compared run folder a"));
  EXPECT_FALSE(fs::exists(dir_ / "a" / "compare.json"));
  out = Compare({"a", "b", "-o", "a_copy"});
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.err, HasSubstr("a_copy: holds the results of a run (study.yaml)"));
  // the same comparison again replaces its own files; another one into them needs --force
  ASSERT_EQ(Compare({"a", "b", "-o", "cmp_again"}).status, 0);
  EXPECT_EQ(Compare({"a", "b", "-o", "cmp_again"}).status, 0);
  out = Compare({"a", "a_copy", "-o", "cmp_again"});
  EXPECT_EQ(out.status, 2);
  EXPECT_THAT(out.err, HasSubstr("holds the comparison of other runs"));
  EXPECT_EQ(Compare({"a", "a_copy", "-o", "cmp_again", "--force"}).status, 0);
}

}  // namespace
