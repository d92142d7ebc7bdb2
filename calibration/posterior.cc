// Posterior sampling (posterior.h): the affine-invariant stretch move of Goodman and Weare (2010) on the model
// coordinates, the walkers in two halves moved in turn (Foreman-Mackey et al. 2013), the proposals of a half
// drawn first from one seeded generator and then evaluated in parallel, so that the sample does not depend on the
// number of threads.
#include "calibration/posterior.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include "calibration/calibration.h"
#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"
#include "calibration/nuisance.h"
#include "core/parallel_for.h"

namespace tdb::calibration {

bool PosteriorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (steps < 0) return fail("posterior steps is " + std::to_string(steps) + "; allowed: >= 0 (0 = off)");
  if (walkers != 0 && (walkers < 4 || walkers % 2 != 0))
    return fail("posterior walkers is " + std::to_string(walkers) + "; allowed: 0 (automatic) or an even number >= 4");
  if (!(burn_in >= 0 && burn_in <= 0.9))
    return fail("posterior burn_in is " + internal::Num(burn_in) + "; allowed: 0 to 0.9 (a fraction of the steps)");
  if (!(stretch > 1 && std::isfinite(stretch)))
    return fail("posterior stretch is " + internal::Num(stretch) + "; allowed: > 1");
  return true;
}

namespace internal {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxStoredDraws = 2000;

// Uniform (0, 1) from 32 bits of std::mt19937: the same numbers on every platform.
class Uniform {
 public:
  explicit Uniform(std::uint32_t seed) : engine_(seed) {}
  double operator()() { return (static_cast<double>(engine_()) + 0.5) / 4294967296.0; }
  std::size_t Index(std::size_t n) { return std::min(n - 1, static_cast<std::size_t>((*this)() * n)); }

 private:
  std::mt19937 engine_;
};

// ln p at model coordinates: -cost / s^2 with the nuisance coordinates re-fitted; -inf outside the bounds or
// when a simulation fails. One per task: its cost function has its own cache.
class LogDensity {
 public:
  LogDensity(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
             const Evaluator& evaluator, const std::vector<double>& nuisance, double scale)
      : problem_(problem), setup_(setup), cost_(problem, setup, options, evaluator),
        nuisance_(nuisance), scale_(scale) {
    cost_.HoldModelCoordinates();  // the nuisance re-fit needs no model columns
  }

  double operator()(const std::vector<double>& model, bool* failed) {
    *failed = false;
    const std::size_t p = setup_.parameters, q = nuisance_.size();
    for (std::size_t j = 0; j < p; ++j)
      if (!(model[j] >= FittedLower(problem_.parameters[j]) && model[j] <= FittedUpper(problem_.parameters[j])))
        return kNegInf;  // outside the prior's support: no simulation
    std::vector<double> x(model);
    x.insert(x.end(), nuisance_.begin(), nuisance_.end());
    double cost = 0;
    if (q == 0) {
      const double* blocks[] = {x.data()};
      std::vector<double> r(setup_.residuals);
      if (!cost_.Evaluate(blocks, r.data(), nullptr)) {
        *failed = true;
        return kNegInf;
      }
      for (double v : r) cost += 0.5 * v * v;
    } else {
      // the nuisance coordinates re-fitted with the model held: no simulation beyond the centre (the cost
      // function's cache is keyed on the model coordinates)
      ceres::Problem::Options problem_options;
      problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      ceres::Problem ceres_problem(problem_options);
      ceres_problem.AddResidualBlock(&cost_, nullptr, x.data());
      std::vector<int> held(p);
      std::iota(held.begin(), held.end(), 0);
      ceres_problem.SetManifold(x.data(), new ceres::SubsetManifold(static_cast<int>(p + q), held));
      SetNuisanceBounds(setup_, x.data(), &ceres_problem);
      ceres::Solver::Options solver_options;
      solver_options.linear_solver_type = ceres::DENSE_QR;
      solver_options.max_num_iterations = 10;
      solver_options.function_tolerance = 1e-10;
      solver_options.logging_type = ceres::SILENT;
      solver_options.num_threads = 1;
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &ceres_problem, &summary);
      if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE ||
          !std::isfinite(summary.final_cost)) {
        *failed = true;
        return kNegInf;
      }
      cost = summary.final_cost;
    }
    return -cost / scale_;
  }

 private:
  const CalibrationProblem& problem_;
  const Setup& setup_;
  DropsCostFunction cost_;
  const std::vector<double>& nuisance_;
  double scale_;
};

double Quantile(std::vector<double> sorted_values, double q) {
  if (sorted_values.empty()) return kNaN;
  const double position = q * static_cast<double>(sorted_values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted_values.size() - 1);
  const double f = position - static_cast<double>(below);
  return sorted_values[below] * (1 - f) + sorted_values[above] * f;
}

// tau = 1 + 2 sum_{lag=1}^{M} rho(lag), rho the normalized autocorrelation averaged over the chains (Goodman and
// Weare's advice for an ensemble), with the smallest window M >= c tau(M) (Sokal 1997): the lags are summed only
// up to the window, O(n M) rather than O(n^2).
double WindowedTime(const std::vector<std::vector<double>>& chains, double c) {
  struct Centred {
    std::vector<double> x;
    double c0 = 0;
  };
  std::vector<Centred> centred;
  std::size_t n = 0;
  for (const auto& chain : chains) {
    if (chain.size() < 2) continue;
    Centred entry;
    const double mean = std::accumulate(chain.begin(), chain.end(), 0.0) / static_cast<double>(chain.size());
    for (double v : chain) entry.x.push_back(v - mean), entry.c0 += (v - mean) * (v - mean);
    if (!(entry.c0 > 0)) continue;  // a chain that never moved: no information on its correlation
    n = n ? std::min(n, chain.size()) : chain.size();
    centred.push_back(std::move(entry));
  }
  if (centred.empty()) return 1.0;
  double tau = 1;
  for (std::size_t lag = 1; lag < n; ++lag) {
    double rho = 0;
    for (const Centred& entry : centred) {
      double sum = 0;
      for (std::size_t t = 0; t + lag < entry.x.size(); ++t) sum += entry.x[t] * entry.x[t + lag];
      rho += sum / entry.c0;
    }
    tau += 2 * rho / static_cast<double>(centred.size());
    if (static_cast<double>(lag) >= c * tau) break;
  }
  return std::max(tau, 1.0);
}

}  // namespace

double SplitRhat(const std::vector<std::vector<double>>& chains) {
  // each chain cut in halves: 2 m chains of n = floor(length / 2)
  std::vector<std::vector<double>> halves;
  for (const auto& chain : chains) {
    const std::size_t n = chain.size() / 2;
    if (n < 2) continue;
    halves.emplace_back(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(n));
    halves.emplace_back(chain.end() - static_cast<std::ptrdiff_t>(n), chain.end());
  }
  if (halves.size() < 2) return kNaN;
  const double n = static_cast<double>(halves.front().size()), m = static_cast<double>(halves.size());
  std::vector<double> means;
  double within = 0;
  for (const auto& h : halves) {
    const double mean = std::accumulate(h.begin(), h.end(), 0.0) / n;
    means.push_back(mean);
    double s2 = 0;
    for (double v : h) s2 += (v - mean) * (v - mean);
    within += s2 / (n - 1);
  }
  within /= m;
  const double grand = std::accumulate(means.begin(), means.end(), 0.0) / m;
  double between = 0;
  for (double mean : means) between += (mean - grand) * (mean - grand);
  between *= n / (m - 1);
  if (!(within > 0)) return between > 0 ? kInfinity : 1.0;
  const double pooled = (n - 1) / n * within + between / n;
  return std::sqrt(pooled / within);
}

double IntegratedAutocorrelationTime(const std::vector<double>& x, double c) { return WindowedTime({x}, c); }

Posterior SamplePosterior(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                          const PosteriorOptions& posterior, const std::vector<double>& u, double s2,
                          const CalibrationResult& fit, std::vector<std::string>* warnings) {
  const auto start = std::chrono::steady_clock::now();
  Posterior out;
  const std::size_t p = setup.parameters;
  out.computed = true;
  out.seed = posterior.seed;
  out.steps = posterior.steps;
  out.variance_scale = std::isfinite(s2) && s2 > 0 ? s2 : 1.0;
  const std::size_t walkers =
      posterior.walkers > 0 ? static_cast<std::size_t>(posterior.walkers) : std::max<std::size_t>(8, 2 * p + 2);
  out.walkers = static_cast<int>(walkers);
  const std::vector<double> nuisance(u.begin() + static_cast<std::ptrdiff_t>(p), u.end());
  const std::vector<double> model_hat(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(p));
  if (walkers <= p || posterior.steps <= 0) {
    out.diagnosis = "no sample: " + std::to_string(walkers) + " walkers for " + std::to_string(p) +
                    " parameters (more walkers than parameters are needed) and " + std::to_string(posterior.steps) +
                    " steps";
    if (warnings) warnings->push_back("posterior: " + out.diagnosis);
    return out;
  }
  // the walkers' simulations one drop at a time each, the walkers in parallel
  const Evaluator evaluator(problem, setup, 1);
  const int threads = ResolveThreadCount(options.threads);
  Uniform uniform(posterior.seed);

  // the start: spread over the profile's 95 % interval (or +-2 SE), clipped to the bounds
  std::vector<double> low(p), high(p);
  for (std::size_t j = 0; j < p; ++j) {
    const FittedParameter& parameter = problem.parameters[j];
    double lo = kNaN, hi = kNaN;
    if (fit.profile.computed && j < fit.profile.parameters.size()) {
      lo = ToFitted(parameter, fit.profile.parameters[j].lower);
      hi = ToFitted(parameter, fit.profile.parameters[j].upper);
    }
    const ParameterEstimate& e = fit.estimates[j];
    const double se = e.log_scale ? e.log_standard_error : e.standard_error / CoordinateScale(parameter);
    if (!std::isfinite(lo)) lo = std::isfinite(se) ? u[j] - 2 * se : u[j] - 1;
    if (!std::isfinite(hi)) hi = std::isfinite(se) ? u[j] + 2 * se : u[j] + 1;
    low[j] = std::max(lo, FittedLower(parameter));
    high[j] = std::min(hi, FittedUpper(parameter));
    if (!(high[j] > low[j])) low[j] = high[j] = u[j];
  }
  std::vector<std::vector<double>> x(walkers, std::vector<double>(p));
  std::vector<double> logp(walkers, kNegInf);
  long failed = 0;
  {
    // draw all starts first (deterministic), evaluate them in parallel; a start that fails moves toward the
    // estimate (halving its distance) until it evaluates
    // a Latin hypercube: per coordinate, each walker in its own slice of the range, the slices shuffled
    std::vector<std::vector<double>> draws(walkers, std::vector<double>(p));
    for (std::size_t j = 0; j < p; ++j) {
      std::vector<std::size_t> slice(walkers);
      std::iota(slice.begin(), slice.end(), 0);
      for (std::size_t k = walkers - 1; k > 0; --k) std::swap(slice[k], slice[uniform.Index(k + 1)]);
      for (std::size_t k = 0; k < walkers; ++k)
        draws[k][j] = low[j] + (high[j] - low[j]) * (static_cast<double>(slice[k]) + uniform()) /
                                   static_cast<double>(walkers);
    }
    std::vector<long> failures(walkers, 0);
    ParallelFor(walkers, threads, [&](std::size_t k) {
      LogDensity density(problem, setup, options, evaluator, nuisance, out.variance_scale);
      std::vector<double> point = draws[k];
      for (int attempt = 0; attempt < 8; ++attempt) {
        bool point_failed = false;
        const double value = density(point, &point_failed);
        failures[k] += point_failed;
        if (std::isfinite(value)) {
          x[k] = point, logp[k] = value;
          return;
        }
        for (std::size_t j = 0; j < p; ++j) point[j] = 0.5 * (point[j] + model_hat[j]);
      }
      x[k] = model_hat;
      bool point_failed = false;
      logp[k] = density(model_hat, &point_failed);
    });
    failed += std::accumulate(failures.begin(), failures.end(), 0L);
  }
  if (std::any_of(logp.begin(), logp.end(), [](double v) { return !std::isfinite(v); })) {
    out.diagnosis = "no sample: the model failed to simulate at the fit's estimate";
    if (warnings) warnings->push_back("posterior: " + out.diagnosis);
    return out;
  }

  // chains[k][step][j]
  const std::size_t steps = static_cast<std::size_t>(posterior.steps);
  std::vector<std::vector<std::vector<double>>> chains(walkers);
  for (auto& chain : chains) chain.reserve(steps);
  const std::size_t burn = static_cast<std::size_t>(std::floor(posterior.burn_in * static_cast<double>(steps)));
  out.burn_in_steps = static_cast<int>(burn);
  long accepted_kept = 0, proposed_kept = 0, accepted_all = 0, proposed_all = 0;
  const double a = posterior.stretch;
  const std::size_t half = walkers / 2;
  for (std::size_t step = 0; step < steps; ++step) {
    for (int h = 0; h < 2; ++h) {
      const std::size_t first = h ? half : 0, other = h ? 0 : half;
      std::vector<std::vector<double>> proposal(half);
      std::vector<double> z(half), log_u(half);
      for (std::size_t i = 0; i < half; ++i) {
        const std::size_t k = first + i, partner = other + uniform.Index(half);
        const double w = (a - 1) * uniform() + 1;
        z[i] = w * w / a;  // density proportional to 1 / sqrt(z) on [1/a, a]
        proposal[i].resize(p);
        for (std::size_t j = 0; j < p; ++j) proposal[i][j] = x[partner][j] + z[i] * (x[k][j] - x[partner][j]);
        log_u[i] = std::log(uniform());
      }
      std::vector<double> value(half, kNegInf);
      std::vector<long> failures(half, 0);
      ParallelFor(half, threads, [&](std::size_t i) {
        LogDensity density(problem, setup, options, evaluator, nuisance, out.variance_scale);
        bool point_failed = false;
        value[i] = density(proposal[i], &point_failed);
        failures[i] = point_failed;
      });
      failed += std::accumulate(failures.begin(), failures.end(), 0L);
      for (std::size_t i = 0; i < half; ++i) {
        const std::size_t k = first + i;
        const double log_ratio = (static_cast<double>(p) - 1) * std::log(z[i]) + value[i] - logp[k];
        const bool accept = std::isfinite(value[i]) && log_u[i] < log_ratio;
        if (accept) x[k] = proposal[i], logp[k] = value[i];
        ++proposed_all;
        accepted_all += accept;
        if (step >= burn) {
          ++proposed_kept;
          accepted_kept += accept;
        }
      }
    }
    for (std::size_t k = 0; k < walkers; ++k) chains[k].push_back(x[k]);
    if (posterior.on_step) {
      posterior.on_step(static_cast<int>(step + 1), posterior.steps,
                        proposed_all ? static_cast<double>(accepted_all) / static_cast<double>(proposed_all) : 0.0);
    }
  }
  out.acceptance_rate = proposed_kept ? static_cast<double>(accepted_kept) / static_cast<double>(proposed_kept) : 0;
  out.failed_points = failed;
  out.simulations = evaluator.simulations();

  // the kept draws, their summaries and diagnostics
  const std::size_t kept = steps - burn;
  std::vector<std::string> problems;
  std::vector<std::vector<double>> si(p);  // per parameter, every kept draw in SI
  for (std::size_t j = 0; j < p; ++j) {
    const FittedParameter& parameter = problem.parameters[j];
    PosteriorParameter summary;
    summary.name = parameter.name;
    summary.unit = parameter.unit;
    summary.log_scale = parameter.log_scale;
    std::vector<std::vector<double>> coordinate_chains(walkers);
    for (std::size_t k = 0; k < walkers; ++k)
      for (std::size_t t = burn; t < steps; ++t) {
        coordinate_chains[k].push_back(chains[k][t][j]);
        si[j].push_back(FromFitted(parameter, chains[k][t][j]));
      }
    summary.rhat = SplitRhat(coordinate_chains);
    summary.autocorrelation_time = WindowedTime(coordinate_chains, 5.0);
    summary.effective_samples =
        static_cast<double>(walkers * kept) / std::max(summary.autocorrelation_time, 1.0);
    const std::vector<double>& values = si[j];
    const double n = static_cast<double>(values.size());
    summary.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
    double ss = 0;
    for (double v : values) ss += (v - summary.mean) * (v - summary.mean);
    summary.standard_deviation = values.size() > 1 ? std::sqrt(ss / (n - 1)) : kNaN;
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    summary.median = Quantile(sorted, 0.5);
    summary.lower = Quantile(sorted, 0.025);
    summary.upper = Quantile(sorted, 0.975);
    if (!(summary.rhat < kPosteriorMaxRhat))
      problems.push_back("R-hat of " + parameter.name + " " + Num(summary.rhat, 3) + " (walkers disagree; needs < " +
                         Num(kPosteriorMaxRhat, 3) + ")");
    if (static_cast<double>(kept) < kPosteriorMinTauMultiple * summary.autocorrelation_time)
      problems.push_back("the kept chain of " + parameter.name + " is " + std::to_string(kept) +
                         " steps, under " + Num(kPosteriorMinTauMultiple, 2) + " autocorrelation times (" +
                         Num(summary.autocorrelation_time, 3) + " steps): too short to estimate them");
    if (!(summary.effective_samples >= kPosteriorMinEss))
      problems.push_back("effective samples of " + parameter.name + " " + Num(summary.effective_samples, 3) +
                         " (autocorrelation time " + Num(summary.autocorrelation_time, 3) + " steps; needs >= " +
                         Num(kPosteriorMinEss, 3) + ")");
    out.parameters.push_back(summary);
  }
  // correlation and the stored (thinned) draws
  const std::size_t rows = walkers * kept;
  out.correlation = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  for (std::size_t a_index = 0; a_index < p; ++a_index)
    for (std::size_t b_index = a_index + 1; b_index < p; ++b_index) {
      double sab = 0, saa = 0, sbb = 0;
      for (std::size_t r = 0; r < rows; ++r) {
        const double da = si[a_index][r] - out.parameters[a_index].mean, db = si[b_index][r] - out.parameters[b_index].mean;
        sab += da * db, saa += da * da, sbb += db * db;
      }
      const double c = saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : kNaN;
      out.correlation(static_cast<Eigen::Index>(a_index), static_cast<Eigen::Index>(b_index)) = c;
      out.correlation(static_cast<Eigen::Index>(b_index), static_cast<Eigen::Index>(a_index)) = c;
    }
  const std::size_t stride = std::max<std::size_t>(1, (rows + kMaxStoredDraws - 1) / kMaxStoredDraws);
  const std::size_t stored = (rows + stride - 1) / stride;
  out.draws.resize(static_cast<Eigen::Index>(stored), static_cast<Eigen::Index>(p));
  for (std::size_t r = 0, row = 0; r < rows; r += stride, ++row)
    for (std::size_t j = 0; j < p; ++j) out.draws(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(j)) = si[j][r];

  out.converged = problems.empty();
  for (std::size_t k = 0; k < problems.size(); ++k) out.diagnosis += (k ? "; " : "") + problems[k];
  (void)warnings;  // a sample that has not converged is its own verdict (study/calibration_verdicts.cc), not an
                   // identifiability warning
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace internal

std::string Posterior::BriefReport() const {
  if (!computed) return "";
  std::ostringstream o;
  o << "posterior (MCMC, affine-invariant ensemble: " << walkers << " walkers x " << steps << " steps, burn-in "
    << burn_in_steps << ", acceptance " << internal::Num(acceptance_rate, 2) << ", " << simulations
    << " simulations, " << internal::Num(wall_time_s, 3) << " s):\n";
  for (const PosteriorParameter& p : parameters)
    o << "  " << p.name << ": mean " << internal::Num(p.mean, 4) << " " << p.unit << ", 95 % credible "
      << IntervalText(p.lower, p.upper, p.unit) << "; R-hat " << internal::Num(p.rhat, 3) << ", "
      << internal::Num(p.effective_samples, 3) << " effective samples\n";
  o << (converged ? "  converged (every R-hat < " + internal::Num(kPosteriorMaxRhat, 3) + ", every effective sample size >= " +
                        internal::Num(kPosteriorMinEss, 3) + ")\n"
                  : "  NOT converged: " + diagnosis + "\n");
  return o.str();
}

}  // namespace tdb::calibration
