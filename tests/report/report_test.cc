// The design-review report of a simulate run: well formed, self-contained, its sections and six labelled SVG
// plots; an interrupted run's report says what is missing; rendered by headless Chromium it is not blank.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "report/report.h"
#include "tests/cli/cli_test_support.h"
#include "tests/report/report_test_support.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using tdb_test::Count;
using tdb_test::kTdb;
using tdb_test::Read;

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/tdb_report_test.XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    run_ = fs::path(pattern) / "run";
    const std::string command = kTdb + " run " TDB_SOURCE_DIR "/studies/paper_3000rpm.yaml --quiet --no-report -o " + run_.string() +
                                " --set simulation.duration=0.05 > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(run_.parent_path()); }
  static fs::path run_;
};
fs::path ReportTest::run_;

TEST_F(ReportTest, IsWellFormedSelfContainedAndHasItsSections) {
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(run_);
  EXPECT_TRUE(outcome.missing.empty());
  const std::string html = Read(outcome.path);
  tdb_test::ExpectWellFormedAndSelfContained(html);
  tdb_test::ExpectSections(html, {"Verdicts", "Headline results", "Drop history", "Where the energy went", "Inputs",
                                  "Solver", "Provenance"});
  // the verdicts of the review and the provenance
  EXPECT_THAT(html, HasSubstr("peak contact stress"));
  EXPECT_THAT(html, HasSubstr("SHA-256"));
  EXPECT_THAT(html, HasSubstr("materials.allowable_contact_stress"));
}

TEST_F(ReportTest, HasTheSixPanelsEachAValidSvgWithLabelledAxes) {
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(run_);
  EXPECT_EQ(outcome.plots, 6);
  const std::string html = Read(outcome.path);
  const std::vector<std::string> svgs = tdb_test::SvgElements(html);
  ASSERT_EQ(svgs.size(), 6u);
  EXPECT_EQ(Count(html, "</svg>"), 6);
  // axis labels with units, as gnuplot writes them into text elements
  const std::vector<std::vector<std::string>> labels = {{"t [s]", "z [mm]"},      {"t [s]", "F_a [kN]"},
                                                        {"x [mm]", "y [mm]"},     {"t [s]", "F_r [kN]"},
                                                        {"t [s]", "speed [rad/s]"}, {"t [s]", "temperature [°C]"}};
  for (std::size_t i = 0; i < svgs.size(); ++i) tdb_test::ExpectValidSvgWithLabels(svgs[i], labels[i]);
  // the provenance names the command that made the run
  EXPECT_THAT(html, HasSubstr("paper_3000rpm.yaml --quiet --no-report"));
}

TEST_F(ReportTest, AnInterruptedRunGetsAReportThatSaysWhatIsMissing) {
  const fs::path partial = run_.parent_path() / "partial";
  fs::create_directories(partial);
  fs::copy_file(run_ / "study.yaml", partial / "study.yaml");
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(partial);
  ASSERT_EQ(outcome.missing.size(), 2u);
  EXPECT_EQ(outcome.plots, 0);
  const std::string html = Read(outcome.path);
  EXPECT_THAT(html, HasSubstr("This run is incomplete"));
  EXPECT_THAT(html, HasSubstr("summary.json"));
  EXPECT_THAT(html, HasSubstr("timeseries.csv"));
  EXPECT_THAT(html, HasSubstr("<h2>Inputs"));
}

TEST_F(ReportTest, RendersInHeadlessChromiumAsANonBlankPage) {
  if (!tdb_test::ChromiumInstalled()) GTEST_SKIP() << "chromium is not installed (scripts/test.sh installs it)";
  const tdb::report::ReportOutcome outcome = tdb::report::BuildReport(run_);
  tdb_test::ExpectRendersNonBlank(outcome.path, run_.parent_path() / "render");
}

}  // namespace
