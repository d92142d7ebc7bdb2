#include "calibration/problem.h"

#include <cmath>
#include <set>
#include <sstream>

#include "core/simulation.h"

namespace tdb::calibration {

const char* RobustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "unknown";
}

std::optional<RobustLoss> RobustLossFromName(const std::string& name) {
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy})
    if (name == RobustLossName(loss)) return loss;
  return std::nullopt;
}

const char* JacobianMethodName(JacobianMethod method) {
  switch (method) {
    case JacobianMethod::kSensitivities:
      return "sensitivities";
    case JacobianMethod::kCentralDifferences:
      return "central_differences";
    case JacobianMethod::kSensitivitiesAtEstimate:
      return "sensitivities_at_estimate";
  }
  return "unknown";
}

std::optional<JacobianMethod> JacobianMethodFromName(const std::string& name) {
  for (JacobianMethod method : {JacobianMethod::kSensitivities, JacobianMethod::kCentralDifferences,
                                JacobianMethod::kSensitivitiesAtEstimate})
    if (name == JacobianMethodName(method)) return method;
  return std::nullopt;
}

bool CalibrationOptions::IsValid(std::string* why) const {
  std::ostringstream out;
  if (!(loss_scale > 0) || !std::isfinite(loss_scale))
    out << "loss_scale " << loss_scale << " must be > 0 (in sigmas)";
  else if (max_iterations < 1)
    out << "max_iterations " << max_iterations << " must be >= 1";
  else if (!(standard_error_tolerance >= 0) || !std::isfinite(standard_error_tolerance))
    out << "standard_error_tolerance " << standard_error_tolerance << " must be >= 0 (0 = off)";
  else if (!(function_tolerance > 0))
    out << "function_tolerance " << function_tolerance << " must be > 0";
  else if (!(parameter_tolerance > 0))
    out << "parameter_tolerance " << parameter_tolerance << " must be > 0";
  else if (!(gradient_tolerance > 0))
    out << "gradient_tolerance " << gradient_tolerance << " must be > 0";
  else if (!(difference_step > 0 && difference_step <= 0.5))
    out << "difference_step " << difference_step << " must be in (0, 0.5]";
  else if (!(relative_tolerance >= 0 && relative_tolerance <= 1e-2))
    out << "relative_tolerance " << relative_tolerance << " must be in [0, 1e-2] (0 = each drop's own)";
  else if (threads < 0)
    out << "threads " << threads << " must be >= 0 (0 = hardware threads)";
  else if (!(min_reciprocal_condition_number > 0 && min_reciprocal_condition_number < 1))
    out << "min_reciprocal_condition_number " << min_reciprocal_condition_number << " must be in (0, 1)";
  else if (!(correlation_limit > 0 && correlation_limit < 1))
    out << "correlation_limit " << correlation_limit << " must be in (0, 1)";
  else if (!(max_relative_standard_error > 0))
    out << "max_relative_standard_error " << max_relative_standard_error << " must be > 0";
  else if (profile_points < 0 || profile_points > 50)
    out << "profile_points " << profile_points << " must be in [0, 50] (0 = no profiles)";
  else if (profile_max_iterations < 1)
    out << "profile_max_iterations " << profile_max_iterations << " must be >= 1";
  else if (starts < 1 || starts > 64)
    out << "starts " << starts << " must be in [1, 64] (1 = the given start only)";
  else if (std::string posterior_why; !posterior.IsValid(&posterior_why))
    out << posterior_why;
  if (out.tellp() == 0) return true;
  if (why) *why = out.str();
  return false;
}

bool CalibrationProblem::IsValid(std::string* why) const {
  std::ostringstream out;
  auto fail = [&]() {
    if (why) *why = out.str();
    return false;
  };
  if (parameters.empty()) return out << "parameters: nothing to fit", fail();
  std::set<std::string> names;
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const FittedParameter& p = parameters[j];
    out << "parameters[" << j << "] '" << p.name << "': ";
    if (p.name.empty()) return out << "has no name", fail();
    if (!names.insert(p.name).second) return out << "fitted twice", fail();
    if (!p.apply) return out << "has no setter (apply)", fail();
    if (!std::isfinite(p.initial)) return out << "initial value " << p.initial << " is not finite", fail();
    if (std::isnan(p.lower) || std::isnan(p.upper) || !(p.lower < p.upper))
      return out << "bounds [" << p.lower << ", " << p.upper << "] need lower < upper", fail();
    if (p.initial < p.lower || p.initial > p.upper)
      return out << "initial value " << p.initial << " is outside the bounds [" << p.lower << ", " << p.upper
                 << "]",
             fail();
    if (p.log_scale && !(p.initial > 0))
      return out << "log_scale needs a positive initial value, not " << p.initial, fail();
    if (p.log_scale && p.lower < 0)
      return out << "log_scale needs lower >= 0 (0 = unbounded in ln), not " << p.lower, fail();
    out.str("");
  }
  if (drops.empty()) return out << "drops: no measured drop", fail();
  for (std::size_t d = 0; d < drops.size(); ++d) {
    const MeasuredDrop& drop = drops[d];
    if (auto problem = FindProblem(drop.options))
      return out << drop.Label(d) << ": simulation option " << problem->key << ": " << problem->message, fail();
    std::set<std::string> channel_names;
    for (const auto& channel : drop.channels) {
      std::string reason;
      if (!IsValidChannel(channel, &reason)) return out << drop.Label(d) << ": " << reason, fail();
      if (!channel_names.insert(channel.name).second)
        return out << drop.Label(d) << ": channel '" << channel.name << "' appears twice", fail();
    }
    if (drop.estimate_time_offset &&
        !(drop.time_offset_bound > 0 && drop.time_offset_bound < drop.options.duration))
      return out << drop.Label(d) << ": time_offset_bound " << drop.time_offset_bound
                 << " s must be > 0 and below the drop's duration " << drop.options.duration << " s",
             fail();
  }
  if (time_series.empty() && features.empty()) return out << "no residual term (time_series or features)", fail();
  for (std::size_t k = 0; k < time_series.size(); ++k) {
    const TimeSeriesResidual& term = time_series[k];
    out << "time_series[" << k << "] '" << term.channel << "': ";
    if (term.channel.empty()) return out << "has no channel", fail();
    if (term.drop != kEveryDrop && term.drop >= drops.size())
      return out << "drop " << term.drop << " does not exist (" << drops.size() << " drops)", fail();
    if (!(term.sigma > 0) || !std::isfinite(term.sigma))
      return out << "sigma " << term.sigma << " must be > 0 and finite", fail();
    if (std::isnan(term.t_begin) || std::isnan(term.t_end) || !(term.t_end > term.t_begin))
      return out << "window [" << term.t_begin << ", " << term.t_end << "] s needs t_end > t_begin", fail();
    std::set<std::size_t> windowed;
    for (const TimeSeriesResidual::DropWindow& window : term.windows) {
      if (window.drop >= drops.size())
        return out << "windows: drop " << window.drop << " does not exist (" << drops.size() << " drops)", fail();
      if (term.drop != kEveryDrop && window.drop != term.drop)
        return out << "windows: " << drops[window.drop].Label(window.drop) << " is not the term's drop "
                   << term.drop,
               fail();
      if (!windowed.insert(window.drop).second)
        return out << "windows: " << drops[window.drop].Label(window.drop) << " has two windows", fail();
      if (std::isnan(window.t_begin) || std::isnan(window.t_end) || !(window.t_end > window.t_begin))
        return out << "windows: " << drops[window.drop].Label(window.drop) << ": [" << window.t_begin << ", "
                   << window.t_end << "] s needs t_end > t_begin",
               fail();
    }
    // one sensor, one gain: every term of a channel fits it or none does
    for (std::size_t other = 0; other < k; ++other)
      if (time_series[other].channel == term.channel && time_series[other].estimate_gain != term.estimate_gain)
        return out << "estimate_gain " << (term.estimate_gain ? "true" : "false") << " but time_series[" << other
                   << "] of the same channel says " << (term.estimate_gain ? "false" : "true")
                   << ": a channel's gain is one per sensor, shared by all its terms",
               fail();
    out.str("");
  }
  for (std::size_t k = 0; k < features.size(); ++k) {
    const FeatureResidual& term = features[k];
    out << "features[" << k << "] '" << FeatureKindName(term.kind) << "': ";
    if (term.drop != kEveryDrop && term.drop >= drops.size())
      return out << "drop " << term.drop << " does not exist (" << drops.size() << " drops)", fail();
    if (!(term.sigma > 0) || !std::isfinite(term.sigma))
      return out << "sigma " << term.sigma << " must be > 0 and finite", fail();
    if (term.t_begin && term.t_end && !(*term.t_end > *term.t_begin))
      return out << "window [" << *term.t_begin << ", " << *term.t_end << "] s needs t_end > t_begin", fail();
    if (!(term.contact_threshold >= 0) || !std::isfinite(term.contact_threshold))
      return out << "contact_threshold " << term.contact_threshold << " N must be >= 0 (0 = automatic)", fail();
    if (!(term.peak_half_width > 0)) return out << "peak_half_width " << term.peak_half_width << " s must be > 0", fail();
    if (term.max_events < 0) return out << "max_events " << term.max_events << " must be >= 0", fail();
    if (term.kind != FeatureKind::kBounceTimes && term.measured.size() > 1)
      return out << "takes one measured value, not " << term.measured.size(), fail();
    for (double value : term.measured)
      if (!std::isfinite(value)) return out << "measured value " << value << " is not finite", fail();
    out.str("");
  }
  return true;
}

}  // namespace tdb::calibration
