// The leave-one-drop-out validation of a calibrate study through the executable (issue 17, item 4): on by default
// with two drops, its summary.json object, validation.csv and console lines; a drop whose scenario is not the one
// it was recorded at makes the validation verdict review; `validation: none` and one drop leave it out; a bad
// key is a located error.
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
using ::testing::StartsWith;

// Two drops of the same 40 ms recording (the default model: axial clearance 0.3 mm); the second one's entry gets
// `second_set` (its scenario) and the calibrate section `extra`.
std::string Study(const std::string& second_set, const std::string& extra) {
  return "study: {name: validation, kind: calibrate}\n"
         "simulation: {duration: 40 ms, relative_tolerance: 1e-6}\n"
         "calibrate:\n"
         "  drops:\n"
         "    - {file: drop.csv, name: first, columns: &c {t: {column: time, unit: s}, z: {column: z, unit: m}, "
         "axial_force: {column: Fa, unit: N}}}\n"
         "    - {file: drop.csv, name: second, columns: *c" + second_set + "}\n"
         "  parameters:\n"
         "    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.12 s/m}\n"
         "    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 1.2e9 N/m, scale: log}\n"
         "  time_series:\n"
         "    - {channel: z, sigma: 1 um, estimate_offset: true}\n"
         "    - {channel: axial_force, sigma: 200 N}\n"
         "  max_iterations: 20\n"
         "  profile: false\n" + extra;
}

class CalibrateValidationCli : public tdb_test::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    Write(dir_ / "drop.csv", tdb_test::SyntheticDropCsv(0.0));
  }
  nlohmann::json Summary() { return nlohmann::json::parse(Read(dir_ / "out" / "summary.json")); }
  static const nlohmann::json* FindVerdict(const nlohmann::json& summary, const std::string& name) {
    for (const nlohmann::json& v : summary["verdicts"])
      if (v["name"] == name) return &v;
    return nullptr;
  }
};

TEST_F(CalibrateValidationCli, TwoDropsAreValidatedByDefaultAndPredictEachOther) {
  Write(dir_ / "s.yaml", Study("", "  validation: {samples: 8}\n"));
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out", "--no-report"});
  ASSERT_EQ(outcome.status, 0) << outcome.err << outcome.out;
  const nlohmann::json summary = Summary();
  const nlohmann::json& v = summary["calibrate"]["validation"];
  EXPECT_EQ(v["kind"], "leave_one_drop_out");
  ASSERT_TRUE(v["computed"].get<bool>()) << v.dump(2);
  EXPECT_EQ(v["samples"], 8);
  EXPECT_TRUE(v["all_predicted"].get<bool>()) << v.dump(2);
  ASSERT_EQ(v["drops"].size(), 2u);
  for (const nlohmann::json& d : v["drops"]) {
    EXPECT_EQ(d["status"], "converged");
    EXPECT_EQ(d["verdict"], "predicted") << d["reason"];
    EXPECT_EQ(d["samples"], 8);
    ASSERT_EQ(d["estimates"].size(), 2u);
    // the other drop is the same recording: its fit is the full fit's, kappa near the truth 0.1 s/m
    EXPECT_NEAR(d["estimates"][0]["value"].get<double>(), 0.1, 0.02);
    ASSERT_EQ(d["channels"].size(), 2u);
    for (const nlohmann::json& c : d["channels"]) {
      // the same noise realization as the fitted drop: RMS / sd_total as the fit's own residuals, about 1
      EXPECT_NEAR(c["normalized_rms"].get<double>(), 1.0, 0.15) << c["channel"];
      EXPECT_GE(c["fraction_inside"].get<double>(), 0.9) << c["channel"];
      EXPECT_EQ(c["count"], 401);  // 0 .. 40 ms at 10 kHz
    }
    EXPECT_TRUE(d["channels"][0]["offset_fitted"].get<bool>());   // z: estimate_offset
    EXPECT_FALSE(d["channels"][1]["offset_fitted"].get<bool>());  // axial_force: none
  }
  const nlohmann::json* verdict = FindVerdict(summary, "validation");
  ASSERT_NE(verdict, nullptr);
  EXPECT_EQ((*verdict)["state"], "pass") << (*verdict)["reason"];
  EXPECT_EQ((*verdict)["value_text"], "2 of 2 predicted");
  // validation.csv: every sample of each held-out drop and channel with its band around the prediction
  const std::string csv = Read(dir_ / "out" / "validation.csv");
  EXPECT_THAT(csv, StartsWith("drop,drop_name,channel,unit,t [s],measured,predicted,band_low,band_high,total_sd\n"));
  EXPECT_THAT(csv, HasSubstr("\n1,second,axial_force,N,"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 2 * 401);
  // the console: a progress line per held-out drop, and the summary in the brief
  EXPECT_THAT(outcome.err, HasSubstr("tdb: held out drop 1 'second': predicted within its band"));  // progress: stderr
  EXPECT_THAT(outcome.out, HasSubstr("leave-one-drop-out validation: 2 of 2 held-out drops predicted"));
  EXPECT_THAT(outcome.out, HasSubstr("validation.csv"));
}

TEST_F(CalibrateValidationCli, ADropRecordedAtAnotherClearanceThanItsLabelIsReview) {
  // the recording is at 0.3 mm; its label says 0.34 mm: the model's impact comes ~0.4 ms late
  Write(dir_ / "s.yaml", Study(", set: {tdb.axial_clearance: 0.34 mm}", "  validation: {samples: 8}\n"));
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out", "--no-report"});
  ASSERT_EQ(outcome.status, 0) << outcome.err << outcome.out;
  const nlohmann::json summary = Summary();
  const nlohmann::json& v = summary["calibrate"]["validation"];
  ASSERT_TRUE(v["computed"].get<bool>());
  EXPECT_FALSE(v["all_predicted"].get<bool>());
  const nlohmann::json& wrong = v["drops"][1];
  EXPECT_EQ(wrong["verdict"], "not predicted") << wrong.dump(2);
  // predicted from the first drop alone (the right label), it misses by far more than the band
  EXPECT_GT(wrong["channels"][1]["normalized_rms"].get<double>(), 3.0);
  const nlohmann::json* verdict = FindVerdict(summary, "validation");
  ASSERT_NE(verdict, nullptr);
  EXPECT_EQ((*verdict)["state"], "review");
  EXPECT_THAT((*verdict)["reason"].get<std::string>(), HasSubstr("drop 1 'second'"));
  EXPECT_NE(summary["verdict"], "pass");
  EXPECT_THAT(outcome.out, HasSubstr("NOT PREDICTED"));
}

TEST_F(CalibrateValidationCli, NoneAndOneDropLeaveItOut) {
  Write(dir_ / "s.yaml", Study("", "  validation: none\n"));
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out", "--no-report"});
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary["calibrate"]["validation"]["kind"], "none");
  EXPECT_FALSE(summary["calibrate"]["validation"]["computed"].get<bool>());
  EXPECT_EQ(FindVerdict(summary, "validation"), nullptr);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "validation.csv"));
  // the effective study keeps the choice
  EXPECT_THAT(Read(dir_ / "out" / "study.yaml"), HasSubstr("  validation: {kind: none, samples: 32, seed: 1}\n"));
}

TEST_F(CalibrateValidationCli, BadValuesAreLocatedErrors) {
  Write(dir_ / "s.yaml", Study("", "  validation: loo\n"));
  Outcome outcome = Tdb({"check", "s.yaml"});
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("s.yaml:15:15: calibrate.validation:"));
  EXPECT_THAT(outcome.err, HasSubstr("leave_one_drop_out"));
  Write(dir_ / "s.yaml", Study("", "  validation: {kind: leave_one_drop_out, samples: 1}\n"));
  outcome = Tdb({"check", "s.yaml"});
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, HasSubstr("calibrate.validation.samples"));
  Write(dir_ / "s.yaml", Study("", "  validation: {kind: leave_one_drop_out, count: 8}\n"));
  outcome = Tdb({"check", "s.yaml"});
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, HasSubstr("count"));
}

}  // namespace
