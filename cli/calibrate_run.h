// `tdb run` of a study of kind calibrate: the fit through tdb_calibration, and what it writes in DIR:
// summary.json (the verdicts, estimates, standard errors, correlations, residuals, history, validation), traces.csv
// (measured against simulated, initial and fitted), validation.csv (each held-out drop measured against predicted with
// its band, when the leave-one-drop-out validation ran) and, for a fit that ran to its end, calibrated.yaml (a simulate study of the
// fitted model).
#ifndef TDB_CLI_CALIBRATE_RUN_H_
#define TDB_CLI_CALIBRATE_RUN_H_

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "calibration/calibration.h"
#include "calibration/validation.h"
#include "cli/study_loader.h"
#include "study/verdicts.h"

namespace tdb::cli {

struct CalibrateRun {
  calibration::CalibrationResult result;
  calibration::ValidationResult validation;  // leave-one-drop-out (calibration/validation.h), when computed
  std::vector<study::Verdict> verdicts;  // study/calibration_verdicts.h, as summary.json "verdicts" has them
};

// Runs the calibration of `study` into `folder` (study.yaml is already there) and writes its files before it
// returns. Throws OutputError.
// `say`, when given, prints a progress line now and then during the fit (cli/progress_bar.h CalibrationProgress).
using ConsoleLine = std::function<void(const std::string& line)>;
CalibrateRun RunCalibrate(const Study& study, const std::filesystem::path& folder, const ConsoleLine& say = {});

}  // namespace tdb::cli

#endif  // TDB_CLI_CALIBRATE_RUN_H_
