// The report of `tdb compare`: on the baseline and the optimum of the default study (the embedded one, 0.2 s
// drops) it is well formed and self-contained, has a section per scenario with the design variables as the inputs
// that differ (both values), the verdicts side by side as the optimization judged them, the headline metrics with
// their difference, and the drops overlaid as valid SVGs with labelled axes; a long, decimated drop against a 0.2 s
// one is drawn with its force band and its orbit over the impact phase; a drop without its time series is said,
// the others still drawn.
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_support.h"
#include "tests/report/report_test_support.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using tdb_test::Read;
using tdb_test::RunTdb;
using Json = nlohmann::json;

class ReportCompareTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/tdb_report_compare_test.XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    // the embedded default study, whatever its design question, at 0.2 s drops
    tdb_test::Outcome run = RunTdb(dir_, {"run", "-o", "opt", "--no-report", "--quiet", "--set", "simulation.duration=0.2 s"});
    ASSERT_EQ(run.status, 0) << run.err;
    // the run-down to thermal runaway (7 s, decimated after its first second) and the optimum at 6000 r/min (0.2 s)
    run = RunTdb(dir_, {"run", TDB_SOURCE_DIR "/studies/soft_support_6000rpm_rundown.yaml", "-o", "long", "--no-report", "--quiet"});
    ASSERT_EQ(run.status, 0) << run.err;
    run = RunTdb(dir_, {"run", "opt/best.yaml", "-o", "best", "--no-report", "--quiet", "--set", "rotor.drop_speed=6000 rpm"});
    ASSERT_EQ(run.status, 0) << run.err;
    compare_ = RunTdb(dir_, {"compare", "opt", "-o", "cmp"});
    ASSERT_EQ(compare_.status, 0) << compare_.err;
    html_ = Read(dir_ / "cmp" / "report.html");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static Json OptimizeSummary() { return Json::parse(Read(dir_ / "opt" / "summary.json"))["optimize"]; }

  static fs::path dir_;
  static tdb_test::Outcome compare_;
  static std::string html_;
};
fs::path ReportCompareTest::dir_;
tdb_test::Outcome ReportCompareTest::compare_;
std::string ReportCompareTest::html_;

TEST_F(ReportCompareTest, TheDefaultStudysBaselineAgainstItsOptimumHasASectionPerScenario) {
  tdb_test::ExpectWellFormedAndSelfContained(html_);
  EXPECT_THAT(html_, HasSubstr("<h1>Comparison of runs</h1>"));
  const Json o = OptimizeSummary();
  ASSERT_FALSE(o["optimum"]["scenarios"].empty());
  for (const auto& [scenario, outcome] : o["optimum"]["scenarios"].items()) {
    tdb_test::ExpectSections(html_, {"scenario " + scenario + " of opt: baseline, optimum"});
    (void)outcome;
  }
  EXPECT_EQ(tdb_test::Count(html_, "<h3>Inputs that differ</h3>"), static_cast<int>(o["optimum"]["scenarios"].size()));
  EXPECT_THAT(html_, HasSubstr("<h2>Provenance"));
}

TEST_F(ReportCompareTest, TheDesignVariablesAreTheInputsThatDifferWithBothValues) {
  const Json o = OptimizeSummary();
  const Json c = Json::parse(Read(dir_ / "cmp" / "compare.json"));
  const Json inputs = c["groups"][0]["inputs"];
  int moved = 0;
  for (const auto& [key, value] : o["optimum"]["x"].items()) {
    if (o["baseline"]["x"][key].get<double>() == value.get<double>()) continue;
    ++moved;
    // the key's row in the report: its engineering values as compare.json gives them, baseline then optimum
    const Json* row = nullptr;
    for (const Json& input : inputs)
      if (input["key"] == key) row = &input;
    ASSERT_NE(row, nullptr) << key;
    const std::string cells = fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>", key,
                                          (*row)["values"][0].get<std::string>(), (*row)["values"][1].get<std::string>());
    EXPECT_THAT(html_, HasSubstr(cells)) << key;
  }
  EXPECT_GE(moved, 1);
}

TEST_F(ReportCompareTest, TheHeadlineForceIsShownWithItsDifferenceAgainstTheBaseline) {
  const Json o = OptimizeSummary();
  const std::string scenario = o["optimum"]["scenarios"].begin().key();
  const double base = o["baseline"]["scenarios"][scenario]["metrics"]["peak_radial_force_N"];
  const double best = o["optimum"]["scenarios"][scenario]["metrics"]["peak_radial_force_N"];
  // kN at 4 significant digits, the difference signed, the percentage with one decimal
  const std::string row = fmt::format("<td>kN</td><td class=\"num\">{:.4g}</td><td class=\"num\">{:.4g}</td><td "
                                      "class=\"num\">{:+.4g} ({:+.1f}&nbsp;%)</td>",
                                      base * 1e-3, best * 1e-3, (best - base) * 1e-3, 100 * (best - base) / base);
  EXPECT_THAT(html_, HasSubstr(row));
}

TEST_F(ReportCompareTest, TheVerdictsAreThoseTheOptimizationJudged) {
  const Json o = OptimizeSummary();
  const std::string scenario = o["optimum"]["scenarios"].begin().key();
  for (const Json& v : o["optimum"]["scenarios"][scenario]["verdicts"]) {
    const std::string state = v["state"] == "not_judged" ? "not judged" : v["state"].get<std::string>();
    EXPECT_THAT(html_, HasSubstr(">" + state + "<br><span class=\"value\">")) << v["name"];
  }
  EXPECT_THAT(html_, HasSubstr("<td><b>worst</b></td>"));
}

TEST_F(ReportCompareTest, TheDropsAreOverlaidInLabelledPlots) {
  const std::vector<std::string> svgs = tdb_test::SvgElements(html_);
  const std::size_t scenarios = OptimizeSummary()["optimum"]["scenarios"].size();
  ASSERT_EQ(svgs.size(), 5 * scenarios);  // radial, axial force, orbit, speeds, temperatures per scenario
  tdb_test::ExpectValidSvgWithLabels(svgs[0], {"t [s]", "F_r [kN]", "baseline", "optimum"});
  tdb_test::ExpectValidSvgWithLabels(svgs[1], {"t [s]", "F_a [kN]"});
  tdb_test::ExpectValidSvgWithLabels(svgs[2], {"x - x_ring [mm]", "y - y_ring [mm]"});
  tdb_test::ExpectValidSvgWithLabels(svgs[3], {"speed [r/min]", "baseline rotor", "optimum inner ring"});
  tdb_test::ExpectValidSvgWithLabels(svgs[4], {"temperature [°C]", "baseline inner ring", "optimum balls"});
  EXPECT_THAT(compare_.out, HasSubstr(fmt::format("({} plots)", 5 * scenarios)));
}

TEST_F(ReportCompareTest, ALongDecimatedDropIsDrawnAsItsBandAndItsImpactPhase) {
  // the run-down to thermal runaway against the 0.2 s optimum
  ASSERT_THAT(Read(dir_ / "long" / "timeseries.csv").substr(0, 4000), HasSubstr("full_resolution [-]"));
  const tdb_test::Outcome out = RunTdb(dir_, {"compare", "best", "long", "-o", "cmp_long"});
  ASSERT_EQ(out.status, 0) << out.err;
  const std::string html = Read(dir_ / "cmp_long" / "report.html");
  const std::vector<std::string> svgs = tdb_test::SvgElements(html);
  ASSERT_EQ(svgs.size(), 5u);
  EXPECT_THAT(svgs[0], HasSubstr("long (band: least to largest)"));
  EXPECT_THAT(svgs[2], HasSubstr("over its impact phase"));
  // the run-down's time axis reaches its end: the 7 s of the drop, not the 1 s of full resolution
  EXPECT_TRUE(std::regex_search(svgs[0], std::regex(R"(>\s*7<)")));
  EXPECT_THAT(html, HasSubstr("<td>simulation.until</td>"));
}

TEST_F(ReportCompareTest, ADropWithoutItsTimeSeriesIsSaidAndTheOthersAreDrawn) {
  fs::copy(dir_ / "opt", dir_ / "opt_cut", fs::copy_options::recursive);
  const Json o = OptimizeSummary();
  const std::string scenario = o["optimum"]["scenarios"].begin().key();
  fs::remove(dir_ / "opt_cut" / "scenarios" / scenario / "optimum_timeseries.csv");
  const tdb_test::Outcome out = RunTdb(dir_, {"compare", "opt_cut", "-o", "cmp_cut"});
  ASSERT_EQ(out.status, 0) << out.err;
  EXPECT_THAT(out.err, HasSubstr("the time series of optimum"));
  const std::string html = Read(dir_ / "cmp_cut" / "report.html");
  EXPECT_THAT(html, HasSubstr("Not everything could be compared."));
  EXPECT_EQ(tdb_test::SvgElements(html).size(), 5 * o["optimum"]["scenarios"].size());  // the baseline still drawn
}

TEST_F(ReportCompareTest, FourDropsStayLegibleOnScreenAndInPrint) {
  // a simulate run, a long one and an optimum in each scenario: long labels, so the tables head by letters
  const tdb_test::Outcome out = RunTdb(dir_, {"compare", "best", "long", "opt", "-o", "cmp_four", "--pdf"});
  ASSERT_TRUE(out.status == 0 || !tdb_test::ChromiumInstalled()) << out.err;
  const fs::path report = dir_ / "cmp_four" / "report.html";
  const std::string html = Read(report);
  EXPECT_THAT(html, HasSubstr("<th>column</th>"));
  EXPECT_THAT(html, HasSubstr("<th>B − A</th>"));
  tdb_test::ExpectPlotTextAtLeastBodyText(html);
  // printed on A4, every page headed by what is compared and when
  EXPECT_THAT(html, HasSubstr("@page { size: A4;"));
  EXPECT_THAT(html, HasSubstr("@top-left { content: \"tdb compare: best, long, opt\""));
  EXPECT_TRUE(std::regex_search(html, std::regex("@top-right \\{ content: \"compared [0-9]{4}-[0-9]{2}-[0-9]{2}")));
  if (!tdb_test::ChromiumInstalled()) GTEST_SKIP() << "chromium is not installed: the layout and the PDF are not checked";
  tdb_test::ExpectLegibleOnScreen(report, dir_ / "scratch");
  tdb_test::ExpectNoPageShrunk(Read(dir_ / "cmp_four" / "report.pdf"));
}

}  // namespace
