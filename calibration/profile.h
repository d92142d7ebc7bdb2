// Profile likelihood of every fitted parameter: the parameter held at a grid of values on both sides of the
// estimate out to its bounds, the others (and the sensor offsets) re-optimized at each point, and the 95 %
// interval read where the profile's cost has risen by the chi-square threshold (1 degree of freedom).
//
// Unlike the covariance interval (a quadratic model of the cost at the optimum), the profile follows the cost
// as far as the bounds: it sees a flat direction for what it is (the data allow the whole range), a curved
// one for its true width, and a lower minimum elsewhere along the parameter.
//
// Delta chi^2 = 2 (cost - cost_min) / s^2, with s^2 = 2 cost_min / (N - P) the residual variance by which the
// standard errors are scaled too (the sigmas given are checked against the scatter, not trusted): the profile
// and the covariance intervals are then on the same footing, and the threshold 3.84 is the 95 % quantile of
// chi^2(1). Without residual degrees of freedom s^2 = 1 (the sigmas taken as given).
//
// Computed by Calibrate when CalibrationOptions::profile_points > 0; result.profile holds it.
#ifndef TDB_CALIBRATION_PROFILE_H_
#define TDB_CALIBRATION_PROFILE_H_

#include <cstddef>
#include <string>
#include <vector>

namespace tdb::calibration {

inline constexpr double kProfileThreshold95 = 3.841459;  // [-] chi^2(1) 95 % quantile

// One point of a profile: the parameter held at `value`, the others re-optimized.
struct ProfilePoint {
  double value = 0;        // [SI]
  double delta_chi2 = 0;   // [-] 2 (cost - cost_min) / s^2; negative: a lower cost than the fit's
  bool ok = true;          // false: the re-optimization failed (no simulation succeeded there)
  bool refinement = false; // a point added to locate the threshold crossing (not on the grid)
  // [fitted] the re-optimized point (parameters, then offsets): where a refit starts when the profile finds a
  // lower cost than the fit's
  std::vector<double> coordinates;
};

enum class ProfileIntervalKind {
  kTwoSided,      // the profile crosses the threshold on both sides: identifiable
  kLowerOnly,     // crosses below the estimate only: above, the data allow up to the upper bound
  kUpperOnly,     // crosses above the estimate only
  kUnbounded,     // crosses on neither side
};
const char* ProfileIntervalKindName(ProfileIntervalKind kind);  // "two_sided", "one_sided_lower", ...

struct ParameterProfile {
  std::string name;
  std::string unit;
  bool log_scale = false;  // the grid is in ln(value)
  double estimate = 0;     // [SI]
  double lower_bound = 0, upper_bound = 0;  // [SI] the fit's bounds (+-inf when unbounded)
  std::vector<ProfilePoint> points;         // by value, the estimate included (delta_chi2 = 0)
  // [SI] the 95 % interval: where the profile crosses the threshold, or the bound (or the farthest point
  // profiled, when unbounded) on a side where it does not
  double lower = 0, upper = 0;
  bool lower_crossed = false, upper_crossed = false;
  ProfileIntervalKind kind = ProfileIntervalKind::kTwoSided;
  bool identifiable = true;  // both sides crossed; else "not identifiable from these data", range [lower, upper]
  // [SI] the covariance interval (estimate +- 1.96 SE, multiplicative for a log-scaled parameter); +-inf when
  // the covariance has no finite SE
  double covariance_lower = 0, covariance_upper = 0;
  bool agrees = true;        // the covariance interval's half-widths are within a factor 2 of the profile's
  std::string disagreement;  // why not, in words
  double lowest_delta_chi2 = 0;  // [-] the lowest along the profile: < -threshold/2 means the fit missed a minimum
  int failed_points = 0;
};

struct ProfileLikelihood {
  bool computed = false;
  double threshold = kProfileThreshold95;  // [-] delta chi^2 of the 95 % interval
  double variance_scale = 1;               // [-] s^2 the cost differences are divided by
  bool scaled_by_residual_variance = false;  // s^2 estimated from the residuals (false: 1, no dof)
  int points_per_side = 0;
  std::vector<ParameterProfile> parameters;  // in the order of CalibrationProblem::parameters
  double wall_time_s = 0;  // [s]
  long simulations = 0;    // [-] of the profiles
  // A profile point with a cost clearly below the fit's (delta chi^2 < -threshold / 2): the fit stopped short of
  // the minimum, and intervals measured from its cost are not the data's. Calibrate re-fits from there.
  bool found_lower_minimum = false;
  double lowest_delta_chi2 = 0;               // [-] the lowest over all profiles
  std::vector<double> lowest_coordinates;     // [fitted] its point (parameters, then offsets)
  std::string lowest_parameter;               // the parameter whose profile found it
  // The profiles as terminal lines: interval, kind, identifiability in the words of the report, and the
  // covariance interval beside it.
  std::string BriefReport() const;
};

struct CalibrationProblem;
struct CalibrationOptions;
struct CalibrationResult;
// Significant digits (3 to 9) that tell the ends of [low, high] apart when both are written to that many: a
// 0.03 % interval of 1e9 must not read "[1e+09, 1e+09]". 4 for an empty or unbounded interval.
int DigitsToTellApart(double low, double high);
// "[low, high] unit" with DigitsToTellApart digits
std::string IntervalText(double low, double high, const std::string& unit);

namespace internal {
struct Setup;
class Evaluator;
// Profiles every parameter of a finished fit at the fitted coordinates u (parameters, then offsets) of cost
// cost_min, with the residual variance s2 (NaN without dof). Fills result->profile and marks the estimates
// the profiles find not identifiable (estimate.identifiable, result->identifiable, a warning naming the range
// the data allow). One thread per parameter and side; each has its own cost function (cache) over the shared,
// re-entrant evaluator.
void ProfileParameters(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                       const Evaluator& evaluator, const std::vector<double>& u, double cost_min, double s2,
                       CalibrationResult* result);
}  // namespace internal

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_PROFILE_H_
