// `tdb run` of kind optimize through the executable: the files it writes, best.yaml repeating the optimum, the
// resume by replaying evaluations.csv, located errors of the optimize section, and the monotone case.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using tdb_test::kTdb;
using tdb_test::Outcome;
using tdb_test::Quote;
using tdb_test::Read;
using tdb_test::RunTdb;
using tdb_test::Write;
using Json = nlohmann::json;
using ::testing::HasSubstr;

// the paper's model sections as an optimize study named `name`, with `section` appended
std::string OptimizeStudy(const std::string& name, const std::string& section) {
  return tdb_test::PaperOptimizeStudy(name, section);
}

const char kSection[] = R"(optimize:
  scenarios:
    - {name: drop_3000rpm, set: {rotor.drop_speed: 3000 rpm}}
  design_variables:
    - {key: tdb.radial_clearance, lower: 0.2 mm, upper: 0.4 mm, initial: 0.3 mm}
    - {key: tdb.support.radial_stiffness, lower: 3e8 N/m, upper: 2e9 N/m, scale: log}
  objective: {terms: [{metric: peak_radial_force_N, weight: 1, reference: 1}], aggregate: max}
  constraints: [{metric: temperature_rise_K.inner_ring, max: 40}]
)";

class OptimizeCliTest : public tdb_test::FolderTest {
 protected:
  Outcome RunStudy(const std::string& name, const std::string& yaml, const std::string& output,
                   const std::string& duration = "0.05") {
    Write(dir_ / (name + ".yaml"), yaml);
    return Tdb({"run", name + ".yaml", "-o", output, "--no-report", "--set", "simulation.duration=" + duration});
  }

  // the data rows of evaluations.csv
  std::vector<std::string> Rows(const std::string& output) {
    std::istringstream in(Read(dir_ / output / "evaluations.csv"));
    std::vector<std::string> rows;
    std::string line;
    int n = 0;
    while (std::getline(in, line))
      if (n++ >= 2 && !line.empty()) rows.push_back(line);
    return rows;
  }

};

std::string WithBudget(int evaluations) {
  return std::string(kSection) + "  optimizer: {algorithm: LN_COBYLA, max_evaluations: " +
         std::to_string(evaluations) + ", xtol_rel: 1e-3}\n";
}

TEST_F(OptimizeCliTest, WritesEvaluationsSummaryAndABestStudyThatRepeatsTheOptimum) {
  const Outcome run = RunStudy("opt", OptimizeStudy("opt", WithBudget(8)), "out");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("peak radial force"));
  EXPECT_THAT(run.err, HasSubstr("evaluation   0"));
  for (const char* file : {"study.yaml", "evaluations.csv", "summary.json", "best.yaml"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / file)) << file;

  const std::string csv = Read(dir_ / "out" / "evaluations.csv");
  EXPECT_THAT(csv, HasSubstr("# study-hash: "));
  for (const char* column : {"index [-]", "tdb.radial_clearance [m]", "tdb.support.radial_stiffness [N/m]",
                             "objective [-]", "feasible [-]", "status [-]", "drop_3000rpm.peak_radial_force_N [N]",
                             "drop_3000rpm.temperature_rise_K.inner_ring [K]", "drop_3000rpm.whirl_state [-]"})
    EXPECT_THAT(csv, HasSubstr(column));

  const Json summary = Json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["kind"], "optimize");
  EXPECT_EQ(summary["status"], "ok");
  const Json& o = summary["optimize"];
  for (const char* key : {"algorithm", "algorithm_note", "termination", "evaluations", "wall_time_s",
                          "evaluations_per_second", "baseline", "optimum", "improvement_percent", "constraints"})
    EXPECT_TRUE(o.contains(key)) << key;
  // the optimizer's designs, then the sensitivity's new ones (at most one per variable) in evaluations.csv
  const Json& holds = o["what_holds_the_optimum"];
  ASSERT_TRUE(holds["computed"].get<bool>()) << holds;
  EXPECT_LE(holds["extra_designs_simulated"].get<int>(), 2);
  EXPECT_EQ(holds["extra_drops_simulated"].get<int>(), holds["extra_designs_simulated"].get<int>());  // 1 scenario
  EXPECT_EQ(static_cast<std::size_t>(o["evaluations"].get<int>() + holds["extra_designs_simulated"].get<int>()),
            Rows("out").size());
  ASSERT_EQ(holds["variables"].size(), 2u);
  for (const Json& v : holds["variables"]) {
    const std::string bound = v["bound"];
    EXPECT_TRUE(bound == "none" || bound == "lower" || bound == "upper") << bound;
    // a bound that holds the optimum: moving off it into the box does not improve the objective, so relaxing
    // it would not make it worse (within the noise of a 0.05 s drop)
    if (bound != "none") {
      EXPECT_LE(v["objective_change_if_relaxed"].get<double>(), 1e-3) << v;
    }
  }
  EXPECT_EQ(holds["constraints"][0]["active"], o["constraints"][0]["activity"] == "active");
  // the whirl of the scenario, baseline against optimum, with the limit-speed estimate
  const Json& whirl = o["whirl"];
  ASSERT_EQ(whirl["scenarios"].size(), 1u);
  EXPECT_NEAR(whirl["scenarios"][0]["drop_speed_rpm"]["optimum"].get<double>(), 3000, 1e-6);
  EXPECT_NEAR(whirl["scenarios"][0]["limit_speed_estimate_rpm"]["baseline"].get<double>(), 4000, 10);
  EXPECT_FALSE(whirl["summary"].get<std::string>().empty());
  EXPECT_THAT(run.out, HasSubstr("what holds the optimum"));
  EXPECT_TRUE(o["optimum"]["scenarios"]["drop_3000rpm"]["metrics"].contains("peak_radial_force_N"));
  EXPECT_TRUE(o["baseline"]["x"].contains("tdb.radial_clearance"));
  ASSERT_EQ(o["constraints"].size(), 1u);
  for (const char* key : {"metric", "limit", "value", "margin", "activity"})
    EXPECT_TRUE(o["constraints"][0].contains(key)) << key;
  EXPECT_LE(o["optimum"]["objective"].get<double>(), o["baseline"]["objective"].get<double>());

  // best.yaml is a simulate study of the optimum: its peak radial force is the optimum's objective (reference 1)
  const Outcome best = Tdb({"run", "out/best.yaml", "-o", "best", "--no-report", "--quiet"});
  ASSERT_EQ(best.status, 0) << best.err;
  const Json repeat = Json::parse(Read(dir_ / "best" / "summary.json"));
  EXPECT_EQ(repeat["kind"], "simulate");
  const double objective = o["optimum"]["objective"].get<double>();
  EXPECT_NEAR(repeat["metrics"]["peak_radial_force_N"].get<double>(), objective, 1e-6 * objective);
}

TEST_F(OptimizeCliTest, ARerunReplaysEvaluationsCsvAndNeverSimulatesAPointTwice) {
  const std::string yaml = OptimizeStudy("resume", WithBudget(5));
  const Outcome first = RunStudy("resume", yaml, "out");
  ASSERT_EQ(first.status, 0) << first.err;
  const std::vector<std::string> rows = Rows("out");
  const Json summary1 = Json::parse(Read(dir_ / "out" / "summary.json"));
  // the optimizer's 5 designs, then the sensitivity's at the optimum
  ASSERT_EQ(rows.size(), 5u + summary1["optimize"]["what_holds_the_optimum"]["extra_designs_simulated"].get<std::size_t>());

  const Outcome again = RunStudy("resume", yaml, "out");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("replayed 5, computed 0"));
  EXPECT_EQ(Rows("out"), rows);
  const Json summary2 = Json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary2["optimize"]["optimum"]["x"], summary1["optimize"]["optimum"]["x"]);
  EXPECT_EQ(summary2["optimize"]["optimum"]["objective"], summary1["optimize"]["optimum"]["objective"]);
  // the sensitivity's designs are replayed too: nothing simulated, the same estimates
  EXPECT_EQ(summary2["optimize"]["what_holds_the_optimum"]["extra_designs_simulated"], 0);
  EXPECT_EQ(summary2["optimize"]["what_holds_the_optimum"]["variables"], summary1["optimize"]["what_holds_the_optimum"]["variables"]);

  // a bigger budget continues: the old rows stay, no design appears twice
  const Outcome more = RunStudy("resume", OptimizeStudy("resume", WithBudget(9)), "out");
  ASSERT_EQ(more.status, 0) << more.err;
  const std::vector<std::string> all = Rows("out");
  ASSERT_GE(all.size(), rows.size());
  EXPECT_TRUE(std::equal(rows.begin(), rows.end(), all.begin()));
  std::set<std::string> designs;
  for (const std::string& row : all) {
    std::istringstream cells(row);
    std::string index, x1, x2;
    std::getline(cells, index, ',');
    std::getline(cells, x1, ',');
    std::getline(cells, x2, ',');
    EXPECT_TRUE(designs.insert(x1 + "," + x2).second) << "simulated twice: " << row;
  }

  // a changed study refuses to resume
  const Outcome changed = RunStudy("resume", yaml, "out", "0.06");
  EXPECT_EQ(changed.status, 2);
  EXPECT_THAT(changed.err, HasSubstr("study changed"));
}

TEST_F(OptimizeCliTest, AMissingKeyOrBoundsInTheWrongOrderAreLocatedErrors) {
  std::string section = kSection;
  section = std::regex_replace(section, std::regex("tdb\\.radial_clearance"), "tdb.radial_clearence");
  Outcome bad = RunStudy("badkey", OptimizeStudy("badkey", section), "out");
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(std::regex_search(bad.err, std::regex("badkey\\.yaml:[0-9]+:[0-9]+: optimize\\.design_variables\\[0\\]\\.key: ")))
      << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("did you mean 'tdb.radial_clearance'"));

  section = std::regex_replace(std::string(kSection), std::regex("lower: 0.2 mm, upper: 0.4 mm"),
                               "lower: 0.4 mm, upper: 0.2 mm");
  bad = RunStudy("order", OptimizeStudy("order", section), "out");
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(std::regex_search(bad.err, std::regex("order\\.yaml:[0-9]+:[0-9]+: optimize\\.design_variables\\[0\\]\\.upper: ")))
      << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("wrong order"));

  section = std::regex_replace(std::string(kSection), std::regex("metric: peak_radial_force_N"),
                               "metric: peak_radial_forc_N");
  bad = RunStudy("metric", OptimizeStudy("metric", section), "out");
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(std::regex_search(bad.err, std::regex("metric\\.yaml:[0-9]+:[0-9]+: optimize\\.objective\\.terms\\[0\\]\\.metric: ")))
      << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("did you mean"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "evaluations.csv"));
}

// An objective term without a reference is normalized by its baseline value; a baseline that cannot give one
// (no runaway in a 50 ms drop: the runaway time is NaN) is bad input that only the baseline shows: exit 2,
// located at the term, and neither study.yaml nor evaluations.csv nor the folder is left behind.
TEST_F(OptimizeCliTest, AReferenceTheBaselineCannotGiveIsLocatedAndLeavesNothingBehind) {
  const std::string section = std::regex_replace(
      std::string(kSection), std::regex("\\{metric: peak_radial_force_N, weight: 1, reference: 1\\}"),
      "{metric: thermal_runaway_time_s, weight: 1}");
  ASSERT_NE(section, kSection);
  Write(dir_ / "noref.yaml", OptimizeStudy("noref", section));
  EXPECT_EQ(Tdb({"check", "noref.yaml"}).status, 0);  // only running shows it
  const Outcome bad = RunStudy("noref", OptimizeStudy("noref", section), "fresh");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_TRUE(std::regex_search(
      bad.err, std::regex("noref\\.yaml:[0-9]+:[0-9]+: optimize\\.objective\\.terms\\[0\\]: the baseline's max of "
                          "'thermal_runaway_time_s' is nan, which cannot normalize the term; give it a reference")))
      << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "fresh")) << "a rejected run into a new folder leaves no folder";

  // into a folder that holds other files: only the run's own files go
  fs::create_directories(dir_ / "kept");
  Write(dir_ / "kept" / "notes.txt", "mine\n");
  EXPECT_EQ(RunStudy("noref", OptimizeStudy("noref", section), "kept").status, 2);
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir_ / "kept")) left.push_back(entry.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});

  // a baseline value of exactly 0 cannot normalize either: without support damping it dissipates nothing
  const std::string zero = std::regex_replace(
      section, std::regex("\\{metric: thermal_runaway_time_s, weight: 1\\}"),
      "{metric: dissipated_energy.support_damping, weight: 1}");
  const std::string undamped = std::regex_replace(
      zero, std::regex("set: \\{rotor.drop_speed: 3000 rpm\\}"),
      "set: {rotor.drop_speed: 3000 rpm, tdb.support.radial_damping: 0, tdb.support.axial_damping: 0}");
  ASSERT_NE(undamped, zero);
  const Outcome nothing = RunStudy("zeroref", OptimizeStudy("zeroref", undamped), "zero");
  EXPECT_EQ(nothing.status, 2) << nothing.err;
  EXPECT_TRUE(std::regex_search(
      nothing.err, std::regex("zeroref\\.yaml:[0-9]+:[0-9]+: optimize\\.objective\\.terms\\[0\\]: the baseline's max of "
                              "'dissipated_energy\\.support_damping' is 0, which cannot normalize the term")))
      << nothing.err;
  EXPECT_FALSE(fs::exists(dir_ / "zero"));
}

// A bound relaxed by 10 % of its span past what the key allows (a clearance below 0) buys nothing a design can
// have: no relaxed bound and no estimate, and the console says why.
TEST_F(OptimizeCliTest, ARelaxationPastTheKeysRangeIsNotEstimated) {
  const std::string section = R"(optimize:
  scenarios: [{name: drop, set: {}}]
  design_variables:
    - {key: tdb.radial_clearance, lower: 0.01 mm, upper: 0.3 mm, initial: 0.2 mm}
  objective: {terms: [{metric: peak_bore_excursion_m, reference: 1e-3}]}
  optimizer: {algorithm: LN_SBPLX, max_evaluations: 15, xtol_rel: 1e-3}
)";
  const Outcome run = RunStudy("tight", OptimizeStudy("tight", section), "out");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json v = Json::parse(Read(dir_ / "out" / "summary.json"))["optimize"]["what_holds_the_optimum"]["variables"][0];
  ASSERT_EQ(v["bound"], "lower") << v.dump();  // the bore excursion is the clearance plus the contact's approach
  EXPECT_DOUBLE_EQ(v["bound_value"].get<double>(), 0.01e-3);
  EXPECT_TRUE(v["relaxed_bound"].is_null());
  EXPECT_TRUE(v["objective_change_if_relaxed_percent"].is_null());
  EXPECT_THAT(run.out, HasSubstr("tdb.radial_clearance on its lower bound: relaxing it by 10 % of its span would "
                                 "leave what the key allows (> 0)"));
}

TEST_F(OptimizeCliTest, TheMonotoneCaseEndsAtTheLowerBound) {
  const std::string section = R"(optimize:
  scenarios: [{name: drop, set: {}}]
  design_variables:
    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 1e9 N/m, scale: log}
  objective: {terms: [{metric: peak_axial_force_N}]}
  optimizer: {algorithm: LN_SBPLX, max_evaluations: 20, xtol_rel: 1e-3}
)";
  const Outcome run = RunStudy("monotone", OptimizeStudy("monotone", section), "out", "0.03");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json o = Json::parse(Read(dir_ / "out" / "summary.json"))["optimize"];
  const double k = o["optimum"]["x"]["tdb.support.axial_stiffness"].get<double>();
  EXPECT_NEAR(std::log10(k), 8.0, 0.02) << k;
  EXPECT_LT(o["optimum"]["objective"].get<double>(), o["baseline"]["objective"].get<double>());
}

}  // namespace
