// Do the reported 95 % intervals mean 95 %? Twenty synthetic drops from the same true model, differing only in
// their sensor noise (seeded), each fitted from the same start: the interval each fit reports (the profile
// likelihood's, the one console, summary and report give) must cover the true stiffnesses in at least 18 of
// the 20 (the 90 %; with a true 95 % coverage, 17 or fewer happen with probability 1.6 %).
//
// And the case the issue was filed on: at a low impact speed (kappa v ~ 0.008, restitution ~ 0.99) the axial
// kappa is barely seen; it must be reported "not identifiable from these data" with the range the data allow,
// not a tight standard error.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include <gtest/gtest.h>

#include "calibration_test_support.h"

namespace tdb::calibration {
namespace {

using namespace testing;

FittedParameter ContactAxialStiffness(double initial) {
  return MakeParameter("contact.axial.stiffness", "N/m^1.5",
                       [](ModelParameters* m, double v) { m->contact.axial.stiffness = v; }, initial, 1e10, 1e14, true);
}

FittedParameter AxialKappa(double initial) {
  return MakeParameter("contact.axial.kappa", "s/m", [](ModelParameters* m, double v) { m->contact.axial.kappa = v; },
                       initial, 0.0, 2.0, false);
}

bool Covers(const ParameterProfile& profile, double truth) {
  return profile.lower <= truth && truth <= profile.upper;
}

// About 6 minutes on the shared 2-core machine (20 fits with profiles, ~18 s each): behind TDB_LONG_TESTS.
TEST(Coverage, ProfileIntervalsOfTheStiffnessesCoverTheTruthInAtLeast18Of20NoiseRealizations) {
  if (!std::getenv("TDB_LONG_TESTS")) GTEST_SKIP() << "set TDB_LONG_TESTS=1 to run (about 6 min)";
  const ModelParameters truth;
  const int realizations = 20;
  int support_covered = 0, contact_covered = 0, kappa_covered = 0, support_cov_covered = 0;
  for (int seed = 0; seed < realizations; ++seed) {
    CalibrationProblem problem;
    problem.drops = {SyntheticAxialDrop(0.3e-3, 1000 + seed, 0.03)};
    AddAxialResiduals(&problem);
    // a start off the truth on every parameter, as an engineer's guess would be
    problem.parameters = {Kappa(0.15), SupportAxialStiffness(2e9), ContactAxialStiffness(1e12)};
    CalibrationOptions options;
    options.profile_points = 4;
    const CalibrationResult result = Calibrate(problem, options);
    ASSERT_TRUE(result.ok()) << "seed " << seed << "\n" << result.BriefReport();
    ASSERT_TRUE(result.profile.computed);
    const auto& profiles = result.profile.parameters;
    const bool kappa = Covers(profiles[0], truth.contact.kappa);
    const bool support = Covers(profiles[1], truth.tdb.support.axial_stiffness);
    const bool contact = Covers(profiles[2], truth.contact.axial.stiffness);
    kappa_covered += kappa;
    support_covered += support;
    contact_covered += contact;
    support_cov_covered += profiles[1].covariance_lower <= truth.tdb.support.axial_stiffness &&
                           truth.tdb.support.axial_stiffness <= profiles[1].covariance_upper;
    std::cout << "seed " << seed << ": kappa " << profiles[0].lower << " .. " << profiles[0].upper
              << (kappa ? "" : " MISS") << "; support " << profiles[1].lower << " .. " << profiles[1].upper
              << (support ? "" : " MISS") << "; contact " << profiles[2].lower << " .. " << profiles[2].upper
              << (contact ? "" : " MISS") << "  (" << result.wall_time_s << " s, " << result.simulations
              << " + " << result.profile.simulations << " simulations)\n";
  }
  std::cout << "covered: kappa " << kappa_covered << ", support stiffness " << support_covered
            << " (covariance interval " << support_cov_covered << "), contact stiffness " << contact_covered
            << " of " << realizations << "\n";
  EXPECT_GE(support_covered, 18);
  EXPECT_GE(contact_covered, 18);
  EXPECT_GE(kappa_covered, 18);
}

// The paper's 0.3 mm of axial clearance: the rotor lands at sqrt(2 g c_a) = 0.077 m/s, kappa v = 0.0077 at the
// truth (restitution ~0.99, as in the case), recorded by a rig's ordinary sensors (z to 5 um, the load
// cell to 2 kN, ~1.5 % of the first impact) over the first 20 ms (the first impact and two bounces).
constexpr double kRigSigmaZ = 5e-6;       // [m]
constexpr double kRigSigmaForce = 2e3;    // [N]
MeasuredDrop LowImpactDrop(std::uint32_t seed, double clearance = 0.3e-3, double sigma_force = kRigSigmaForce) {
  ModelParameters truth;
  truth.tdb.axial_clearance = clearance;
  SyntheticDropOptions synthetic;
  synthetic.sample_rate = kSampleRate;
  synthetic.channels = {{"z", kRigSigmaZ, 0.0}, {"axial_force", sigma_force, 0.0}};
  synthetic.seed = seed;
  SyntheticDropResult generated = GenerateSyntheticDrop(truth, DropOptions(0.02), synthetic);
  if (!generated.ok) throw std::runtime_error("synthetic drop: " + generated.message);
  MeasuredDrop drop = std::move(generated.drop);
  drop.name = "c_a " + std::to_string(clearance * 1e3).substr(0, 3) + " mm";
  drop.scenario = [clearance](ModelParameters* m) { m->tdb.axial_clearance = clearance; };
  return drop;
}

TEST(LowImpactSpeed, AxialKappaIsReportedNotIdentifiableWithTheRangeTheDataAllow) {
  CalibrationProblem problem;
  problem.drops = {LowImpactDrop(77)};
  TimeSeriesResidual z;
  z.channel = "z";
  z.sigma = kRigSigmaZ;
  TimeSeriesResidual force;
  force.channel = "axial_force";
  force.sigma = kRigSigmaForce;
  problem.time_series = {z, force};
  problem.parameters = {AxialKappa(0.3), SupportAxialStiffness(2e9), ContactAxialStiffness(1e12)};
  CalibrationOptions options;
  options.profile_points = 4;
  const CalibrationResult result = Calibrate(problem, options);
  std::cout << result.BriefReport() << result.profile.BriefReport();
  ASSERT_TRUE(result.ok()) << result.BriefReport();
  ASSERT_TRUE(result.profile.computed);
  const ParameterProfile& kappa = result.profile.parameters[0];
  EXPECT_FALSE(kappa.identifiable);
  EXPECT_NE(kappa.kind, ProfileIntervalKind::kTwoSided);
  EXPECT_FALSE(result.estimates[0].identifiable);
  EXPECT_FALSE(result.identifiable);
  // the range the data allow holds the truth and reaches (at least) one of the fit's bounds
  const double true_kappa = 0.1;
  EXPECT_LE(kappa.lower, true_kappa);
  EXPECT_GE(kappa.upper, true_kappa);
  EXPECT_TRUE(!kappa.lower_crossed || !kappa.upper_crossed);
  // and the words the console prints
  EXPECT_NE(result.profile.BriefReport().find("not identifiable from these data"), std::string::npos);
  // the stiffnesses stay identified: the bounce period and the peak force see them at any impact speed
  EXPECT_TRUE(result.profile.parameters[1].identifiable);
  EXPECT_TRUE(result.profile.parameters[2].identifiable);
  const ModelParameters truth;
  EXPECT_TRUE(Covers(result.profile.parameters[1], truth.tdb.support.axial_stiffness));
  EXPECT_TRUE(Covers(result.profile.parameters[2], truth.contact.axial.stiffness));
  std::cout << "kappa: range the data allow " << kappa.lower << " .. " << kappa.upper << " s/m ("
            << ProfileIntervalKindName(kappa.kind) << "), " << result.wall_time_s << " s\n";
}

// At 0.1 mm and a 1 kN load cell the fit from this start stops in a shallower minimum (support 9.46e8 N/m,
// contact 6.3e12 N/m^1.5: the truth is 1e9 and 2.5e12), and the contact stiffness's profile walks down to a cost
// far below it (delta chi^2 -33). Calibrate must restart from there and end at the lower minimum, whose intervals
// then hold the truth.
TEST(LowImpactSpeed, AProfileThatFindsALowerMinimumRestartsTheFit) {
  CalibrationProblem problem;
  problem.drops = {LowImpactDrop(77, 0.1e-3, 1e3)};
  TimeSeriesResidual z;
  z.channel = "z";
  z.sigma = kRigSigmaZ;
  TimeSeriesResidual force;
  force.channel = "axial_force";
  force.sigma = 1e3;
  problem.time_series = {z, force};
  problem.parameters = {AxialKappa(0.3), SupportAxialStiffness(2e9), ContactAxialStiffness(1e12)};
  CalibrationOptions options;
  options.profile_points = 4;
  const CalibrationResult result = Calibrate(problem, options);
  std::cout << result.BriefReport();
  ASSERT_TRUE(result.ok()) << result.BriefReport();
  const bool restarted = std::any_of(result.notes.begin(), result.notes.end(), [](const std::string& note) {
    return note.find("the fit was restarted from there") != std::string::npos;
  });
  EXPECT_TRUE(restarted);
  EXPECT_FALSE(result.profile.found_lower_minimum);
  // the lower minimum is the truth's: a noise-level cost (N/2 = 201; the first fit's was 232) and the stiffnesses
  // near the true ones (the first fit's were 5.4 % and a factor 2.5 off; one seed, so no coverage is asserted)
  EXPECT_NEAR(result.final_cost / (0.5 * result.residual_count), 1.0, 0.1);
  const ModelParameters truth;
  EXPECT_LT(std::abs(std::log(result.estimates[1].value / truth.tdb.support.axial_stiffness)), 0.02);
  EXPECT_LT(std::abs(std::log(result.estimates[2].value / truth.contact.axial.stiffness)), 0.1);
  // what the user started from stays the result's initial point
  EXPECT_DOUBLE_EQ(result.estimates[1].initial, 2e9);
}

}  // namespace
}  // namespace tdb::calibration
