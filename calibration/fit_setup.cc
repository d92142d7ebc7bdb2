#include "calibration/fit_setup.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace tdb::calibration::internal {
namespace {

// spin-up criterion of the ring_spinup_time feature, as in DropMetrics::ring_spinup_time_s
constexpr double kSpinupFraction = 0.95;
// default contact threshold: this share of the largest measured axial force
constexpr double kDefaultThresholdShare = 0.02;

}  // namespace

std::string Num(double value, int digits) {
  std::ostringstream out;
  out << std::setprecision(digits) << value;
  return out.str();
}

// ---------------------------------------------------------------------------------------------------------
// fitted coordinates: u = ln(x) when log-scaled, else u = x / scale

double CoordinateScale(const FittedParameter& p) { return p.initial != 0 ? std::abs(p.initial) : 1.0; }

double ToFitted(const FittedParameter& p, double x) {
  return p.log_scale ? std::log(x) : x / CoordinateScale(p);
}

double FromFitted(const FittedParameter& p, double u) {
  return p.log_scale ? std::exp(u) : u * CoordinateScale(p);
}

// dx/du at u
double FittedDerivative(const FittedParameter& p, double u) {
  return p.log_scale ? std::exp(u) : CoordinateScale(p);
}

double FittedLower(const FittedParameter& p) {
  if (p.log_scale) return p.lower > 0 ? std::log(p.lower) : -kInfinity;
  return std::isfinite(p.lower) ? p.lower / CoordinateScale(p) : -kInfinity;
}

double FittedUpper(const FittedParameter& p) {
  if (p.log_scale) return std::isfinite(p.upper) ? std::log(p.upper) : kInfinity;
  return std::isfinite(p.upper) ? p.upper / CoordinateScale(p) : kInfinity;
}

// "ln(contact.kappa)" or "contact.kappa/0.1", for descriptions of directions in fitted coordinates
std::string CoordinateLabel(const FittedParameter& p) {
  if (p.log_scale) return "ln(" + p.name + ")";
  return p.name + "/" + Num(CoordinateScale(p), 3);
}

// ---------------------------------------------------------------------------------------------------------
// residual terms resolved against the drops

namespace {

// where a feature looks by default
void DefaultWindow(FeatureKind kind, const SimulationOptions& options, double* begin, double* end) {
  if (kind == FeatureKind::kSettledWhirlSpeed || kind == FeatureKind::kSettledOrbitRadius) {
    *begin = options.duration * (1 - options.settle_fraction);
    *end = options.duration;
  } else {
    *begin = 0;
    *end = options.duration;
  }
}

}  // namespace

std::vector<double> ExtractFeature(const FeatureTerm& term, std::size_t count, const ChannelGetter& get,
                                   bool penalize_missing) {
  const std::vector<double>*t = nullptr, *v = nullptr;
  const double missing = penalize_missing ? term.t_end : kNaN;
  switch (term.kind) {
    case FeatureKind::kFirstAxialImpactTime: {
      if (!get("axial_force", &t, &v)) return {kNaN};
      const double time = FirstRiseTime(*t, *v, term.threshold, term.t_begin, term.t_end);
      return {std::isfinite(time) ? time : missing};
    }
    case FeatureKind::kPeakAxialForce: {
      if (!get("axial_force", &t, &v)) return {kNaN};
      const double peak = PeakValue(*t, *v, term.t_begin, term.t_end, term.half_width);
      return {std::isfinite(peak) ? peak : (penalize_missing ? 0.0 : kNaN)};
    }
    case FeatureKind::kBounceTimes: {
      if (!get("axial_force", &t, &v)) return std::vector<double>(std::max<std::size_t>(count, 1), kNaN);
      std::vector<double> events =
          ContactEventTimes(*t, *v, term.threshold, 0.5 * term.threshold, term.t_begin, term.t_end);
      if (count > 0) events.resize(count, missing);
      return events;
    }
    case FeatureKind::kRingSpinupTime: {
      const std::vector<double>*tf = nullptr, *force = nullptr, *tr = nullptr, *rotor = nullptr;
      if (!get("axial_force", &tf, &force) || !get("ring_speed", &t, &v) || !get("rotor_speed", &tr, &rotor))
        return {kNaN};
      const double impact = FirstRiseTime(*tf, *force, term.threshold, term.t_begin, term.t_end);
      const double spinup = SpinupTime(*t, *v, *tr, *rotor, impact, kSpinupFraction, term.t_end);
      if (std::isfinite(spinup)) return {spinup};
      return {penalize_missing ? term.t_end - (std::isfinite(impact) ? impact : term.t_begin) : kNaN};
    }
    case FeatureKind::kSettledWhirlSpeed:
    case FeatureKind::kSettledOrbitRadius: {
      const std::vector<double>*ty = nullptr, *y = nullptr;
      if (!get("x", &t, &v) || !get("y", &ty, &y)) return {kNaN};
      const double value = term.kind == FeatureKind::kSettledWhirlSpeed
                               ? MeanOrbitRate(*t, *v, *ty, *y, term.t_begin, term.t_end)
                               : MeanOrbitRadius(*t, *v, *ty, *y, term.t_begin, term.t_end);
      return {std::isfinite(value) ? value : (penalize_missing ? 0.0 : kNaN)};
    }
  }
  return {kNaN};
}

ChannelGetter MeasuredGetter(const MeasuredDrop& drop) {
  return [&drop](const std::string& name, const std::vector<double>** t, const std::vector<double>** v) {
    const MeasuredChannel* channel = drop.Find(name);
    if (!channel) return false;
    *t = &channel->times;
    *v = &channel->values;
    return true;
  };
}

ChannelGetter SimulatedGetter(const TimeSeries& series) {
  return [&series](const std::string& name, const std::vector<double>** t, const std::vector<double>** v) {
    const Channel* channel = series.Find(name);
    const Channel* time = series.Find("t");
    if (!channel || !time) return false;
    *t = &time->values;
    *v = &channel->values;
    return true;
  };
}

std::vector<double> Setup::SimulationKey(const double* x) const {
  std::vector<double> key(x, x + parameters);
  const std::size_t first = parameters + offsets + gains;
  key.insert(key.end(), x + first, x + first + time_offsets);
  return key;
}

double Setup::TimeOffset(std::size_t d, const std::vector<double>& key) const {
  const DropSetup& drop = drops[d];
  if (drop.time_offset < 0) return 0;
  const std::size_t at = static_cast<std::size_t>(drop.time_offset) - offsets - gains;
  return at < key.size() ? key[at] * drop.time_offset_bound : 0.0;
}

bool BuildSetup(const CalibrationProblem& problem, const CalibrationOptions& options, Setup* setup,
                std::string* why) {
  std::ostringstream error;
  const std::size_t n_drops = problem.drops.size();
  setup->parameters = problem.parameters.size();
  setup->drops.resize(n_drops);
  std::size_t offset_index = problem.parameters.size();
  for (std::size_t d = 0; d < n_drops; ++d) {
    const MeasuredDrop& drop = problem.drops[d];
    DropSetup& drop_setup = setup->drops[d];
    drop_setup.options = drop.options;
    if (options.relative_tolerance > 0) drop_setup.options.relative_tolerance = options.relative_tolerance;
    drop_setup.first = setup->residuals;
    double needed_end = 0;  // [s] latest time any residual of this drop reads

    // time series
    for (std::size_t k = 0; k < problem.time_series.size(); ++k) {
      const TimeSeriesResidual& spec = problem.time_series[k];
      if (spec.drop != kEveryDrop && spec.drop != d) continue;
      const MeasuredChannel* channel = drop.Find(spec.channel);
      if (!channel) {
        if (spec.drop == kEveryDrop) continue;
        error << "time_series[" << k << "] '" << spec.channel << "': " << drop.Label(d)
              << " has no measured channel '" << spec.channel << "'";
        *why = error.str();
        return false;
      }
      SeriesTerm term;
      term.source = k;
      term.drop = d;
      term.channel = spec.channel;
      term.sigma = spec.sigma;
      // the drop's own window, when the term lists one
      double begin = spec.t_begin, end = spec.t_end;
      for (const TimeSeriesResidual::DropWindow& window : spec.windows)
        if (window.drop == d) begin = window.t_begin, end = window.t_end;
      end = std::min(end, drop.options.duration);
      for (std::size_t i = 0; i < channel->times.size(); ++i) {
        const double t = channel->times[i];
        if (t < begin || t > end || t < 0) continue;
        term.times.push_back(t);
        term.measured.push_back(channel->values[i]);
      }
      if (term.times.empty()) {
        error << "time_series[" << k << "] '" << spec.channel << "': " << drop.Label(d)
              << " has no measured samples in [" << begin << ", " << end << "] s (its samples span ["
              << channel->times.front() << ", " << channel->times.back() << "] s, duration "
              << drop.options.duration << " s)";
        *why = error.str();
        return false;
      }
      if (spec.estimate_offset) term.offset = static_cast<int>(offset_index++);
      term.first = setup->residuals;
      setup->residuals += term.times.size();
      needed_end = std::max(needed_end, term.times.back());
      drop_setup.series.push_back(setup->series.size());
      setup->series.push_back(std::move(term));
    }

    // features
    for (std::size_t k = 0; k < problem.features.size(); ++k) {
      const FeatureResidual& spec = problem.features[k];
      if (spec.drop != kEveryDrop && spec.drop != d) continue;
      const std::string label = "features[" + std::to_string(k) + "] '" + FeatureKindName(spec.kind) + "'";
      // every channel the extractor reads must be there unless the value is given
      bool has_channels = true;
      std::string missing;
      for (const auto& name : FeatureChannels(spec.kind))
        if (!drop.Find(name)) has_channels = false, missing = name;
      if (!has_channels && spec.measured.empty()) {
        if (spec.drop == kEveryDrop) continue;
        error << label << ": " << drop.Label(d) << " has no measured channel '" << missing
              << "' and no measured value is given";
        *why = error.str();
        return false;
      }
      FeatureTerm term;
      term.source = k;
      term.drop = d;
      term.kind = spec.kind;
      term.sigma = spec.sigma;
      term.half_width = spec.peak_half_width;
      DefaultWindow(spec.kind, drop.options, &term.t_begin, &term.t_end);
      if (spec.t_begin) term.t_begin = *spec.t_begin;
      if (spec.t_end) term.t_end = std::min(*spec.t_end, drop.options.duration);
      if (!(term.t_end > term.t_begin)) {
        error << label << ": " << drop.Label(d) << ": empty window [" << term.t_begin << ", " << term.t_end
              << "] s";
        *why = error.str();
        return false;
      }
      term.threshold = spec.contact_threshold;
      const bool needs_threshold = spec.kind == FeatureKind::kFirstAxialImpactTime ||
                                   spec.kind == FeatureKind::kBounceTimes ||
                                   spec.kind == FeatureKind::kRingSpinupTime;
      if (needs_threshold && term.threshold == 0) {
        const MeasuredChannel* force = drop.Find("axial_force");
        if (!force) {
          error << label << ": " << drop.Label(d)
                << " has no measured axial_force to set the default contact threshold from; give "
                   "contact_threshold";
          *why = error.str();
          return false;
        }
        term.threshold = kDefaultThresholdShare * *std::max_element(force->values.begin(), force->values.end());
        if (!(term.threshold > 0)) {
          error << label << ": " << drop.Label(d) << ": the measured axial_force never rises above 0 N";
          *why = error.str();
          return false;
        }
      }
      if (!spec.measured.empty()) {
        term.measured = spec.measured;
        if (spec.kind == FeatureKind::kBounceTimes && spec.max_events > 0 &&
            term.measured.size() > static_cast<std::size_t>(spec.max_events))
          term.measured.resize(spec.max_events);
      } else {
        term.measured = ExtractFeature(term, 0, MeasuredGetter(drop), false);
        if (spec.kind == FeatureKind::kBounceTimes && spec.max_events > 0 &&
            term.measured.size() > static_cast<std::size_t>(spec.max_events))
          term.measured.resize(spec.max_events);
      }
      if (term.measured.empty() ||
          std::any_of(term.measured.begin(), term.measured.end(), [](double v) { return !std::isfinite(v); })) {
        error << label << ": " << drop.Label(d) << ": not found in the measured data in [" << term.t_begin
              << ", " << term.t_end << "] s";
        if (needs_threshold) error << " (contact threshold " << term.threshold << " N)";
        *why = error.str();
        return false;
      }
      term.first = setup->residuals;
      setup->residuals += term.measured.size();
      needed_end = std::max(needed_end, term.t_end);
      drop_setup.features.push_back(setup->features.size());
      setup->features.push_back(std::move(term));
    }
    drop_setup.count = setup->residuals - drop_setup.first;
    if (drop_setup.count == 0) {
      error << drop.Label(d) << ": no residual term applies to it (no time series or feature of its channels)";
      *why = error.str();
      return false;
    }
    // simulate no further than the residuals read (plus two output intervals for the interpolation), and the
    // time offset's bound beyond: a recording that lags the simulation reads it up to t_end + bound
    const double end = needed_end + 2 * drop.options.output_interval;
    if (end < drop_setup.options.duration) drop_setup.options.duration = end;
    if (drop.estimate_time_offset) {
      drop_setup.time_offset_bound = drop.time_offset_bound;
      drop_setup.options.duration += drop.time_offset_bound;
    }
    drop_setup.options.output_interval = std::min(drop_setup.options.output_interval, drop_setup.options.duration);
  }
  setup->offsets = offset_index - problem.parameters.size();
  // the gains, one per channel in the order of first use; then the time offsets, one per drop
  for (SeriesTerm& term : setup->series) {
    if (!problem.time_series[term.source].estimate_gain) continue;
    const auto found = std::find(setup->gain_channels.begin(), setup->gain_channels.end(), term.channel);
    term.gain = static_cast<int>(offset_index + static_cast<std::size_t>(found - setup->gain_channels.begin()));
    if (found == setup->gain_channels.end()) setup->gain_channels.push_back(term.channel);
  }
  setup->gains = setup->gain_channels.size();
  offset_index += setup->gains;
  for (std::size_t d = 0; d < n_drops; ++d)
    if (problem.drops[d].estimate_time_offset) setup->drops[d].time_offset = static_cast<int>(offset_index++);
  setup->time_offsets = offset_index - problem.parameters.size() - setup->offsets - setup->gains;
  return true;
}


}  // namespace tdb::calibration::internal
