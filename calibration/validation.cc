#include "calibration/validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include <Eigen/Dense>

#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"
#include "core/parallel_for.h"

namespace tdb::calibration {
namespace {

using internal::Num;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// the standard normal quantile of probability q in (0, 1), by bisection of the CDF (to ~1e-12: plenty for limits)
double NormalQuantile(double q) {
  double lo = -40, hi = 40;
  for (int k = 0; k < 200 && hi - lo > 1e-12; ++k) {
    const double mid = 0.5 * (lo + hi);
    (NormalCdf(mid) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The q-quantile of the equal mixture of N(centre_k, sd^2): the predictive distribution of one measured sample,
// the parameter samples blurred by the sensor noise. Bisection of the mixture's CDF.
double MixtureQuantile(const std::vector<double>& centres, double sd, double q) {
  const auto [min_it, max_it] = std::minmax_element(centres.begin(), centres.end());
  double lo = *min_it - 10 * sd, hi = *max_it + 10 * sd;
  const double inv = 1.0 / static_cast<double>(centres.size());
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    double cdf = 0;
    for (double c : centres) cdf += NormalCdf((mid - c) / sd);
    (cdf * inv < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Reproducible standard normals: Box-Muller on a std::mt19937_64 (53-bit uniforms in (0, 1)).
class Normals {
 public:
  explicit Normals(std::uint64_t seed) : engine_(seed) {}
  double Uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  double Next() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2 * std::log(Uniform())), angle = 2 * M_PI * Uniform();
    spare_ = r * std::sin(angle);
    have_spare_ = true;
    return r * std::cos(angle);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool have_spare_ = false;
};

// The residual terms of `problem` that apply to the drops `keep` (in that order), re-indexed to them.
CalibrationProblem SubProblem(const CalibrationProblem& problem, const std::vector<std::size_t>& keep,
                              bool with_features) {
  CalibrationProblem sub;
  sub.model = problem.model;
  sub.parameters = problem.parameters;
  auto index_of = [&keep](std::size_t drop) -> std::optional<std::size_t> {
    if (drop == kEveryDrop) return kEveryDrop;
    const auto it = std::find(keep.begin(), keep.end(), drop);
    if (it == keep.end()) return std::nullopt;
    return static_cast<std::size_t>(it - keep.begin());
  };
  for (std::size_t d : keep) sub.drops.push_back(problem.drops[d]);
  for (TimeSeriesResidual term : problem.time_series)
    if (const auto index = index_of(term.drop)) term.drop = *index, sub.time_series.push_back(term);
  if (with_features)
    for (FeatureResidual term : problem.features)
      if (const auto index = index_of(term.drop)) term.drop = *index, sub.features.push_back(term);
  return sub;
}

// Sampling coordinate of a parameter: ln(value) when log-scaled (the fit's own), else the value.
double ToSampling(const FittedParameter& p, double x) { return p.log_scale ? std::log(x) : x; }
double FromSampling(const FittedParameter& p, double s) { return p.log_scale ? std::exp(s) : s; }
double SamplingLower(const FittedParameter& p) {
  return p.log_scale ? (p.lower > 0 ? std::log(p.lower) : -kInfinity) : p.lower;
}
double SamplingUpper(const FittedParameter& p) { return p.log_scale ? std::log(p.upper) : p.upper; }

// The parameter sets to simulate: row 0 the estimate, then `count` samples (see the header).
struct Draws {
  std::vector<std::vector<double>> values;  // [SI] per set, per parameter
  std::vector<std::string> over_range;      // parameters drawn over their whole range
  std::string impossible;                   // non-empty: no finite band (an unidentified, unbounded parameter)
};

Draws DrawParameters(const std::vector<FittedParameter>& parameters, const CalibrationResult& sub, int count,
                     std::uint64_t seed) {
  Draws draws;
  const std::size_t p = parameters.size();
  std::vector<double> centre(p);
  std::vector<std::size_t> gaussian, uniform;
  for (std::size_t j = 0; j < p; ++j) {
    const ParameterEstimate& e = sub.estimates[j];
    centre[j] = ToSampling(parameters[j], e.value);
    const bool known = e.identifiable && std::isfinite(e.standard_error) && sub.covariance.rows() > static_cast<Eigen::Index>(j) &&
                       std::isfinite(sub.covariance(j, j));
    (known ? gaussian : uniform).push_back(j);
  }
  for (std::size_t j : uniform) {
    draws.over_range.push_back(parameters[j].name);
    if (!std::isfinite(SamplingLower(parameters[j])) || !std::isfinite(SamplingUpper(parameters[j])))
      draws.impossible = parameters[j].name + " is not identified by the other drops and has no finite bounds to " +
                         "sample (the prediction band is unbounded)";
  }
  // covariance of the identified parameters in sampling coordinates: C_ln = C / (x_i x_j) for log-scaled ones
  const auto g = static_cast<Eigen::Index>(gaussian.size());
  Eigen::MatrixXd cov(g, g);
  for (Eigen::Index a = 0; a < g; ++a)
    for (Eigen::Index b = 0; b < g; ++b) {
      const std::size_t i = gaussian[a], j = gaussian[b];
      double c = sub.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      if (parameters[i].log_scale) c /= sub.estimates[i].value;
      if (parameters[j].log_scale) c /= sub.estimates[j].value;
      cov(a, b) = std::isfinite(c) ? c : 0.0;
    }
  // a square root that tolerates a semi-definite matrix (a rounding-negative eigenvalue counts as 0)
  Eigen::MatrixXd root = Eigen::MatrixXd::Zero(g, g);
  if (g > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (cov + cov.transpose()));
    root = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  draws.values.push_back({});
  for (std::size_t j = 0; j < p; ++j) draws.values[0].push_back(sub.estimates[j].value);
  Normals normals(seed);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd z(g);
    for (Eigen::Index a = 0; a < g; ++a) z(a) = normals.Next();
    const Eigen::VectorXd step = root * z;
    std::vector<double> s = centre;
    for (Eigen::Index a = 0; a < g; ++a) s[gaussian[a]] += step(a);
    for (std::size_t j : uniform) {
      const double lo = SamplingLower(parameters[j]), hi = SamplingUpper(parameters[j]);
      const double u = normals.Uniform();
      s[j] = std::isfinite(lo) && std::isfinite(hi) ? lo + u * (hi - lo) : centre[j];
    }
    std::vector<double> x(p);
    for (std::size_t j = 0; j < p; ++j) {
      const double clipped = std::clamp(s[j], SamplingLower(parameters[j]), SamplingUpper(parameters[j]));
      x[j] = std::clamp(FromSampling(parameters[j], clipped), parameters[j].lower, parameters[j].upper);
    }
    draws.values.push_back(std::move(x));
  }
  return draws;
}

// s_c: the sub-fit's RMS / sigma of `channel` over the drops it fitted (1 when it fitted none of it)
double NoiseScale(const CalibrationResult& sub, const std::string& channel) {
  double sum = 0;
  std::size_t n = 0;
  for (const ResidualSummary& r : sub.residuals)
    if (!r.feature && r.name == channel && std::isfinite(r.normalized_rms))
      sum += static_cast<double>(r.count) * r.normalized_rms * r.normalized_rms, n += r.count;
  return n > 0 && sum > 0 ? std::sqrt(sum / static_cast<double>(n)) : 1.0;
}

// Predicts held-out drop `d` from the sub-fit `sub` (over the problem's parameters, warm-started copies).
void Predict(const CalibrationProblem& problem, std::size_t d, const std::vector<FittedParameter>& parameters,
             const CalibrationOptions& options, const ValidationOptions& validation, const CalibrationResult& sub,
             HeldOutDrop* out) {
  CalibrationProblem held = SubProblem(problem, {d}, /*with_features=*/false);
  held.parameters = parameters;
  if (held.time_series.empty()) {
    out->reason = "not scored: no time-series term applies to this drop (features are not scored)";
    return;
  }
  internal::Setup setup;
  std::string why;
  if (!internal::BuildSetup(held, options, &setup, &why)) {
    out->reason = "not scored: " + why;
    return;
  }
  const Draws draws = DrawParameters(parameters, sub, validation.samples, validation.seed + d);
  out->sampled_over_range = draws.over_range;
  if (!draws.impossible.empty()) {
    out->reason = "not predicted: " + draws.impossible;
    return;
  }
  internal::Evaluator evaluator(held, setup, options.threads);
  std::vector<internal::SimulationOutcome> runs(draws.values.size());
  ParallelFor(draws.values.size(), options.threads, [&](std::size_t k) {
    std::vector<double> u(parameters.size());
    for (std::size_t j = 0; j < parameters.size(); ++j) u[j] = internal::ToFitted(parameters[j], draws.values[k][j]);
    runs[k] = evaluator.Run(0, u);
  });
  out->simulations += evaluator.simulations();
  if (!runs[0].ok) {
    out->reason = "not predicted: the held-out drop failed to simulate at the sub-fit's estimate: " + runs[0].failure;
    return;
  }
  std::vector<std::size_t> good;
  for (std::size_t k = 1; k < runs.size(); ++k)
    if (runs[k].ok) good.push_back(k);
  out->samples = static_cast<int>(good.size());
  out->failed_samples = static_cast<int>(runs.size() - 1 - good.size());
  if (good.size() < 2) {
    out->reason = "not predicted: fewer than 2 of the " + std::to_string(runs.size() - 1) +
                  " sampled parameter sets simulated (" + evaluator.last_failure() + ")";
    return;
  }
  const double z_band = NormalQuantile(0.5 * (1 + validation.band_probability));
  const double q_low = 0.5 * (1 - validation.band_probability), q_high = 1 - q_low;
  for (const internal::SeriesTerm& term : setup.series) {
    ChannelPrediction c;
    c.channel = term.channel;
    const Channel* simulated = runs[0].result->series.Find(term.channel);
    c.unit = simulated ? simulated->unit : "";
    c.sigma = term.sigma;
    c.noise_scale = NoiseScale(sub, term.channel);
    const double noise = term.sigma * c.noise_scale;
    const std::size_t n = term.times.size();
    c.times = term.times;
    c.measured = term.measured;
    // simulated = measured + r sigma (Evaluator's raw residuals are (simulated - measured) / sigma)
    auto value = [&](std::size_t k, std::size_t i) { return term.measured[i] + runs[k].residuals[term.first + i] * term.sigma; };
    c.offset_fitted = term.offset >= 0;
    if (c.offset_fitted) {
      double sum = 0;
      for (std::size_t i = 0; i < n; ++i) sum += term.measured[i] - value(0, i);
      c.offset = sum / static_cast<double>(n);
    }
    double z2 = 0;
    std::size_t inside = 0;
    std::vector<double> centres(good.size());
    for (std::size_t i = 0; i < n; ++i) {
      double mean = 0;
      for (std::size_t m = 0; m < good.size(); ++m) centres[m] = value(good[m], i) + c.offset, mean += centres[m];
      mean /= static_cast<double>(good.size());
      double var = 0;
      for (double y : centres) var += (y - mean) * (y - mean);
      var /= static_cast<double>(good.size() - 1);
      const double sd = std::sqrt(var + noise * noise);
      const double predicted = value(0, i) + c.offset;
      // the band: quantiles of the mixture; without parameter spread it is predicted +- z sigma_eff
      const double low = var > 0 ? MixtureQuantile(centres, noise, q_low) : predicted - z_band * noise;
      const double high = var > 0 ? MixtureQuantile(centres, noise, q_high) : predicted + z_band * noise;
      c.predicted.push_back(predicted);
      c.low.push_back(low);
      c.high.push_back(high);
      c.total_sd.push_back(sd);
      const double z = (term.measured[i] - predicted) / sd;
      z2 += z * z;
      if (term.measured[i] >= low && term.measured[i] <= high) ++inside;
    }
    c.normalized_rms = std::sqrt(z2 / static_cast<double>(n));
    c.fraction_inside = static_cast<double>(inside) / static_cast<double>(n);
    c.rms_limit = NormalizedRmsLimit(n, validation.rms_tail_probability);
    c.predicted_ok = c.normalized_rms <= c.rms_limit && c.fraction_inside >= validation.min_fraction_inside &&
                     c.noise_scale <= validation.max_noise_scale;
    out->channels.push_back(std::move(c));
  }
  out->scored = !out->channels.empty();
  out->predicted = out->scored;
  std::ostringstream reason;
  for (const ChannelPrediction& c : out->channels) {
    if (c.predicted_ok) continue;
    out->predicted = false;
    // only the criteria it fails
    std::vector<std::string> failed;
    if (!(c.normalized_rms <= c.rms_limit))
      failed.push_back("normalized RMS " + Num(c.normalized_rms, 3) + " > " + Num(c.rms_limit, 3));
    if (!(c.fraction_inside >= validation.min_fraction_inside))
      failed.push_back(Num(100 * c.fraction_inside, 3) + " % inside the band < " + Num(100 * validation.min_fraction_inside, 3) + " %");
    if (!(c.noise_scale <= validation.max_noise_scale))
      failed.push_back("the fit to the other drops leaves " + Num(c.noise_scale, 3) + " sigma in it (above " +
                       Num(validation.max_noise_scale, 3) + ": it misses them, its band is no test)");
    reason << (reason.tellp() > 0 ? "; " : "") << c.channel << ": ";
    for (std::size_t k = 0; k < failed.size(); ++k) reason << (k ? ", " : "") << failed[k];
  }
  out->reason = out->predicted ? "predicted within its band in every channel"
                               : "not predicted within its band: " + reason.str();
}

}  // namespace

const char* ValidationModeName(ValidationMode mode) {
  return mode == ValidationMode::kNone ? "none" : "leave_one_drop_out";
}

std::optional<ValidationMode> ValidationModeFromName(const std::string& name) {
  if (name == "none") return ValidationMode::kNone;
  if (name == "leave_one_drop_out") return ValidationMode::kLeaveOneDropOut;
  return std::nullopt;
}

bool ValidationOptions::IsValid(std::string* why) const {
  std::ostringstream error;
  if (samples < 2) error << "samples must be >= 2, got " << samples;
  else if (!(band_probability > 0 && band_probability < 1)) error << "band_probability must be in (0, 1), got " << band_probability;
  else if (!(min_fraction_inside > 0 && min_fraction_inside <= 1))
    error << "min_fraction_inside must be in (0, 1], got " << min_fraction_inside;
  else if (!(rms_tail_probability > 0 && rms_tail_probability < 0.5))
    error << "rms_tail_probability must be in (0, 0.5), got " << rms_tail_probability;
  else if (max_iterations < 1) error << "max_iterations must be >= 1, got " << max_iterations;
  else if (!(max_noise_scale >= 1)) error << "max_noise_scale must be >= 1, got " << max_noise_scale;
  if (error.tellp() == 0) return true;
  if (why) *why = error.str();
  return false;
}

bool ValidationResult::all_predicted() const {
  if (!applicable) return true;  // nothing to predict
  return computed && std::all_of(drops.begin(), drops.end(), [](const HeldOutDrop& d) { return d.predicted; });
}

std::string HeldOutDropLine(const HeldOutDrop& d) {
  std::ostringstream out;
  out << "  held out drop " << d.drop << (d.drop_name.empty() ? "" : " '" + d.drop_name + "'") << ": "
      << (d.predicted ? "predicted" : d.scored ? "NOT PREDICTED" : "not scored") << " (fit to the others "
      << CalibrationStatusName(d.status);
  for (const ParameterEstimate& e : d.estimates) out << ", " << e.name << " = " << Num(e.value, 4) << " " << e.unit;
  out << "; " << Num(d.wall_time_s, 3) << " s)\n";
  for (const ChannelPrediction& c : d.channels)
    out << "    " << c.channel << ": normalized RMS " << Num(c.normalized_rms, 3) << " (limit " << Num(c.rms_limit, 3)
        << "), " << Num(100 * c.fraction_inside, 3) << " % inside the band"
        << (c.offset_fitted ? ", offset fitted on it " + Num(c.offset, 3) + " " + c.unit : std::string())
        << (c.predicted_ok ? "" : "  [outside its band]") << "\n";
  if (!d.sampled_over_range.empty()) {
    out << "    sampled over the whole allowed range (not identified by the other drops):";
    for (const std::string& name : d.sampled_over_range) out << " " << name;
    out << "\n";
  }
  if (!d.predicted) out << "    " << d.reason << "\n";
  return out.str();
}

std::string ValidationResult::BriefReport() const {
  if (!computed) return skipped.empty() || options.mode == ValidationMode::kNone ? "" : "validation: not computed: " + skipped + "\n";
  std::ostringstream out;
  int predicted = 0;
  for (const HeldOutDrop& d : drops) predicted += d.predicted ? 1 : 0;
  out << "leave-one-drop-out validation: " << predicted << " of " << drops.size() << " held-out drops predicted within "
      << "their " << Num(100 * options.band_probability, 3) << " % band (" << options.samples
      << " parameter samples each, " << simulations << " simulations, " << Num(wall_time_s, 3) << " s)\n";
  for (const HeldOutDrop& d : drops) out << HeldOutDropLine(d);
  return out.str();
}

double NormalizedRmsLimit(std::size_t count, double tail_probability) {
  if (count == 0) return kNaN;
  // Wilson-Hilferty: (chi2_k / k)^(1/3) is close to normal with mean 1 - 2/(9k) and variance 2/(9k)
  const double k = static_cast<double>(count), v = 2.0 / (9.0 * k);
  const double base = std::max(1 - v + NormalQuantile(1 - tail_probability) * std::sqrt(v), 0.0);
  return std::sqrt(base * base * base);
}

ValidationResult LeaveOneDropOut(const CalibrationProblem& problem, const CalibrationOptions& options,
                                 const CalibrationResult& full, const ValidationOptions& validation) {
  ValidationResult result;
  result.options = validation;
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (validation.mode == ValidationMode::kNone) {
    result.skipped = "validation: none";
    return result;
  }
  if (!validation.IsValid(&why)) {
    result.skipped = "invalid validation options: " + why;
    return result;
  }
  if (problem.drops.size() < 2) {
    result.skipped = "one drop: nothing to hold out";
    return result;
  }
  if (problem.time_series.empty()) {
    result.skipped = "no time-series term: only time series are scored, not features";
    return result;
  }
  result.applicable = true;
  if (!full.ok() || full.estimates.size() != problem.parameters.size()) {
    result.skipped = std::string("the fit reached no estimate (") + CalibrationStatusName(full.status) + ")";
    return result;
  }
  result.computed = true;
  // the sub-fits: warm-started at the full fit's estimates, no profiles, no progress lines
  std::vector<FittedParameter> parameters = problem.parameters;
  for (std::size_t j = 0; j < parameters.size(); ++j) parameters[j].initial = full.estimates[j].value;
  CalibrationOptions sub_options = options;
  sub_options.profile_points = 0;
  sub_options.posterior.steps = 0;  // the posterior is the full fit's, not each sub-fit's
  sub_options.posterior.on_step = nullptr;
  sub_options.starts = 1;  // warm-started at the full fit's estimate: the multi-start is the full fit's
  sub_options.on_start = nullptr;
  sub_options.on_iteration = nullptr;
  sub_options.max_iterations = std::min(options.max_iterations, validation.max_iterations);
  for (std::size_t d = 0; d < problem.drops.size(); ++d) {
    const auto drop_start = std::chrono::steady_clock::now();
    HeldOutDrop held;
    held.drop = d;
    held.drop_name = problem.drops[d].name;
    std::vector<std::size_t> others;
    for (std::size_t k = 0; k < problem.drops.size(); ++k)
      if (k != d) others.push_back(k);
    CalibrationProblem sub_problem = SubProblem(problem, others, /*with_features=*/true);
    sub_problem.parameters = parameters;
    const CalibrationResult sub = Calibrate(sub_problem, sub_options);
    held.status = sub.status;
    held.message = sub.message;
    held.estimates = sub.estimates;
    held.simulations = sub.simulations;
    if (!sub.ok() || sub.estimates.size() != parameters.size()) {
      held.reason = std::string("not predicted: the fit to the other drops failed (") + CalibrationStatusName(sub.status) +
                    "): " + sub.message;
    } else {
      Predict(problem, d, parameters, options, validation, sub, &held);
    }
    held.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - drop_start).count();
    result.simulations += held.simulations;
    if (validation.on_drop) validation.on_drop(held);
    result.drops.push_back(std::move(held));
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace tdb::calibration
