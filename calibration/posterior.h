// Bayesian posterior of the fitted parameters by Markov chain Monte Carlo, for where the profiles are not enough
// (a banana-shaped or multi-modal cost, where an interval per parameter hides how they trade off): the
// affine-invariant ensemble sampler of Goodman and Weare (2010, "stretch move"), in the parallel form of
// Foreman-Mackey et al. (2013, emcee §3: the walkers split in two halves, each half moved against the other, its
// walkers' simulations run at once).
//
// Target: ln p(u) = -cost(u) / s^2 on the model coordinates u, with s^2 the residual variance by which the
// standard errors and the profiles are scaled too (1 without residual dof), and a prior uniform in the fitted
// coordinates within the bounds (uniform in ln(value) for a log-scaled parameter). The nuisance coordinates (sensor
// offsets, ...) are re-fitted at every point (profiled out; for offsets, which enter linearly with a Jacobian
// that does not depend on the model, that equals marginalizing them under a flat prior).
//
// Diagnostics per parameter: the split R-hat over the walkers' chains (Gelman et al., Bayesian Data Analysis,
// 3rd ed., §11.4), the integrated autocorrelation time of the ensemble-mean chain with Sokal's automatic window
// (c = 5, as emcee), and the effective sample size walkers x kept steps / tau. The sample is called converged
// when every R-hat is below 1.05 and every effective sample size is at least 100.
#ifndef TDB_CALIBRATION_POSTERIOR_H_
#define TDB_CALIBRATION_POSTERIOR_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tdb::calibration {

struct PosteriorOptions {
  int steps = 0;        // [-] >= 0; steps of every walker; 0 = no posterior
  int walkers = 0;      // [-] 0 = max(8, 2 p + 2); else even, >= 4 and more than p (the stretch move needs p + 1)
  double burn_in = 0.5; // [-] [0, 0.9]; fraction of the steps discarded as burn-in
  double stretch = 2.0; // [-] > 1; a of the stretch move's z ~ 1/sqrt(z) on [1/a, a] (Goodman and Weare: 2)
  std::uint32_t seed = 1;
  bool IsValid(std::string* why) const;
};

inline constexpr double kPosteriorMaxRhat = 1.05;   // [-] split R-hat above it: the walkers disagree
inline constexpr double kPosteriorMinEss = 100;     // [-] effective samples below it: too few to read quantiles

struct PosteriorParameter {
  std::string name;
  std::string unit;
  bool log_scale = false;
  double mean = 0, standard_deviation = 0;  // [SI]
  double median = 0;                        // [SI]
  double lower = 0, upper = 0;              // [SI] 95 % equal-tailed credible interval (2.5 %, 97.5 % quantiles)
  double rhat = 0;                          // [-] split R-hat
  double autocorrelation_time = 0;          // [steps] integrated, of the ensemble-mean chain
  double effective_samples = 0;             // [-] walkers x kept steps / autocorrelation_time
};

struct Posterior {
  bool computed = false;
  int walkers = 0, steps = 0, burn_in_steps = 0;
  std::uint32_t seed = 1;
  double variance_scale = 1;  // [-] s^2 the cost is divided by
  double acceptance_rate = 0; // [-] of the kept steps (0.2-0.5 is healthy for the stretch move)
  bool converged = false;     // every R-hat < kPosteriorMaxRhat and every effective sample size >= kPosteriorMinEss
  std::string diagnosis;      // why not, in words; empty when converged
  std::vector<PosteriorParameter> parameters;  // in the order of CalibrationProblem::parameters
  Eigen::MatrixXd correlation;                 // [-] of the kept draws (in SI values)
  // [SI] the kept draws, one row per (step, walker), p columns; at most 2000 rows (evenly thinned) for plots
  Eigen::MatrixXd draws;
  long simulations = 0, failed_points = 0;  // [-] drops simulated; proposals whose simulation failed (rejected)
  double wall_time_s = 0;                   // [s]
  // Terminal lines: per parameter the mean, the 95 % credible interval and R-hat / ESS; the verdict.
  std::string BriefReport() const;
};

struct CalibrationProblem;
struct CalibrationOptions;
struct CalibrationResult;

namespace internal {
struct Setup;
// Samples the posterior from the finished fit `fit` at the fitted coordinates u (parameters, then nuisance), with
// the residual variance s2 (NaN without dof). The walkers start spread over the profile's 95 % intervals when
// fit.profile is computed, else over +-2 covariance standard errors (clipped to the bounds; a coordinate with
// neither over its bounds, or +-1 fitted unit). A sample that has not converged adds a warning to *warnings.
Posterior SamplePosterior(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                          const PosteriorOptions& posterior, const std::vector<double>& u, double s2,
                          const CalibrationResult& fit, std::vector<std::string>* warnings);

// Diagnostics of chains[c][k] (c chains of equal length), exposed for the tests.
double SplitRhat(const std::vector<std::vector<double>>& chains);
// Integrated autocorrelation time of x with Sokal's window (smallest M with M >= c tau(M)).
double IntegratedAutocorrelationTime(const std::vector<double>& x, double c = 5.0);
}  // namespace internal

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_POSTERIOR_H_
