#include "study/calibration_verdicts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "calibration/features.h"

namespace tdb::study {
namespace {

namespace cal = tdb::calibration;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What every verdict of the estimate says when the fit reached none.
std::string NoEstimate(const cal::CalibrationResult& result) {
  return std::string("not computed: the fit reached no estimate (") + cal::CalibrationStatusName(result.status) + ")";
}

// A verdict of a dimensionless quantity (sigmas, a fraction, a count) against `limit`, not judged until judged.
Verdict Check(std::string name, std::string title, double limit, std::string limit_text) {
  Verdict v;
  v.name = std::move(name);
  v.title = std::move(title);
  v.unit = "-";
  v.limit = limit;
  v.limit_text = std::move(limit_text);
  return v;
}

Verdict NotJudged(Verdict v, std::string reason) {
  v.state = VerdictState::kNotJudged;
  v.value_text = "n/a";
  v.reason = std::move(reason);
  return v;
}

std::string Percent(double fraction) { return fmt::format("{:.3g} %", 100 * fraction); }

int Iterations(const cal::CalibrationResult& result) {
  return result.history.empty() ? 0 : result.history.back().iteration;
}

Verdict FitVerdict(const cal::CalibrationResult& result) {
  Verdict v = Check("fit", "fit", kNaN, "converged");
  const char* status = cal::CalibrationStatusName(result.status);
  v.value_text = result.ceres_termination.empty()
                     ? fmt::format("{} (Ceres not run)", status)
                     : fmt::format("{} ({} iterations, Ceres {})", status, Iterations(result), result.ceres_termination);
  switch (result.status) {
    case cal::CalibrationStatus::kConverged:
      v.state = VerdictState::kPass;
      v.reason = result.ceres_message;
      break;
    case cal::CalibrationStatus::kNoConvergence:
      v.state = VerdictState::kReview;
      v.reason = "the iteration limit stopped the fit: the estimates are the best point found, not a verified minimum "
                 "(raise calibrate.max_iterations)";
      break;
    case cal::CalibrationStatus::kInvalidInput:
    case cal::CalibrationStatus::kSimulationFailure:
    case cal::CalibrationStatus::kSolverFailure:
      v.state = VerdictState::kFail;
      v.reason = result.message.empty() ? result.ceres_message : result.message;
      break;
  }
  return v;
}

// The names of the residual terms: the problem's (a failed fit computed none of them), then any the result has
// besides.
std::vector<std::string> TermNames(const cal::CalibrationProblem& problem, const cal::CalibrationResult& result) {
  std::vector<std::string> names;
  auto add = [&names](const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  };
  for (const cal::TimeSeriesResidual& term : problem.time_series) add(term.channel);
  for (const cal::FeatureResidual& term : problem.features) add(cal::FeatureKindName(term.kind));
  for (const cal::ResidualSummary& r : result.residuals) add(r.name);
  return names;
}

// The residual scatter of one channel (time series) or feature over the drops that recorded it.
Verdict ResidualVerdict(const std::string& name, const cal::CalibrationResult& result) {
  // in sigmas; the limit is the side of the band it is judged against (below)
  Verdict v = Check("residual_rms." + name, "residual RMS of " + name, kNaN,
                    fmt::format("{} ... {} sigma (fail above {})", kLowestNormalizedRms, kHighestNormalizedRms,
                                kFailingNormalizedRms));
  if (!result.ok()) return NotJudged(v, NoEstimate(result));
  double low = kInf, high = -kInf;
  int terms = 0;
  bool known = true;
  for (const cal::ResidualSummary& r : result.residuals) {
    if (r.name != name) continue;
    ++terms;
    known = known && std::isfinite(r.normalized_rms);
    low = std::min(low, r.normalized_rms);
    high = std::max(high, r.normalized_rms);
  }
  if (terms == 0) return NotJudged(v, "no drop gave this term a residual");
  if (!known) return NotJudged(v, "not computed (a residual is not a number)");
  // the side of the band it is nearer to (or beyond), relative to that limit
  const double above = (kHighestNormalizedRms - high) / kHighestNormalizedRms;
  const double below = (low - kLowestNormalizedRms) / kLowestNormalizedRms;
  v.value = below < above ? low : high;
  v.limit = below < above ? kLowestNormalizedRms : kHighestNormalizedRms;
  v.margin = std::min(above, below);
  v.value_text = terms > 1 ? fmt::format("{:.3g} to {:.3g} sigma ({} drops)", low, high, terms)
                           : fmt::format("{:.3g} sigma", high);
  v.state = NormalizedRmsState(low, high);
  v.reason = high > kHighestNormalizedRms ? "the model misses the recording by more than its noise, or sigma is understated"
             : low < kLowestNormalizedRms ? "smaller than the stated noise: sigma is overstated, the standard errors too wide"
                                          : "the residuals scatter as the stated sensor noise";
  return v;
}

Verdict BoundVerdict(const cal::CalibrationResult& result) {
  Verdict v = Check("estimates_on_bound", "estimates on a bound", 0, "none");  // a count
  if (!result.ok()) return NotJudged(v, NoEstimate(result));
  std::string list;
  int count = 0;
  for (const cal::ParameterEstimate& e : result.estimates)
    if (e.at_bound) list += (count++ ? ", " : "") + e.name;
  v.value = count;
  v.value_text = count == 0 ? "none" : list;
  v.state = count == 0 ? VerdictState::kPass : VerdictState::kReview;
  v.reason = count == 0 ? "every estimate lies inside its bounds"
                        : "an estimate on its bound is held there, not fitted: its standard error is not valid (widen "
                          "the bound, or fix the key)";
  return v;
}

Verdict PrecisionVerdict(const cal::CalibrationResult& result) {
  Verdict v = Check("relative_standard_error", "largest relative standard error", kRelativeSeLimit,
                    fmt::format("<= {:.0f} %", 100 * kRelativeSeLimit));
  if (!result.ok()) return NotJudged(v, NoEstimate(result));
  const cal::ParameterEstimate* worst = nullptr;
  double largest = -kInf;
  for (const cal::ParameterEstimate& e : result.estimates) {
    // +inf in a rank-deficient direction, NaN without residual degrees of freedom: both are not known at all
    const double relative = std::isfinite(e.relative_standard_error) ? e.relative_standard_error : kInf;
    if (!worst || relative > largest) worst = &e, largest = relative;
  }
  if (!worst) return NotJudged(v, "no parameter was estimated");
  v.value = largest;
  v.margin = (v.limit - v.value) / v.limit;
  v.value_text = std::isfinite(largest) ? fmt::format("{} ({})", Percent(largest), worst->name)
                                        : fmt::format("not determined ({})", worst->name);
  v.state = largest <= kRelativeSeLimit ? VerdictState::kPass : VerdictState::kReview;
  v.reason = std::isfinite(largest)
                 ? "1 standard error over the estimate (for a log-scaled key: the SE of its logarithm)"
                 : "the standard error of " + worst->name +
                       " is not determined (a rank-deficient direction, or no residual degrees of freedom)";
  return v;
}

Verdict CorrelationVerdict(const cal::CalibrationResult& result) {
  Verdict v = Check("correlation", "strongest correlation", kCorrelationLimit, fmt::format("|r| < {}", kCorrelationLimit));
  if (!result.ok()) return NotJudged(v, NoEstimate(result));
  v.reason = "over every fitted quantity (parameters, sensor offsets, gains, time offsets): a pair near +-1 is fitted only in combination";
  const Eigen::MatrixXd& r = result.correlation;
  auto label = [&result](Eigen::Index i) {
    return static_cast<std::size_t>(i) < result.correlation_labels.size() ? result.correlation_labels[i]
                                                                          : std::to_string(i + 1);
  };
  if (r.rows() < 2) {
    // nothing to be confused with: a single fitted quantity is judged by its standard error alone
    v.state = VerdictState::kPass;
    v.value_text = "no pair (one fitted quantity)";
    return v;
  }
  double strongest = std::nan("");
  Eigen::Index first = 0, second = 0;
  for (Eigen::Index i = 0; i < r.rows(); ++i)
    for (Eigen::Index j = i + 1; j < r.cols(); ++j)
      if (std::isfinite(r(i, j)) && !(std::abs(r(i, j)) <= std::abs(strongest))) strongest = r(i, j), first = i, second = j;
  if (!std::isfinite(strongest))
    return NotJudged(v, "no correlation was computed (the covariance is rank-deficient: see identifiability)");
  v.value = std::abs(strongest);
  v.margin = (v.limit - v.value) / v.limit;
  v.value_text = fmt::format("{:+.3f} ({} / {})", strongest, label(first), label(second));
  v.state = v.value < kCorrelationLimit ? VerdictState::kPass : VerdictState::kReview;
  return v;
}

Verdict IdentifiabilityVerdict(const cal::CalibrationResult& result) {
  Verdict v = Check("identifiability", "identifiability", 0, "identifiable, no warning");  // a count of warnings
  if (!result.ok()) return NotJudged(v, NoEstimate(result));
  const std::size_t warnings = result.warnings.size();
  v.value = static_cast<double>(warnings);
  v.value_text = result.identifiable ? (warnings == 0 ? "yes, no warning" : fmt::format("yes, {} warning(s)", warnings))
                                     : fmt::format("no ({} warning(s))", warnings);
  v.state = result.identifiable && warnings == 0 ? VerdictState::kPass : VerdictState::kReview;
  v.reason = warnings == 0 ? (result.identifiable ? "no identifiability warning" : "the covariance is rank-deficient")
                           : result.warnings.front() +
                                 (warnings > 1 ? fmt::format(" (and {} more warning(s))", warnings - 1)
                                               : std::string());
  return v;
}

Verdict FailedSimulationsVerdict(const cal::CalibrationResult& result) {
  Verdict v = Check("failed_simulations", "failed simulations", 0, "0");  // a count
  if (result.simulations == 0) return NotJudged(v, "nothing was simulated");
  v.value = static_cast<double>(result.failed_simulations);
  v.value_text = fmt::format("{} of {}", result.failed_simulations, result.simulations);
  v.state = result.failed_simulations == 0 ? VerdictState::kPass : VerdictState::kReview;
  v.reason = result.failed_simulations == 0 ? "every simulation of the fit ran to its end" : result.last_failure;
  return v;
}

// Only when a posterior was sampled (calibrate.posterior): its convergence (calibration/posterior.h).
Verdict PosteriorVerdict(const cal::CalibrationResult& result) {
  Verdict v = Check("posterior", "posterior sample", cal::kPosteriorMaxRhat,
                    fmt::format("R-hat < {}, effective samples >= {}", cal::kPosteriorMaxRhat, cal::kPosteriorMinEss));
  const cal::Posterior& posterior = result.posterior;
  double worst_rhat = 0;
  for (const cal::PosteriorParameter& p : posterior.parameters) worst_rhat = std::max(worst_rhat, p.rhat);
  if (posterior.parameters.empty()) return NotJudged(v, posterior.diagnosis.empty() ? "no sample" : posterior.diagnosis);
  v.value = worst_rhat;
  v.value_text = fmt::format("{} (largest R-hat {:.3g})", posterior.converged ? "converged" : "not converged", worst_rhat);
  v.state = posterior.converged ? VerdictState::kPass : VerdictState::kReview;
  v.reason = posterior.converged ? "the walkers agree and the sample is large enough to read its quantiles"
                                 : posterior.diagnosis + "; raise calibrate.posterior.steps";
  return v;
}

}  // namespace

std::optional<Verdict> ValidationVerdict(const cal::ValidationResult& validation) {
  if (!validation.applicable) return std::nullopt;
  // a count of the held-out drops not predicted within their band
  Verdict v = Check("validation", "leave-one-drop-out validation", 0,
                    fmt::format("every held-out drop inside its {:.3g} % band", 100 * validation.options.band_probability));
  if (!validation.computed) return NotJudged(v, "not computed: " + validation.skipped);
  std::string missed;
  int failed = 0;
  for (const cal::HeldOutDrop& d : validation.drops)
    if (!d.predicted) {
      missed += fmt::format("{}drop {}{}: {}", failed ? "; " : "", d.drop, d.drop_name.empty() ? "" : " '" + d.drop_name + "'",
                            d.reason);
      ++failed;
    }
  v.value = failed;
  v.value_text = fmt::format("{} of {} predicted", validation.drops.size() - failed, validation.drops.size());
  v.state = failed == 0 ? VerdictState::kPass : VerdictState::kReview;
  v.reason = failed == 0 ? "the model fitted to the other drops predicts each drop within its band (normalized RMS "
                           "under the chi-square limit, enough samples inside)"
                         : "the calibrated model does not predict every drop it was not fitted to: " + missed;
  return v;
}

VerdictState NormalizedRmsState(double lowest, double highest) {
  if (!std::isfinite(lowest) || !std::isfinite(highest)) return VerdictState::kNotJudged;
  if (highest > kFailingNormalizedRms) return VerdictState::kFail;
  if (lowest >= kLowestNormalizedRms && highest <= kHighestNormalizedRms) return VerdictState::kPass;
  return VerdictState::kReview;
}

std::vector<Verdict> JudgeCalibration(const cal::CalibrationProblem& problem, const cal::CalibrationResult& result) {
  std::vector<Verdict> verdicts = {FitVerdict(result)};
  for (const std::string& name : TermNames(problem, result)) verdicts.push_back(ResidualVerdict(name, result));
  verdicts.push_back(BoundVerdict(result));
  verdicts.push_back(PrecisionVerdict(result));
  verdicts.push_back(CorrelationVerdict(result));
  verdicts.push_back(IdentifiabilityVerdict(result));
  verdicts.push_back(FailedSimulationsVerdict(result));
  if (result.posterior.computed) verdicts.push_back(PosteriorVerdict(result));
  return verdicts;
}

}  // namespace tdb::study
