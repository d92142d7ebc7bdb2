// `kind: calibrate`: the calibration problem a study defines (calibration/calibration.h): its measured drops with
// their scenarios, the fitted model keys and the residual terms, over the study's base model.
#ifndef TDB_STUDY_CALIBRATE_PROBLEM_H_
#define TDB_STUDY_CALIBRATE_PROBLEM_H_

#include "calibration/calibration.h"
#include "study/study.h"

namespace tdb::study {

// Each drop is simulated for its `duration` with the base simulation options, sampled at least every 0.1 ms (the
// residuals interpolate the simulated channels at the measured times). The model stays unresolved: a fitted key
// feeds the defaults derived from it (contact.kappa -> contact.axial.kappa).
calibration::CalibrationProblem BuildCalibrationProblem(const CalibrateDefinition& definition,
                                                        const StudyParameters& base);

}  // namespace tdb::study

#endif  // TDB_STUDY_CALIBRATE_PROBLEM_H_
