// The time offsets, gains and windows per drop of a calibrate study through the executable (issue 17, item 6):
// the keys drops[i].estimate_time_offset / time_offset_bound, time_series[i].estimate_gain and
// time_series[i].windows {DROP: [from, until]}; a located error for an unknown drop, a reversed window, one beyond
// the recording, one for a drop without the channel, and a bound that is no bound; the effective study reads back;
// a short fit writes the estimates to summary.json and the console.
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

// Two drops, 'a' (z and axial_force) and 'b' (z only); `a_extra` goes into drop a's entry, `series` are the
// time_series.
std::string Study(const std::string& a_extra, const std::string& series) {
  return "study: {name: nuisance, kind: calibrate}\n"
         "simulation: {relative_tolerance: 1e-6}\n"
         "calibrate:\n"
         "  drops:\n"
         "    - file: a.csv\n"
         "      name: a\n" +
         a_extra +
         "      columns: {t: {column: time, unit: s}, z: {column: z, unit: m}, axial_force: {column: Fa, unit: N}}\n"
         "    - file: b.csv\n"
         "      name: b\n"
         "      columns: {t: {column: time, unit: s}, z: {column: z, unit: m}}\n"
         "  parameters:\n"
         "    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 1.3e9 N/m, scale: log}\n"
         "  profile: false\n"
         "  time_series:\n" +
         series;
}

class CalibrateNuisance : public tdb_test::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    // drop a recorded 0.5 ms after the release with its load cell 3 % high; b on time
    Write(dir_ / "a.csv", tdb_test::SyntheticDropCsv(0.0, 0.5e-3, 1.03, 21));
    Write(dir_ / "b.csv", tdb_test::SyntheticDropCsv(0.0, 0.0, 1.0, 22));
  }
  // `tdb check` of the study: exit status 2 and the message on stderr
  std::string Refused(const std::string& study) {
    Write(dir_ / "s.yaml", study);
    const Outcome outcome = Tdb({"check", "s.yaml"});
    EXPECT_EQ(outcome.status, 2) << outcome.out;
    return outcome.err;
  }
};

TEST_F(CalibrateNuisance, WindowsPerDropAreReadAndWrittenBack) {
  Write(dir_ / "s.yaml", Study("", "    - {channel: z, sigma: 1 um, until: 30 ms, windows: {a: [0 ms, 20 ms], 1: [5 ms, 40 ms]}}\n"));
  const Outcome outcome = Tdb({"check", "s.yaml"});
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  // in the effective study in SI, each drop by its name
  EXPECT_THAT(outcome.out, HasSubstr("windows: {\"a\": [0, 0.02], \"b\": [0.005, 0.04]}")) << outcome.out;
  // which reads back to the same effective study
  Write(dir_ / "effective.yaml", outcome.out);
  const Outcome again = Tdb({"check", "effective.yaml"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("windows: {\"a\": [0, 0.02], \"b\": [0.005, 0.04]}"));
}

TEST_F(CalibrateNuisance, AnUnknownDropIsALocatedError) {
  const std::string err = Refused(Study("", "    - {channel: z, sigma: 1 um, windows: {a: [0 ms, 20 ms], c: [5 ms, 40 ms]}}\n"));
  // line 15 (the series), at the key c
  EXPECT_THAT(err, HasSubstr("s.yaml:15:"));
  EXPECT_THAT(err, HasSubstr("calibrate.time_series[0].windows.c: 'c' is no drop;"));
  EXPECT_THAT(err, HasSubstr("a drop is named by its name (a, b) or its index, 0 to 1"));
  const std::string index = Refused(Study("", "    - {channel: z, sigma: 1 um, windows: {2: [0 ms, 20 ms]}}\n"));
  EXPECT_THAT(index, HasSubstr("calibrate.time_series[0].windows.2: '2' is no drop"));
  // and a drop: of one entry by a name that is not there
  const std::string single = Refused(Study("", "    - {channel: z, sigma: 1 um, drop: bb}\n"));
  EXPECT_THAT(single, HasSubstr("calibrate.time_series[0].drop: 'bb' is no drop; did you mean 'b'?"));
}

TEST_F(CalibrateNuisance, AReversedWindowIsALocatedError) {
  const std::string err = Refused(Study("", "    - {channel: z, sigma: 1 um, windows: {b: [30 ms, 10 ms]}}\n"));
  EXPECT_THAT(err, HasSubstr("s.yaml:15:"));
  EXPECT_THAT(err, HasSubstr("calibrate.time_series[0].windows.b[1]: is 10 ms, not after from = 30 ms: the window is "
                             "reversed or empty"));
}

TEST_F(CalibrateNuisance, AWindowBeyondTheRecordIsALocatedError) {
  const std::string err = Refused(Study("", "    - {channel: z, sigma: 1 um, windows: {b: [0 ms, 60 ms]}}\n"));
  EXPECT_THAT(err, HasSubstr("s.yaml:15:"));
  EXPECT_THAT(err, HasSubstr("calibrate.time_series[0].windows.b[1]: is 60 ms, beyond drop 1 'b', simulated for "
                             "40 ms (its recording's last sample)"));
}

TEST_F(CalibrateNuisance, AWindowForADropWithoutTheChannelIsALocatedError) {
  const std::string err = Refused(Study("", "    - {channel: axial_force, sigma: 200 N, windows: {b: [0 ms, 20 ms]}}\n"));
  EXPECT_THAT(err, HasSubstr("calibrate.time_series[0].windows.b: drop 1 'b' records no 'axial_force'"));
  const std::string twice =
      Refused(Study("", "    - {channel: z, sigma: 1 um, windows: {b: [0 ms, 20 ms], 1: [0 ms, 30 ms]}}\n"));
  EXPECT_THAT(twice, HasSubstr("calibrate.time_series[0].windows.1: names drop 1 'b' a second time"));
  const std::string other =
      Refused(Study("", "    - {channel: z, sigma: 1 um, drop: a, windows: {b: [0 ms, 20 ms]}}\n"));
  EXPECT_THAT(other, HasSubstr("is drop 1 'b', but the entry reads only drop 0 'a' (drop:)"));
}

TEST_F(CalibrateNuisance, ATimeOffsetBoundMustBoundAFittedOffset) {
  const std::string alone = Refused(Study("      time_offset_bound: 2 ms\n", "    - {channel: z, sigma: 1 um}\n"));
  EXPECT_THAT(alone, HasSubstr("s.yaml:7:"));
  EXPECT_THAT(alone, HasSubstr("calibrate.drops[0].time_offset_bound: is given but estimate_time_offset is not true"));
  const std::string long_bound = Refused(
      Study("      estimate_time_offset: true\n      time_offset_bound: 50 ms\n", "    - {channel: z, sigma: 1 um}\n"));
  EXPECT_THAT(long_bound, HasSubstr("calibrate.drops[0].time_offset_bound: is 50 ms, not below drop 0 'a''s simulated "
                                    "length 40 ms"));
  const std::string gains = Refused(Study("", "    - {channel: z, sigma: 1 um, estimate_gain: true, drop: a}\n"
                                              "    - {channel: z, sigma: 1 um, drop: b}\n"));
  EXPECT_THAT(gains, HasSubstr("time_series[1] 'z': estimate_gain false but time_series[0] of the same channel says "
                               "true"));
}

// The fit: drop a's 0.5 ms delay and its load cell's 3 % come back within two standard errors (summary.json), the
// console prints them in ms, and the effective study keeps the keys.
TEST_F(CalibrateNuisance, AFitReportsTheTimeOffsetAndTheGain) {
  Write(dir_ / "s.yaml", Study("      estimate_time_offset: true\n      time_offset_bound: 2 ms\n",
                               "    - {channel: z, sigma: 1 um}\n"
                               "    - {channel: axial_force, sigma: 200 N, estimate_gain: true}\n"));
  const Outcome check = Tdb({"check", "s.yaml"});
  ASSERT_EQ(check.status, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("      estimate_time_offset: true\n      time_offset_bound: 0.002\n"));
  EXPECT_THAT(check.out, HasSubstr("estimate_gain: true"));
  const Outcome outcome = Tdb({"run", "s.yaml", "-o", "out"});
  const std::string console = outcome.out + outcome.err;
  const nlohmann::json summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  const nlohmann::json& c = summary["calibrate"];
  ASSERT_EQ(c["status"], "converged") << console;
  ASSERT_EQ(c["time_offsets"].size(), 1u);
  const nlohmann::json& t = c["time_offsets"][0];
  EXPECT_EQ(t["drop_name"], "a");
  EXPECT_EQ(t["unit"], "s");
  EXPECT_DOUBLE_EQ(t["bound"].get<double>(), 2e-3);
  EXPECT_LT(std::abs(t["value"].get<double>() - 0.5e-3), 2 * t["standard_error"].get<double>()) << t;
  ASSERT_EQ(c["gains"].size(), 1u);
  const nlohmann::json& g = c["gains"][0];
  EXPECT_EQ(g["channel"], "axial_force");
  EXPECT_LT(std::abs(g["value"].get<double>() - 1.03), 2 * g["standard_error"].get<double>()) << g;
  // the console: the time offset in ms, the gain, each with its standard error, as summary.json has them
  std::smatch m;
  ASSERT_TRUE(std::regex_search(console, m, std::regex("time offset \\(drop 0 'a'\\) ([0-9.e+-]+) \\+- ([0-9.e+-]+) ms\n")))
      << console;
  EXPECT_NEAR(std::stod(m[1]), 1e3 * t["value"].get<double>(), 1e-3 * std::abs(1e3 * t["value"].get<double>()));
  EXPECT_NEAR(std::stod(m[2]), 1e3 * t["standard_error"].get<double>(), 0.01 * 1e3 * t["standard_error"].get<double>());
  ASSERT_TRUE(std::regex_search(console, m, std::regex("gain axial_force ([0-9.e+-]+) \\+- ([0-9.e+-]+)\n"))) << console;
  EXPECT_NEAR(std::stod(m[1]), g["value"].get<double>(), 1e-4);
  // the correlation matrix carries them: the stiffness, the gain, the time offset
  EXPECT_EQ(c["correlation"]["labels"].size(), 3u);
}

}  // namespace
