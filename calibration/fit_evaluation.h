// Internal to tdb_calibration (not a public header; it includes Ceres): the simulations of a fit and the one
// Ceres cost function over all drops.
#ifndef TDB_CALIBRATION_FIT_EVALUATION_H_
#define TDB_CALIBRATION_FIT_EVALUATION_H_

#include <atomic>
#include <cstddef>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "calibration/problem.h"
#include "calibration/fit_setup.h"
#include "core/simulation.h"

namespace tdb::calibration::internal {

// One simulated drop and its raw normalized residuals (without offsets).
struct SimulationOutcome {
  bool ok = false;
  std::shared_ptr<const SimulationResult> result;
  std::vector<double> residuals;
  std::string failure;  // drop, parameter values and reason when !ok
};

// The residual rows of one drop differentiated by the model coordinates through the simulator's forward
// sensitivities (Evaluator::RunSensitivities).
struct SensitivityOutcome {
  bool ok = false;
  Eigen::MatrixXd jacobian;   // d r / d u of the drop's rows (count x p), raw (without offsets)
  std::vector<double> times;  // [s] the sensitivity integration's output grid (the centre's must be the same)
  std::string failure;        // drop, parameter values and reason when !ok
};

// Builds the model of a drop at given model coordinates, simulates it and computes its residuals; counts the
// simulations and failures. Re-entrant: Run may be called from several threads.
class Evaluator {
 public:
  Evaluator(const CalibrationProblem& problem, const Setup& setup, int threads);

  // The model of drop d at model coordinates u (p entries): base model, scenario, fitted values. False with
  // the reason when a setter throws.
  bool BuildModel(std::size_t d, const double* u, ModelParameters* model, std::string* why) const;
  // Simulates drop d at u (a simulation key: model coordinates, then time offsets; Setup::SimulationKey) and
  // computes its raw residuals. Never throws.
  SimulationOutcome Run(std::size_t d, const std::vector<double>& u) const;
  // Raw normalized residuals (simulated - measured) / sigma of drop d, without offsets and gains, read at the
  // drop's time offset `time_offset` [s] (the series at t + time_offset, event times - time_offset, feature
  // windows shifted); empty with `why` set when a channel is not simulated or the run ended too early.
  std::vector<double> Residuals(std::size_t d, const TimeSeries& series, double time_offset, std::string* why) const;
  // Whether drop d's rows can be differentiated by forward sensitivities: time-series terms only (no features),
  // each on a channel that is a function of the state alone (core/channel_sensitivities.h), and no fitted time
  // offset.
  bool SensitivitiesApply(std::size_t d) const;
  // The Jacobian of drop d's rows at u from one integration with the p forward sensitivities (each parameter by
  // the models at u_j +- kSensitivityStep, for the difference quotients of the right-hand side): d r_i / d u_j =
  // (d c / d u_j)(t_i) / sigma, the channel's derivatives interpolated at the measured times as Residuals
  // interpolates the channel. Counts as one simulation. Never throws.
  SensitivityOutcome RunSensitivities(std::size_t d, const std::vector<double>& u) const;
  // [fitted coordinate] the half step of those models: far below any effect of the parameter on the drop, far
  // above the round-off of a right-hand side (relative 1e-6 of a log-scaled value)
  static constexpr double kSensitivityStep = 1e-6;

  int threads() const { return threads_; }
  long simulations() const { return simulations_; }
  long failures() const { return failures_; }
  std::string last_failure() const;

 private:
  std::string Describe(std::size_t d, const std::vector<double>& u) const;

  const CalibrationProblem& problem_;
  const Setup& setup_;
  int threads_;
  mutable std::atomic<long> simulations_{0};
  mutable std::atomic<long> failures_{0};
  mutable std::mutex mutex_;
  mutable std::string last_failure_;
};

// One evaluated point in model coordinates: the centre simulations, raw residuals, and (when asked) the raw
// Jacobian with respect to the model coordinates.
struct CachedPoint {
  std::vector<double> u;  // the simulation key: model coordinates (p), then time offsets (Setup::SimulationKey)
  std::vector<std::shared_ptr<const SimulationResult>> results;  // per drop
  Eigen::VectorXd residuals;                                     // raw, without offsets
  Eigen::MatrixXd jacobian;  // raw d r / d u (N x p); empty until asked
};

// The whole fit as one Ceres residual block over one parameter block (model coordinates, then offsets). Each
// evaluation simulates every drop in parallel threads; the Jacobian by central differences of the
// simulations (one-sided at a bound or when one side fails) or, with JacobianMethod::kSensitivities, by the
// forward sensitivities of each drop that allows them (a drop whose sensitivities fail falls back to the
// differences), the offsets' columns analytically. The robust
// loss is applied inside, per residual, as r~ = sign(r) sqrt(rho(r^2)) so that 1/2 |r~|^2 = 1/2 sum rho(r_i^2)
// (a Ceres loss on the single block would act on the whole sum). A few evaluated points are cached by their
// model coordinates, so Ceres' repeated evaluations (Jacobian after an accepted candidate, the covariance)
// and offset-only changes cost no simulation.
class DropsCostFunction final : public ceres::CostFunction {
 public:
  DropsCostFunction(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                    const Evaluator& evaluator);

  // Ceres' entry point: false when a needed simulation failed (Ceres then shortens the step). Never throws.
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  // Length in standard errors of the Gauss-Newton step from the point of the latest Jacobian evaluation (the
  // current iterate of the fit) to the minimum of the linearized problem: sqrt(2 decrement / s^2) with
  // decrement = 1/2 |J dx|^2 and s^2 = |r|^2 / (N - P). NaN before any Jacobian or without residual dof.
  double GaussNewtonStepInStandardErrors() const;

  // The fit's iterations are over, what follows is the estimate's (its Jacobian, the covariance): with
  // JacobianMethod::kSensitivitiesAtEstimate the Jacobians from here on are the sensitivities' (the cached
  // ones by differences are dropped; the centres are kept). No effect with the other methods.
  void BeginEstimate();

  // For a solve with the model coordinates held (the posterior's nuisance re-fit): the Jacobians asked for have
  // zero model columns and cost no simulation beyond the centre; only the nuisance columns are computed.
  void HoldModelCoordinates() { hold_model_ = true; }

  // The evaluated point at model coordinates u (simulating it when not cached); nullptr when a centre
  // simulation (or, with the Jacobian, both sides of a difference) failed.
  const CachedPoint* Point(const std::vector<double>& u, bool with_jacobian) const;

 private:
  bool EvaluateImpl(const double* x, double* residuals, double* jacobian) const;
  const CachedPoint* PointLocked(const std::vector<double>& u, bool with_jacobian) const;
  bool Complete(CachedPoint* point, bool with_jacobian) const;

  static constexpr std::size_t kCacheSize = 4;
  const CalibrationProblem& problem_;
  const Setup& setup_;
  const CalibrationOptions& options_;
  const Evaluator& evaluator_;
  std::unique_ptr<ceres::LossFunction> loss_;
  mutable bool sensitivities_ = false;  // the Jacobians by forward sensitivities (else by differences)
  bool hold_model_ = false;             // HoldModelCoordinates
  mutable std::mutex mutex_;
  mutable std::list<CachedPoint> cache_;
  mutable Eigen::VectorXd last_residuals_;  // as Ceres sees them (offsets and loss applied), of the latest
  mutable Eigen::MatrixXd last_jacobian_;   // evaluation with a Jacobian
};

}  // namespace tdb::calibration::internal

#endif  // TDB_CALIBRATION_FIT_EVALUATION_H_
