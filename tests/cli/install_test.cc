// `cmake --install` into a fresh prefix gives a `tdb` that runs on its own, from a folder that is neither the
// source nor the build tree: the embedded default study, and the installed example studies (the calibration one
// with its recordings, found relative to the study file).
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using tdb_test::Outcome;
using tdb_test::Read;
using tdb_test::RunProgram;
using ::testing::HasSubstr;

class Installed : public tdb_test::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    prefix_ = dir_ / "prefix";
    work_ = dir_ / "work";
    fs::create_directories(work_);
    const Outcome install =
        RunProgram(dir_, TDB_CMAKE_COMMAND, {"--install", TDB_BINARY_DIR, "--prefix", prefix_.string()});
    ASSERT_EQ(install.status, 0) << install.out << install.err;
  }
  Outcome InstalledTdb(const std::vector<std::string>& args) {
    return RunProgram(work_, (prefix_ / "bin" / "tdb").string(), args);
  }

  fs::path prefix_, work_;
};

TEST_F(Installed, HasTheProgramTheStudiesAndTheDocuments) {
  EXPECT_TRUE(fs::is_regular_file(prefix_ / "bin" / "tdb"));
  for (const char* study : {"default_design.yaml", "paper_3000rpm.yaml", "paper_6000rpm.yaml", "paper_waterfall.yaml",
                            "paper_calibration.yaml"})
    EXPECT_TRUE(fs::is_regular_file(prefix_ / "share" / "tdb" / "studies" / study)) << study;
  EXPECT_TRUE(fs::is_directory(prefix_ / "share" / "tdb" / "studies" / "data"));
  EXPECT_TRUE(fs::is_regular_file(prefix_ / "share" / "doc" / "tdb" / "MODEL.md"));
}

TEST_F(Installed, RunsAnInstalledStudyFromAnyFolder) {
  const fs::path study = prefix_ / "share" / "tdb" / "studies" / "paper_3000rpm.yaml";
  const Outcome run = InstalledTdb({"run", study.string(), "--no-report", "--set", "simulation.duration=0.05 s"});
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(Read(work_ / "runs" / "paper_3000rpm" / "summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  // the first axial impact of a free fall through the axial clearance: sqrt(2 c_a / g) = 7.8 ms
  EXPECT_NEAR(summary["metrics"]["first_axial_impact_s"].get<double>(), 7.82e-3, 0.05e-3);
}

TEST_F(Installed, RunsTheEmbeddedDefaultStudyWithItsReport) {
  const Outcome run = InstalledTdb({"run", "--threads", "2"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("optimize: "));
  const nlohmann::json summary = nlohmann::json::parse(Read(work_ / "runs" / "default_design" / "summary.json"));
  // converged, or (on a slow machine, e.g. under the sanitizers) stopped by the study's wall-time budget
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_LE(summary["optimize"]["optimum"]["objective"].get<double>(),
            summary["optimize"]["baseline"]["objective"].get<double>());
  EXPECT_TRUE(fs::is_regular_file(work_ / "runs" / "default_design" / "report.html"));
}

TEST_F(Installed, FindsTheRecordingsOfTheInstalledCalibrationStudy) {
  const fs::path study = prefix_ / "share" / "tdb" / "studies" / "paper_calibration.yaml";
  const Outcome check = InstalledTdb({"check", study.string()});
  ASSERT_EQ(check.status, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr((prefix_ / "share" / "tdb" / "studies" / "data").string()));
}

}  // namespace
