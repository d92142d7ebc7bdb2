// Leave-one-drop-out validation of a calibration: does the model fitted to the other drops predict a drop it has
// not seen, within the uncertainty it claims?
//
//   CalibrationResult full = Calibrate(problem, options);
//   ValidationResult v = LeaveOneDropOut(problem, options, full, ValidationOptions{});
//
// For each drop d of a problem with two drops or more: the parameters are re-fitted to the other drops (Calibrate
// on the sub-problem of those drops and the residual terms that apply to them; warm-started at the full fit's
// estimates, no profiles), then drop d is predicted: simulated at the sub-fit's estimate, and at `samples` parameter
// sets drawn from the sub-fit's uncertainty (below). The prediction band of each measured channel at each sample
// time is the 2.5 % and 97.5 % quantiles of the mixture of the sampled simulations, each blurred by the channel's
// noise (a Gaussian of sigma_eff). The held-out drop is scored per channel by
//   normalized RMS  sqrt(mean(((measured - predicted) / sd_total)^2)), sd_total^2 = var(sampled) + sigma_eff^2,
//   fraction inside the fraction of measured samples inside the 95 % band,
// and it is predicted when, in every channel, the normalized RMS is at most sqrt(chi2_{0.999}(N) / N) (N samples:
// what a model that explains the drop to its band exceeds once in a thousand), at least 90 % of the samples lie
// inside the 95 % band, and the noise scale s_c (below) is at most 2.
//
// The choices, as the report states them:
// - Sampling: the parameters the sub-fit identifies (finite standard error, `identifiable`) from its covariance
//   (in ln(value) for a log-scaled key), as a multivariate normal, clipped to the bounds; a parameter it does not
//   identify (infinite or NaN standard error, or not identifiable) uniformly over its whole allowed range (in ln
//   for a log-scaled key): the data of the other drops say nothing about it, so the prediction must allow all of it.
//   Such a parameter without finite bounds makes the band infinite: that drop is not predicted.
// - Noise: sigma_eff = sigma * s_c, where s_c is the sub-fit's own residual RMS / sigma of that channel over the
//   drops it fitted: the scatter the model leaves on the drops it has seen, which a new drop should show too.
// - Sensor offsets: a fitted offset (estimate_offset) belongs to the held-out drop's sensor, not to the model, so
//   the sub-fit cannot know it: it is fitted alone on the held-out recording, as the mean of measured -
//   predicted over the channel's window (the least-squares offset; one degree of freedom of N), and the same
//   offset shifts the band. Without estimate_offset none is applied.
// - Only time-series terms are scored (the channels with samples); features of the held-out drop are not.
// Pure library: no files, no printing. Deterministic for a seed (samples drawn from a std::mt19937_64 through
// Box-Muller, not std::normal_distribution).
#ifndef TDB_CALIBRATION_VALIDATION_H_
#define TDB_CALIBRATION_VALIDATION_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration.h"
#include "calibration/problem.h"

namespace tdb::calibration {

enum class ValidationMode {
  kNone,            // no validation
  kLeaveOneDropOut  // fit on all but one drop, predict the held-out one (needs >= 2 drops)
};
const char* ValidationModeName(ValidationMode mode);  // "none", "leave_one_drop_out"
std::optional<ValidationMode> ValidationModeFromName(const std::string& name);

struct HeldOutDrop;  // below

struct ValidationOptions {
  ValidationMode mode = ValidationMode::kLeaveOneDropOut;
  // [-] >= 2; sampled parameter sets per held-out drop (one simulation each, in parallel). The band's quantiles
  // are those of a mixture of Gaussians of width sigma_eff around the samples, so a few dozen give smooth
  // bands where the noise dominates. Measured on studies/paper_calibration.yaml (3 drops of 60 ms): see README.
  int samples = 32;
  std::uint64_t seed = 1;              // of the parameter samples (drop d draws from seed + d)
  double band_probability = 0.95;      // [-] (0, 1); central probability of the band
  double min_fraction_inside = 0.90;   // [-] (0, 1]; fewer measured samples inside the band: not predicted
  // [-] (0, 0.5); the normalized-RMS limit is sqrt(chi2_{1 - tail}(N) / N) (Wilson-Hilferty)
  double rms_tail_probability = 1e-3;
  // [-] >= 1; Ceres iterations of each sub-fit (warm-started at the full fit's estimates, it usually needs few);
  // the sub-fit also keeps the full fit's CalibrationOptions::max_iterations when that is smaller
  int max_iterations = 15;
  // [-] >= 1; a channel whose noise scale s_c (below) exceeds it is not predicted: the fit to the other drops
  // misses them by more than their noise, and a band widened by that much would pass anything. 2 is the residual
  // scatter the calibration verdicts still accept (study/calibration_verdicts.h kHighestNormalizedRms).
  double max_noise_scale = 2.0;
  // called after each held-out drop (from the caller's thread), e.g. for a console line; empty: none
  std::function<void(const HeldOutDrop&)> on_drop;
  bool IsValid(std::string* why) const;
};

// One measured channel of a held-out drop: measured against predicted with the band, at the samples of its
// time-series term (window of that term).
struct ChannelPrediction {
  std::string channel;
  std::string unit;                 // SI unit of the channel
  double sigma = 0;                 // [unit] the term's sensor noise
  double noise_scale = 1;           // [-] s_c: sigma_eff = sigma * noise_scale
  bool offset_fitted = false;       // the term estimates a sensor offset
  double offset = 0;                // [unit] fitted on the held-out recording (0 when not fitted)
  std::vector<double> times;        // [s]
  std::vector<double> measured;     // [unit] as recorded (the fitted offset not removed)
  std::vector<double> predicted;    // [unit] at the sub-fit's estimate, offset added
  std::vector<double> low, high;    // [unit] the band (offset added)
  std::vector<double> total_sd;     // [unit] sqrt(var(sampled) + sigma_eff^2)
  double normalized_rms = 0;        // [-]
  double fraction_inside = 0;       // [-]
  double rms_limit = 0;             // [-] sqrt(chi2_{1 - tail}(N) / N)
  // normalized_rms <= rms_limit, fraction_inside >= min_fraction_inside and noise_scale <= max_noise_scale
  bool predicted_ok = false;
};

struct HeldOutDrop {
  std::size_t drop = 0;
  std::string drop_name;
  CalibrationStatus status = CalibrationStatus::kConverged;  // of the sub-fit
  std::string message;                       // the sub-fit's, or why the drop could not be predicted
  std::vector<ParameterEstimate> estimates;  // the sub-fit's
  // the parameters sampled over their whole allowed range (the sub-fit does not identify them)
  std::vector<std::string> sampled_over_range;
  int samples = 0;         // [-] parameter sets simulated successfully (the estimate itself not counted)
  int failed_samples = 0;  // [-] parameter sets whose simulation failed (left out of the band)
  std::vector<ChannelPrediction> channels;
  bool scored = false;     // a band was computed for at least one channel
  bool predicted = false;  // scored, and every channel predicted within its band
  std::string reason;      // what decided it, for the console and the report
  long simulations = 0;    // [-] of the sub-fit and the prediction
  double wall_time_s = 0;  // [s]
};

struct ValidationResult {
  // asked for and possible in principle: mode leave_one_drop_out, two drops or more and a time-series term (then a
  // fit without an estimate leaves it applicable but not computed; a held-out drop no time series applies to is
  // "not scored", which counts as not predicted)
  bool applicable = false;
  bool computed = false;
  std::string skipped;  // why not computed (mode none, one drop, no time series, the full fit gave no estimate)
  ValidationOptions options;
  std::vector<HeldOutDrop> drops;
  long simulations = 0;
  double wall_time_s = 0;
  // every held-out drop was scored and predicted within its band (true when not applicable: nothing to predict;
  // false when applicable but not computed)
  bool all_predicted() const;
  // For a terminal: a line per held-out drop (sub-fit status and estimates, per channel normalized RMS and the
  // fraction inside the band, the decision); "" when not computed for want of a second drop or by choice.
  std::string BriefReport() const;
};

// One held-out drop in a line (and its channels), as BriefReport and the progress lines write it.
std::string HeldOutDropLine(const HeldOutDrop& drop);

// Runs the validation of `problem` whose full fit with `options` gave `full`; not computed (with the reason)
// when options.mode is none, the problem has fewer than two drops, or `full` has no estimate. Never throws for a
// failed sub-fit or simulation: that drop says so.
ValidationResult LeaveOneDropOut(const CalibrationProblem& problem, const CalibrationOptions& options,
                                 const CalibrationResult& full, const ValidationOptions& validation);

// [-] The normalized-RMS limit for `count` samples: sqrt(chi2_{1 - tail}(count) / count) (Wilson-Hilferty), what
// the RMS of `count` independent standard normals exceeds with probability `tail_probability`.
double NormalizedRmsLimit(std::size_t count, double tail_probability);

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_VALIDATION_H_
