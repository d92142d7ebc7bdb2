#include "calibration/features.h"

#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Dense>

#include "calibration/measured_drop.h"
#include "core/parameters.h"

namespace tdb::calibration {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct FeatureInfo {
  FeatureKind kind;
  const char* name;
  const char* unit;
};
constexpr FeatureInfo kFeatures[] = {
    {FeatureKind::kFirstAxialImpactTime, "first_axial_impact_time", "s"},
    {FeatureKind::kPeakAxialForce, "peak_axial_force", "N"},
    {FeatureKind::kBounceTimes, "bounce_times", "s"},
    {FeatureKind::kRingSpinupTime, "ring_spinup_time", "s"},
    {FeatureKind::kSettledWhirlSpeed, "settled_whirl_speed", "rad/s"},
    {FeatureKind::kSettledOrbitRadius, "settled_orbit_radius", "m"},
};

// time at which the segment (t0, v0)-(t1, v1) crosses `level`
double CrossingTime(double t0, double v0, double t1, double v1, double level) {
  if (v1 == v0) return t1;
  return t0 + (level - v0) / (v1 - v0) * (t1 - t0);
}

// y interpolated onto the times of x (the same vector when the time bases agree)
std::vector<double> OnTimes(const std::vector<double>& x_times, const std::vector<double>& y_times,
                            const std::vector<double>& y) {
  if (x_times == y_times) return y;
  std::vector<double> out(x_times.size());
  for (std::size_t i = 0; i < x_times.size(); ++i) out[i] = InterpolateLinear(y_times, y, x_times[i]);
  return out;
}

}  // namespace

const char* FeatureKindName(FeatureKind kind) {
  for (const auto& info : kFeatures)
    if (info.kind == kind) return info.name;
  return "unknown";
}

std::optional<FeatureKind> FeatureKindFromName(const std::string& name) {
  for (const auto& info : kFeatures)
    if (name == info.name) return info.kind;
  return std::nullopt;
}

const char* FeatureUnit(FeatureKind kind) {
  for (const auto& info : kFeatures)
    if (info.kind == kind) return info.unit;
  return "-";
}

std::vector<std::string> FeatureChannels(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kFirstAxialImpactTime:
    case FeatureKind::kPeakAxialForce:
    case FeatureKind::kBounceTimes:
      return {"axial_force"};
    case FeatureKind::kRingSpinupTime:
      return {"ring_speed", "rotor_speed", "axial_force"};
    case FeatureKind::kSettledWhirlSpeed:
    case FeatureKind::kSettledOrbitRadius:
      return {"x", "y"};
  }
  return {};
}

double FirstRiseTime(const std::vector<double>& times, const std::vector<double>& values, double threshold,
                     double t_begin, double t_end) {
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] < t_begin) continue;
    if (times[i - 1] > t_end) break;
    if (values[i - 1] < threshold && values[i] >= threshold) {
      const double t = CrossingTime(times[i - 1], values[i - 1], times[i], values[i], threshold);
      if (t >= t_begin && t <= t_end) return t;
    }
  }
  return kNaN;
}

std::vector<double> ContactEventTimes(const std::vector<double>& times, const std::vector<double>& force,
                                      double on_threshold, double off_threshold, double t_begin, double t_end) {
  std::vector<double> events;
  bool in_contact = false;
  // start in contact when the window opens above the threshold: the first event is then a separation, which
  // would shift the pairing, so the scan waits for the force to fall first
  std::size_t first = 0;
  while (first < times.size() && times[first] < t_begin) ++first;
  if (first < times.size() && force[first] >= on_threshold) in_contact = true;
  bool skip_initial_contact = in_contact;
  for (std::size_t i = first + 1; i < times.size() && times[i - 1] <= t_end; ++i) {
    if (!in_contact && force[i - 1] < on_threshold && force[i] >= on_threshold) {
      in_contact = true;
      events.push_back(CrossingTime(times[i - 1], force[i - 1], times[i], force[i], on_threshold));
    } else if (in_contact && force[i - 1] > off_threshold && force[i] <= off_threshold) {
      in_contact = false;
      if (skip_initial_contact)
        skip_initial_contact = false;
      else
        events.push_back(CrossingTime(times[i - 1], force[i - 1], times[i], force[i], off_threshold));
    }
  }
  while (!events.empty() && events.back() > t_end) events.pop_back();
  return events;
}

double PeakValue(const std::vector<double>& times, const std::vector<double>& values, double t_begin,
                 double t_end, double half_width) {
  std::size_t best = times.size();
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i] < t_begin || times[i] > t_end) continue;
    if (best == times.size() || values[i] > values[best]) best = i;
  }
  if (best == times.size()) return kNaN;
  // least-squares parabola v = a + b tau + c tau^2, tau = t - t_best, over the samples near the largest one
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < times.size(); ++i)
    if (times[i] >= t_begin && times[i] <= t_end && std::abs(times[i] - times[best]) <= half_width)
      near.push_back(i);
  if (near.size() < 3) return values[best];
  Eigen::MatrixXd design(near.size(), 3);
  Eigen::VectorXd rhs(near.size());
  for (std::size_t k = 0; k < near.size(); ++k) {
    const double tau = (times[near[k]] - times[best]) / half_width;  // scaled for conditioning
    design(k, 0) = 1.0;
    design(k, 1) = tau;
    design(k, 2) = tau * tau;
    rhs(k) = values[near[k]];
  }
  const Eigen::Vector3d coefficients = design.colPivHouseholderQr().solve(rhs);
  const double a = coefficients(0), b = coefficients(1), c = coefficients(2);
  if (!(c < 0)) return values[best];
  const double vertex = -b / (2 * c);
  if (std::abs(vertex) > 1.0) return values[best];
  return a - b * b / (4 * c);
}

double SpinupTime(const std::vector<double>& ring_times, const std::vector<double>& ring_speed,
                  const std::vector<double>& rotor_times, const std::vector<double>& rotor_speed,
                  double t_impact, double fraction, double t_end) {
  if (!std::isfinite(t_impact)) return kNaN;
  // the gap g = ring - fraction * rotor rises through zero at spin-up
  const std::vector<double> rotor = OnTimes(ring_times, rotor_times, rotor_speed);
  for (std::size_t i = 1; i < ring_times.size(); ++i) {
    if (ring_times[i] < t_impact) continue;
    if (ring_times[i - 1] > t_end) break;
    const double g0 = ring_speed[i - 1] - fraction * rotor[i - 1];
    const double g1 = ring_speed[i] - fraction * rotor[i];
    if (g1 >= 0 && (g0 < 0 || ring_times[i - 1] < t_impact)) {
      const double t = g0 < 0 ? CrossingTime(ring_times[i - 1], g0, ring_times[i], g1, 0.0) : ring_times[i];
      return std::max(t, t_impact) - t_impact;
    }
  }
  return kNaN;
}

double MeanOrbitRate(const std::vector<double>& x_times, const std::vector<double>& x,
                     const std::vector<double>& y_times, const std::vector<double>& y, double t_begin,
                     double t_end) {
  const std::vector<double> yy = OnTimes(x_times, y_times, y);
  // unwrapped angle, then its least-squares slope (robust to noise at the window's ends)
  double angle = 0, previous = 0;
  bool started = false;
  double n = 0, st = 0, sa = 0, stt = 0, sta = 0;
  double t_ref = 0;
  for (std::size_t i = 0; i < x_times.size(); ++i) {
    if (x_times[i] < t_begin || x_times[i] > t_end) continue;
    const double raw = std::atan2(yy[i], x[i]);
    if (!started) {
      angle = raw;
      t_ref = x_times[i];
      started = true;
    } else {
      double step = raw - previous;
      step -= 2 * kPi * std::round(step / (2 * kPi));
      angle += step;
    }
    previous = raw;
    const double t = x_times[i] - t_ref;
    n += 1;
    st += t;
    sa += angle;
    stt += t * t;
    sta += t * angle;
  }
  const double denominator = n * stt - st * st;
  if (n < 2 || !(denominator > 0)) return kNaN;
  return (n * sta - st * sa) / denominator;
}

double MeanOrbitRadius(const std::vector<double>& x_times, const std::vector<double>& x,
                       const std::vector<double>& y_times, const std::vector<double>& y, double t_begin,
                       double t_end) {
  const std::vector<double> yy = OnTimes(x_times, y_times, y);
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < x_times.size(); ++i) {
    if (x_times[i] < t_begin || x_times[i] > t_end) continue;
    sum += std::hypot(x[i], yy[i]);
    ++n;
  }
  return n >= 2 ? sum / n : kNaN;
}

}  // namespace tdb::calibration
