// `tdb run` of kind optimize through the executable: the files it writes (evaluations.csv a plain CSV with its
// legend beside it), best.yaml repeating the optimum, the resume by replaying evaluations.csv, located errors of
// the optimize section, the monotone case, and the console's progress lines.
#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/csv.h"
#include "cli/progress_bar.h"
#include "core/metrics.h"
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

// the bits of a double, to compare values exactly (-0 is not 0, as for the cache)
std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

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

  // the data rows of evaluations.csv (past its one header row)
  std::vector<std::string> Rows(const std::string& output) {
    std::istringstream in(Read(dir_ / output / "evaluations.csv"));
    std::vector<std::string> rows;
    std::string line;
    int n = 0;
    while (std::getline(in, line))
      if (n++ >= 1 && !line.empty()) rows.push_back(line);
    return rows;
  }

  // the header's cells of evaluations.csv
  std::vector<std::string> Header(const std::string& output) {
    std::istringstream in(Read(dir_ / output / "evaluations.csv"));
    std::string line;
    std::getline(in, line);
    return tdb::cli::SplitCsvLine(line);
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
  for (const char* file : {"study.yaml", "evaluations.csv", "summary.json", "best.yaml"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / file)) << file;

  EXPECT_TRUE(fs::exists(dir_ / "out" / "evaluations.meta.json"));
  // the console: a short line now and then with the best design in engineering units, no raw SI design
  EXPECT_THAT(run.err, HasSubstr("tdb: 1 design  "));
  EXPECT_THAT(run.err, HasSubstr("best J=3.426e+04 at #0 (radial_clearance 0.3 mm, radial_stiffness 8.335e+08 N/m)"));
  EXPECT_THAT(run.err, HasSubstr("latest #0 feasible"));
  EXPECT_THAT(run.err, ::testing::Not(HasSubstr("tdb.radial_clearance=")));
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

// evaluations.csv is a plain CSV: one header row with the unit of every quantity in the style of
// timeseries.csv ([N], [J], [s]; [1] for a dimensionless number, no unit for an index, an indicator or a name;
// never [-]), the whirl state by its name, numbers in their shortest exact form; the study hash and the legend
// are in evaluations.meta.json.
TEST_F(OptimizeCliTest, EvaluationsCsvIsAPlainCsvWithUnitsNamesAndExactNumbers) {
  const Outcome run = RunStudy("plain", OptimizeStudy("plain", WithBudget(6)), "out");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string csv = Read(dir_ / "out" / "evaluations.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_NE(csv.front(), '#');
  EXPECT_THAT(csv, ::testing::Not(HasSubstr("\n#")));
  EXPECT_THAT(csv, ::testing::Not(HasSubstr("[-]")));

  const std::vector<std::string> header = Header("out");
  auto column = [&](const std::string& name) -> std::size_t {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column '" << name << "'";
    return 0;
  };
  for (const char* name :
       {"index", "tdb.radial_clearance [m]", "tdb.support.radial_stiffness [N/m]", "objective [1]", "feasible",
        "status", "message", "constraint temperature_rise_K.inner_ring <= 40 [K]", "drop_3000rpm.status",
        "drop_3000rpm.peak_radial_force_N [N]", "drop_3000rpm.temperature_rise_K.inner_ring [K]",
        "drop_3000rpm.heating_rate_K_per_s.balls [K/s]", "drop_3000rpm.whirl_speed_rad_s [rad/s]",
        "drop_3000rpm.dissipated_energy.friction_radial [J]", "drop_3000rpm.solver.wall_time_s [s]",
        "drop_3000rpm.peak_end_face_pv_Pa_m_s [Pa*m/s]", "drop_3000rpm.peak_end_face_power_density_W_m2 [W/m^2]",
        "drop_3000rpm.whirl_ratio [1]", "drop_3000rpm.min_static_safety [1]", "drop_3000rpm.solver.steps [1]",
        "drop_3000rpm.whirl_state", "drop_3000rpm.thermal_runaway", "drop_3000rpm.is_synchronous_whirl"})
    column(name);
  // every unit is one a reader knows: SI of the quantity, or [1]
  const std::set<std::string> units = {"m", "N/m", "N", "J", "s", "K", "K/s", "Pa", "rad/s", "Pa*m/s", "W/m^2", "1"};
  for (const std::string& cell : header) {
    const std::size_t open = cell.find(" [");
    if (open == std::string::npos) continue;
    ASSERT_EQ(cell.back(), ']') << cell;
    EXPECT_EQ(units.count(cell.substr(open + 2, cell.size() - open - 3)), 1u) << cell;
  }

  const std::vector<std::string> rows = Rows("out");
  ASSERT_GE(rows.size(), 6u);
  const std::size_t whirl = column("drop_3000rpm.whirl_state"), clearance = column("tdb.radial_clearance [m]");
  const std::size_t force = column("drop_3000rpm.peak_radial_force_N [N]");
  for (const std::string& row : rows) {
    const std::vector<std::string> cells = tdb::cli::SplitCsvLine(row);
    ASSERT_EQ(cells.size(), header.size()) << row;
    // the category by its name: "synchronous_whirl", not its enum index
    EXPECT_TRUE(tdb::WhirlStateFromName(cells[whirl]).has_value()) << cells[whirl];
    // a number written in its shortest exact form: writing the value read back gives the same text, and no
    // cell has the 17 digits of a fixed precision where fewer do (0.3 mm is "0.0003")
    for (const std::size_t c : {clearance, force}) {
      const double value = tdb::cli::ParseCsvNumber(cells[c]);
      ASSERT_TRUE(std::isfinite(value)) << cells[c];
      EXPECT_EQ(tdb::cli::CsvNumber(value), cells[c]);
    }
  }
  EXPECT_EQ(tdb::cli::SplitCsvLine(rows[0])[clearance], "0.0003");  // the baseline, 0.3 mm

  // the optimum of summary.json is a row of the file, bit for bit (what the replay keys the cache on)
  const Json o = Json::parse(Read(dir_ / "out" / "summary.json"))["optimize"];
  const double best_clearance = o["optimum"]["x"]["tdb.radial_clearance"].get<double>();
  const double best_stiffness = o["optimum"]["x"]["tdb.support.radial_stiffness"].get<double>();
  const std::size_t stiffness = column("tdb.support.radial_stiffness [N/m]");
  int matches = 0;
  for (const std::string& row : rows) {
    const std::vector<std::string> cells = tdb::cli::SplitCsvLine(row);
    matches += Bits(tdb::cli::ParseCsvNumber(cells[clearance])) == Bits(best_clearance) &&
               Bits(tdb::cli::ParseCsvNumber(cells[stiffness])) == Bits(best_stiffness);
  }
  EXPECT_GE(matches, 1);

  // the legend: the study hash, a column entry per header cell with the same unit, and the whirl states
  const Json meta = Json::parse(Read(dir_ / "out" / "evaluations.meta.json"));
  EXPECT_TRUE(std::regex_match(meta["study_hash"].get<std::string>(), std::regex("[0-9a-f]{16}"))) << meta["study_hash"];
  ASSERT_EQ(meta["columns"].size(), header.size());
  for (std::size_t i = 0; i < header.size(); ++i) {
    const Json& c = meta["columns"][i];
    const std::string expected = c["unit"].is_null() ? c["name"].get<std::string>()
                                                     : c["name"].get<std::string>() + " [" + c["unit"].get<std::string>() + "]";
    EXPECT_EQ(expected, header[i]);
  }
  EXPECT_EQ(meta["columns"][whirl]["kind"], "name");
  EXPECT_EQ(meta["columns"][column("feasible")]["kind"], "indicator");
  for (const char* state : {"no_contact", "bouncing", "synchronous_whirl", "subsynchronous_whip",
                            "supersynchronous_whirl", "backward_whirl"})
    EXPECT_TRUE(meta["legend"]["SCENARIO.whirl_state"].contains(state)) << state;
  EXPECT_TRUE(meta["legend"].contains("feasible"));
}

// A rerun replays every design from the file (no drop simulated, the same optimum to the bit), and refuses an
// evaluations.csv it cannot vouch for: a changed study, a missing legend, the format of an earlier tdb.
TEST_F(OptimizeCliTest, TheReplaySkipsEverySimulationAndRefusesWhatItCannotVouchFor) {
  const std::string yaml = OptimizeStudy("again", WithBudget(6));
  ASSERT_EQ(RunStudy("again", yaml, "out").status, 0);
  const std::string csv = Read(dir_ / "out" / "evaluations.csv");
  const Json first = Json::parse(Read(dir_ / "out" / "summary.json"))["optimize"];

  const Outcome again = RunStudy("again", yaml, "out");
  ASSERT_EQ(again.status, 0) << again.err;
  const Json second = Json::parse(Read(dir_ / "out" / "summary.json"))["optimize"];
  EXPECT_EQ(second["simulated"], 0);
  EXPECT_EQ(second["simulations"], 0);
  EXPECT_EQ(second["replayed"], first["evaluations"]);
  EXPECT_EQ(second["what_holds_the_optimum"]["extra_designs_simulated"], 0);
  EXPECT_EQ(second["optimum"]["x"], first["optimum"]["x"]);
  EXPECT_EQ(second["optimum"]["objective"], first["optimum"]["objective"]);
  EXPECT_EQ(second["optimum"]["scenarios"], first["optimum"]["scenarios"]);  // the metrics, to the bit
  EXPECT_EQ(Read(dir_ / "out" / "evaluations.csv"), csv);
  EXPECT_THAT(again.err, HasSubstr(" replayed)"));

  // a changed study (a longer drop) is refused at once, the file untouched
  const Outcome changed = RunStudy("again", yaml, "out", "0.06");
  EXPECT_EQ(changed.status, 2);
  EXPECT_THAT(changed.err, HasSubstr("evaluations.csv: written by a different study"));
  EXPECT_THAT(changed.err, HasSubstr("the study changed since that run"));
  EXPECT_EQ(Read(dir_ / "out" / "evaluations.csv"), csv);

  // without its legend the file cannot say which study wrote it
  const std::string meta = Read(dir_ / "out" / "evaluations.meta.json");
  fs::remove(dir_ / "out" / "evaluations.meta.json");
  const Outcome orphan = RunStudy("again", yaml, "out");
  EXPECT_EQ(orphan.status, 2);
  EXPECT_THAT(orphan.err, HasSubstr("evaluations.meta.json beside it"));
  Write(dir_ / "out" / "evaluations.meta.json", meta);

  // the format of an earlier tdb (the hash as a comment line) is refused, saying so
  Write(dir_ / "out" / "evaluations.csv", "# study-hash: " + meta.substr(meta.find("\"study_hash\": \"") + 15, 16) + "\n" + csv);
  const Outcome old = RunStudy("again", yaml, "out");
  EXPECT_EQ(old.status, 2);
  EXPECT_THAT(old.err, HasSubstr("written by an earlier tdb"));
}

// Every double is written in a form that reads back to it bit for bit, in no more characters than the
// shortest such form needs (at most 17 significant digits, "0.1" for 0.1).
TEST(EvaluationsCsvNumbers, RoundTripExactlyInTheirShortestForm) {
  using tdb::cli::CsvNumber;
  using tdb::cli::ParseCsvNumber;
  EXPECT_EQ(CsvNumber(0.1), "0.1");
  EXPECT_EQ(CsvNumber(3e-4), "0.0003");
  EXPECT_EQ(CsvNumber(1e8), "100000000");
  EXPECT_EQ(CsvNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::quiet_NaN()), "");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::infinity()), "");
  EXPECT_TRUE(std::isnan(ParseCsvNumber("")));
  EXPECT_TRUE(std::isnan(ParseCsvNumber("ok")));
  EXPECT_TRUE(std::isnan(ParseCsvNumber("1.5 mm")));
  EXPECT_EQ(ParseCsvNumber(" 2.5 "), 2.5);
  std::mt19937_64 random(16);
  std::vector<double> values = {std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::denorm_min(), -0.0, 0.15, 5e4, 0.046436143954181};
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = random();
    double value = 0;
    std::memcpy(&value, &bits, sizeof value);
    if (std::isfinite(value)) values.push_back(value);
  }
  for (const double value : values) {
    const std::string text = CsvNumber(value);
    ASSERT_EQ(Bits(ParseCsvNumber(text)), Bits(value)) << text;
    // the shortest: the value rounded to one significant digit fewer reads back to another double
    const std::string mantissa = text.substr(0, text.find_first_of("eE"));
    std::string digits;
    for (const char c : mantissa)
      if (c >= '0' && c <= '9') digits += c;
    digits.erase(0, digits.find_first_not_of('0'));
    digits.erase(digits.find_last_not_of('0') + 1);
    ASSERT_LE(digits.size(), 17u) << text;
    if (digits.size() > 1) {
      EXPECT_NE(ParseCsvNumber(fmt::format("{:.{}e}", value, digits.size() - 2)), value) << text;
    }
  }
}

// The console of an optimization: a line at the first design, then at most one per interval (a batch of quick
// designs gives one line), the best feasible design spelled out when it changed, how the latest went.
TEST(OptimizationProgressLines, ShortLinesAtMostOncePerInterval) {
  using Design = tdb::cli::OptimizationProgress::Design;
  tdb::cli::OptimizationProgress progress({"tdb.radial_clearance", "tdb.support.radial_stiffness", "contact.friction"},
                                          /*interval_s=*/1.0);
  std::string line = progress.Add(Design{0, false, true, true, 1.0, {0.3e-3, 8.335e8, 0.15}, ""}, 0.2);
  EXPECT_EQ(line, "tdb: 1 design  0.2 s  best J=1 at #0 (radial_clearance 0.3 mm, radial_stiffness 8.335e+08 N/m, "
                  "friction 0.15)  latest #0 feasible\n");
  // within the interval: nothing, whatever the designs
  EXPECT_EQ(progress.Add(Design{1, false, true, true, 0.5, {0.2e-3, 5e8, 0.1}, ""}, 0.5), "");
  EXPECT_EQ(progress.Add(Design{2, false, true, false, 0.1, {0.15e-3, 1e8, 0.05}, ""}, 0.9), "");
  // past it: the best feasible (#1; the infeasible #2 is lower but does not count), the latest infeasible
  line = progress.Add(Design{3, false, true, false, 0.2, {0.16e-3, 1e8, 0.05}, ""}, 1.3);
  EXPECT_EQ(line, "tdb: 4 designs  1.3 s  best J=0.5 at #1 (radial_clearance 0.2 mm, radial_stiffness 5e+08 N/m, "
                  "friction 0.1)  latest #3 infeasible\n");
  // the same best again is not spelled out; a failure says why, in its first words
  line = progress.Add(Design{4, false, false, false, std::nan(""), {0.4e-3, 2e9, 0.3},
                             "drop_3000rpm: the integrator failed at t = 0.0123 s: too much work, the step shrank"},
                      2.5);
  EXPECT_EQ(line, "tdb: 5 designs (1 failed)  2.5 s  best J=0.5 at #1 (as before)  latest #4 failed: "
                  "drop_3000rpm: the integrator failed at t = 0.0123 s: too...\n");
  EXPECT_EQ(progress.Finish(2.6), "");  // nothing new since
  EXPECT_EQ(progress.Add(Design{5, true, true, true, 0.4, {0.25e-3, 4e8, 0.1}, ""}, 2.7), "");
  EXPECT_EQ(progress.Finish(2.8), "tdb: 6 designs (1 replayed) (1 failed)  2.8 s  best J=0.4 at #5 (radial_clearance "
                                  "0.25 mm, radial_stiffness 4e+08 N/m, friction 0.1)  latest #5 feasible\n");

  // no feasible design yet; two keys ending alike are named in full; a speed in rpm
  tdb::cli::OptimizationProgress other({"tdb.support.radial_stiffness", "tdb.balls.radial_stiffness", "rotor.drop_speed"});
  EXPECT_THAT(other.Add(Design{0, false, true, false, 2.0, {1e8, 2e8, 314.15926535897932}, ""}, 0.1),
              HasSubstr("no feasible design yet  latest #0 infeasible"));
  EXPECT_EQ(tdb::cli::OptimizationProgress::DesignText({"tdb.support.radial_stiffness", "tdb.balls.radial_stiffness",
                                                        "rotor.drop_speed"},
                                                       {1e8, 2e8, 314.15926535897932}),
            "tdb.support.radial_stiffness 1e+08 N/m, tdb.balls.radial_stiffness 2e+08 N/m, drop_speed 3000 rpm");
}

}  // namespace
