// calibrate.multistart through the executable (issue 17, item 2): the starts' end points, costs, delta chi^2,
// minima and statuses in summary.json, a line per start on the console, the table in the console's report; the
// key's mistakes are located errors; `multistart: false` fits from the given start only.
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_support.h"
#include "tests/cli/synthetic_drop_csv.h"

namespace {

using tdb_test::Outcome;
using tdb_test::Read;
using tdb_test::Write;
using ::testing::HasSubstr;

// one drop of the synthetic 40 ms recording (truth: kappa 0.1 s/m, stiffness 1e9 N/m), bounds a factor 4
// around the truth so that the design's starts are a factor 3-5 off; `multistart` is the key's text
std::string Study(const std::string& multistart) {
  return "study: {name: multistart, kind: calibrate}\n"
         "calibrate:\n"
         "  drops:\n"
         "    - file: drop.csv\n"
         "      columns: {t: {column: time, unit: s}, z: {column: z, unit: m}, axial_force: {column: Fa, unit: N}}\n"
         "  parameters:\n"
         "    - {key: contact.kappa, lower: 0.025 s/m, upper: 0.4 s/m, initial: 0.3 s/m}\n"
         "    - {key: tdb.support.axial_stiffness, lower: 2.5e8 N/m, upper: 4e9 N/m, initial: 3e9 N/m, scale: log}\n"
         "  time_series:\n"
         "    - {channel: z, sigma: 1 um}\n"
         "    - {channel: axial_force, sigma: 200 N}\n"
         "  profile: false\n" +
         multistart;
}

class CalibrateMultiStart : public tdb_test::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    Write(dir_ / "drop.csv", tdb_test::SyntheticDropCsv(0.0));
  }
};

TEST_F(CalibrateMultiStart, TheStartsAndTheirMinimaAreInTheSummaryAndOnTheConsole) {
  Write(dir_ / "s.yaml", Study("  multistart: {starts: 3, seed: 2}\n"));
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out", "--threads", "2", "--no-report"});
  const std::string console = outcome.out + outcome.err;
  ASSERT_EQ(outcome.status, 0) << console;
  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  const nlohmann::json& c = summary["calibrate"];
  ASSERT_EQ(c["status"], "converged") << console;
  const nlohmann::json& ms = c["multistart"];
  ASSERT_TRUE(ms["computed"].get<bool>()) << ms.dump(1);
  EXPECT_EQ(ms["starts"], 3);
  EXPECT_EQ(ms["seed"], 2);
  EXPECT_EQ(ms["keys"], nlohmann::json({"contact.kappa", "tdb.support.axial_stiffness"}));
  EXPECT_EQ(ms["threads_per_fit"].get<int>() * ms["fits_at_once"].get<int>(), 2);
  ASSERT_EQ(ms["end_points"].size(), 3u);
  // start 0 is the given start; every start reports its status, cost, delta chi^2 and minimum
  EXPECT_EQ(ms["end_points"][0]["initial"], nlohmann::json({0.3, 3e9}));
  std::set<int> seen;
  for (const nlohmann::json& e : ms["end_points"]) {
    seen.insert(e["start"].get<int>());
    EXPECT_EQ(e["status"], "converged") << e.dump();
    EXPECT_EQ(e["cluster"], 0) << e.dump();
    EXPECT_LT(e["delta_chi2"].get<double>(), 0.5) << e.dump();
    EXPECT_LT(e["distance_standard_errors"].get<double>(), 1.0) << e.dump();
    // the truth within a few standard errors (kappa ~7 %, stiffness ~0.03 %)
    EXPECT_NEAR(e["end"][0].get<double>(), 0.1, 0.02) << e.dump();
    EXPECT_NEAR(e["end"][1].get<double>(), 1e9, 2e6) << e.dump();
    EXPECT_GT(e["simulations"].get<long>(), 0);
  }
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2}));
  ASSERT_EQ(ms["minima"].size(), 1u);
  EXPECT_TRUE(ms["decided"].get<bool>());
  EXPECT_EQ(ms["minima"][0]["starts"], nlohmann::json({0, 1, 2}));
  // the estimate is the best start's end point
  const int best = ms["best_start"];
  EXPECT_DOUBLE_EQ(c["estimates"][0]["value"].get<double>(), ms["end_points"][best]["end"][0].get<double>());
  EXPECT_DOUBLE_EQ(c["cost"]["final"].get<double>(), ms["end_points"][best]["cost"].get<double>());
  // one minimum: no multi-start warning, the identifiability verdict passes
  for (const nlohmann::json& w : c["warnings"]) EXPECT_THAT(w.get<std::string>(), ::testing::Not(HasSubstr("multi-start")));
  for (const nlohmann::json& v : summary["verdicts"])
    if (v["name"] == "identifiability") {
      EXPECT_EQ(v["state"], "pass") << v.dump();
    }
  // the console: a line per start, the table and the verdict
  for (int k = 0; k < 3; ++k)
    EXPECT_THAT(console, ::testing::ContainsRegex("tdb: start " + std::to_string(k) +
                                                  " \\(of 3\\) converged  cost [0-9.e+]+  [0-9]+ iterations  "
                                                  "[0-9.]+ s\n"));
  EXPECT_THAT(console, HasSubstr("multi-start: 3 starts (seed 2"));
  EXPECT_THAT(console, HasSubstr("every converged start ended in the estimate's minimum"));
}

TEST_F(CalibrateMultiStart, FalseFitsFromTheGivenStartOnly) {
  Write(dir_ / "s.yaml", Study("  multistart: false\n  max_iterations: 2\n"));
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out", "--threads", "2", "--no-report"});
  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_FALSE(summary["calibrate"]["multistart"]["computed"].get<bool>()) << outcome.out + outcome.err;
  EXPECT_THAT(outcome.out + outcome.err, ::testing::Not(HasSubstr("multi-start")));
}

TEST_F(CalibrateMultiStart, MistakesInTheKeyAreLocated) {
  Write(dir_ / "a.yaml", Study("  multistart: {starts: 0}\n"));
  Outcome outcome = Tdb({"check", "a.yaml"});
  EXPECT_NE(outcome.status, 0);
  EXPECT_THAT(outcome.err, HasSubstr("a.yaml:13:"));
  EXPECT_THAT(outcome.err, HasSubstr("starts"));
  Write(dir_ / "b.yaml", Study("  multistart: often\n"));
  outcome = Tdb({"check", "b.yaml"});
  EXPECT_NE(outcome.status, 0);
  EXPECT_THAT(outcome.err, HasSubstr("b.yaml:13:"));
  EXPECT_THAT(outcome.err, HasSubstr("expected true, false or {starts: N, seed: S}"));
  Write(dir_ / "c.yaml", Study("  multistart: {starts: 4, sead: 1}\n"));
  outcome = Tdb({"check", "c.yaml"});
  EXPECT_NE(outcome.status, 0);
  EXPECT_THAT(outcome.err, HasSubstr("sead"));
}

}  // namespace
