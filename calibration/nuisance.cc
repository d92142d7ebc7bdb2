#include "calibration/nuisance.h"

#include <algorithm>
#include <cmath>

namespace tdb::calibration::internal {
namespace {

// slope at node k: centred over its neighbours, one-sided at the ends
double NodeSlope(const std::vector<double>& times, const std::vector<double>& values, std::size_t k) {
  const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < times.size() ? k + 1 : k;
  return (values[b] - values[a]) / (times[b] - times[a]);
}

}  // namespace

double InterpolateSmooth(const std::vector<double>& times, const std::vector<double>& values, double t,
                         double* slope) {
  if (slope) *slope = 0;
  if (times.empty()) return 0;
  if (times.size() < 2 || t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double h = times[k + 1] - times[k], s = (t - times[k]) / h;
  const double m0 = h * NodeSlope(times, values, k), m1 = h * NodeSlope(times, values, k + 1);
  const double y0 = values[k], y1 = values[k + 1];
  const double s2 = s * s, s3 = s2 * s;
  if (slope)
    *slope = ((6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * m0 + (6 * s - 6 * s2) * y1 + (3 * s2 - 2 * s) * m1) / h;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 + (3 * s2 - 2 * s3) * y1 + (s3 - s2) * m1;
}

bool IsEventTime(FeatureKind kind) {
  return kind == FeatureKind::kFirstAxialImpactTime || kind == FeatureKind::kBounceTimes;
}

void ApplyNuisances(const Setup& setup, const CachedPoint& point, const double* x, Eigen::VectorXd* residuals,
                    Eigen::MatrixXd* jacobian) {
  const auto p = static_cast<Eigen::Index>(setup.parameters);
  const auto P = static_cast<Eigen::Index>(setup.parameters + setup.nuisances());
  Eigen::VectorXd& r = *residuals;
  r = point.residuals;
  if (jacobian) {
    jacobian->setZero(r.size(), P);
    jacobian->leftCols(p) = point.jacobian;
  }
  for (const SeriesTerm& term : setup.series) {
    const double g = term.gain >= 0 ? 1 + x[term.gain] : 1.0;
    const double b = term.offset >= 0 ? x[term.offset] : 0.0;
    const DropSetup& drop = setup.drops[term.drop];
    // the centre's simulated channel, for the time offset's column
    const std::vector<double>*t = nullptr, *v = nullptr;
    double delta = 0;
    if (jacobian && drop.time_offset >= 0 && point.results[term.drop]) {
      const TimeSeries& series = point.results[term.drop]->series;
      const Channel *time = series.Find("t"), *channel = series.Find(term.channel);
      if (time && channel) t = &time->values, v = &channel->values;
      delta = setup.TimeOffset(term.drop, point.u);
    }
    for (std::size_t i = 0; i < term.times.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(term.first + i);
      const double measured = term.measured[i] / term.sigma;
      const double raw = point.residuals(row);  // (simulated - measured) / sigma
      r(row) = g * raw + (g - 1) * measured + b;
      if (!jacobian) continue;
      jacobian->row(row).head(p) *= g;
      if (term.offset >= 0) (*jacobian)(row, term.offset) = 1;
      if (term.gain >= 0) (*jacobian)(row, term.gain) = raw + measured;  // simulated / sigma
      if (t) {
        double slope = 0;
        InterpolateSmooth(*t, *v, term.times[i] + delta, &slope);
        (*jacobian)(row, drop.time_offset) = g * slope * drop.time_offset_bound / term.sigma;
      }
    }
  }
  if (!jacobian) return;
  for (const FeatureTerm& term : setup.features) {
    const DropSetup& drop = setup.drops[term.drop];
    if (drop.time_offset < 0 || !IsEventTime(term.kind)) continue;
    for (std::size_t i = 0; i < term.measured.size(); ++i)
      (*jacobian)(static_cast<Eigen::Index>(term.first + i), drop.time_offset) =
          -drop.time_offset_bound / term.sigma;
  }
}

void StartTimeOffsets(const Setup& setup, const CachedPoint& initial, std::vector<double>* x) {
  for (std::size_t d = 0; d < setup.drops.size(); ++d) {
    const DropSetup& drop = setup.drops[d];
    if (drop.time_offset < 0 || !initial.results[d]) continue;
    const TimeSeries& series = initial.results[d]->series;
    const Channel* time = series.Find("t");
    if (!time) continue;
    // the event-time features: simulated - measured at zero shift, and sigma, per value
    std::vector<std::pair<double, double>> events;
    for (std::size_t index : drop.features) {
      const FeatureTerm& term = setup.features[index];
      if (!IsEventTime(term.kind)) continue;
      for (std::size_t i = 0; i < term.measured.size(); ++i)
        events.emplace_back(initial.residuals(static_cast<Eigen::Index>(term.first + i)) * term.sigma, term.sigma);
    }
    const double bound = drop.time_offset_bound;
    const double step = std::min(bound / 200, drop.options.output_interval / 4);
    const int n = static_cast<int>(std::ceil(bound / step));
    double best_cost = kInfinity, best_shift = 0;
    for (int k = -n; k <= n; ++k) {
      const double shift = std::clamp(k * step, -bound, bound);
      double cost = 0;
      for (std::size_t index : drop.series) {
        const SeriesTerm& term = setup.series[index];
        const Channel* channel = series.Find(term.channel);
        if (!channel) continue;
        // the sums of the least squares measured ~ g simulated + b over the term's samples
        double count = 0, s = 0, m = 0, ss = 0, sm = 0, mm = 0;
        for (std::size_t i = 0; i < term.times.size(); ++i) {
          const double y = InterpolateSmooth(time->values, channel->values, term.times[i] + shift);
          const double z = term.measured[i];
          count += 1, s += y, m += z, ss += y * y, sm += y * z, mm += z * z;
        }
        double g = 1, b = 0;
        if (term.gain >= 0 && term.offset >= 0) {
          const double det = count * ss - s * s;
          if (det > 0) g = (count * sm - s * m) / det, b = (m - g * s) / count;
        } else if (term.gain >= 0) {
          if (ss > 0) g = sm / ss;
        } else if (term.offset >= 0) {
          b = (m - s) / count;
        }
        // sum (g y + b - z)^2 from the sums
        const double sse = g * g * ss + count * b * b + mm + 2 * g * b * s - 2 * g * sm - 2 * b * m;
        cost += std::max(sse, 0.0) / (term.sigma * term.sigma);
      }
      for (const auto& [difference, sigma] : events) cost += std::pow((difference - shift) / sigma, 2);
      if (cost < best_cost) best_cost = cost, best_shift = shift;
    }
    (*x)[static_cast<std::size_t>(drop.time_offset)] = best_shift / bound;
  }
}

void SetNuisanceBounds(const Setup& setup, double* x, ceres::Problem* problem) {
  for (const DropSetup& drop : setup.drops)
    if (drop.time_offset >= 0) {
      problem->SetParameterLowerBound(x, drop.time_offset, -1.0);
      problem->SetParameterUpperBound(x, drop.time_offset, 1.0);
    }
}

void AppendNuisanceLabels(const CalibrationProblem& problem, const Setup& setup, std::vector<std::string>* labels,
                          std::vector<std::string>* coordinate_labels) {
  const std::size_t p = setup.parameters;
  std::vector<std::string> names(setup.nuisances()), coordinates(setup.nuisances());
  for (const SeriesTerm& term : setup.series) {
    if (term.offset >= 0) {
      const std::size_t k = static_cast<std::size_t>(term.offset) - p;
      names[k] = "offset " + term.channel + " (" + problem.drops[term.drop].Label(term.drop) + ")";
      coordinates[k] = names[k] + "/sigma";
    }
    if (term.gain >= 0) {
      const std::size_t k = static_cast<std::size_t>(term.gain) - p;
      names[k] = "gain " + term.channel;
      coordinates[k] = names[k] + " - 1";
    }
  }
  for (std::size_t d = 0; d < setup.drops.size(); ++d) {
    const DropSetup& drop = setup.drops[d];
    if (drop.time_offset < 0) continue;
    const std::size_t k = static_cast<std::size_t>(drop.time_offset) - p;
    names[k] = "time offset (" + problem.drops[d].Label(d) + ")";
    coordinates[k] = names[k] + "/" + Num(1e3 * drop.time_offset_bound, 3) + " ms";
  }
  labels->insert(labels->end(), names.begin(), names.end());
  coordinate_labels->insert(coordinate_labels->end(), coordinates.begin(), coordinates.end());
}

void SetNuisanceScales(const Setup& setup, Eigen::VectorXd* dxdu) {
  for (const SeriesTerm& term : setup.series) {
    if (term.offset >= 0) (*dxdu)(term.offset) = term.sigma;
    if (term.gain >= 0) (*dxdu)(term.gain) = 1.0;
  }
  for (const DropSetup& drop : setup.drops)
    if (drop.time_offset >= 0) (*dxdu)(drop.time_offset) = drop.time_offset_bound;
}

void CollectNuisanceEstimates(const CalibrationProblem& problem, const Setup& setup, const std::vector<double>& u,
                              const std::vector<std::shared_ptr<const SimulationResult>>& results,
                              CalibrationResult* result) {
  auto standard_error = [&](int index) { return std::sqrt(result->covariance(index, index)); };
  for (const SeriesTerm& term : setup.series) {
    if (term.offset < 0) continue;
    OffsetEstimate offset;
    offset.drop = term.drop;
    offset.channel = term.channel;
    const Channel* channel = results[term.drop] ? results[term.drop]->series.Find(term.channel) : nullptr;
    offset.unit = channel ? channel->unit : "";
    offset.value = u[term.offset] * term.sigma;
    offset.standard_error = standard_error(term.offset);
    result->offsets.push_back(offset);
  }
  for (std::size_t k = 0; k < setup.gains; ++k) {
    const int index = static_cast<int>(setup.parameters + setup.offsets + k);
    GainEstimate gain;
    gain.channel = setup.gain_channels[k];
    gain.value = 1 + u[index];
    gain.standard_error = standard_error(index);
    result->gains.push_back(gain);
  }
  for (std::size_t d = 0; d < setup.drops.size(); ++d) {
    const DropSetup& drop = setup.drops[d];
    if (drop.time_offset < 0) continue;
    TimeOffsetEstimate offset;
    offset.drop = d;
    offset.drop_name = problem.drops[d].name;
    offset.value = u[drop.time_offset] * drop.time_offset_bound;
    offset.standard_error = standard_error(drop.time_offset);
    offset.bound = drop.time_offset_bound;
    offset.at_bound = std::abs(u[drop.time_offset]) >= 1 - 1e-9;
    if (offset.at_bound)
      result->warnings.push_back("the time offset of " + problem.drops[d].Label(d) + " = " +
                                 Num(1e3 * offset.value, 4) + " ms sits on its bound " +
                                 Num(1e3 * offset.bound, 3) +
                                 " ms: the fit wants a larger shift (raise time_offset_bound, or check the "
                                 "recording's time column); its standard error assumes an interior minimum");
    result->time_offsets.push_back(offset);
  }
}

}  // namespace tdb::calibration::internal
