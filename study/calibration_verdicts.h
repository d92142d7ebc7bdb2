// The verdicts of a calibration (the README's "Verdicts", kind calibrate): is the fit to be trusted. The same
// model as a drop's (study/verdicts.h): each check with its value, limit, margin, state and reason, so that
// summary.json, the console, the report and `tdb run --fail-on` read one judgement. Pure: no files, no printing.
#ifndef TDB_STUDY_CALIBRATION_VERDICTS_H_
#define TDB_STUDY_CALIBRATION_VERDICTS_H_

#include <optional>
#include <vector>

#include "calibration/calibration.h"
#include "calibration/problem.h"
#include "calibration/validation.h"
#include "study/verdicts.h"

namespace tdb::study {

// The limits of the review. RMS over sigma of a residual term at the estimate: about 1 when the model explains
// the recording to the stated sensor noise.
inline constexpr double kLowestNormalizedRms = 0.5;   // below: the stated sigmas overstate the noise (SEs too wide)
inline constexpr double kHighestNormalizedRms = 2.0;  // above: the model misses the data, or the sigmas are too small
inline constexpr double kFailingNormalizedRms = 5.0;  // far above: the model does not describe the recording
// the strongest |correlation| between two fitted quantities that passes (calibration's own correlation_limit
// defaults to the same 0.95)
inline constexpr double kCorrelationLimit = 0.95;
inline constexpr double kRelativeSeLimit = 0.10;  // a parameter known to better than 10 % (1 standard error)

// The state of a residual term whose RMS / sigma over the drops spans [lowest, highest]: fail above
// kFailingNormalizedRms, pass inside [kLowestNormalizedRms, kHighestNormalizedRms], review otherwise, not_judged
// when either is not a number. One drop: lowest = highest.
VerdictState NormalizedRmsState(double lowest, double highest);

// The verdicts of a calibration of `problem` that gave `result`, in a fixed order: fit, residual_rms.<term> (one
// per channel or feature the problem fits, over its drops, in the order of the terms), estimates_on_bound,
// relative_standard_error, correlation, identifiability, failed_simulations. A fit that reached no estimate
// (invalid input, a failed simulation at the start, a solver failure) judges only `fit` (fail) and
// `failed_simulations`; everything else is not_judged, with the reason.
std::vector<Verdict> JudgeCalibration(const calibration::CalibrationProblem& problem,
                                      const calibration::CalibrationResult& result);

// The leave-one-drop-out validation (calibration/validation.h) as one verdict, `validation`, appended after
// JudgeCalibration's: pass when every held-out drop is predicted within its band, review when one is not (or could
// not be scored), not_judged when the fit reached no estimate. None (nullopt) when the validation does not apply
// (one drop, or validation: none), so that it does not turn a single drop's verdict into not_judged.
std::optional<Verdict> ValidationVerdict(const calibration::ValidationResult& validation);

}  // namespace tdb::study

#endif  // TDB_STUDY_CALIBRATION_VERDICTS_H_
