// The engineer's options of a calibrate study through the executable (issue 17, item 6): a drop is simulated
// over its recording unless its duration is set, and a window beyond that is a located error; a drop may be
// named; a fit stopped at its iteration limit is never called identifiable on the console, which agrees with
// summary.json's verdicts; log-scaled estimates are written as value × / ÷ factor; the fit shows its progress.
#include <cmath>
#include <regex>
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
using ::testing::Not;

// one drop of the synthetic 40 ms recording; `drop_extra` goes into its entry, `series` are the time_series
std::string Study(const std::string& drop_extra, const std::string& series, int max_iterations = 30) {
  return "study: {name: options, kind: calibrate}\n"
         "simulation: {duration: 10 ms, relative_tolerance: 1e-6}\n"  // not the drops' length: that is theirs
         "calibrate:\n"
         "  drops:\n"
         "    - file: drop.csv\n" +
         drop_extra +
         "      columns: {t: {column: time, unit: s}, z: {column: z, unit: m}, axial_force: {column: Fa, unit: N}}\n"
         "  parameters:\n"
         "    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.2 s/m}\n"
         "    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 2e9 N/m, scale: log}\n"
         "  time_series:\n" +
         series + "  max_iterations: " + std::to_string(max_iterations) +
         "\n"
         // one fit, whose progress lines are the result's (with several starts they follow start 0 only)
         "  multistart: false\n";
}

class CalibrateOptions : public tdb_test::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    Write(dir_ / "drop.csv", tdb_test::SyntheticDropCsv(0.0));  // 0 .. 40 ms
  }
};

// The drop's simulated length in the effective study `tdb check` prints [s].
double EffectiveDuration(const std::string& effective) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(effective, m, std::regex("\n      duration: ([0-9.eE+-]+)\n"))) << effective;
  return m.empty() ? NAN : std::stod(m[1]);
}

TEST_F(CalibrateOptions, ADropIsSimulatedOverItsRecordingNotItsShortestWindow) {
  // z read only to 15 ms: the axial force must still be simulated (and fitted) over the whole 40 ms recording
  Write(dir_ / "s.yaml", Study("", "    - {channel: z, sigma: 1 um, until: 15 ms}\n"
                                   "    - {channel: axial_force, sigma: 200 N}\n"));
  const Outcome outcome = Tdb({"check", "s.yaml"});
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_NEAR(EffectiveDuration(outcome.out), 0.04, 1e-9);  // the last sample at 40 ms (10 kHz)
}

TEST_F(CalibrateOptions, AnExplicitDurationIsKept) {
  Write(dir_ / "s.yaml", Study("      duration: 25 ms\n", "    - {channel: z, sigma: 1 um, until: 20 ms}\n"));
  const Outcome outcome = Tdb({"check", "s.yaml"});
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_NEAR(EffectiveDuration(outcome.out), 0.025, 1e-9);
}

TEST_F(CalibrateOptions, AWindowBeyondTheRecordingIsALocatedError) {
  Write(dir_ / "s.yaml", Study("", "    - {channel: z, sigma: 1 um}\n"
                                   "    - {channel: axial_force, sigma: 200 N, until: 60 ms}\n"));
  const Outcome outcome = Tdb({"check", "s.yaml"});
  EXPECT_EQ(outcome.status, 2) << outcome.out;
  // line 12 (the second series), the column of the value
  EXPECT_THAT(outcome.err, HasSubstr("s.yaml:12:"));
  EXPECT_THAT(outcome.err, HasSubstr("calibrate.time_series[1].until: is 60 ms, beyond drop 0"));
  EXPECT_THAT(outcome.err, HasSubstr("simulated for 40 ms (its recording's last sample); allowed: up to 40 ms"));
}

TEST_F(CalibrateOptions, AWindowBeyondAnExplicitDurationIsALocatedError) {
  Write(dir_ / "s.yaml", Study("      duration: 20 ms\n", "    - {channel: z, sigma: 1 um, until: 30 ms}\n"));
  const Outcome outcome = Tdb({"check", "s.yaml"});
  EXPECT_EQ(outcome.status, 2) << outcome.out;
  EXPECT_THAT(outcome.err, HasSubstr("calibrate.time_series[0].until: is 30 ms, beyond drop 0"));
  EXPECT_THAT(outcome.err, HasSubstr("simulated for 20 ms (its duration); allowed: up to 20 ms"));
}

TEST_F(CalibrateOptions, TwoDropsOfOneNameAreRefused) {
  Write(dir_ / "s.yaml", "study: {name: options, kind: calibrate}\n"
                         "calibrate:\n"
                         "  drops:\n"
                         "    - {file: drop.csv, name: a, columns: {t: {column: time, unit: s}, z: {column: z, unit: m}}}\n"
                         "    - {file: drop.csv, name: a, columns: {t: {column: time, unit: s}, z: {column: z, unit: m}}}\n"
                         "  parameters: [{key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m}]\n"
                         "  time_series: [{channel: z, sigma: 1 um}]\n");
  const Outcome outcome = Tdb({"check", "s.yaml"});
  EXPECT_EQ(outcome.status, 2) << outcome.out;
  EXPECT_THAT(outcome.err, HasSubstr("s.yaml:5:"));
  EXPECT_THAT(outcome.err, HasSubstr("'a' names drops 0 and 1"));
}

// One short fit stopped by its iteration budget (2 iterations, far below what the start a factor 2 off needs):
// the console's identifiability is the summary's, never "yes"; the named drop appears by its name; log-scaled
// estimates are written with their 95 % factor; the progress lines appear.
TEST_F(CalibrateOptions, AStoppedFitIsNotCalledIdentifiableAndTheConsoleAgreesWithTheSummary) {
  Write(dir_ / "s.yaml", Study("      name: bench_drop_7\n",
                               "    - {channel: z, sigma: 1 um}\n    - {channel: axial_force, sigma: 200 N}\n",
                               /*max_iterations=*/2));
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out"});
  const std::string console = outcome.out + outcome.err;
  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  const nlohmann::json& c = summary["calibrate"];
  ASSERT_EQ(c["status"], "no_convergence") << console;

  // never "identifiable: yes": the flag, the identifiability verdict and the console say the same
  EXPECT_FALSE(c["identifiable"].get<bool>());
  EXPECT_THAT(console, Not(HasSubstr("identifiable: yes")));
  EXPECT_THAT(console, HasSubstr("identifiable: NO\n"));
  EXPECT_THAT(console, HasSubstr("identifiability not established: the fit stopped at the iteration limit"));
  for (const nlohmann::json& v : summary["verdicts"]) {
    // each verdict's line on the console: its state, its title, its value as summary.json has them
    const std::string state = v["state"], title = v["title"], value = v["value_text"];
    EXPECT_THAT(console, HasSubstr(state)) << title;
    EXPECT_NE(console.find(title + std::string(std::max<int>(0, 22 - static_cast<int>(title.size())) + 1, ' ') + value),
              std::string::npos)
        << title << " " << value << "\n" << console;
    if (v["name"] == "identifiability") {
      EXPECT_NE(state, "pass");
      EXPECT_THAT(value, ::testing::StartsWith("no"));
    }
    if (v["name"] == "fit") {
      EXPECT_EQ(state, "review");
    }
  }

  // the log-scaled stiffness: value, unit, × / ÷ the 95 % factor (exp(1.96 SE(ln k))) and its band
  const nlohmann::json& k = c["estimates"][1];
  ASSERT_TRUE(k["log_scale"].get<bool>());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(console, m,
                                std::regex("tdb\\.support\\.axial_stiffness +([0-9.e+-]+) N/m  × / ÷ ([0-9.]+) "
                                           "\\(95 %: ([0-9.e+-]+) … ([0-9.e+-]+) N/m\\)")))
      << console;
  const double value = k["value"], factor = std::exp(1.96 * k["log_standard_error"].get<double>());
  EXPECT_NEAR(std::stod(m[1]), value, 1e-4 * value);
  EXPECT_NEAR(std::stod(m[2]), factor, 0.005 * factor);  // 3 significant digits
  EXPECT_NEAR(std::stod(m[3]), value / factor, 0.005 * value / factor);
  EXPECT_NEAR(std::stod(m[4]), value * factor, 0.005 * value * factor);
  EXPECT_THAT(console, Not(HasSubstr("x/ ")));

  // progress: the initial point's line, and one for the last iteration with its cost, step and best
  EXPECT_THAT(console, HasSubstr("tdb: fit iteration 0 "));
  std::smatch last;
  ASSERT_TRUE(std::regex_search(console, last,
                                std::regex("tdb: fit iteration 2 .* cost ([0-9.e+-]+)  step [0-9.e+-]+ "
                                           "(accepted|rejected)  best ([0-9.e+-]+) at #[0-2]  [0-9]+ simulations\n")))
      << console;
  // the best is the final cost Ceres reports (the lowest accepted)
  EXPECT_NEAR(std::stod(last[3]), c["cost"]["final"].get<double>(), 1e-3 * c["cost"]["final"].get<double>());

  // the named drop: on the console, in summary.json and traces.csv
  EXPECT_THAT(console, HasSubstr("drop 0 'bench_drop_7' z:"));
  for (const nlohmann::json& r : c["residual_rms"]) EXPECT_EQ(r["drop_name"], "bench_drop_7");
  EXPECT_THAT(Read(dir_ / "out" / "traces.csv"), HasSubstr(",bench_drop_7,z,m,"));
  EXPECT_THAT(Read(dir_ / "out" / "study.yaml"), HasSubstr("      name: \"bench_drop_7\"\n"));
}

}  // namespace
