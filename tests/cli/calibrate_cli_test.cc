// `tdb run` and `tdb check` of kind calibrate through the executable: every located error of the measured-data
// CSV files (exit 2), a small synthetic fit (1 drop, 40 ms, 2 parameters) that writes summary.json (with its
// verdicts), traces.csv and calibrated.yaml and recovers the truth within two standard errors, and --fail-on
// reading those verdicts.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/cli/cli_test_support.h"
#include "tests/cli/synthetic_drop_csv.h"
#include <nlohmann/json.hpp>

#include "calibration/synthetic_data.h"
#include "study/model_keys.h"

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

// the study of the tests: one drop at the default model (the truth: contact.kappa 0.1 s/m,
// tdb.support.axial_stiffness 1e9 N/m), z and axial_force over 40 ms
std::string Study(const std::string& columns = "{t: {column: time, unit: s}, z: {column: z, unit: m}, "
                                               "axial_force: {column: Fa, unit: N}}") {
  return "study: {name: small_calibration, kind: calibrate}\n"
         "simulation: {duration: 40 ms, relative_tolerance: 1e-6}\n"
         "calibrate:\n"
         "  drops:\n"
         "    - file: drop.csv\n"
         "      columns: " + columns + "\n"
         "  parameters:\n"
         "    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.2 s/m}\n"
         "    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 2e9 N/m, scale: log}\n"
         "  time_series:\n"
         "    - {channel: z, sigma: 1 um}\n"
         "    - {channel: axial_force, sigma: 200 N}\n"
         "  max_iterations: 30\n";
}

class CalibrateCli : public tdb_test::FolderTest {
 protected:
  // `tdb check s.yaml` with drop.csv = `csv`
  Outcome CheckWithCsv(const std::string& csv, const std::string& study = Study()) {
    Write(dir_ / "drop.csv", csv);
    Write(dir_ / "s.yaml", study);
    return Tdb({"check", "s.yaml"});
  }

};

const char kGoodCsv[] =
    "# a comment at the top\n"
    "time,z,Fa\n"
    "0,0,0\n"
    "0.001,-1e-6,10\n"
    "0.002,-2e-6,20\n";

TEST_F(CalibrateCli, AGoodFileChecks) {
  const Outcome outcome = CheckWithCsv(kGoodCsv);
  EXPECT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_THAT(outcome.out, HasSubstr("calibrate:\n  drops:\n"));
}

TEST_F(CalibrateCli, MissingColumn) {
  const Outcome outcome = CheckWithCsv("time,z\n0,0\n0.001,1e-6\n");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("drop.csv:1:1: missing column 'Fa' (mapped to channel 'axial_force' at s.yaml:6:"));
  EXPECT_THAT(outcome.err, HasSubstr("the file has: time, z"));
}

TEST_F(CalibrateCli, UnknownChannelInTheColumnMap) {
  const Outcome outcome = CheckWithCsv(
      kGoodCsv, Study("{t: {column: time, unit: s}, zz: {column: z, unit: m}, axial_force: {column: Fa, unit: N}}"));
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("s.yaml:6:45: calibrate.drops[0].columns.zz: unknown channel;"));
}

TEST_F(CalibrateCli, ARowWithTooFewCells) {
  const Outcome outcome = CheckWithCsv("time,z,Fa\n0,0,0\n0.001,1e-6\n");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("drop.csv:3:11: row 2: expected 3 cells (time, z, Fa), got 2"));
}

TEST_F(CalibrateCli, NonNumericCellNamesRowAndColumn) {
  const Outcome outcome = CheckWithCsv("# c\ntime,z,Fa\n0,0,0\n0.001, abc ,10\n");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("drop.csv:4:8: row 2, column 'z': expected a number, got 'abc'"));
}

TEST_F(CalibrateCli, TimeNotIncreasing) {
  const Outcome outcome = CheckWithCsv("time,z,Fa\n0,0,0\n0.002,0,0\n0.002,0,0\n");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("drop.csv:4:1: row 3, column 'time': time not increasing: 0.002 after 0.002"));
}

TEST_F(CalibrateCli, NaN) {
  const Outcome outcome = CheckWithCsv("time,z,Fa\n0,0,0\n0.001,0,nan\n");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("drop.csv:3:9: row 2, column 'Fa': NaN"));
}

// a finite sample that leaves the doubles in SI (1e308 kN is 1e311 N), or once its offset is subtracted, is
// refused at its row, not later at the calibrate section (a finding of fuzz/csv_reader_fuzz.cc)
TEST_F(CalibrateCli, SampleBeyondTheDoublesInSi) {
  const Outcome outcome = CheckWithCsv(
      "time,z,Fa\n0,0,0\n0.001,0,1e308\n",
      Study("{t: {column: time, unit: s}, z: {column: z, unit: m}, axial_force: {column: Fa, unit: kN}}"));
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("drop.csv:3:1: row 2, column 'Fa': 1e+308 kN is beyond the range of a number "
                                      "in N (channel 'axial_force' at s.yaml:6:"));
  const Outcome offset = CheckWithCsv(
      "time,z,Fa\n0,0,0\n0.001,-1e308,0\n",
      Study("{t: {column: time, unit: s}, z: {column: z, unit: m, offset: 1e308 m}, axial_force: {column: Fa, "
            "unit: N}}"));
  EXPECT_EQ(offset.status, 2);
  EXPECT_THAT(offset.err, StartsWith("drop.csv:3:1: row 2, column 'z': -1e+308 m less its offset is beyond the range "
                                     "of a number in m (channel 'z' at s.yaml:6:"));
}

TEST_F(CalibrateCli, UnitNotKnown) {
  const Outcome outcome = CheckWithCsv(
      kGoodCsv,
      Study("{t: {column: time, unit: s}, z: {column: z, unit: furlong}, axial_force: {column: Fa, unit: N}}"));
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err,
              StartsWith("s.yaml:6:66: calibrate.drops[0].columns.z.unit: unit 'furlong' is not known; channel 'z' "
                         "is a length, in m, mm, um"));
}

TEST_F(CalibrateCli, UnitOfTheWrongDimension) {
  const Outcome outcome = CheckWithCsv(
      kGoodCsv, Study("{t: {column: time, unit: s}, z: {column: z, unit: m}, axial_force: {column: Fa, unit: mm}}"));
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, HasSubstr("calibrate.drops[0].columns.axial_force.unit: unit 'mm' has the wrong dimension"));
}

TEST_F(CalibrateCli, MissingFile) {
  Write(dir_ / "s.yaml", Study());
  const Outcome outcome = Tdb({"check", "s.yaml"});
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.err, StartsWith("drop.csv: cannot open: No such file or directory"));
}

TEST_F(CalibrateCli, RunRecoversTheTruthAndWritesItsFiles) {
  Write(dir_ / "drop.csv", tdb_test::SyntheticDropCsv(0.0));
  Write(dir_ / "s.yaml", Study());
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out"});
  ASSERT_EQ(outcome.status, 0) << outcome.err << outcome.out;
  EXPECT_THAT(outcome.out, HasSubstr("contact.kappa"));
  EXPECT_THAT(outcome.out, HasSubstr("+-"));

  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["kind"], "calibrate");
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["study"], "small_calibration");
  for (const char* key : {"version", "git"}) EXPECT_TRUE(summary["tool"].contains(key)) << key;
  const nlohmann::json& c = summary["calibrate"];
  for (const char* key : {"estimates", "offsets", "correlation", "identifiable", "warnings", "notes", "residual_rms",
                          "history", "simulations", "wall_time_s"})
    EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_TRUE(c["correlation"].contains("labels"));
  EXPECT_TRUE(c["correlation"].contains("matrix"));
  EXPECT_TRUE(c["identifiable"].get<bool>());
  EXPECT_FALSE(c["history"].empty());
  ASSERT_EQ(c["residual_rms"].size(), 2u);
  const double truth[] = {0.1, 1e9};
  ASSERT_EQ(c["estimates"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& e = c["estimates"][i];
    for (const char* key : {"key", "value", "standard_error", "relative_standard_error", "identifiable", "at_bound"})
      EXPECT_TRUE(e.contains(key)) << key;
    const double value = e["value"], se = e["standard_error"];
    EXPECT_GT(se, 0.0);
    EXPECT_LE(std::abs(value - truth[i]), 2 * se) << e["key"] << " = " << value << " +- " << se;
    EXPECT_FALSE(e["at_bound"].get<bool>());
  }
  EXPECT_EQ(c["estimates"][0]["key"], "contact.kappa");

  // the run's verdicts, as every kind writes them: the fit at the recording's own noise is to be trusted
  ASSERT_TRUE(summary["verdicts"].is_array());
  std::vector<std::string> names;
  for (const nlohmann::json& v : summary["verdicts"]) {
    names.push_back(v["name"]);
    for (const char* key : {"title", "state", "value", "limit", "unit", "margin", "value_text", "limit_text", "reason"})
      EXPECT_TRUE(v.contains(key)) << v["name"] << ": " << key;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"fit", "residual_rms.z", "residual_rms.axial_force", "estimates_on_bound",
                                             "relative_standard_error", "correlation", "identifiability",
                                             "failed_simulations"}));
  for (const nlohmann::json& v : summary["verdicts"])
    if (v["name"] == "fit" || v["name"].get<std::string>().rfind("residual_rms.", 0) == 0) {
      EXPECT_EQ(v["state"], "pass") << v["name"] << ": " << v["reason"];
      if (v["name"] != "fit") {
        EXPECT_NEAR(v["value"].get<double>(), 1.0, 0.2) << v["name"] << ": RMS / sigma at the noise";
      }
    }
  EXPECT_TRUE(summary["verdict"] == "pass" || summary["verdict"] == "review") << summary["verdict"];
  // and on the console
  EXPECT_THAT(outcome.out, HasSubstr("verdicts: " + summary["verdict"].get<std::string>() + "\n"));
  EXPECT_THAT(outcome.out, HasSubstr("residual RMS of z"));

  const std::string traces = Read(dir_ / "out" / "traces.csv");
  EXPECT_THAT(traces, StartsWith("drop,drop_name,channel,unit,t [s],measured,simulated_initial,simulated_fitted\n"));
  EXPECT_THAT(traces, HasSubstr(",axial_force,N,"));
  EXPECT_THAT(traces, HasSubstr(",z,m,"));

  // calibrated.yaml: a simulate study with the fitted values, which `tdb check` accepts
  const std::string calibrated = Read(dir_ / "out" / "calibrated.yaml");
  EXPECT_THAT(calibrated, HasSubstr("kind: simulate"));
  EXPECT_THAT(calibrated, HasSubstr("  kappa: " + tdb::study::FormatNumber(c["estimates"][0]["value"].get<double>())));
  const Outcome check = Tdb({"check", "out/calibrated.yaml"});
  EXPECT_EQ(check.status, 0) << check.err;
  // the effective study repeats the run's input
  const Outcome check_effective = Tdb({"check", "out/study.yaml"});
  EXPECT_EQ(check_effective.status, 0) << check_effective.err;
  EXPECT_EQ(check_effective.out, Read(dir_ / "out" / "study.yaml"));
}

// --fail-on reads the calibration's verdicts: the stated z noise a tenth of the recording's (0.1 um) leaves
// residuals near 10 sigma, beyond the 5 sigma that fails (3 iterations keep the fit short)
TEST_F(CalibrateCli, FailOnTripsOnTheVerdicts) {
  Write(dir_ / "drop.csv", tdb_test::SyntheticDropCsv(0.0));
  std::string study = Study();
  const std::string sigma = "sigma: 1 um", iterations = "max_iterations: 30";
  study.replace(study.find(sigma), sigma.size(), "sigma: 0.1 um");
  study.replace(study.find(iterations), iterations.size(), "max_iterations: 3");
  Write(dir_ / "s.yaml", study);
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out", "--no-report", "--fail-on", "fail"});
  EXPECT_EQ(outcome.status, 6) << outcome.err << outcome.out;
  EXPECT_THAT(outcome.err, HasSubstr("the verdict is fail (--fail-on fail)"));
  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["status"], "ok") << "the run itself ended as asked";
  EXPECT_EQ(summary["verdict"], "fail");
  for (const nlohmann::json& v : summary["verdicts"])
    if (v["name"] == "residual_rms.z") {
      EXPECT_EQ(v["state"], "fail");
      EXPECT_GT(v["value"].get<double>(), 5.0);
      EXPECT_LT(v["margin"].get<double>(), 0.0);
    }
  EXPECT_THAT(outcome.out, HasSubstr("verdicts: fail\n"));

  // the same study with both sigmas stated three times the recording's noise: residuals near 0.33 sigma, a
  // review (the standard errors are too wide), which only --fail-on review trips
  study = Study();
  study.replace(study.find(sigma), sigma.size(), "sigma: 3 um");
  study.replace(study.find("sigma: 200 N"), 12, "sigma: 600 N");
  Write(dir_ / "s.yaml", study);
  const Outcome review = Tdb({"run", "s.yaml", "-o", "out", "--no-report", "--quiet", "--fail-on", "review"});
  EXPECT_EQ(review.status, 6) << review.err;
  const nlohmann::json again = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(again["verdict"], "review");
  for (const nlohmann::json& v : again["verdicts"])
    if (v["name"].get<std::string>().rfind("residual_rms.", 0) == 0) {
      EXPECT_EQ(v["state"], "review") << v["name"];
      EXPECT_NEAR(v["value"].get<double>(), 1.0 / 3, 0.1) << v["name"];
      EXPECT_THAT(v["reason"].get<std::string>(), HasSubstr("sigma is overstated"));
    }
  const Outcome gate_fail = Tdb({"run", "s.yaml", "-o", "out", "--no-report", "--quiet", "--fail-on", "fail"});
  EXPECT_EQ(gate_fail.status, 0) << gate_fail.err;
}

TEST_F(CalibrateCli, InitWritesACalibrateStudy) {
  const Outcome outcome = Tdb({"init", "c.yaml", "--kind", "calibrate"});
  EXPECT_EQ(outcome.status, 0) << outcome.err;
  const std::string text = Read(dir_ / "c.yaml");
  EXPECT_THAT(text, HasSubstr("kind: calibrate"));
  EXPECT_THAT(text, HasSubstr("\ncalibrate:\n  drops:"));
  // with its data file in place, the template checks
  fs::create_directories(dir_ / "data");
  Write(dir_ / "data" / "drop_ca0.2mm.csv", "time,z_um,Fa_kN\n0,0,0\n1,1,1\n60,0,0\n");
  const Outcome check = Tdb({"check", "c.yaml"});
  EXPECT_EQ(check.status, 0) << check.err;
}

TEST_F(CalibrateCli, TheExampleStudyChecks) {
  const Outcome outcome = Tdb({"check", std::string(TDB_SOURCE_DIR) + "/studies/paper_calibration.yaml"});
  EXPECT_EQ(outcome.status, 0) << outcome.err;
}

}  // namespace
