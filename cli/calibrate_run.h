// kind: calibrate (issue 7): the calibrate section of a study, read strictly with located errors, and the run
// that fits it with tdb_calibration and writes summary.json, traces.csv and calibrated.yaml.
//
//   calibrate:
//     drops:                    # one per measured drop, fitted jointly
//       - file: data/drop.csv   # relative to the study file (the effective study writes it absolute)
//         set: {tdb.axial_clearance: 0.2 mm}   # the scenario it was measured at (model keys)
//         columns: {t: {column: time, unit: ms}, z: {column: z_um, unit: um, offset: 0 um}, ...}
//         duration: 60 ms       # optional: simulated time (default: the latest window end / last sample)
//     parameters: [{key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.3 s/m, scale: linear|log}]
//     time_series: [{channel: z, sigma: 1 um, from: 0 s, until: 60 ms, estimate_offset: true, drop: 0}]
//     features: [{kind: first_axial_impact_time, sigma: 0.05 ms, drop: 0}]
//     loss: {kind: none | huber | cauchy, scale: 3}
//     max_iterations: 30
//     relative_tolerance: 1e-6
#ifndef TDB_CLI_CALIBRATE_RUN_H_
#define TDB_CLI_CALIBRATE_RUN_H_

#include <filesystem>
#include <memory>
#include <utility>
#include <string>
#include <vector>

#include "calibration/calibration.h"
#include "cli/measured_data.h"
#include "cli/study_loader.h"

namespace YAML {
class Node;
}

namespace tdb::cli {

struct CalibrateDrop {
  std::string file;  // absolute path of the CSV
  std::string display_file;  // the path as the study gives it, joined to the study's folder (for messages)
  std::vector<std::pair<std::string, double>> set;  // scenario: model key -> SI value
  ColumnMap time;
  std::vector<ColumnMap> channels;
  double duration = 0;  // [s] simulated time of the drop
};

struct CalibrateParameter {
  std::string key;
  double lower = 0, upper = 0, initial = 0;  // [SI]
  bool log_scale = false;
};

// The calibrate section in SI, with the measured data loaded.
struct CalibrateDefinition {
  std::vector<CalibrateDrop> drops;
  std::vector<CalibrateParameter> parameters;
  // the problem's drops (data in SI, scenarios), parameters and residual terms; `model` is left to the caller
  calibration::CalibrationProblem problem;
  calibration::CalibrationOptions options;
};

// Reads the calibrate section `node` (at `line`/`column`, 1-based, of `source`) against the study's base
// parameters; loads every CSV. Throws InputError with `FILE:LINE:COL: KEY: what is wrong`.
std::shared_ptr<const CalibrateDefinition> ParseCalibrateSection(const YAML::Node& node, const std::string& source,
                                                                 int line, int column,
                                                                 const StudyParameters& base);

// The calibrate section as the effective study writes it (SI, absolute file paths), or for `tdb init` an
// example (study == nullptr).
std::string CalibrateSectionYaml(const CalibrateDefinition* definition);

// Runs the calibration of `study` into `folder` (study.yaml is already there); prints unless quiet. Returns the
// exit code: 0 ok, 3 a failed fit (files written first), 2 when the library rejects the problem.
int RunCalibrateStudy(const Study& study, const std::filesystem::path& folder, bool quiet);

}  // namespace tdb::cli

#endif  // TDB_CLI_CALIBRATE_RUN_H_
