// Regression of the paper's two drop studies against golden metrics, per metric with a tolerance scaled to
// what the metric is (OpenFAST/SUNDIALS style). Regenerate the golden files, then review their diff:
//   scripts/regenerate_golden.sh
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/study_loader.h"
#include "core/simulation.h"

namespace tdb {
namespace {

struct Tolerance {
  double relative;
  double absolute;
};

// Integrator-level changes move the metrics by ~1e-3 (README, numerics); physics changes move them by more.
Tolerance ToleranceFor(const std::string& name) {
  if (name.rfind("solver.", 0) == 0) return {0.25, 0};        // step and rhs counts: +-25 %
  if (name == "energy_residual") return {0, 1e-6};            // docs/MODEL.md §6
  if (name == "whirl_state" || name == "thermal_runaway") return {0, 0};
  if (name.rfind("temperature_rise_K.", 0) == 0) return {0.02, 0.01};
  if (name.rfind("max_temperature_K.", 0) == 0) return {0, 0.2};
  if (name.rfind("dissipated_energy.", 0) == 0) return {0.02, 1.0};
  // the directivity of a whip orbit moves with its small backward content: an absolute 0.02
  if (name == "directivity_index") return {0, 2e-2};
  if (name == "whirl_ratio" || name == "radial_contact_fraction") return {0, 5e-3};
  if (name == "peak_radial_force_time_s" || name == "thermal_runaway_time_s") return {0.05, 0};
  return {0.01, 1e-12};
}

std::string GoldenPath(const std::string& study) {
  return std::string(TDB_SOURCE_DIR) + "/tests/regression/golden/" + study + ".json";
}

nlohmann::json MetricsJson(const DropMetrics& metrics) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, value] : NamedScalarMetrics(metrics)) {
    if (name == "solver.wall_time_s") continue;  // not reproducible
    out[name] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  }
  return out;
}

void CheckStudy(const std::string& study_name) {
  const cli::Study study = cli::LoadStudyFile(std::string(TDB_SOURCE_DIR) + "/studies/" + study_name + ".yaml");
  const SimulationResult result = Simulate(study.parameters.model, study.parameters.options);
  ASSERT_TRUE(result.ok()) << result.message;
  const nlohmann::json actual = MetricsJson(result.metrics);

  if (std::getenv("TDB_REGENERATE_GOLDEN")) {
    std::ofstream(GoldenPath(study_name)) << nlohmann::json{{"study", study_name}, {"metrics", actual}}.dump(2) << "\n";
    GTEST_SKIP() << "golden file rewritten: " << GoldenPath(study_name);
  }
  std::ifstream in(GoldenPath(study_name));
  ASSERT_TRUE(in) << "no golden file " << GoldenPath(study_name) << " (scripts/regenerate_golden.sh)";
  const nlohmann::json golden = nlohmann::json::parse(in)["metrics"];
  for (const auto& [name, expected] : golden.items()) {
    ASSERT_TRUE(actual.contains(name)) << name << " is no longer reported";
    const nlohmann::json& value = actual[name];
    if (expected.is_null()) {
      EXPECT_TRUE(value.is_null()) << name;
      continue;
    }
    ASSERT_FALSE(value.is_null()) << name << " became null (NaN)";
    const double a = value.get<double>(), e = expected.get<double>();
    ASSERT_TRUE(std::isfinite(a)) << name;
    const Tolerance tol = ToleranceFor(name);
    if (name == "energy_residual") {
      EXPECT_LE(a, tol.absolute) << name;
    } else {
      EXPECT_NEAR(a, e, tol.relative * std::abs(e) + tol.absolute) << name;
    }
  }
}

TEST(PaperRegressionTest, Drop3000rpm) { CheckStudy("paper_3000rpm"); }
TEST(PaperRegressionTest, Drop6000rpm) { CheckStudy("paper_6000rpm"); }

}  // namespace
}  // namespace tdb
