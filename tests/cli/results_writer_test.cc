// The result files: summary.json names and nulls, timeseries.csv layout and digits, atomic writes.
#include "cli/results_writer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"

namespace tdb::cli {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TimeSeriesCsv, HeaderWithUnitsAndRoundTripDigits) {
  TimeSeries series;
  series.channels = {{"t", "s", {0.0, 1e-4}}, {"x", "m", {1.0 / 3.0, -2.5e-7}}, {"ratio", "", {0.1, 0.2}}};
  EXPECT_EQ(TimeSeriesCsv(series), "t [s],x [m],ratio [-]\n0,0.3333333333333333,0.1\n0.0001,-2.5e-07,0.2\n");
  EXPECT_EQ(std::stod("0.3333333333333333"), 1.0 / 3.0);
}

TEST(SimulationSummaryJson, ContractNamesAndNulls) {
  Study study;
  study.name = "case";
  SimulationResult result;
  result.status = SimulationStatus::kIntegratorFailure;
  result.message = "CVODES gave up at t = 0.5 s";
  result.metrics.peak_radial_force_N = 2.8e5;
  result.metrics.whirl_state = WhirlState::kSynchronousWhirl;
  result.metrics.dissipated_energy.friction_radial = 12.5;
  result.metrics.solver.steps = 42;
  const nlohmann::json summary = nlohmann::json::parse(SimulationSummaryJson(study, result));
  EXPECT_EQ(summary["study"], "case");
  EXPECT_EQ(summary["kind"], "simulate");
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["message"], "CVODES gave up at t = 0.5 s");
  const nlohmann::json& m = summary["metrics"];
  EXPECT_EQ(m["peak_radial_force_N"], 2.8e5);
  EXPECT_TRUE(m["first_axial_impact_s"].is_null());  // NaN: not applicable
  EXPECT_TRUE(m["whirl_ratio"].is_null());
  EXPECT_EQ(m["whirl_state"], "synchronous_whirl");
  EXPECT_EQ(m["dissipated_energy_J"]["friction_radial"], 12.5);
  EXPECT_EQ(m["solver"]["steps"], 42);
  for (const char* node : {"rotor", "inner_ring", "balls", "outer_ring", "housing"}) {
    EXPECT_TRUE(m["temperature_rise_K"].contains(node)) << node;
    EXPECT_TRUE(m["max_temperature_K"].contains(node)) << node;
  }
  EXPECT_EQ(m["thermal_runaway"], false);
  for (const char* name : {"jacobian_evaluations", "newton_iterations", "newton_convergence_failures",
                           "error_test_failures", "events", "wall_time_s", "rhs_evaluations"})
    EXPECT_TRUE(m["solver"].contains(name)) << name;
}

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/tdb_atomic_test.XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t Files() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReplaces) {
  WriteFileAtomically(dir_ / "a.txt", "first");
  EXPECT_EQ(Read(dir_ / "a.txt"), "first");
  WriteFileAtomically(dir_ / "a.txt", "second, longer");
  EXPECT_EQ(Read(dir_ / "a.txt"), "second, longer");
  EXPECT_EQ(Files(), 1u);  // no temporary file left
}

TEST_F(AtomicFile, FailureNamesTheFileAndLeavesNothing) {
  try {
    WriteFileAtomically(dir_ / "missing" / "a.txt", "x");
    FAIL() << "wrote into a missing folder";
  } catch (const OutputError& error) {
    EXPECT_EQ(std::string(error.what()), (dir_ / "missing" / "a.txt").string() + ": cannot write: No such file or directory");
  }
  EXPECT_EQ(Files(), 0u);
  WriteFileAtomically(dir_ / "file", "x");
  EXPECT_THROW(CreateFolder(dir_ / "file"), OutputError);
  CreateFolder(dir_ / "b" / "c");
  EXPECT_TRUE(fs::is_directory(dir_ / "b" / "c"));
}

}  // namespace
}  // namespace tdb::cli
