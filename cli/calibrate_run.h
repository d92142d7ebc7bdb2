// `tdb run` of a study of kind calibrate: the fit through tdb_calibration, and what it writes in DIR:
// summary.json (estimates, standard errors, correlations, residuals, history), traces.csv (measured against
// simulated, initial and fitted) and, for a fit that ran to its end, calibrated.yaml (a simulate study of the
// fitted model).
#ifndef TDB_CLI_CALIBRATE_RUN_H_
#define TDB_CLI_CALIBRATE_RUN_H_

#include <filesystem>

#include "calibration/calibration.h"
#include "cli/study_loader.h"

namespace tdb::cli {

// Runs the calibration of `study` into `folder` (study.yaml is already there) and writes its files before it
// returns. Throws OutputError.
calibration::CalibrationResult RunCalibrate(const Study& study, const std::filesystem::path& folder);

}  // namespace tdb::cli

#endif  // TDB_CLI_CALIBRATE_RUN_H_
