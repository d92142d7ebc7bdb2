// Features of a drop: scalar (or short vector) summaries that a rig reports more robustly than whole traces.
// One extractor per feature, applied alike to the measured samples and to the simulation's output grid, so that
// both sides of a feature residual follow the same definition (threshold, interpolation, window). Crossing
// times are interpolated linearly between samples, so a simulated feature moves continuously with the fitted
// parameters (central differences need that).
#ifndef TDB_CALIBRATION_FEATURES_H_
#define TDB_CALIBRATION_FEATURES_H_

#include <optional>
#include <string>
#include <vector>

namespace tdb::calibration {

enum class FeatureKind {
  kFirstAxialImpactTime,  // [s] first rise of axial_force through the contact threshold
  kPeakAxialForce,        // [N] largest axial_force, refined by a parabola through the samples around it
  kBounceTimes,           // [s] axial contact onsets and separations in order: on_1, off_1, on_2, off_2, ...
  kRingSpinupTime,        // [s] from the first axial impact until ring_speed >= 95 % of rotor_speed
  kSettledWhirlSpeed,     // [rad/s] least-squares rate of the unwrapped orbit angle atan2(y, x) over the window
  kSettledOrbitRadius,    // [m] mean of sqrt(x^2 + y^2) over the window
};

// "first_axial_impact_time", "peak_axial_force", "bounce_times", "ring_spinup_time", "settled_whirl_speed",
// "settled_orbit_radius" (the names the study file uses)
const char* FeatureKindName(FeatureKind kind);
std::optional<FeatureKind> FeatureKindFromName(const std::string& name);
const char* FeatureUnit(FeatureKind kind);  // "s", "N", "rad/s", "m"
// The channels the extractor reads: axial_force; ring_speed, rotor_speed, axial_force; x, y.
std::vector<std::string> FeatureChannels(FeatureKind kind);

// The first time in [t_begin, t_end] at which `values` rises through `threshold` (interpolated between the
// samples on either side); NaN when it does not.
double FirstRiseTime(const std::vector<double>& times, const std::vector<double>& values, double threshold,
                     double t_begin, double t_end);

// Contact onsets and separations of a force history with hysteresis against noise: an onset when the force
// rises through `on_threshold`, a separation when it then falls through `off_threshold` (<= on_threshold).
// Returns the interpolated times in order (onset, separation, onset, ...) within [t_begin, t_end].
std::vector<double> ContactEventTimes(const std::vector<double>& times, const std::vector<double>& force,
                                      double on_threshold, double off_threshold, double t_begin, double t_end);

// The largest value in [t_begin, t_end], refined by a least-squares parabola through the samples within
// `half_width` [s] of the largest sample (the plain sample value when the parabola has no interior maximum
// there or fewer than three samples fall inside); NaN for an empty window.
double PeakValue(const std::vector<double>& times, const std::vector<double>& values, double t_begin,
                 double t_end, double half_width);

// The time from `t_impact` until the ring first reaches `fraction` of the rotor speed (rotor speed interpolated
// onto the ring's times), searched up to t_end; NaN when it does not.
double SpinupTime(const std::vector<double>& ring_times, const std::vector<double>& ring_speed,
                  const std::vector<double>& rotor_times, const std::vector<double>& rotor_speed,
                  double t_impact, double fraction, double t_end);

// Settled orbit over [t_begin, t_end] from the journal-centre coordinates (y interpolated onto x's times):
// least-squares slope of the unwrapped angle atan2(y, x) [rad/s], and the mean radius [m]. NaN when fewer
// than two samples fall inside.
double MeanOrbitRate(const std::vector<double>& x_times, const std::vector<double>& x,
                     const std::vector<double>& y_times, const std::vector<double>& y, double t_begin,
                     double t_end);
double MeanOrbitRadius(const std::vector<double>& x_times, const std::vector<double>& x,
                       const std::vector<double>& y_times, const std::vector<double>& y, double t_begin,
                       double t_end);

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_FEATURES_H_
