// The design-review report of a calibrate run, on a small synthetic fit (1 drop of 40 ms, contact.kappa and
// tdb.support.axial_stiffness, a fitted z sensor offset): well formed and self-contained, its sections, nine
// (five, and a multi-start plot and a profile per parameter) labelled SVG plots (measured against simulated and
// residuals per channel, the cost history), the estimates
// with their standard errors, a p x p correlation matrix with 1 on its diagonal, the verdicts summary.json holds
// (none made up when it holds none), and the reports of interrupted runs, which say what is missing.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibration/synthetic_data.h"
#include "report/html.h"
#include "report/report.h"
#include "study/model_keys.h"
#include "tests/cli/cli_test_support.h"
#include "tests/cli/synthetic_drop_csv.h"
#include "tests/report/report_test_support.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using tdb_test::Count;
using tdb_test::Read;
using tdb_test::Write;


constexpr char kStudy[] =
    "study: {name: small_calibration, kind: calibrate}\n"
    "simulation: {duration: 40 ms, relative_tolerance: 1e-6}\n"
    "calibrate:\n"
    "  drops:\n"
    "    - file: drop.csv\n"
    "      columns: {t: {column: time, unit: s}, z: {column: z, unit: m}, axial_force: {column: Fa, unit: N}}\n"
    "  parameters:\n"
    "    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.2 s/m}\n"
    "    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 2e9 N/m, scale: log}\n"
    "  time_series:\n"
    "    - {channel: z, sigma: 1 um, until: 40 ms, estimate_offset: true}\n"
    "    - {channel: axial_force, sigma: 200 N, until: 40 ms}\n"
    "  max_iterations: 30\n"
    "  multistart: {starts: 2}\n";  // the section and its plots at the least cost (each test runs the fit)

class ReportCalibrateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/tdb_report_calibrate_test.XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    root_ = pattern;
    Write(root_ / "drop.csv", tdb_test::SyntheticDropCsv(2e-6));
    Write(root_ / "s.yaml", kStudy);
    const tdb_test::Outcome run = tdb_test::RunTdb(root_, {"run", "s.yaml", "-o", "run", "--quiet", "--no-report"});
    ASSERT_EQ(run.status, 0) << run.err << run.out;
    run_ = root_ / "run";
    summary_ = nlohmann::json::parse(Read(run_ / "summary.json"));
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // A copy of the run's folder holding only `files`.
  static fs::path PartialCopy(const std::string& name, const std::vector<std::string>& files) {
    const fs::path folder = root_ / name;
    fs::create_directories(folder);
    for (const std::string& file : files) fs::copy_file(run_ / file, folder / file, fs::copy_options::overwrite_existing);
    return folder;
  }

  static fs::path root_, run_;
  static nlohmann::json summary_;
};
fs::path ReportCalibrateTest::root_, ReportCalibrateTest::run_;
nlohmann::json ReportCalibrateTest::summary_;

// The report's way of writing a number in a table (report_html.h: 4 significant digits).
std::string Number(double value) { return fmt::format("{:.4g}", value); }

// The <tr> of a table row whose first cell is `first`, "" when there is none.
std::string Row(const std::string& html, const std::string& first) {
  const std::size_t at = html.find("<tr><td>" + first + "</td>");
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</tr>", at) - at);
}

// The contents of the <td> cells of a row.
std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  const std::regex cell(R"(<td[^>]*>(.*?)</td>)");
  for (auto it = std::sregex_iterator(row.begin(), row.end(), cell); it != std::sregex_iterator(); ++it)
    cells.push_back((*it)[1].str());
  return cells;
}

// A number as the report wrote it, near `expected`.
void ExpectNear(const std::string& text, double expected, double tolerance, const std::string& what) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  ASSERT_NE(end, text.c_str()) << what << ": '" << text << "' is not a number";
  EXPECT_NEAR(value, expected, tolerance) << what << ": '" << text << "'";
}

TEST_F(ReportCalibrateTest, IsWellFormedSelfContainedAndHasItsSections) {
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(run_);
  EXPECT_TRUE(outcome.missing.empty());
  const std::string html = Read(outcome.path);
  tdb_test::ExpectWellFormedAndSelfContained(html);
  tdb_test::ExpectSections(html, {"Verdicts", "Estimates", "Correlation matrix", "Identifiability", "Multi-start",
                                  "Measured and simulated",
                                  "Residuals", "Fit statistics", "What the study fits", "Inputs", "Provenance"});
  EXPECT_THAT(html, Not(HasSubstr("This run is incomplete")));
  // the verdicts of the review, a sensor offset, the residual RMS per term, the calibrated study
  for (const char* check : {"residual RMS of z", "residual RMS of axial_force", "estimates on a bound", "strongest correlation",
                            "identifiability", "largest relative standard error"})
    EXPECT_THAT(html, HasSubstr("<td>" + std::string(check) + "</td>")) << check;
  EXPECT_THAT(html, HasSubstr("Sensor offsets fitted"));
  EXPECT_THAT(html, HasSubstr("calibrated.yaml"));
  EXPECT_THAT(html, HasSubstr("SHA-256"));
}

// 5 fit plots, and per fitted parameter (2) a multi-start plot and a profile (calibrate.profile is on by default)
TEST_F(ReportCalibrateTest, HasNinePlotsEachAValidLightSvgWithLabelledAxes) {
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(run_);
  EXPECT_EQ(outcome.plots, 9);
  const std::string html = Read(outcome.path);
  const std::vector<std::string> svgs = tdb_test::SvgElements(html);
  ASSERT_EQ(svgs.size(), 9u);
  // where each start went and the profiles (their sections come first), measured against simulated per
  // channel, the residuals per channel (σ on the left, the unit on the right), the cost history
  const std::vector<std::vector<std::string>> labels = {
      {"contact.kappa [s/m]", "start [-]", "end in the best minimum"},
      {"tdb.support.axial_stiffness [N/m]", "start [-]", "end in the best minimum"},
      {"Δχ² [-]", "95 % threshold Δχ² = 3.841", "estimate"},
      {"Δχ² [-]", "95 % threshold Δχ² = 3.841", "estimate"},
      {"t [ms]", "z [µm]", "measured − fitted offset", "simulated, fitted"},
      {"t [ms]", "axial_force [kN]", "measured", "simulated, start values"},
      {"t [ms]", "(simulated − measured) / σ [-]", "simulated − measured [µm]"},
      {"t [ms]", "(simulated − measured) / σ [-]", "simulated − measured [N]"},
      {"iteration [-]", "cost ½ Σ r² [-]"}};
  for (std::size_t i = 0; i < svgs.size(); ++i) {
    tdb_test::ExpectValidSvgWithLabels(svgs[i], labels[i]);
    EXPECT_LT(svgs[i].size(), 300000u) << "plot " << i;
  }
}

TEST_F(ReportCalibrateTest, ParameterTableShowsEachEstimateWithItsStandardErrorAndInterval) {
  const std::string html = Read(tdb::report::BuildReport(run_).path);
  const nlohmann::json& estimates = summary_["calibrate"]["estimates"];
  ASSERT_EQ(estimates.size(), 2u);
  for (const nlohmann::json& e : estimates) {
    const std::string key = e["key"];
    const std::vector<std::string> cells = Cells(Row(html, key));
    // parameter, unit, start, fitted, standard error, 95 % interval, relative SE, bounds, scale, flags
    ASSERT_EQ(cells.size(), 10u) << key;
    const double value = e["value"], se = e["standard_error"], initial = e["initial"];
    EXPECT_GT(se, 0.0) << key;
    EXPECT_EQ(cells[1], e["unit"].get<std::string>()) << key;
    EXPECT_EQ(cells[2], Number(initial)) << key;
    EXPECT_THAT(cells[3], ::testing::StartsWith("<b>")) << "the estimate in bold";
    EXPECT_THAT(cells[3], ::testing::EndsWith("</b>"));
    ExpectNear(cells[3].substr(3), value, 5e-4 * std::abs(value), key + " fitted");
    EXPECT_EQ(cells[4], Number(se)) << key;
    // the 95 % interval: ±1.96 SE, multiplicative for the log-scaled stiffness; written finely enough that its
    // ends differ from the estimate
    const bool log_scale = e["log_scale"];
    const double low = log_scale ? value * std::exp(-1.959964 * e["log_standard_error"].get<double>()) : value - 1.959964 * se;
    const double high = log_scale ? value * std::exp(1.959964 * e["log_standard_error"].get<double>()) : value + 1.959964 * se;
    const std::size_t dots = cells[5].find(" … ");
    ASSERT_NE(dots, std::string::npos) << cells[5];
    ExpectNear(cells[5].substr(0, dots), low, 0.05 * (value - low), key + " interval low");
    ExpectNear(cells[5].substr(dots + 5), high, 0.05 * (high - value), key + " interval high");
    EXPECT_EQ(cells[8], log_scale ? "log" : "linear") << key;
    EXPECT_EQ(cells[9], "none") << key << ": no flag on a good fit";
  }
}

TEST_F(ReportCalibrateTest, CorrelationMatrixHasPByPCellsWithOneOnTheDiagonal) {
  const std::string html = Read(tdb::report::BuildReport(run_).path);
  const int p = summary_["calibrate"]["fitted_count"];
  ASSERT_EQ(p, 3);  // two parameters and the z offset
  EXPECT_EQ(Count(html, "<td class=\"corr"), p * p);
  EXPECT_EQ(Count(html, "<td class=\"corr diag\""), p);
  const std::regex diagonal(R"(<td class="corr diag"[^>]*>([^<]*)</td>)");
  int ones = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), diagonal); it != std::sregex_iterator(); ++it) {
    EXPECT_EQ((*it)[1].str(), "1.00");
    ++ones;
  }
  EXPECT_EQ(ones, p);
  // the row labels are the fitted quantities
  EXPECT_THAT(html, HasSubstr("<th>1 contact.kappa</th>"));
  EXPECT_THAT(html, HasSubstr("<th>3 offset z"));
}

TEST_F(ReportCalibrateTest, VerdictsAreTheRunsOwn) {
  // the fit of synthetic data at its own noise: converged, residuals at about 1 sigma, nothing on a bound
  const nlohmann::json& verdicts = summary_["verdicts"];
  ASSERT_TRUE(verdicts.is_array());
  const std::string html = Read(tdb::report::BuildReport(run_).path);
  // one row per verdict of summary.json, in its state, with its value and limit as the run wrote them
  const std::size_t begin = html.find("<h2>Verdicts"), end = html.find("<h2>", begin + 1);
  EXPECT_EQ(Count(html.substr(begin, end - begin), "<tr><td>"), static_cast<int>(verdicts.size()));
  for (const nlohmann::json& v : verdicts) {
    std::vector<std::string> cells = Cells(Row(html, v["title"].get<std::string>()));
    // the report may break long key names after their dots and underscores (<wbr>): the text is the run's
    for (std::string& cell : cells)
      for (std::size_t at = cell.find("<wbr>"); at != std::string::npos; at = cell.find("<wbr>")) cell.erase(at, 5);
    ASSERT_GE(cells.size(), 4u) << v["name"];
    EXPECT_EQ(cells[1], tdb::report::Escape(v["value_text"].get<std::string>())) << v["name"];
    EXPECT_EQ(cells[2], tdb::report::Escape(v["limit_text"].get<std::string>())) << v["name"];
    const std::string state = v["state"];
    EXPECT_EQ(cells[3], state == "not_judged" ? "not judged" : state) << v["name"];
  }
  EXPECT_THAT(Row(html, "fit"), HasSubstr("class=\"pass\""));
  EXPECT_THAT(Row(html, "residual RMS of z"), HasSubstr("class=\"pass\""));
  EXPECT_THAT(Row(html, "estimates on a bound"), HasSubstr("class=\"pass\""));

  // the report judges nothing itself: a verdict edited in summary.json is shown as edited
  const fs::path edited = PartialCopy("edited", {"study.yaml", "traces.csv", "calibrated.yaml"});
  nlohmann::json summary = summary_;
  for (nlohmann::json& v : summary["verdicts"])
    if (v["name"] == "correlation") v["state"] = "review", v["value_text"] = "+0.990 (contact.kappa / offset z)";
  summary["calibrate"]["residual_rms"][1]["normalized_rms"] = 8.0;
  Write(edited / "summary.json", summary.dump());
  const std::string review = Read(tdb::report::BuildReport(edited).path);
  EXPECT_THAT(Row(review, "strongest correlation"), HasSubstr("class=\"review\""));
  EXPECT_THAT(Row(review, "strongest correlation"), HasSubstr("+0.990"));
  EXPECT_THAT(Row(review, "fit"), HasSubstr("class=\"pass\""));
  // the residual table colours a term by the verdicts' band: 8 sigma is beyond 5, a fail
  EXPECT_THAT(review, HasSubstr("<td class=\"num fail\">8</td>"));
}

TEST_F(ReportCalibrateTest, ASummaryWithoutVerdictsSaysTheyAreMissing) {
  // a folder an earlier tdb wrote: the calibrate object, no verdicts
  const fs::path older = PartialCopy("older", {"study.yaml", "traces.csv", "calibrated.yaml"});
  nlohmann::json summary = summary_;
  summary.erase("verdicts");
  summary.erase("verdict");
  Write(older / "summary.json", summary.dump());
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(older);
  const std::string html = Read(outcome.path);
  tdb_test::ExpectWellFormedAndSelfContained(html);
  EXPECT_THAT(html, HasSubstr("No verdicts: this summary.json has none"));
  EXPECT_EQ(Row(html, "fit"), "") << "no verdict is made up";
  // the rest of the report is still there
  tdb_test::ExpectSections(html, {"Verdicts", "Estimates", "Correlation matrix", "Residuals", "Fit statistics"});
  EXPECT_EQ(outcome.plots, 9);
}

TEST_F(ReportCalibrateTest, AnInterruptedRunGetsAReportThatSaysWhatIsMissing) {
  const fs::path partial = PartialCopy("partial", {"study.yaml"});
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(partial);
  ASSERT_EQ(outcome.missing.size(), 3u);
  EXPECT_EQ(outcome.plots, 0);
  const std::string html = Read(outcome.path);
  tdb_test::ExpectWellFormedAndSelfContained(html);
  EXPECT_THAT(html, HasSubstr("This run is incomplete"));
  for (const char* file : {"summary.json", "traces.csv", "calibrated.yaml"}) EXPECT_THAT(html, HasSubstr("<li>" + std::string(file))) << file;
  EXPECT_EQ(Count(html, "<svg"), 0);
  // what the study asks is still there: the fitted keys with their bounds, the data file, the inputs
  tdb_test::ExpectSections(html, {"Verdicts", "What the study fits", "Inputs", "Provenance"});
  EXPECT_THAT(html, Not(HasSubstr("<h2>Estimates")));
  EXPECT_THAT(html, HasSubstr("<tr><td>contact.kappa</td><td class=\"num\">0.01</td><td class=\"num\">0.2</td><td class=\"num\">1</td>"));
  EXPECT_THAT(html, HasSubstr("<tr><td>tdb.support.axial_stiffness</td>"));
  EXPECT_THAT(html, HasSubstr((root_ / "drop.csv").string()));
}

TEST_F(ReportCalibrateTest, ARunWithoutTracesStillShowsTheEstimates) {
  const fs::path partial = PartialCopy("no_traces", {"study.yaml", "summary.json", "calibrated.yaml"});
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(partial);
  ASSERT_EQ(outcome.missing.size(), 1u);
  EXPECT_THAT(outcome.missing[0], HasSubstr("traces.csv"));
  EXPECT_EQ(outcome.plots, 5);  // the cost history, the two multi-start plots and the two profiles (summary.json)
  const std::string html = Read(outcome.path);
  EXPECT_EQ(Count(html, "<svg"), 5);
  tdb_test::ExpectSections(html, {"Estimates", "Correlation matrix", "Residuals", "Fit statistics"});
  EXPECT_THAT(html, Not(HasSubstr("<h2>Measured and simulated")));
}

TEST_F(ReportCalibrateTest, PlotTextIsAtLeastTheBodyTextOnScreenAndInPrint) {
  tdb_test::ExpectPlotTextAtLeastBodyText(Read(tdb::report::BuildReport(run_).path));
}

TEST_F(ReportCalibrateTest, IsLegibleInAHeadlessChromiumWindow) {
  if (!tdb_test::ChromiumInstalled()) GTEST_SKIP() << "chromium is not installed (scripts/test.sh installs it)";
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(run_);
  tdb_test::ExpectLegibleOnScreen(outcome.path, root_ / "layout");
}

TEST_F(ReportCalibrateTest, RendersInHeadlessChromiumAsANonBlankPage) {
  if (!tdb_test::ChromiumInstalled()) GTEST_SKIP() << "chromium is not installed (scripts/test.sh installs it)";
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(run_);
  tdb_test::ExpectRendersNonBlank(outcome.path, root_ / "render");
}

}  // namespace
