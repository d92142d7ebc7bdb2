// A simulation that fails inside the fit makes Ceres shorten the step, not crash; failures at the initial
// values and invalid input come back as a status with a located message. Synthetic 30 ms drops, one parameter.
#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

CalibrationProblem StiffnessProblem() {
  CalibrationProblem problem;
  problem.drops = {SyntheticAxialDrop(0.3e-3, 41, 0.03)};
  problem.parameters = {SupportAxialStiffness(2e9)};
  AddAxialResiduals(&problem);
  return problem;
}

// The setter fails on its calls number `first` to `last` (1-based) by `how`; the counter is shared by the
// threads that simulate. Calls: 1 = the initial point, 2-3 = its central difference, 4 = Ceres' first
// candidate step, ...
enum class FailureMode { kInvalidModel, kThrow };
FittedParameter FailingStiffness(std::shared_ptr<std::atomic<int>> calls, int first, int last, FailureMode how) {
  FittedParameter p = SupportAxialStiffness(2e9);
  p.apply = [calls, first, last, how](ModelParameters* m, double v) {
    const int call = ++*calls;
    m->tdb.support.axial_stiffness = v;
    if (call < first || call > last) return;
    if (how == FailureMode::kThrow) throw std::runtime_error("rig database offline");
    m->tdb.axial_clearance = -1.0;  // the simulator rejects the model (FindProblem)
  };
  return p;
}

TEST(Failure, FailedSimulationsInsideTheFitShortenTheStep) {
  for (FailureMode how : {FailureMode::kInvalidModel, FailureMode::kThrow}) {
    CalibrationProblem problem = StiffnessProblem();
    auto calls = std::make_shared<std::atomic<int>>(0);
    problem.parameters = {FailingStiffness(calls, 4, 5, how)};  // the first two candidate steps fail
    const CalibrationResult result = Calibrate(problem);
    std::cout << result.BriefReport();
    ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
    EXPECT_EQ(result.failed_simulations, 2);
    EXPECT_NE(result.last_failure.find(how == FailureMode::kThrow ? "rig database offline" : "axial_clearance"),
              std::string::npos)
        << result.last_failure;
    // Ceres rejected the failed steps and went on with a shorter one
    int rejected = 0;
    for (const auto& record : result.history) rejected += record.step_successful ? 0 : 1;
    EXPECT_GE(rejected, 2);
    EXPECT_LT(std::abs(std::log(result.estimates[0].value / 1e9)), 2 * result.estimates[0].log_standard_error);
  }
}

TEST(Failure, AFailedDifferenceFallsBackToOneSide) {
  CalibrationProblem problem = StiffnessProblem();
  auto calls = std::make_shared<std::atomic<int>>(0);
  problem.parameters = {FailingStiffness(calls, 2, 2, FailureMode::kInvalidModel)};  // one side of the first difference
  const CalibrationResult result = Calibrate(problem);
  ASSERT_EQ(result.status, CalibrationStatus::kConverged) << result.BriefReport();
  EXPECT_EQ(result.failed_simulations, 1);
  EXPECT_LT(std::abs(std::log(result.estimates[0].value / 1e9)), 2 * result.estimates[0].log_standard_error);
}

TEST(Failure, AFailureAtTheInitialValuesIsReportedNotFitted) {
  CalibrationProblem problem = StiffnessProblem();
  auto calls = std::make_shared<std::atomic<int>>(0);
  problem.parameters = {FailingStiffness(calls, 1, 1000000, FailureMode::kInvalidModel)};
  const CalibrationResult result = Calibrate(problem);
  EXPECT_EQ(result.status, CalibrationStatus::kSimulationFailure);
  EXPECT_FALSE(result.ok());
  // the message names the drop, the parameter values and the simulator's reason
  EXPECT_NE(result.message.find("drop 0"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("tdb.support.axial_stiffness = 2e+09"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("axial_clearance"), std::string::npos) << result.message;
  EXPECT_NE(result.BriefReport().find("simulation_failure"), std::string::npos);
}

TEST(Failure, InvalidInputIsLocated) {
  CalibrationProblem problem = StiffnessProblem();
  // a channel the rig recorded but the simulator does not produce
  problem.drops[0].channels.push_back({"shaft_strain", {0.0, 0.01}, {0.0, 1.0}});
  problem.time_series.push_back({0, "shaft_strain", 1.0, 0.0, kInfinity, false, false, {}});
  CalibrationResult result = Calibrate(problem);
  EXPECT_EQ(result.status, CalibrationStatus::kInvalidInput);
  EXPECT_NE(result.message.find("'shaft_strain' is not a simulated channel"), std::string::npos) << result.message;

  // a residual on a channel the drop did not record
  problem = StiffnessProblem();
  problem.time_series.push_back({0, "ring_speed", 1.0, 0.0, kInfinity, false, false, {}});
  result = Calibrate(problem);
  EXPECT_EQ(result.status, CalibrationStatus::kInvalidInput);
  EXPECT_NE(result.message.find("time_series[2] 'ring_speed': drop 0 'c_a 0.30 mm' has no measured channel"),
            std::string::npos)
      << result.message;

  // bounds that exclude the initial value
  problem = StiffnessProblem();
  problem.parameters[0].initial = 1e12;
  result = Calibrate(problem);
  EXPECT_EQ(result.status, CalibrationStatus::kInvalidInput);
  EXPECT_NE(result.message.find("parameters[0] 'tdb.support.axial_stiffness': initial value 1e+12 is outside"),
            std::string::npos)
      << result.message;

  // a feature that the measured data do not contain: no impact above a 1 MN threshold
  problem = StiffnessProblem();
  FeatureResidual impact;
  impact.drop = 0;
  impact.kind = FeatureKind::kFirstAxialImpactTime;
  impact.sigma = 1e-4;
  impact.contact_threshold = 1e6;
  problem.features = {impact};
  result = Calibrate(problem);
  EXPECT_EQ(result.status, CalibrationStatus::kInvalidInput);
  EXPECT_NE(result.message.find("features[0] 'first_axial_impact_time': drop 0"), std::string::npos)
      << result.message;
  EXPECT_NE(result.message.find("not found in the measured data"), std::string::npos) << result.message;
}

}  // namespace
}  // namespace tdb::calibration
