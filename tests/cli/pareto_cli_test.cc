// `tdb run` of an optimize study with `pareto:` (optim/pareto.h) through the executable: the front of
// studies/pareto_force_excursion.yaml on short drops, checked for what a front is (feasible points none of which
// dominates another, each epsilon solve within its bound, the knee on the front and the run's optimum), the files
// it writes (pareto.csv with units, a runnable study per point) and the located refusals of a bad section.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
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
using ::testing::MatchesRegex;

// the study with a 4-point front and a small budget per solve
std::string ShortFront(const std::string& pareto_line) {
  std::string text = Read(TDB_SOURCE_DIR "/studies/pareto_force_excursion.yaml");
  text = std::regex_replace(text, std::regex("  pareto: \\{[^\n]*"), pareto_line);
  return std::regex_replace(text, std::regex("max_evaluations: 150, max_time: 90 s"),
                            "max_evaluations: 25, max_time: 60 s");
}

class ParetoCliTest : public tdb_test::FolderTest {
 protected:
  Outcome Run(const std::string& yaml) {
    Write(dir_ / "front.yaml", yaml);
    return Tdb({"run", "front.yaml", "-o", "out", "--no-report", "--set", "simulation.duration=0.3 s"});
  }
};

TEST_F(ParetoCliTest, AFrontOfFeasibleUndominatedPointsWithTheKneeAsTheOptimum) {
  const Outcome run = Run(ShortFront("  pareto: {metric: peak_excursion_m, aggregate: max, points: 4}"));
  ASSERT_EQ(run.status, 0) << run.err;
  const Json summary = Json::parse(Read(dir_ / "out" / "summary.json"));
  const Json& pareto = summary["optimize"]["pareto"];
  ASSERT_EQ(pareto["points"].size(), 4u);
  EXPECT_EQ(pareto["second_metric"], "peak_excursion_m");
  EXPECT_EQ(pareto["points"][0]["kind"], "first_anchor");
  EXPECT_EQ(pareto["points"][1]["kind"], "second_anchor");

  // the anchors: the second anchor has the least excursion of all solves, the first the least force among the
  // points whose solves did not restrict the excursion (the second anchor's force is at least the first's)
  const Json& a = pareto["points"][0];
  const Json& b = pareto["points"][1];
  for (const Json& p : pareto["points"]) EXPECT_GE(p["second"].get<double>(), b["second"].get<double>() * (1 - 1e-9));
  EXPECT_GE(b["first"].get<double>(), a["first"].get<double>());
  ASSERT_LT(b["second"].get<double>(), a["second"].get<double>()) << "this case has a trade-off";

  std::vector<const Json*> front;
  for (const Json& p : pareto["points"]) {
    if (p["kind"] == "epsilon" && p["feasible"].get<bool>()) {
      // each epsilon solve meets its bound (to the feasibility tolerance on the bound normalized by the front's
      // extent) and its bound lies between the anchors
      const double extent = a["second"].get<double>() - b["second"].get<double>();
      EXPECT_LE(p["second"].get<double>(), p["epsilon"].get<double>() + 1e-5 * extent);
      EXPECT_LT(p["epsilon"].get<double>(), a["second"].get<double>());
      EXPECT_GT(p["epsilon"].get<double>(), b["second"].get<double>());
    }
    if (p["on_front"].get<bool>()) {
      EXPECT_TRUE(p["feasible"].get<bool>());
      front.push_back(&p);
    }
  }
  ASSERT_GE(front.size(), 3u);
  for (const Json* p : front)
    for (const Json* q : front) {
      if (p == q) continue;
      const bool dominates = (*q)["objective"].get<double>() <= (*p)["objective"].get<double>() &&
                             (*q)["second"].get<double>() <= (*p)["second"].get<double>() &&
                             ((*q)["objective"].get<double>() < (*p)["objective"].get<double>() ||
                              (*q)["second"].get<double>() < (*p)["second"].get<double>());
      EXPECT_FALSE(dominates) << "point " << (*q)["index"] << " dominates point " << (*p)["index"];
    }

  // the knee is on the front and is the run's optimum
  ASSERT_TRUE(pareto["knee"].is_number());
  const Json& knee = pareto["points"][pareto["knee"].get<std::size_t>()];
  EXPECT_TRUE(knee["on_front"].get<bool>());
  for (const auto& [key, value] : knee["x"].items())
    EXPECT_DOUBLE_EQ(summary["optimize"]["optimum"]["x"][key].get<double>(), value.get<double>()) << key;
  EXPECT_NEAR(summary["optimize"]["optimum"]["objective"].get<double>(), knee["objective"].get<double>(), 1e-12);

  // pareto.csv: a header with units and a row per solve; a study per point on the front, which tdb accepts
  const std::string csv = Read(dir_ / "out" / "pareto.csv");
  EXPECT_THAT(csv, HasSubstr("peak_radial_force_N [N]"));
  EXPECT_THAT(csv, HasSubstr("peak_excursion_m [m]"));
  EXPECT_THAT(csv, HasSubstr("tdb.support.radial_stiffness [N/m]"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  for (const Json* p : front) {
    const fs::path point = dir_ / "out" / "pareto" / ("point_" + std::to_string((*p)["index"].get<int>()) + ".yaml");
    ASSERT_TRUE(fs::is_regular_file(point)) << point;
    const Outcome check = Tdb({"check", point.string()});
    EXPECT_EQ(check.status, 0) << check.err;
  }
  // the terminal lists the front in engineering units
  EXPECT_THAT(run.err + run.out, HasSubstr("Pareto front of peak_radial_force_N against peak_excursion_m"));
  EXPECT_THAT(run.err + run.out, HasSubstr("<- knee"));
}

TEST_F(ParetoCliTest, ABadParetoSectionIsRefusedWhereItIsWritten) {
  Outcome run = Run(ShortFront("  pareto: {metric: peak_excursion, points: 4}"));
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, MatchesRegex("(.|\n)*front.yaml:[0-9]+:[0-9]+: optimize.pareto.metric(.|\n)*"));
  EXPECT_THAT(run.err, HasSubstr("peak_excursion"));
  run = Run(ShortFront("  pareto: {metric: peak_excursion_m, points: 2}"));
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("points"));
  run = Run(ShortFront("  pareto: {metric: peak_radial_force_N}"));
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("already the objective"));
  run = Run(ShortFront("  pareto: {metric: whirl_state}"));
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr("not a continuous quantity"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "pareto.csv"));
}

}  // namespace
