// `tdb run` of a robust design (optimize.uncertain) through the executable: bad input refused with its location,
// a small robust run with the nominal optimum judged on the same samples, its replay, and the study hash that
// keeps a changed sample set from replaying.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using tdb_test::Outcome;
using tdb_test::Read;
using tdb_test::Write;
using Json = nlohmann::json;
using ::testing::HasSubstr;

std::string RobustStudy(const std::string& section) { return tdb_test::PaperOptimizeStudy("robust", section); }

const char kSection[] = R"(optimize:
  scenarios:
    - {name: drop_3000rpm, set: {rotor.drop_speed: 3000 rpm}}
  design_variables:
    - {key: tdb.support.radial_stiffness, lower: 3e8 N/m, upper: 2e9 N/m, scale: log}
  objective: {terms: [{metric: peak_radial_force_N, weight: 1}], aggregate: max}
  constraints: [{metric: temperature_rise_K.inner_ring, max: 40}]
  uncertain:
    parameters:
      - {key: contact.friction, lower: 0.1, upper: 0.3}
    samples: 3
    sampling: lhs
    seed: 4
    aggregate: worst
  optimizer: {algorithm: LN_COBYLA, max_evaluations: 6, xtol_rel: 1e-2}
)";

// "FILE:LINE:COL: " of the first line of `text` that contains `needle`, at the column of `at` in it (1-based)
std::string Where(const std::string& file, const std::string& text, const std::string& needle, const std::string& at) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos)
      return file + ":" + std::to_string(n) + ":" + std::to_string(line.find(at) + 1) + ": ";
  return "<" + needle + " not in the study>";
}

class RobustDesignTest : public tdb_test::FolderTest {
 protected:
  Outcome Run(const std::string& yaml, const std::string& output, const std::vector<std::string>& extra = {}) {
    Write(dir_ / "robust.yaml", yaml);
    std::vector<std::string> args = {"run", "robust.yaml", "-o", output, "--no-report", "--set",
                                     "simulation.duration=0.05"};
    args.insert(args.end(), extra.begin(), extra.end());
    return Tdb(args);
  }
};

struct BadCase {
  const char* what;
  const char* from;     // the text of kSection replaced
  const char* to;       // by this
  const char* line_of;  // the refused line contains this
  const char* column;   // the location's column is where this starts in that line
  const char* message;  // "KEY: what is wrong"
};

TEST_F(RobustDesignTest, RefusesBadInputWithItsLocation) {
  const BadCase cases[] = {
      {"bounds in the wrong order", "upper: 0.3}", "upper: 0.05}", "contact.friction", "0.05",
       "optimize.uncertain.parameters[0].upper: must be above lower"},
      {"a normal spread without std", "lower: 0.1, upper: 0.3}", "mean: 0.2}", "contact.friction", "{key",
       "optimize.uncertain.parameters[0]: a normal spread needs both 'mean' and 'std'"},
      {"a spread reaching below what the key allows", "lower: 0.1, upper: 0.3}", "mean: 0.05, std: 0.1}",
       "contact.friction", "{key", "optimize.uncertain.parameters[0]: sample 2 of 3 draws contact.friction = -"},
      {"an uncertain design variable", "{key: contact.friction,", "{key: tdb.support.radial_stiffness,",
       "- {key: tdb.support.radial_stiffness, lower: 0.1", "tdb.support",
       "optimize.uncertain.parameters[0].key: 'tdb.support.radial_stiffness' is design_variables[0]"},
      {"a key a scenario sets", "{key: contact.friction,", "{key: rotor.drop_speed,",
       "- {key: rotor.drop_speed, lower", "rotor.drop_speed",
       "optimize.uncertain.parameters[0].key: scenario 'drop_3000rpm' sets 'rotor.drop_speed'"},
      {"no samples", "samples: 3", "samples: 0", "samples: 0", "0", "optimize.uncertain.samples: expected an integer in [1, 1000]"},
      {"an unknown sampling", "sampling: lhs", "sampling: halton", "sampling: halton", "halton",
       "optimize.uncertain.sampling: must be one of lhs, sobol; got 'halton'"},
      {"an unknown aggregate", "aggregate: worst", "aggregate: median", "aggregate: median", "median",
       "optimize.uncertain.aggregate: must be one of worst, mean, quantile; got 'median'"},
      {"a quantile no aggregate reads", "aggregate: worst", "aggregate: worst\n    quantile: 0.9", "quantile: 0.9",
       "0.9", "optimize.uncertain.quantile: is read only with aggregate: quantile"},
      {"a quantile outside [0, 1]", "aggregate: worst", "aggregate: {objective: quantile}\n    quantile: 1.5",
       "quantile: 1.5", "1.5", "optimize.uncertain.quantile:"},
      {"a misspelt key", "seed: 4", "sead: 4", "sead: 4", "sead", "optimize.uncertain.sead: unknown key"},
      {"a Pareto front over the samples", "  uncertain:\n", "  pareto: {metric: peak_axial_force_N}\n  uncertain:\n",
       "  uncertain:", "uncertain", "optimize.uncertain: a Pareto front over a sample set is not supported"},
  };
  for (const BadCase& c : cases) {
    std::string section = kSection;
    const std::size_t at = section.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.what;
    section.replace(at, std::string(c.from).size(), c.to);
    const std::string yaml = RobustStudy(section);
    const Outcome run = Run(yaml, "out");
    EXPECT_NE(run.status, 0) << c.what;
    EXPECT_THAT(run.err, HasSubstr(Where("robust.yaml", yaml, c.line_of, c.column) + c.message)) << c.what;
    EXPECT_FALSE(fs::exists(dir_ / "out" / "evaluations.csv")) << c.what;  // refused before any drop
  }
}

TEST_F(RobustDesignTest, RunsTheRobustAndTheNominalOptimumOverTheSameSamplesAndReplaysThem) {
  const Outcome run = Run(RobustStudy(kSection), "out");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("robust design over 3 samples"));
  EXPECT_THAT(run.out, HasSubstr("nominal optimum: J = "));

  // the effective study keeps the uncertainty (a rerun from it is the same study)
  EXPECT_THAT(Read(dir_ / "out" / "study.yaml"), HasSubstr("{key: contact.friction, lower: 0.1, upper: 0.3}"));
  const std::string csv = Read(dir_ / "out" / "evaluations.csv");
  for (const char* column : {"drop_3000rpm.peak_radial_force_N [N]", "drop_3000rpm@s1.peak_radial_force_N [N]",
                             "drop_3000rpm@s3.temperature_rise_K.inner_ring [K]"})
    EXPECT_THAT(csv, HasSubstr(column));
  // only the study's scenario has its drops with histories (not every sample case)
  EXPECT_TRUE(fs::exists(dir_ / "out" / "scenarios" / "drop_3000rpm" / "optimum_timeseries.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "scenarios" / "drop_3000rpm@s1"));

  const Json summary = Json::parse(Read(dir_ / "out" / "summary.json"));
  const Json& o = summary["optimize"];
  const Json& r = o["robust"];
  EXPECT_EQ(r["samples"], 3);
  EXPECT_EQ(r["sampling"], "lhs");
  // a Latin hypercube of 3 over 0.1..0.3: one friction in each third
  std::vector<int> thirds;
  for (const Json& v : r["sample_values"]) thirds.push_back(static_cast<int>((v["contact.friction"].get<double>() - 0.1) / (0.2 / 3)));
  std::sort(thirds.begin(), thirds.end());
  EXPECT_EQ(thirds, (std::vector<int>{0, 1, 2}));
  // 1 scenario x (1 nominal + 3 samples) drops per design
  EXPECT_EQ(o["simulations"].get<int>(), 4 * o["simulated"].get<int>());

  ASSERT_TRUE(r["nominal_run"]["computed"].get<bool>()) << r["nominal_run"];
  EXPECT_GT(r["nominal_run"]["evaluations"].get<int>(), 1);
  for (const char* name : {"baseline", "nominal_optimum", "robust_optimum"}) {
    const Json& d = r["designs"][name];
    ASSERT_TRUE(d["ok"].get<bool>()) << name;
    // the objective is the worst sample's (J_k over the samples): exactly the largest of them
    double worst = -1;
    for (const Json& j : d["sample_objectives"]) worst = std::max(worst, j.get<double>());
    EXPECT_NEAR(d["objective"].get<double>(), worst, 1e-12 * worst) << name;
    // the spread of the objective's metric: ordered, the max the worst sample's force x its reference
    const Json& spread = d["metrics"]["peak_radial_force_N"]["scenarios"]["drop_3000rpm"];
    EXPECT_LE(spread["min"].get<double>(), spread["median"].get<double>()) << name;
    EXPECT_LE(spread["median"].get<double>(), spread["quantile"].get<double>()) << name;
    EXPECT_LE(spread["quantile"].get<double>(), spread["max"].get<double>()) << name;
    EXPECT_NEAR(spread["max"].get<double>(), worst * o["objective"]["references"][0].get<double>(),
                1e-9 * spread["max"].get<double>())
        << name;
  }
  // the robust optimum is the best feasible design of the robust run: never worse over the samples than the
  // nominal optimum judged on the same samples, when that one is feasible
  const Json& nominal = r["designs"]["nominal_optimum"];
  if (nominal["feasible"].get<bool>()) {
    EXPECT_LE(o["optimum"]["objective"].get<double>(), nominal["objective"].get<double>() * (1 + 1e-12));
  }
  // the nominal cases are the nominal run's drops: its objective at its optimum is the nominal optimum's nominal
  // force over the baseline's (the nominal run's reference)
  auto nominal_force = [&](const char* design) {
    return r["designs"][design]["metrics"]["peak_radial_force_N"]["scenarios"]["drop_3000rpm"]["nominal"].get<double>();
  };
  EXPECT_NEAR(r["nominal_run"]["objective_nominal"].get<double>(),
              nominal_force("nominal_optimum") / nominal_force("baseline"), 1e-12);

  // the report's robust section: both optima over the samples, one plot per objective and constraint metric
  const Outcome report = Tdb({"report", "out"});
  ASSERT_EQ(report.status, 0) << report.err;
  const std::string html = Read(dir_ / "out" / "report.html");
  EXPECT_THAT(html, HasSubstr("<h2>Robust design: the nominal and the robust optimum over the samples</h2>"));
  EXPECT_THAT(html, HasSubstr("<tr><td>nominal optimum</td>"));
  EXPECT_THAT(html, HasSubstr("<tr><td>robust optimum</td>"));
  for (const char* title : {"peak_radial_force_N over the samples", "temperature_rise_K.inner_ring over the samples"})
    EXPECT_THAT(html, HasSubstr(title));

  // a rerun replays every design (the nominal run's too, where the robust run had them) and gives the same
  const Outcome again = Run(RobustStudy(kSection), "out");
  ASSERT_EQ(again.status, 0) << again.err;
  const Json replay = Json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(replay["optimize"]["simulated"], 0);
  EXPECT_EQ(replay["optimize"]["robust"]["nominal_run"]["optimum_simulated_over_samples"], 0);
  EXPECT_EQ(replay["optimize"]["optimum"]["objective"], o["optimum"]["objective"]);
  EXPECT_EQ(replay["optimize"]["robust"]["designs"]["nominal_optimum"]["objective"], nominal["objective"]);

  // another seed is another sample set: another study, not replayed
  std::string reseeded = kSection;
  reseeded.replace(reseeded.find("seed: 4"), 7, "seed: 5");
  const Outcome changed = Run(RobustStudy(reseeded), "out");
  EXPECT_NE(changed.status, 0);
  EXPECT_THAT(changed.err, HasSubstr("written by a different study"));
}

}  // namespace
