// A study as typed data: what it is (kind), the model it starts from, and the section of its kind, every value
// validated and in SI. The command line reads it from a YAML file (cli/study_loader.h) and writes it back
// (cli/effective_study.h); everything between (sweeps, problem building) works on this and knows no file format.
#ifndef TDB_STUDY_STUDY_H_
#define TDB_STUDY_STUDY_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "calibration/calibration.h"
#include "calibration/validation.h"
#include "core/parameters.h"
#include "optim/design_problem.h"
#include "optim/optimizer.h"
#include "optim/uncertainty.h"
#include "study/model_keys.h"

namespace tdb::study {

enum class StudyKind { kSimulate, kSweep, kOptimize, kCalibrate };
const char* StudyKindName(StudyKind kind);  // "simulate", "sweep", "optimize", "calibrate"
std::optional<StudyKind> ParseStudyKind(std::string_view name);
// every kind, in the order a study file's documentation lists them
const std::vector<StudyKind>& AllStudyKinds();

// (model key, SI value) pairs applied to a base model in order: a sweep case, a scenario, a measured drop's setup.
using Overrides = std::vector<std::pair<std::string, double>>;

// The base parameters with `overrides` applied through the key registry. Throws std::logic_error for a key that
// is not a model key (the loader has checked every key before).
StudyParameters WithOverrides(const StudyParameters& base, const Overrides& overrides);

// ---- kind: sweep

// One model key a sweep varies, with its values in SI (a range is expanded to its values).
struct SweepParameter {
  std::string key;             // a numeric model key, e.g. "rotor.drop_speed"
  std::vector<double> values;  // [SI unit of the key] in grid order, no value twice
};

// The sweep section; the model sections of the study are the base case.
struct SweepDefinition {
  // one or two keys; the grid is their product, the first varying slowest
  std::vector<SweepParameter> parameters;
  // [rad/s] > 0; bisection tolerance of the limit speed; 25 r/min resolves the paper's ~4000 r/min to < 1 %
  double limit_speed_tolerance = 25.0 * kRpm;
  // [rad/s] >= 0; waterfall lines kept, |whirl speed| <= this; the loader resolves the default: 1.5 x the
  // largest drop speed of the grid (the paper's Figure 7 shows whirl up to about the spin speed)
  double spectrum_max_frequency = 0.0;

  std::size_t CaseCount() const;  // the product of the parameters' value counts
};

// ---- kind: optimize (optim/design_problem.h is the problem these define)

struct OptimizeScenarioDef {
  std::string name;
  Overrides set;  // (model key, SI value) in file order
};

struct OptimizeVariableDef {
  std::string key;     // a numeric model key
  double lower = 0;    // [SI]
  double upper = 0;    // [SI]
  double initial = 0;  // [SI]; the base model's value when the file gives none
  bool log_scale = false;
};

struct OptimizeTermDef {
  std::string metric;
  double weight = 1;
  std::optional<double> reference;  // [metric's unit]
};

struct OptimizeConstraintDef {
  std::string metric;
  bool at_most = true;  // max: (<=) or min: (>=)
  double limit = 0;     // [metric's unit]
  // over the scenarios; none: the worst case (max for an upper limit, min for a lower one)
  std::optional<optim::Aggregation> aggregate;
};

// One uncertain model key of a robust design (optim/uncertainty.h): uniform in [lower, upper], or normal (mean,
// std) truncated to [lower, upper] (infinite when not given).
struct OptimizeUncertainDef {
  std::string key;  // a numeric model key
  bool normal = false;
  double lower = -std::numeric_limits<double>::infinity();  // [SI]
  double upper = std::numeric_limits<double>::infinity();   // [SI]
  double mean = 0;     // [SI] normal only
  double std_dev = 0;  // [SI] normal only
};

// `optimize.uncertain`: the keys, the sample set and the statistics over it; no parameters: a nominal design.
struct OptimizeUncertaintyDef {
  std::vector<OptimizeUncertainDef> parameters;
  optim::Sampling sampling = optim::Sampling::kLatinHypercube;
  int samples = 6;
  std::uint64_t seed = 1;
  optim::SampleStatistic objective;    // over the samples
  optim::SampleStatistic constraints;  // over the samples
};

// A Pareto front of the objective against a second metric (optim/pareto.h): `optimize.pareto`.
struct ParetoDefinition {
  std::string metric;                                       // the second objective
  optim::Aggregation aggregate = optim::Aggregation::kMax;  // over the scenarios
  int points = 10;                                          // solves along the front, the two anchors included
};

struct OptimizeDefinition {
  std::vector<OptimizeScenarioDef> scenarios;
  std::vector<OptimizeVariableDef> variables;
  std::vector<OptimizeTermDef> terms;
  optim::Aggregation aggregate = optim::Aggregation::kMax;  // of the objective over the scenarios: max or mean
  std::vector<OptimizeConstraintDef> constraints;
  std::optional<ParetoDefinition> pareto;  // a front instead of one optimum
  // optimizer settings (optim::OptimizerOptions)
  optim::Algorithm algorithm = optim::Algorithm::kLnCobyla;
  optim::Algorithm local_algorithm = optim::Algorithm::kLnSbplx;
  int max_evaluations = 60;
  double max_time_s = 0;  // [s] 0: unlimited
  double xtol_rel = 1e-3;
  double ftol_rel = 1e-4;
  double initial_step = 0;
  double feasibility_tolerance = 1e-6;
  OptimizeUncertaintyDef uncertain;  // robust design (none by default)
  // where each part was written ("STUDY:LINE:COL"), by DesignProblem's key below "optimize." ("objective.terms[0]",
  // "scenarios[1]", ...), for problems found only when the run evaluates the baseline
  std::map<std::string, std::string> where;
};

// ---- kind: calibrate (calibration/calibration.h is the problem these define)

// How one measured channel is read from a recording: the column, the unit its numbers are in, and the sensor
// offset to subtract (in the same dimension, SI).
struct ColumnMap {
  std::string channel;   // simulated channel name ("z", "axial_force", ...) or "t"
  std::string column;    // header name
  std::string unit;      // unit name as written (study/units.h), e.g. "um", "kN", "ms"
  double offset_si = 0;  // [SI] subtracted from every value
  std::string where;     // where the map was written ("STUDY:LINE:COL"), for messages about it
};

// One measured drop: where its recording is, the scenario it was measured at, and its data in SI.
struct CalibrateDrop {
  std::string file;          // absolute path of the recording
  std::string display_file;  // the path as the study gives it, joined to the study's folder (for messages)
  std::string name;          // drops[].name: in messages, summary.json and the report; empty: the file's name
  Overrides set;             // scenario: model key -> SI value
  ColumnMap time;
  std::vector<ColumnMap> channels;
  double duration = 0;  // [s] simulated time of the drop
  bool estimate_time_offset = false;  // fit the recording's trigger delay (calibration/measured_drop.h)
  double time_offset_bound = 2e-3;    // [s] its bound
  // the recording's channels in SI with the offsets removed (calibration/measured_drop.h)
  std::vector<calibration::MeasuredChannel> measured;
};

struct CalibrateParameter {
  std::string key;
  double lower = 0, upper = 0, initial = 0;  // [SI]
  bool log_scale = false;
};

struct CalibrateDefinition {
  std::vector<CalibrateDrop> drops;
  std::vector<CalibrateParameter> parameters;
  std::vector<calibration::TimeSeriesResidual> time_series;
  std::vector<calibration::FeatureResidual> features;
  calibration::CalibrationOptions options;
  calibration::ValidationOptions validation;  // calibrate.validation (leave-one-drop-out by default)
};

// ---- the study

struct Study {
  std::string name;  // study.name; default: the file's stem
  StudyKind kind = StudyKind::kSimulate;
  std::string description;     // study.description
  StudyParameters parameters;  // for a sweep: the base case
  SweepDefinition sweep;       // kind sweep only (empty otherwise)
  OptimizeDefinition optimize;  // kind optimize only
  // kind calibrate only: the section in SI with the measured data loaded (shared: a study is copied per drop of
  // a sweep, the recordings need not be)
  std::shared_ptr<const CalibrateDefinition> calibrate;
};

}  // namespace tdb::study

#endif  // TDB_STUDY_STUDY_H_
