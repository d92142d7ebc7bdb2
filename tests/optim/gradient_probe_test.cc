// The forward sensitivities of a drop (core/sensitivity_probe.h) against central differences of Simulate where
// the drop is smooth: its first 50 ms (the axial impacts and the first radial contacts, 8 events) at a tight
// tolerance (rtol 1e-8), where the central differences of the KS force agree to 1e-4 between steps of 1e-3 and
// 1e-5 of the box. With the
// paper's Hunt-Crossley law the vector field is continuous at every event (F = K delta^n (1 + a delta') is 0 at
// delta = 0) and the jump conditions change nothing; with the linear law F = K delta + c delta' the force jumps
// by c delta' at an onset, and without the jump of Hiskens and Pai the sensitivity is off by percents.
#include "optim/gradient_probe.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/parameters.h"
#include "core/simulation.h"

namespace tdb::optim {
namespace {

// The paper's drop at 3000 r/min over its first 50 ms, with the clearance and the friction as design variables
// (the default study's boxes).
DesignProblem FirstImpacts(ContactLaw law) {
  DesignProblem problem;
  problem.base_model.rotor.drop_speed = 3000 * kRpm;
  problem.base_model.contact.law = law;
  if (law == ContactLaw::kLinear) {
    // an over-damped linear contact: c delta' ~ 4 kN at the radial onset
    problem.base_model.contact.radial.damping = 2e5;
    problem.base_model.contact.axial.stiffness = 2e10;
    problem.base_model.contact.axial.damping = 2e5;
  }
  problem.simulation.duration = 0.05;
  problem.simulation.relative_tolerance = 1e-8;
  DesignVariable clearance;
  clearance.name = "tdb.radial_clearance";
  clearance.set = [](ModelParameters& m, double v) { m.tdb.radial_clearance = v; };
  clearance.lower = 0.15e-3, clearance.upper = 0.5e-3, clearance.initial = 0.3e-3;
  DesignVariable friction;
  friction.name = "contact.friction";
  friction.set = [](ModelParameters& m, double v) { m.contact.friction = v; };
  friction.lower = 0.05, friction.upper = 0.3, friction.initial = 0.15;
  problem.variables = {clearance, friction};
  problem.scenarios = {Scenario{"3000rpm", {}}};
  return problem;
}

std::vector<double> Initial(const DesignProblem& problem) {
  std::vector<double> x;
  for (const DesignVariable& v : problem.variables) x.push_back(ToScaled(v, v.initial));
  return x;
}

// d/dx_j of the KS radial force and the inner ring's temperature rise by central differences (`step` of the box)
struct Reference {
  std::vector<double> ks_radial, temperature;
  double ks_radial_value = 0;
};
Reference CentralReference(const DesignProblem& problem, double step) {
  const CentralDifferenceStudy study = MeasureCentralDifferences(problem, Initial(problem), {step}, 2);
  Reference r;
  for (const CentralDifference& row : study.rows) {
    r.ks_radial.push_back(row.derivative[0]);
    r.temperature.push_back(row.derivative[2]);
  }
  r.ks_radial_value = study.center[0][0];
  return r;
}

double RelativeError(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

TEST(GradientProbe, SensitivitiesOfTheFirstImpactsAgreeWithCentralDifferences) {
  const DesignProblem problem = FirstImpacts(ContactLaw::kHuntCrossley);
  // a step of 1e-3: the temperature's differences are noisier than the force's
  const Reference reference = CentralReference(problem, 1e-3);
  const std::vector<SensitivityGradient> gradients =
      MeasureSensitivityGradients(problem, Initial(problem), SensitivityProbeOptions{});
  ASSERT_EQ(gradients.size(), 1u);
  const DropSensitivities& s = gradients[0].sensitivities;
  ASSERT_TRUE(s.ok()) << s.message;
  // the same drop as Simulate's (the probe's steps differ: its error test includes the sensitivities)
  EXPECT_LT(RelativeError(s.ks_radial_force_N, reference.ks_radial_value), 1e-5);
  EXPECT_GE(s.events, 4);  // axial impacts and radial contacts: a hybrid trajectory, not one smooth arc
  for (std::size_t j = 0; j < 2; ++j) {
    // measured: 1.3e-4 (clearance) and 1.2e-4 (friction) on the KS force; the temperature's central differences
    // scatter by +-2e-3 between steps of 1e-2 and 1e-4 at this tolerance (a rise of 0.65 K), the sensitivity sits
    // inside that scatter (2.3e-3 and 8e-4 from the step of 1e-3)
    EXPECT_LT(RelativeError(s.ks_radial_gradient[j], reference.ks_radial[j]), 3e-4) << problem.variables[j].name;
    EXPECT_LT(RelativeError(s.temperature_rise_gradient[j][kNodeInnerRing], reference.temperature[j]), 5e-3)
        << problem.variables[j].name;
  }
  // Hunt-Crossley's force is continuous at the events: the jumps are at the size of the one-sided limits' offset
  EXPECT_LT(s.largest_jump, 1e-3);
}

TEST(GradientProbe, JumpConditionsWhereTheContactForceJumpsAtOnset) {
  const DesignProblem problem = FirstImpacts(ContactLaw::kLinear);
  // a step of 3e-4: the onset time moves by 5 us (the over-damped contact's transient is m/c = 6 us)
  const Reference reference = CentralReference(problem, 3e-4);
  SensitivityProbeOptions with_jumps, without_jumps;
  without_jumps.jump_conditions = false;
  const DropSensitivities s = MeasureSensitivityGradients(problem, Initial(problem), with_jumps)[0].sensitivities;
  const DropSensitivities ignored = MeasureSensitivityGradients(problem, Initial(problem), without_jumps)[0].sensitivities;
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_TRUE(ignored.ok()) << ignored.message;
  // the onset's jump is of the size of the sensitivity itself
  EXPECT_GT(s.largest_jump, 0.1);
  // measured: 1.2e-4 (clearance), 1.4e-4 (friction) with the jumps; 3.3 % and 2.2 % without
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_LT(RelativeError(s.ks_radial_gradient[j], reference.ks_radial[j]), 3e-4) << problem.variables[j].name;
    EXPECT_GT(RelativeError(ignored.ks_radial_gradient[j], reference.ks_radial[j]), 1e-2) << problem.variables[j].name;
  }
}

TEST(GradientProbe, RefusesWhatItCannotDifferentiate) {
  ModelParameters model;
  ParameterPerturbation friction{"contact.friction", model, model, 1e-6};
  friction.plus.contact.friction += 1e-6;
  friction.minus.contact.friction -= 1e-6;
  SimulationOptions options;
  // a drop Simulate integrates by the multiscale scheme (docs/MODEL.md §14.3) is not the probe's full integration
  options.duration = 3.0;
  const DropSensitivities long_drop = SimulateSensitivities(model, {friction}, options);
  EXPECT_EQ(long_drop.status, SimulationStatus::kInvalidInput);
  EXPECT_NE(long_drop.message.find("multiscale"), std::string::npos) << long_drop.message;
  options.duration = 0.01;
  EXPECT_EQ(SimulateSensitivities(model, {}, options).status, SimulationStatus::kInvalidInput);
  friction.step = 0;
  const DropSensitivities no_step = SimulateSensitivities(model, {friction}, options);
  EXPECT_EQ(no_step.status, SimulationStatus::kInvalidInput);
  EXPECT_NE(no_step.message.find("contact.friction"), std::string::npos) << no_step.message;
}

}  // namespace
}  // namespace tdb::optim
