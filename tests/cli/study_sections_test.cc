// Every section of a study read by the one YAML reader (cli/yaml_reader.h): a misspelt key anywhere (model
// sections, sweep, optimize, calibrate and the items of their lists) gets a located "did you mean"; --set reaches
// the items of lists in every section, and `tdb check` prints the value it set; a --set key that names nothing
// gets a located error.
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/study_loader.h"
#include "tests/cli/cli_test_support.h"
#include "tests/cli/study_text_support.h"

namespace tdb::cli {
namespace {

using tdb_test::ErrorOf;

using tdb_test::Outcome;
using tdb_test::Write;
using ::testing::HasSubstr;


// `text` with its first `from` replaced by `to` (which must be there)
std::string With(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const char kSweep[] =
    "study: {kind: sweep}\n"
    "sweep:\n"
    "  parameters:\n"
    "    - {key: rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, count: 15}\n"
    "    - key: tdb.radial_clearance\n"
    "      values: [0.2 mm, 0.3 mm]\n"
    "  limit_speed_tolerance: 25 rpm\n";

const char kOptimize[] =
    "study: {kind: optimize}\n"
    "optimize:\n"
    "  scenarios:\n"
    "    - {name: slow, set: {rotor.drop_speed: 3000 rpm}}\n"
    "  design_variables:\n"
    "    - {key: tdb.radial_clearance, lower: 0.2 mm, upper: 0.4 mm}\n"
    "    - {key: tdb.support.radial_stiffness, lower: 3e8 N/m, upper: 2e9 N/m, scale: log}\n"
    "  objective: {terms: [{metric: peak_radial_force_N, weight: 1}], aggregate: max}\n"
    "  constraints: [{metric: temperature_rise_K.inner_ring, max: 60}]\n"
    "  optimizer: {algorithm: LN_COBYLA, max_evaluations: 10}\n";

// its recording (drop.csv) is read after every key is checked: the key errors need none
const char kCalibrate[] =
    "study: {kind: calibrate}\n"
    "calibrate:\n"
    "  drops:\n"
    "    - file: drop.csv\n"
    "      columns:\n"
    "        t: {column: time, unit: s}\n"
    "        z: {column: z, unit: m}\n"
    "  parameters:\n"
    "    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.2 s/m}\n"
    "  time_series:\n"
    "    - {channel: z, sigma: 1 um}\n"
    "  features:\n"
    "    - {kind: first_axial_impact_time, sigma: 0.05 ms}\n"
    "  loss: {kind: none}\n"
    "  max_iterations: 5\n";

const char kDropCsv[] = "time,z\n0,0\n0.001,-1e-6\n0.002,-2e-6\n";

struct Misspelt {
  std::string yaml;
  std::string message;
};

void ExpectEach(const std::vector<Misspelt>& cases) {
  for (const Misspelt& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_EQ(ErrorOf(c.yaml), c.message);
  }
}

// ---- a misspelt key, located, with "did you mean"

TEST(DidYouMean, ModelSections) {
  ExpectEach({
      {"rotor:\n  dorp_speed: 3000 rpm\n", "s.yaml:2:3: rotor.dorp_speed: unknown key; did you mean 'rotor.drop_speed'?"},
      {"tdb:\n  support:\n    axial_stifness: 1e9\n",
       "s.yaml:3:5: tdb.support.axial_stifness: unknown key; did you mean 'tdb.support.axial_stiffness'?"},
      {"materials:\n  ring:\n    densty: 7800\n",
       "s.yaml:3:5: materials.ring.densty: unknown key; did you mean 'materials.ring.density'?"},
      {"thermal: {ambient_temprature: 20 degC}\n",
       "s.yaml:1:11: thermal.ambient_temprature: unknown key; did you mean 'thermal.ambient_temperature'?"},
      {"simulation.duraton: 1 s\n", "s.yaml:1:1: simulation.duraton: unknown key; did you mean 'simulation.duration'?"},
      {"optimze: {}\n", "s.yaml:1:1: optimze: unknown key; did you mean 'optimize'?"},
  });
}

TEST(DidYouMean, Sweep) {
  ExpectEach({
      {With(kSweep, "  limit_speed_tolerance", "  limit_speed_tolerence"),
       "s.yaml:7:3: sweep.limit_speed_tolerence: unknown key; did you mean 'sweep.limit_speed_tolerance'?"},
      {With(kSweep, "count: 15", "cuont: 15"),
       "s.yaml:4:61: sweep.parameters[0].cuont: unknown key; did you mean 'sweep.parameters[0].count'?"},
      {With(kSweep, "      values:", "      valuse:"),
       "s.yaml:6:7: sweep.parameters[1].valuse: unknown key; did you mean 'sweep.parameters[1].values'?"},
      {With(kSweep, "key: tdb.radial_clearance", "key: tdb.radial_clearence"),
       "s.yaml:5:12: sweep.parameters[1].key: unknown model key 'tdb.radial_clearence'; did you mean "
       "'tdb.radial_clearance'?"},
  });
}

TEST(DidYouMean, Optimize) {
  ExpectEach({
      {With(kOptimize, "  design_variables:", "  design_variable:"),
       "s.yaml:5:3: optimize.design_variable: unknown key; did you mean 'optimize.design_variables'?"},
      {With(kOptimize, "{name: slow", "{nmae: slow"),
       "s.yaml:4:8: optimize.scenarios[0].nmae: unknown key; did you mean 'optimize.scenarios[0].name'?"},
      {With(kOptimize, "{rotor.drop_speed: 3000 rpm}", "{rotor.drop_sped: 3000 rpm}"),
       "s.yaml:4:26: optimize.scenarios[0].set.rotor.drop_sped: unknown model key 'rotor.drop_sped'; did you mean "
       "'rotor.drop_speed'?"},
      {With(kOptimize, "upper: 0.4 mm", "uper: 0.4 mm"),
       "s.yaml:6:50: optimize.design_variables[0].uper: unknown key; did you mean "
       "'optimize.design_variables[0].upper'?"},
      {With(kOptimize, "scale: log", "sacle: log"),
       "s.yaml:7:75: optimize.design_variables[1].sacle: unknown key; did you mean "
       "'optimize.design_variables[1].scale'?"},
      {With(kOptimize, "scale: log", "scale: logg"),
       "s.yaml:7:82: optimize.design_variables[1].scale: must be one of linear, log; got 'logg'; did you mean "
       "'log'?"},
      {With(kOptimize, "aggregate: max}", "agregate: max}"),
       "s.yaml:8:66: optimize.objective.agregate: unknown key; did you mean 'optimize.objective.aggregate'?"},
      {With(kOptimize, "weight: 1", "wieght: 1"),
       "s.yaml:8:53: optimize.objective.terms[0].wieght: unknown key; did you mean "
       "'optimize.objective.terms[0].weight'?"},
      {With(kOptimize, "[{metric: temperature", "[{metirc: temperature"),
       "s.yaml:9:18: optimize.constraints[0].metirc: unknown key; did you mean 'optimize.constraints[0].metric'?"},
      {With(kOptimize, "max_evaluations: 10", "max_evaluation: 10"),
       "s.yaml:10:37: optimize.optimizer.max_evaluation: unknown key; did you mean "
       "'optimize.optimizer.max_evaluations'?"},
      {With(kOptimize, "LN_COBYLA", "LN_COBYL"),
       "s.yaml:10:26: optimize.optimizer.algorithm: must be one of LN_COBYLA, LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD, "
       "GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_MLSL_LDS, AUGLAG, IPOPT; got 'LN_COBYL'; did you mean 'LN_COBYLA'?"},
  });
}

TEST(DidYouMean, Calibrate) {
  ExpectEach({
      {With(kCalibrate, "  max_iterations", "  max_iteration"),
       "s.yaml:15:3: calibrate.max_iteration: unknown key; did you mean 'calibrate.max_iterations'?"},
      {With(kCalibrate, "      columns:", "      colums:"),
       "s.yaml:5:7: calibrate.drops[0].colums: unknown key; did you mean 'calibrate.drops[0].columns'?"},
      {With(kCalibrate, "{column: z,", "{colum: z,"),
       "s.yaml:7:13: calibrate.drops[0].columns.z.colum: unknown key; did you mean "
       "'calibrate.drops[0].columns.z.column'?"},
      {With(kCalibrate, "        z: {", "        zz: {"),
       "s.yaml:7:9: calibrate.drops[0].columns.zz: unknown channel; did you mean 'z'? the simulated channels are t, "
       "x, y, z, rotor_speed, ring_speed, whirl_speed, radial_force, axial_force, orbit_radius, T_<node>"},
      {With(kCalibrate, "initial: 0.2 s/m", "intial: 0.2 s/m"),
       "s.yaml:9:59: calibrate.parameters[0].intial: unknown key; did you mean 'calibrate.parameters[0].initial'?"},
      {With(kCalibrate, "{key: contact.kappa", "{key: contact.kapa"),
       "s.yaml:9:13: calibrate.parameters[0].key: unknown model key 'contact.kapa'; did you mean 'contact.kappa'?"},
      {With(kCalibrate, "sigma: 1 um", "sigam: 1 um"),
       "s.yaml:11:20: calibrate.time_series[0].sigam: unknown key; did you mean 'calibrate.time_series[0].sigma'?"},
      {With(kCalibrate, "sigma: 0.05 ms", "sigm: 0.05 ms"),
       "s.yaml:13:39: calibrate.features[0].sigm: unknown key; did you mean 'calibrate.features[0].sigma'?"},
      {With(kCalibrate, "kind: first_axial_impact_time", "kind: first_axial_impact_tme"),
       "s.yaml:13:14: calibrate.features[0].kind: must be one of first_axial_impact_time, peak_axial_force, "
       "bounce_times, ring_spinup_time, settled_whirl_speed, settled_orbit_radius; got 'first_axial_impact_tme'; "
       "did you mean 'first_axial_impact_time'?"},
      {With(kCalibrate, "{kind: none}", "{knd: none}"),
       "s.yaml:14:10: calibrate.loss.knd: unknown key; did you mean 'calibrate.loss.kind'?"},
      {With(kCalibrate, "{kind: none}", "{kind: huberr}"),
       "s.yaml:14:16: calibrate.loss.kind: must be one of none, huber, cauchy; got 'huberr'; did you mean 'huber'?"},
  });
}

TEST(DidYouMean, ANameFarFromEveryKeyListsTheKeys) {
  EXPECT_EQ(ErrorOf(With(kOptimize, "max_evaluations: 10", "budget: 10")),
            "s.yaml:10:37: optimize.optimizer.budget: unknown key; the keys of 'optimize.optimizer' are: algorithm, "
            "local_algorithm, max_evaluations, max_time, xtol_rel, ftol_rel, initial_step, feasibility_tolerance");
  EXPECT_EQ(ErrorOf(With(kCalibrate, "  loss: {kind: none}", "  weights: {kind: none}")),
            "s.yaml:14:3: calibrate.weights: unknown key; the keys of 'calibrate' are: drops, parameters, "
            "time_series, features, loss, max_iterations, relative_tolerance, threads, profile, multistart, "
            "posterior, validation, jacobian");
}

TEST(SectionKeys, WrittenTwiceOrMissing) {
  EXPECT_EQ(ErrorOf(With(kOptimize, "max_evaluations: 10}", "max_evaluations: 10, max_evaluations: 20}")),
            "s.yaml:10:58: optimize.optimizer.max_evaluations: set twice (first at 10:37); keep one");
  EXPECT_EQ(ErrorOf(With(kCalibrate, "    - file: drop.csv\n", "    - name: first\n")),
            "s.yaml:4:7: calibrate.drops[0].file: is missing (calibrate.drops[0] needs: file, columns)");
  EXPECT_EQ(ErrorOf("study: {kind: optimize}\noptimize:\n"),
            "s.yaml:2:1: optimize: is a section: expected its keys beneath it (scenarios, design_variables, "
            "objective, constraints, pareto, optimizer, uncertain), got nothing");
}

// ---- --set on the items of lists: the loaded study has the value

TEST(SetListItems, LoadedStudiesHaveTheValues) {
  Study sweep = LoadStudyText(kSweep, "s.yaml", "s", {"sweep.parameters[0].count=20"});
  EXPECT_EQ(sweep.sweep.parameters[0].values.size(), 20u);
  sweep = LoadStudyText(kSweep, "s.yaml", "s", {"sweep.parameters[1].values=[0.25 mm]"});
  EXPECT_EQ(sweep.sweep.parameters[1].values, (std::vector<double>{0.25e-3}));

  const Study optimize = LoadStudyText(kOptimize, "s.yaml", "s",
                                       {"optimize.design_variables[1].upper=1.5e9 N/m",
                                        "optimize.optimizer.max_evaluations=100",
                                        "optimize.scenarios[0].set.rotor.drop_speed=4000 rpm",
                                        "optimize.scenarios[0].set.tdb.width=30 mm"});
  EXPECT_EQ(optimize.optimize.variables[1].upper, 1.5e9);
  EXPECT_EQ(optimize.optimize.max_evaluations, 100);
  ASSERT_EQ(optimize.optimize.scenarios[0].set.size(), 2u);  // the dotted key replaced, the nested one added
  EXPECT_EQ(optimize.optimize.scenarios[0].set[0].first, "rotor.drop_speed");
  EXPECT_NEAR(optimize.optimize.scenarios[0].set[0].second, 4000 * kRpm, 1e-12);
  EXPECT_EQ(optimize.optimize.scenarios[0].set[1], (std::pair<std::string, double>{"tdb.width", 0.03}));
}

class SetInCheck : public tdb_test::FolderTest {
 protected:
  Outcome Check(const std::string& yaml, const std::vector<std::string>& sets) {
    Write(dir_ / "s.yaml", yaml);
    Write(dir_ / "drop.csv", kDropCsv);
    std::vector<std::string> args = {"check", "s.yaml"};
    for (const std::string& set : sets) args.insert(args.end(), {"--set", set});
    return Tdb(args);
  }
};

TEST_F(SetInCheck, SweepParameter) {
  const Outcome o = Check(kSweep, {"sweep.parameters[0].count=20"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("sweep:                                      # 40 cases"));
  EXPECT_THAT(o.out, HasSubstr("    - key: rotor.drop_speed"));
  EXPECT_THAT(o.out, HasSubstr("      values:                               # 20 values\n"));
  // the paper's waterfall, as the README shows it
  const Outcome waterfall =
      Tdb({"check", TDB_SOURCE_DIR "/studies/paper_waterfall.yaml", "--set", "sweep.parameters[0].count=5"});
  ASSERT_EQ(waterfall.status, 0) << waterfall.err;
  EXPECT_THAT(waterfall.out, HasSubstr("# 5 cases"));
}

TEST_F(SetInCheck, OptimizeVariableAndOptimizer) {
  const Outcome o = Check(kOptimize, {"optimize.design_variables[1].upper=1.5e9 N/m",
                                      "optimize.optimizer.max_evaluations=100"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("    - {key: tdb.support.radial_stiffness, lower: 300000000, upper: 1500000000, "));
  EXPECT_THAT(o.out, HasSubstr("    max_evaluations: 100 "));
  // an optimizer section the file does not have
  const Outcome added = Check(With(kOptimize, "  optimizer: {algorithm: LN_COBYLA, max_evaluations: 10}\n", ""),
                              {"optimize.optimizer.max_evaluations=7"});
  ASSERT_EQ(added.status, 0) << added.err;
  EXPECT_THAT(added.out, HasSubstr("    max_evaluations: 7 "));
}

TEST_F(SetInCheck, CalibrateParameterAndOptions) {
  const Outcome o = Check(kCalibrate, {"calibrate.parameters[0].initial=0.3 s/m", "calibrate.max_iterations=10"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("    - {key: contact.kappa, lower: 0.01, upper: 1, initial: 0.3, scale: linear}\n"));
  EXPECT_THAT(o.out, HasSubstr("  max_iterations: 10\n"));
  // the example study, with its recordings
  const Outcome example = Tdb({"check", TDB_SOURCE_DIR "/studies/paper_calibration.yaml", "--set",
                               "calibrate.parameters[0].initial=0.2 s/m", "--set", "calibrate.max_iterations=10"});
  ASSERT_EQ(example.status, 0) << example.err;
  EXPECT_THAT(example.out, HasSubstr("    - {key: contact.kappa, lower: 0.01, upper: 1, initial: 0.2, scale: linear}"));
  EXPECT_THAT(example.out, HasSubstr("  max_iterations: 10\n"));
}

TEST_F(SetInCheck, AnErrorNamesTheSet) {
  const Outcome o = Check(kCalibrate, {"calibrate.parameters[0].upper=0.001 s/m"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err,
            "--set calibrate.parameters[0].upper=0.001 s/m: calibrate.parameters[0].upper: must be above lower (0.01 "
            "s/m), got 0.001 s/m: the bounds are in the wrong order\n");
  EXPECT_EQ(o.out, "");
}

// ---- --set keys that name nothing

TEST(BadSetPath, LocatedAtTheSet) {
  struct Case {
    const char* yaml;
    const char* set;
    const char* message;
  };
  const Case cases[] = {
      {kSweep, "sweep.parameters[2].count=5",
       "--set sweep.parameters[2].count=5: sweep.parameters[2]: no such item: sweep.parameters has 2 items, [0] to "
       "[1]"},
      {kSweep, "sweep.parameters[0].cuont=5",
       "--set sweep.parameters[0].cuont=5: sweep.parameters[0].cuont: unknown key; did you mean "
       "'sweep.parameters[0].count'?"},
      {kSweep, "sweep.limit_speed_tolerance.low=1",
       "--set sweep.limit_speed_tolerance.low=1: sweep.limit_speed_tolerance.low: sweep.limit_speed_tolerance is "
       "'25 rpm', not a map: it has no key 'low'"},
      {kSweep, "sweep.parameters.count=5",
       "--set sweep.parameters.count=5: sweep.parameters.count: sweep.parameters is a list: give the index of an "
       "item, e.g. sweep.parameters[0].count"},
      {kSweep, "sweep.parameters[0][1]=5",
       "--set sweep.parameters[0][1]=5: sweep.parameters[0][1]: sweep.parameters[0] is a map, not a list: it has "
       "no item [1]"},
      {kSweep, "sweep.parameters[first].count=5",
       "--set sweep.parameters[first].count=5: sweep.parameters[first].count: cannot read the key: write names "
       "joined by '.' and list items as [N], e.g. sweep.parameters[0].count"},
      {kSweep, "sweep.parameters..count=5",
       "--set sweep.parameters..count=5: sweep.parameters..count: cannot read the key: write names joined by '.' "
       "and list items as [N], e.g. sweep.parameters[0].count"},
      {kSweep, "sweep={parameters: []}",
       "--set sweep={parameters: []}: sweep: is a section, not a key; set one of its keys: parameters, "
       "limit_speed_tolerance, spectrum_max_frequency"},
      {kOptimize, "optimize.design_variables[5].upper=1",
       "--set optimize.design_variables[5].upper=1: optimize.design_variables[5]: no such item: "
       "optimize.design_variables has 2 items, [0] to [1]"},
      {kOptimize, "optimize.optimzer.max_evaluations=100",
       "--set optimize.optimzer.max_evaluations=100: optimize.optimzer: unknown key; did you mean "
       "'optimize.optimizer'?"},
      {kOptimize, "optimize.constraints[0].aggregat=mean",
       "--set optimize.constraints[0].aggregat=mean: optimize.constraints[0].aggregat: unknown key; did you mean "
       "'optimize.constraints[0].aggregate'?"},
      {kOptimize, "optimize.optimizer.max_evaluations=0",
       "--set optimize.optimizer.max_evaluations=0: optimize.optimizer.max_evaluations: expected an integer in [1, "
       "10000000], got '0'"},
      {kCalibrate, "calibrate.time_series[0].channel.name=z",
       "--set calibrate.time_series[0].channel.name=z: calibrate.time_series[0].channel.name: "
       "calibrate.time_series[0].channel is 'z', not a map: it has no key 'name'"},
      {kCalibrate, "calibrate.features[1].sigma=1 ms",
       "--set calibrate.features[1].sigma=1 ms: calibrate.features[1]: no such item: calibrate.features has 1 item, "
       "[0]"},
      {kCalibrate, "calibrate.max_iteration=10",
       "--set calibrate.max_iteration=10: calibrate.max_iteration: unknown key; did you mean "
       "'calibrate.max_iterations'?"},
      // a section of another kind
      {kSweep, "calibrate.max_iterations=10",
       "--set calibrate.max_iterations=10: calibrate: the calibrate section is for study.kind 'calibrate', and "
       "this study is of kind 'sweep'"},
      // a list the study does not have
      {"study: {kind: sweep}\n", "sweep.parameters[0].count=5",
       "--set sweep.parameters[0].count=5: sweep.parameters: no such list: sweep.parameters is not set"},
      // a misspelt list
      {"study: {kind: sweep}\nsweep: {parameters: [{key: rotor.mass, values: [1, 2]}]}\n",
       "sweep.parameter[0].count=5",
       "--set sweep.parameter[0].count=5: sweep.parameter: no such list; did you mean 'sweep.parameters'?"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    EXPECT_EQ(ErrorOf(c.yaml, {c.set}), c.message);
  }
}

TEST(BadSetPath, ModelKeysAreAsBefore) {
  // a model key with an index is an unknown key of its section, as any misspelt model key
  EXPECT_EQ(ErrorOf("rotor:\n", {"tdb.balls[0].count=3"}),
            "--set tdb.balls[0].count=3: tdb.balls[0].count: unknown key; did you mean 'tdb.balls.count'?");
}

}  // namespace
}  // namespace tdb::cli
