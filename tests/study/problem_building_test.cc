// The problems a study defines, built by the study layer: every design variable, scenario, fitted parameter and
// measured drop reaches the model through the key registry, and the settings arrive as given.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/calibrate_problem.h"
#include "study/optimize_problem.h"

namespace tdb::study {
namespace {

OptimizeDefinition TwoScenarioDesign() {
  OptimizeDefinition d;
  d.scenarios = {{"slow", {{"rotor.drop_speed", 3000 * kRpm}}}, {"fast", {{"rotor.drop_speed", 6000 * kRpm}}}};
  d.variables = {{"tdb.radial_clearance", 0.15e-3, 0.5e-3, 0.3e-3, false},
                 {"tdb.support.radial_stiffness", 1e8, 2e9, 8.335e8, true}};
  d.terms = {{"peak_radial_force_N", 2, 1e5}};
  d.aggregate = optim::Aggregation::kMean;
  d.constraints = {{"temperature_rise_K.inner_ring", true, 60, std::nullopt},
                   {"orbit_radius_m", true, 1e-3, optim::Aggregation::kMax}};
  d.algorithm = optim::Algorithm::kLnBobyqa;
  d.max_evaluations = 77;
  return d;
}

TEST(DesignProblemOfAStudy, VariablesAndScenariosSetTheirModelKeys) {
  const StudyParameters base;
  const optim::DesignProblem problem = BuildDesignProblem(TwoScenarioDesign(), base);
  ASSERT_EQ(problem.variables.size(), 2u);
  EXPECT_EQ(problem.variables[1].scaling, optim::Scaling::kLog);
  const ModelParameters fast = problem.ModelAt({0.2e-3, 5e8}, 1);
  EXPECT_EQ(fast.tdb.radial_clearance, 0.2e-3);
  EXPECT_EQ(fast.tdb.support.radial_stiffness, 5e8);
  EXPECT_DOUBLE_EQ(fast.rotor.drop_speed, 6000 * kRpm);
  EXPECT_DOUBLE_EQ(problem.ModelAt({0.2e-3, 5e8}, 0).rotor.drop_speed, 3000 * kRpm);
  // the base model is untouched by the variables of another design
  EXPECT_EQ(problem.base_model.tdb.radial_clearance, base.model.tdb.radial_clearance);
  EXPECT_EQ(problem.objective.aggregation, optim::Aggregation::kMean);
  ASSERT_EQ(problem.objective.terms.size(), 1u);
  EXPECT_EQ(problem.objective.terms[0].weight, 2);
  ASSERT_EQ(problem.constraints.size(), 2u);
  EXPECT_FALSE(problem.constraints[0].aggregation);  // the worst case
  EXPECT_EQ(problem.constraints[1].aggregation, optim::Aggregation::kMax);
  EXPECT_FALSE(optim::FindProblem(problem)) << optim::FindProblem(problem)->message;
}

TEST(DesignProblemOfAStudy, OptimizerSettingsAndWhatAResumeMustShare) {
  const OptimizeDefinition d = TwoScenarioDesign();
  const optim::OptimizerOptions options = OptimizerOptionsOf(d, 3);
  EXPECT_EQ(options.algorithm, optim::Algorithm::kLnBobyqa);
  EXPECT_EQ(options.max_evaluations, 77);
  EXPECT_EQ(options.max_threads, 3);
  const OptimizeDefinition shared = WithoutOptimizerSettings(d);
  EXPECT_EQ(shared.algorithm, OptimizeDefinition{}.algorithm);
  EXPECT_EQ(shared.max_evaluations, OptimizeDefinition{}.max_evaluations);
  EXPECT_EQ(shared.variables.size(), 2u);  // the problem itself stays
  EXPECT_EQ(shared.feasibility_tolerance, d.feasibility_tolerance);
}

TEST(CalibrationProblemOfAStudy, DropsAndParametersSetTheirModelKeys) {
  CalibrateDefinition d;
  CalibrateDrop drop;
  drop.file = "/data/drop_ca0.2mm.csv";
  drop.set = {{"tdb.axial_clearance", 0.2e-3}};
  drop.duration = 0.06;
  drop.measured = {{"z", {0, 1e-3, 2e-3}, {0, -1e-6, -2e-6}}};
  d.drops = {drop};
  d.parameters = {{"contact.kappa", 0.01, 1, 0.3, false}, {"tdb.support.axial_stiffness", 1e8, 1e10, 3e9, true}};
  calibration::TimeSeriesResidual z;
  z.channel = "z";
  z.sigma = 1e-6;
  d.time_series = {z};
  StudyParameters base;
  base.options.output_interval = 1e-3;
  const calibration::CalibrationProblem problem = BuildCalibrationProblem(d, base);
  ASSERT_EQ(problem.drops.size(), 1u);
  EXPECT_EQ(problem.drops[0].name, "drop_ca0.2mm.csv");
  EXPECT_EQ(problem.drops[0].options.duration, 0.06);
  EXPECT_EQ(problem.drops[0].options.output_interval, 1e-4);  // at least every 0.1 ms for the residuals
  ModelParameters model;
  problem.drops[0].scenario(&model);
  EXPECT_EQ(model.tdb.axial_clearance, 0.2e-3);
  ASSERT_EQ(problem.parameters.size(), 2u);
  EXPECT_EQ(problem.parameters[1].unit, "N/m");
  EXPECT_TRUE(problem.parameters[1].log_scale);
  problem.parameters[1].apply(&model, 4e9);
  EXPECT_EQ(model.tdb.support.axial_stiffness, 4e9);
  EXPECT_EQ(problem.time_series.size(), 1u);
  std::string why;
  EXPECT_TRUE(problem.IsValid(&why)) << why;
}

}  // namespace
}  // namespace tdb::study
