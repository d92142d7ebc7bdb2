// Regression of the paper's two drop studies against golden metrics, per metric with a tolerance scaled to
// what the metric is (OpenFAST/SUNDIALS style). Regenerate the golden files, then review their diff:
//   scripts/regenerate_golden.sh
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/results_writer.h"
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
  if (name == "peak_radial_force_time_s" || name == "thermal_runaway_time_s" || name == "peak_excursion_time_s")
    return {0.05, 0};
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

// The state of the verdict `name` of the paper study's drop (its design review, README "Verdicts").
std::string StateOf(const std::vector<study::Verdict>& verdicts, const std::string& name) {
  for (const study::Verdict& v : verdicts)
    if (v.name == name) return study::VerdictStateName(v.state);
  return "missing";
}

std::vector<study::Verdict> CheckStudy(const std::string& study_name) {
  const cli::Study study = cli::LoadStudyFile(std::string(TDB_SOURCE_DIR) + "/studies/" + study_name + ".yaml");
  const SimulationResult result = Simulate(study.parameters.model, study.parameters.options);
  EXPECT_TRUE(result.ok()) << result.message;
  if (!result.ok()) return {};
  const std::vector<study::Verdict> verdicts = cli::DropVerdicts(study, result);
  const nlohmann::json actual = MetricsJson(result.metrics);

  if (std::getenv("TDB_REGENERATE_GOLDEN")) {
    std::ofstream(GoldenPath(study_name)) << nlohmann::json{{"study", study_name}, {"metrics", actual}}.dump(2) << "\n";
    std::cout << "golden file rewritten: " << GoldenPath(study_name) << " (review its diff)\n";
    return verdicts;
  }
  std::ifstream in(GoldenPath(study_name));
  EXPECT_TRUE(in) << "no golden file " << GoldenPath(study_name) << " (scripts/regenerate_golden.sh)";
  if (!in) return verdicts;
  const nlohmann::json golden = nlohmann::json::parse(in)["metrics"];
  for (const auto& [name, _] : actual.items())
    EXPECT_TRUE(golden.contains(name)) << name << " has no golden value (scripts/regenerate_golden.sh)";
  for (const auto& [name, expected] : golden.items()) {
    if (!actual.contains(name)) {
      ADD_FAILURE() << name << " is no longer reported";
      continue;
    }
    const nlohmann::json& value = actual[name];
    if (expected.is_null()) {
      EXPECT_TRUE(value.is_null()) << name;
      continue;
    }
    if (value.is_null()) {
      ADD_FAILURE() << name << " became null (NaN)";
      continue;
    }
    const double a = value.get<double>(), e = expected.get<double>();
    EXPECT_TRUE(std::isfinite(a)) << name;
    const Tolerance tol = ToleranceFor(name);
    if (name == "energy_residual") {
      EXPECT_LE(a, tol.absolute) << name;
    } else {
      EXPECT_NEAR(a, e, tol.relative * std::abs(e) + tol.absolute) << name;
    }
  }
  return verdicts;
}

// The design review of the paper's drops (issue 14): the pair of 71938AC is loaded beyond its static capacity at
// both speeds (s0 0.60 and 0.37; 5.5 and 6.4 GPa on a raceway), the journal passes the estimated 0.6 mm air gap
// (0.83 and 1.22 mm from the housing axis), and at 6000 r/min the balls pass the grease's 120 degC while every
// temperature is still rising at 1 s.
TEST(PaperRegressionTest, Drop3000rpm) {
  const std::vector<study::Verdict> v = CheckStudy("paper_3000rpm");
  EXPECT_EQ(StateOf(v, "static_safety"), "fail");
  EXPECT_EQ(StateOf(v, "raceway_pressure"), "fail");
  EXPECT_EQ(StateOf(v, "excursion_air_gap"), "fail");
  EXPECT_EQ(StateOf(v, "contact_stress"), "pass");
  EXPECT_EQ(StateOf(v, "whirl_state"), "pass");
  EXPECT_EQ(StateOf(v, "lubricant_temperature"), "review");  // 58 degC, still rising
}
TEST(PaperRegressionTest, Drop6000rpm) {
  const std::vector<study::Verdict> v = CheckStudy("paper_6000rpm");
  EXPECT_EQ(StateOf(v, "static_safety"), "fail");
  EXPECT_EQ(StateOf(v, "raceway_pressure"), "fail");
  EXPECT_EQ(StateOf(v, "excursion_air_gap"), "fail");
  EXPECT_EQ(StateOf(v, "temperature"), "review");  // 141 degC against 150 degC, not settled
  for (const study::Verdict& each : v) {
    if (each.name == "temperature") {
      EXPECT_NE(each.reason.find("not settled"), std::string::npos) << each.reason;
    }
  }
  EXPECT_EQ(StateOf(v, "lubricant_temperature"), "fail");
  EXPECT_EQ(StateOf(v, "whirl_state"), "review");  // dry-friction whip
}

}  // namespace
}  // namespace tdb
