// The calibration driver: Ceres over the drops' cost function (fit_evaluation.h), then covariance,
// identifiability, the notes on what the data constrain, and the result's tables and traces.
#include "calibration/calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>
#include <thread>
#include <functional>
#include <utility>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"
#include "calibration/multistart.h"
#include "calibration/nuisance.h"
#include "calibration/posterior.h"
#include "calibration/profile.h"
#include "core/simulation.h"

namespace tdb::calibration {
namespace {

using internal::CachedPoint;
using internal::CoordinateLabel;
using internal::DropsCostFunction;
using internal::Evaluator;
using internal::ExtractFeature;
using internal::FeatureTerm;
using internal::FittedDerivative;
using internal::FittedLower;
using internal::FittedUpper;
using internal::FromFitted;
using internal::kNaN;
using internal::Num;
using internal::SeriesTerm;
using internal::Setup;
using internal::SimulatedGetter;
using internal::ToFitted;

// Records the iteration history, and stops the fit once the estimate is within standard_error_tolerance
// standard errors of the linearized minimum.
class HistoryCallback final : public ceres::IterationCallback {
 public:
  HistoryCallback(std::vector<IterationRecord>* history, const Evaluator& evaluator,
                  const DropsCostFunction& cost_function, double standard_error_tolerance,
                  std::chrono::steady_clock::time_point start, std::function<void(const IterationRecord&)> report)
      : history_(history),
        evaluator_(evaluator),
        cost_function_(cost_function),
        tolerance_(standard_error_tolerance),
        start_(start),
        report_(std::move(report)) {}
  double stopped_at() const { return stopped_at_; }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    IterationRecord record;
    record.iteration = summary.iteration;
    record.cost = summary.cost;
    record.gradient_max_norm = summary.gradient_max_norm;
    record.step_norm = summary.step_norm;
    record.trust_region_radius = summary.trust_region_radius;
    record.step_successful = summary.iteration == 0 || summary.step_is_successful;
    record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    record.simulations = evaluator_.simulations();
    history_->push_back(record);
    if (report_) report_(record);
    if (tolerance_ > 0 && record.step_successful) {
      const double length = cost_function_.GaussNewtonStepInStandardErrors();
      if (std::isfinite(length) && length < tolerance_) {
        stopped_at_ = length;
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::vector<IterationRecord>* history_;
  const Evaluator& evaluator_;
  const DropsCostFunction& cost_function_;
  double tolerance_;
  std::chrono::steady_clock::time_point start_;
  std::function<void(const IterationRecord&)> report_;
  double stopped_at_ = kNaN;
};

// ---------------------------------------------------------------------------------------------------------
// what the data constrain

bool IsKappaKey(const std::string& name) {
  return name == "contact.kappa" || name == "contact.axial.kappa" || name == "contact.radial.kappa";
}

void AddNotes(const CalibrationProblem& problem, const Evaluator& evaluator, const std::vector<double>& u,
              CalibrationResult* result) {
  const std::size_t p = problem.parameters.size();
  auto fitted = [&](const std::string& name) -> const ParameterEstimate* {
    for (const auto& estimate : result->estimates)
      if (estimate.name == name) return &estimate;
    return nullptr;
  };
  for (std::size_t j = 0; j < p; ++j) {
    const std::string& name = problem.parameters[j].name;
    if (!IsKappaKey(name)) continue;
    const ParameterEstimate& estimate = result->estimates[j];
    if (name == "contact.radial.kappa") {
      result->notes.push_back(
          "contact.radial.kappa enters the Hunt-Crossley law only as kappa * (radial penetration rate): the radial "
          "impacts of a whirl have many speeds, so it is constrained only by data from radial contact");
      continue;
    }
    // the axial impact speeds of the drops at the estimate: free fall through the axial clearance
    std::vector<double> speeds;
    bool hunt_crossley = true, overridden = false;
    for (std::size_t d = 0; d < problem.drops.size(); ++d) {
      ModelParameters model;
      std::string why;
      if (!evaluator.BuildModel(d, u.data(), &model, &why)) continue;
      hunt_crossley = hunt_crossley && model.contact.law == ContactLaw::kHuntCrossley;
      if (name == "contact.kappa" && model.contact.axial.kappa) overridden = true;
      speeds.push_back(std::sqrt(2 * model.environment.gravity * model.tdb.axial_clearance));
    }
    if (!hunt_crossley) {
      result->notes.push_back(name + " has no effect: the contact law is not hunt_crossley");
      continue;
    }
    if (overridden) {
      result->notes.push_back(name +
                              " acts on the radial contact only (contact.axial.kappa overrides it for the axial "
                              "impacts): axial data do not constrain it");
      continue;
    }
    if (speeds.empty()) continue;
    const double v_min = *std::min_element(speeds.begin(), speeds.end());
    const double v_max = *std::max_element(speeds.begin(), speeds.end());
    const double v_mean = 0.5 * (v_min + v_max);
    std::ostringstream note;
    note << name << " enters the Hunt-Crossley law only as kappa * v_impact (docs/MODEL.md §2): ";
    if (v_max < 1.05 * v_min) {
      note << "the drops' axial impact speed " << Num(v_mean, 3) << " m/s (sqrt(2 g c_a)) constrains kappa * v = "
           << Num(estimate.value * v_mean, 3) << " +- " << Num(estimate.standard_error * v_mean, 2)
           << ", not kappa alone; the value carries to other impact speeds only as far as the law does";
    } else {
      note << "the drops' axial impact speeds span " << Num(v_min, 3) << " to " << Num(v_max, 3)
           << " m/s (sqrt(2 g c_a)), so kappa * v = " << Num(estimate.value * v_min, 3) << " to "
           << Num(estimate.value * v_max, 3)
           << "; one kappa for all of them assumes the law's kappa does not depend on the impact speed";
    }
    result->notes.push_back(note.str());
  }
  if (fitted("tdb.support.axial_stiffness") && fitted("tdb.balls.axial_stiffness"))
    result->notes.push_back(
        "tdb.support.axial_stiffness and tdb.balls.axial_stiffness act in series between rotor and housing: the "
        "axial bounce constrains mainly their series stiffness (look at their correlation)");
  if (fitted("tdb.support.radial_stiffness") && fitted("tdb.balls.radial_stiffness"))
    result->notes.push_back(
        "tdb.support.radial_stiffness and tdb.balls.radial_stiffness act in series: radial data constrain mainly "
        "their series stiffness (look at their correlation)");
}

double Rms(const Eigen::VectorXd& v) { return v.size() ? std::sqrt(v.squaredNorm() / v.size()) : 0.0; }

std::string TerminationName(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
      return "CONVERGENCE";
    case ceres::NO_CONVERGENCE:
      return "NO_CONVERGENCE";
    case ceres::FAILURE:
      return "FAILURE";
    case ceres::USER_SUCCESS:
      return "USER_SUCCESS";
    case ceres::USER_FAILURE:
      return "USER_FAILURE";
  }
  return "UNKNOWN";
}

}  // namespace

// -------------------------------------------------------------------------------------------------------------

const char* CalibrationStatusName(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kConverged:
      return "converged";
    case CalibrationStatus::kNoConvergence:
      return "no_convergence";
    case CalibrationStatus::kInvalidInput:
      return "invalid_input";
    case CalibrationStatus::kSimulationFailure:
      return "simulation_failure";
    case CalibrationStatus::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

namespace internal {

FitOutcome FitFromStart(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                        const Evaluator& evaluator, DropsCostFunction* cost_function, std::vector<double>* u,
                        std::chrono::steady_clock::time_point start,
                        const std::function<void(const IterationRecord&)>& on_iteration) {
  const std::size_t p = problem.parameters.size();
  FitOutcome fit;
  // Ceres: one residual block over all drops, bounds in fitted coordinates
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres_problem.AddResidualBlock(cost_function, nullptr, u->data());
  for (std::size_t j = 0; j < p; ++j) {
    const double lo = FittedLower(problem.parameters[j]), hi = FittedUpper(problem.parameters[j]);
    if (std::isfinite(lo)) ceres_problem.SetParameterLowerBound(u->data(), static_cast<int>(j), lo);
    if (std::isfinite(hi)) ceres_problem.SetParameterUpperBound(u->data(), static_cast<int>(j), hi);
  }
  SetNuisanceBounds(setup, u->data(), &ceres_problem);
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.num_threads = 1;  // one residual block; the parallelism is inside it
  // no projected line search on the bounds: each of its trial points needs a Jacobian (2 p simulations per
  // drop); the trust-region step is still clamped to the bounds
  solver_options.max_num_line_search_step_size_iterations = 0;
  HistoryCallback history(&fit.history, evaluator, *cost_function, options.standard_error_tolerance, start,
                          on_iteration);
  solver_options.callbacks.push_back(&history);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  fit.termination = TerminationName(summary.termination_type);
  fit.message = summary.message;
  if (summary.termination_type == ceres::USER_SUCCESS)
    fit.message = "the Gauss-Newton step to the linearized minimum is " + Num(history.stopped_at(), 2) +
                  " standard errors (< standard_error_tolerance " + Num(options.standard_error_tolerance, 3) + ")";
  fit.initial_cost = summary.initial_cost;
  fit.final_cost = summary.final_cost;
  fit.failed = summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE;
  fit.converged =
      summary.termination_type == ceres::CONVERGENCE || summary.termination_type == ceres::USER_SUCCESS;
  return fit;
}

}  // namespace internal

namespace {

// One fit (from one start or a multi-start) with its covariance, profiles, posterior and notes.
CalibrationResult CalibrateOnce(const CalibrationProblem& problem, const CalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CalibrationResult result;
  result.fitted_model = problem.model;
  auto finish = [&](CalibrationStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  std::string why;
  if (!options.IsValid(&why)) return finish(CalibrationStatus::kInvalidInput, "options: " + why);
  if (!problem.IsValid(&why)) return finish(CalibrationStatus::kInvalidInput, why);
  Setup setup;
  if (!internal::BuildSetup(problem, options, &setup, &why)) return finish(CalibrationStatus::kInvalidInput, why);

  const std::size_t p = setup.parameters, q = setup.nuisances(), P = p + q, N = setup.residuals;
  const int threads =
      options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  Evaluator evaluator(problem, setup, threads);
  DropsCostFunction cost_function(problem, setup, options, evaluator);
  // the multi-start's fits, each with its own evaluator and cache (kept to the end: the estimate's cache holds
  // its Jacobian)
  std::unique_ptr<internal::StartRuns> runs;
  if (options.starts > 1) runs = std::make_unique<internal::StartRuns>(problem, setup, options, threads);
  auto record_counts = [&]() {
    result.simulations = evaluator.simulations() + (runs ? runs->simulations() : 0);
    result.failed_simulations = evaluator.failures() + (runs ? runs->failures() : 0);
    const std::string last = runs ? runs->last_failure() : std::string();
    result.last_failure = last.empty() ? evaluator.last_failure() : last;
  };

  // the initial point: every drop must simulate, and its channels must exist
  std::vector<double> u(P, 0.0);
  for (std::size_t j = 0; j < p; ++j) u[j] = ToFitted(problem.parameters[j], problem.parameters[j].initial);
  const std::vector<double> u_initial = setup.SimulationKey(u.data());
  const CachedPoint* initial_point = cost_function.Point(u_initial, false);
  if (!initial_point) {
    record_counts();
    const std::string failure = evaluator.last_failure();
    const bool channel_problem = failure.find("not a simulated channel") != std::string::npos;
    return finish(channel_problem ? CalibrationStatus::kInvalidInput : CalibrationStatus::kSimulationFailure,
                  "at the initial values: " + failure);
  }
  const std::vector<std::shared_ptr<const SimulationResult>> initial_results = initial_point->results;
  const Eigen::VectorXd initial_residuals = initial_point->residuals;
  internal::StartTimeOffsets(setup, *initial_point, &u);  // each drop's best shift at the initial values

  // the fit: once from the given start, or from every start of the multi-start (multistart.h), the estimate
  // then the lowest end point
  DropsCostFunction* fit_cost = &cost_function;
  internal::FitOutcome fit;
  if (runs) {
    runs->Run(u, &result.multistart);
    const int best = runs->Best();
    if (best < 0) {
      record_counts();
      return finish(CalibrationStatus::kSolverFailure,
                    "every one of the " + std::to_string(options.starts) +
                        " starts failed; from the given start: " + result.multistart.outcomes.front().message);
    }
    fit = runs->outcome(best);
    u = runs->u(best);
    fit_cost = runs->cost_function(best);
    fit.initial_cost = runs->outcome(0).initial_cost;  // "initial" is the given start throughout the result
  } else {
    fit = internal::FitFromStart(problem, setup, options, evaluator, &cost_function, &u, start, options.on_iteration);
  }
  result.history = std::move(fit.history);
  result.ceres_termination = fit.termination;
  result.ceres_message = fit.message;
  result.initial_cost = fit.initial_cost;
  result.final_cost = fit.final_cost;
  result.residual_count = N;
  result.fitted_count = P;
  if (fit.failed) {
    record_counts();
    return finish(CalibrationStatus::kSolverFailure,
                  "Ceres: " + fit.message +
                      (result.last_failure.empty() ? "" : "; last failed simulation: " + result.last_failure));
  }
  result.status = fit.converged ? CalibrationStatus::kConverged : CalibrationStatus::kNoConvergence;
  if (result.status == CalibrationStatus::kNoConvergence) result.message = "Ceres: " + fit.message;
  // the problem the covariance is computed on: the fit's cost function (its cache holds the end point)
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres_problem.AddResidualBlock(fit_cost, nullptr, u.data());

  // the estimate: its simulations and Jacobian (cached from the last accepted step)
  const std::vector<double> u_final = setup.SimulationKey(u.data());
  fit_cost->BeginEstimate();  // calibrate.jacobian: sensitivities_at_estimate
  const CachedPoint* final_point = fit_cost->Point(u_final, true);
  if (!final_point) {
    record_counts();
    return finish(CalibrationStatus::kSolverFailure,
                  "the Jacobian at the estimate could not be evaluated: " + result.last_failure);
  }
  const std::vector<std::shared_ptr<const SimulationResult>> final_results = final_point->results;
  Eigen::VectorXd final_residuals;  // with the nuisance parameters
  internal::ApplyNuisances(setup, *final_point, u.data(), &final_residuals, nullptr);

  // the Jacobian Ceres sees (robust loss applied), for the singular values
  Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(P));
  {
    std::vector<double> residual_buffer(N);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major(N, P);
    const double* parameter_blocks[] = {u.data()};
    double* jacobian_blocks[] = {row_major.data()};
    if (!fit_cost->Evaluate(parameter_blocks, residual_buffer.data(), jacobian_blocks)) {
      record_counts();
      return finish(CalibrationStatus::kSolverFailure, "the Jacobian at the estimate could not be evaluated");
    }
    jacobian = row_major;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
  result.singular_values = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();

  // residual variance s^2 = 2 cost / (N - P)
  const bool has_dof = N > P;
  const double s2 = has_dof ? 2 * fit.final_cost / static_cast<double>(N - P) : kNaN;
  result.residual_variance = s2;
  if (!has_dof)
    result.warnings.push_back("no residual degrees of freedom (" + std::to_string(N) + " residuals for " +
                              std::to_string(P) + " fitted values): no standard errors");

  // labels of the fitted coordinates
  std::vector<std::string> labels, coordinate_labels;
  for (std::size_t j = 0; j < p; ++j) {
    labels.push_back(problem.parameters[j].name);
    coordinate_labels.push_back(CoordinateLabel(problem.parameters[j]));
  }
  internal::AppendNuisanceLabels(problem, setup, &labels, &coordinate_labels);
  result.correlation_labels = labels;

  // covariance in fitted coordinates: Ceres (J^T J)^-1 by DENSE_SVD, times s^2; when rank-deficient, the
  // pseudo-inverse over the directions the data see, and the parameters in the others marked
  Eigen::MatrixXd cov_u = Eigen::MatrixXd::Constant(P, P, kNaN);
  std::vector<bool> in_null_space(P, false);
  bool rank_deficient = false;
  {
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.min_reciprocal_condition_number = options.min_reciprocal_condition_number;
    covariance_options.null_space_rank = 0;
    covariance_options.apply_loss_function = true;
    std::vector<std::pair<const double*, const double*>> blocks = {{u.data(), u.data()}};
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(P, P);
    const double sigma_max = result.singular_values.size() ? result.singular_values(0) : 0.0;
    // own rank test first (the same criterion as Ceres), so that Ceres is asked only for what it can give
    // without logging its rank-deficiency error
    std::vector<int> dropped;
    for (Eigen::Index k = 0; k < result.singular_values.size(); ++k) {
      const double ratio = sigma_max > 0 ? result.singular_values(k) / sigma_max : 0.0;
      if (ratio * ratio < options.min_reciprocal_condition_number) dropped.push_back(static_cast<int>(k));
    }
    rank_deficient = !dropped.empty();
    if (rank_deficient) covariance_options.null_space_rank = -1;
    ceres::Covariance covariance(covariance_options);
    bool computed = covariance.Compute(blocks, &ceres_problem) &&
                    covariance.GetCovarianceBlock(u.data(), u.data(), block.data());
    if (!computed && !rank_deficient) {
      // Ceres found a deficiency our test did not: take its pseudo-inverse
      rank_deficient = true;
      covariance_options.null_space_rank = -1;
      ceres::Covariance pseudo(covariance_options);
      computed = pseudo.Compute(blocks, &ceres_problem) && pseudo.GetCovarianceBlock(u.data(), u.data(), block.data());
    }
    if (computed && has_dof) cov_u = s2 * Eigen::MatrixXd(block);
    if (rank_deficient) {
      std::ostringstream warning;
      warning << "not identifiable: the Jacobian is rank-deficient (sigma_min^2/sigma_max^2 = "
              << Num(sigma_max > 0 ? std::pow(result.singular_values(P - 1) / sigma_max, 2) : 0.0, 3) << " < "
              << Num(options.min_reciprocal_condition_number, 3) << "); the data do not see ";
      for (std::size_t n = 0; n < dropped.size(); ++n) {
        const int k = dropped[n];
        // the direction, scaled so that its largest component is 1
        Eigen::Index largest;
        V.col(k).cwiseAbs().maxCoeff(&largest);
        const Eigen::VectorXd direction = V.col(k) / V(largest, k);
        warning << (n ? "; nor " : "");
        bool first = true;
        for (std::size_t j = 0; j < P; ++j) {
          if (std::abs(direction(j)) < 0.1) continue;
          in_null_space[j] = true;
          warning << (first ? "" : (direction(j) < 0 ? " - " : " + "));
          if (first && direction(j) < 0) warning << "-";
          if (std::abs(std::abs(direction(j)) - 1) > 1e-3) warning << Num(std::abs(direction(j)), 3) << " ";
          warning << coordinate_labels[j];
          first = false;
        }
      }
      if (dropped.empty()) warning << "one direction (Ceres Covariance::Compute failed)";
      result.warnings.push_back(warning.str());
    }
  }

  // standard errors in SI (delta method through the log mapping) and the correlation matrix
  result.covariance = Eigen::MatrixXd::Constant(P, P, kNaN);
  result.correlation = Eigen::MatrixXd::Constant(P, P, kNaN);
  Eigen::VectorXd dxdu(P);
  for (std::size_t j = 0; j < p; ++j) dxdu(j) = FittedDerivative(problem.parameters[j], u[j]);
  internal::SetNuisanceScales(setup, &dxdu);
  for (std::size_t a = 0; a < P; ++a)
    for (std::size_t b = 0; b < P; ++b) {
      if (in_null_space[a] || in_null_space[b]) continue;
      result.covariance(a, b) = dxdu(a) * cov_u(a, b) * dxdu(b);
      result.correlation(a, b) = cov_u(a, b) / std::sqrt(cov_u(a, a) * cov_u(b, b));
    }
  for (std::size_t j = 0; j < p; ++j) {
    const FittedParameter& parameter = problem.parameters[j];
    ParameterEstimate estimate;
    estimate.name = parameter.name;
    estimate.unit = parameter.unit;
    estimate.log_scale = parameter.log_scale;
    estimate.initial = parameter.initial;
    estimate.value = FromFitted(parameter, u[j]);
    const double se_u = in_null_space[j] ? kInfinity : std::sqrt(cov_u(j, j));
    estimate.standard_error = in_null_space[j] ? kInfinity : dxdu(j) * se_u;
    estimate.log_standard_error = parameter.log_scale ? se_u : kNaN;
    estimate.relative_standard_error =
        parameter.log_scale ? se_u : estimate.standard_error / std::abs(estimate.value);
    const double scale = std::max(1.0, std::abs(u[j])) * 1e-9;
    estimate.at_bound = std::abs(u[j] - FittedLower(parameter)) <= scale ||
                        std::abs(u[j] - FittedUpper(parameter)) <= scale;
    estimate.identifiable = !in_null_space[j];
    if (estimate.at_bound)
      result.warnings.push_back(parameter.name + " = " + Num(estimate.value) +
                                " sits on a bound: its standard error assumes an interior minimum");
    if (!in_null_space[j] && std::isfinite(estimate.relative_standard_error) &&
        estimate.relative_standard_error > options.max_relative_standard_error) {
      estimate.identifiable = false;
      result.warnings.push_back("not identifiable: " + parameter.name + " has a relative standard error of " +
                                Num(100 * estimate.relative_standard_error, 3) + " % (limit " +
                                Num(100 * options.max_relative_standard_error, 3) +
                                " %): the data barely see it");
    }
    result.estimates.push_back(estimate);
  }
  internal::CollectNuisanceEstimates(problem, setup, u, final_results, &result);
  for (std::size_t a = 0; a < P; ++a)
    for (std::size_t b = a + 1; b < P; ++b) {
      const double c = result.correlation(a, b);
      if (std::isfinite(c) && std::abs(c) > options.correlation_limit) {
        result.warnings.push_back("not identifiable separately: " + labels[a] + " and " + labels[b] +
                                  " are correlated by " + Num(c, 4) + " (limit " +
                                  Num(options.correlation_limit, 3) + "): the data constrain a combination");
        if (a < p) result.estimates[a].identifiable = false;
        if (b < p) result.estimates[b].identifiable = false;
      }
    }
  result.identifiable = std::all_of(result.estimates.begin(), result.estimates.end(),
                                    [](const ParameterEstimate& e) { return e.identifiable; }) &&
                        !rank_deficient;
  // Stopped at the iteration limit, the point is not a verified minimum: its Jacobian says nothing certain about
  // what the data determine, so no output may call the parameters identifiable (the console, summary.json and the
  // report all read this flag and the warning).
  if (result.status == CalibrationStatus::kNoConvergence) {
    result.identifiable = false;
    result.warnings.push_back("identifiability not established: the fit stopped at the iteration limit after " +
                              std::to_string(result.history.empty() ? 0 : result.history.back().iteration) +
                              " iterations (no_convergence), the estimates are not a verified minimum (raise "
                              "calibrate.max_iterations)");
  }
  // the multi-start's minima: one, or several the data do not decide between (a warning)
  if (runs) internal::ClusterStarts(problem, p, jacobian, s2, &result.multistart, &result);
  // profile likelihood: the intervals where the cost is not quadratic, and the parameters the data do not bound
  if (options.profile_points > 0)
    internal::ProfileParameters(problem, setup, options, evaluator, u, fit.final_cost, s2, &result);
  // the posterior where asked (posterior.h): after the profiles, whose intervals spread the walkers' start
  if (options.posterior.steps > 0)
    result.posterior = internal::SamplePosterior(problem, setup, options, options.posterior, u, s2, result,
                                                 &result.warnings);

  // residual RMS per term, feature comparisons and traces
  for (const SeriesTerm& term : setup.series) {
    ResidualSummary summary_entry;
    summary_entry.drop = term.drop;
    summary_entry.drop_name = problem.drops[term.drop].name;
    summary_entry.name = term.channel;
    const Channel* channel = final_results[term.drop]->series.Find(term.channel);
    summary_entry.unit = channel ? channel->unit : "";
    summary_entry.count = term.times.size();
    const auto n = static_cast<Eigen::Index>(term.times.size());
    summary_entry.initial_rms = term.sigma * Rms(initial_residuals.segment(term.first, n));
    summary_entry.normalized_rms = Rms(final_residuals.segment(term.first, n));
    summary_entry.rms = term.sigma * summary_entry.normalized_rms;
    result.residuals.push_back(summary_entry);
  }
  for (const FeatureTerm& term : setup.features) {
    ResidualSummary summary_entry;
    summary_entry.drop = term.drop;
    summary_entry.drop_name = problem.drops[term.drop].name;
    summary_entry.name = FeatureKindName(term.kind);
    summary_entry.unit = FeatureUnit(term.kind);
    summary_entry.feature = true;
    summary_entry.count = term.measured.size();
    const auto n = static_cast<Eigen::Index>(term.measured.size());
    summary_entry.initial_rms = term.sigma * Rms(initial_residuals.segment(term.first, n));
    summary_entry.normalized_rms = Rms(final_residuals.segment(term.first, n));
    summary_entry.rms = term.sigma * summary_entry.normalized_rms;
    result.residuals.push_back(summary_entry);
    FeatureComparison comparison;
    comparison.drop = term.drop;
    comparison.drop_name = problem.drops[term.drop].name;
    comparison.kind = term.kind;
    comparison.unit = FeatureUnit(term.kind);
    comparison.measured = term.measured;
    comparison.initial_simulated =
        ExtractFeature(term, term.measured.size(), SimulatedGetter(initial_results[term.drop]->series), true);
    comparison.simulated =
        ExtractFeature(term, term.measured.size(), SimulatedGetter(final_results[term.drop]->series), true);
    result.features.push_back(comparison);
  }
  for (std::size_t d = 0; d < problem.drops.size(); ++d) {
    const TimeSeries& initial_series = initial_results[d]->series;
    const TimeSeries& final_series = final_results[d]->series;
    const std::vector<double>& t_initial = initial_series.Values("t");
    const std::vector<double>& t_final = final_series.Values("t");
    const double end = std::min(t_initial.back(), t_final.back());
    for (const MeasuredChannel& channel : problem.drops[d].channels) {
      const Channel* simulated_final = final_series.Find(channel.name);
      const Channel* simulated_initial = initial_series.Find(channel.name);
      if (!simulated_final || !simulated_initial) continue;
      Trace trace;
      trace.drop = d;
      trace.drop_name = problem.drops[d].name;
      trace.channel = channel.name;
      trace.unit = simulated_final->unit;
      for (std::size_t i = 0; i < channel.times.size(); ++i) {
        const double t = channel.times[i];
        if (t < 0 || t > end) continue;
        trace.times.push_back(t);
        trace.measured.push_back(channel.values[i]);
        trace.initial_simulated.push_back(InterpolateLinear(t_initial, simulated_initial->values, t));
        trace.simulated.push_back(InterpolateLinear(t_final, simulated_final->values, t));
      }
      result.traces.push_back(std::move(trace));
    }
  }

  // the fitted model (base model, no scenario) and the notes on what the data constrain
  try {
    for (std::size_t j = 0; j < p; ++j) problem.parameters[j].apply(&result.fitted_model, result.estimates[j].value);
  } catch (const std::exception& e) {
    result.warnings.push_back(std::string("applying the estimates to the base model threw: ") + e.what());
  }
  AddNotes(problem, evaluator, u_final, &result);
  if (has_dof)
    result.notes.push_back("standard errors are scaled by s^2 = 2 cost / (N - p) = " + Num(s2, 3) +
                           " (1 when the residuals scatter as the stated sigmas); they assume independent "
                           "Gaussian residuals and a locally linear model");
  record_counts();
  if (result.failed_simulations > 0)
    result.warnings.push_back(std::to_string(result.failed_simulations) +
                              " simulations failed during the fit (Ceres shortened those steps); the last: " +
                              result.last_failure);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// Restarts after a profile found a lower cost than the fit's: at most this many (each a whole fit and profiles)
constexpr int kMaxProfileRestarts = 2;

}  // namespace

// The fit; when a profile finds a point clearly below the fit's cost (the fit stopped short of the minimum,
// profile.h) after a converged fit, the fit is run again from that point (its parameters as the initial values, a single start), so
// that the estimate, its covariance and its profiles are the lower minimum's. What the user started from stays
// the result's "initial" (values, cost, residuals, traces).
CalibrationResult Calibrate(const CalibrationProblem& problem, const CalibrationOptions& options) {
  CalibrationResult result = CalibrateOnce(problem, options);
  // only after a converged fit: one stopped by max_iterations is already no verified minimum, and a restart would
  // spend iterations the study capped
  for (int restart = 1; restart <= kMaxProfileRestarts && result.status == CalibrationStatus::kConverged &&
                        result.profile.found_lower_minimum &&
                        result.profile.lowest_coordinates.size() >= problem.parameters.size();
       ++restart) {
    CalibrationProblem from_there = problem;
    for (std::size_t j = 0; j < problem.parameters.size(); ++j)
      from_there.parameters[j].initial = std::clamp(
          internal::FromFitted(problem.parameters[j], result.profile.lowest_coordinates[j]),
          problem.parameters[j].lower, problem.parameters[j].upper);
    CalibrationOptions single = options;
    single.starts = 1;  // the multi-start, if any, ran in the first fit; its record is kept below
    CalibrationResult again = CalibrateOnce(from_there, single);
    if (!again.ok() || !(again.final_cost < result.final_cost)) {
      result.warnings.push_back("the fit restarted from the lower point the profile of " +
                                result.profile.lowest_parameter + " found did not end lower (" +
                                (again.ok() ? "cost " + Num(again.final_cost, 7) : std::string(again.message)) +
                                "): the estimate is the first fit's");
      break;
    }
    again.notes.insert(again.notes.begin(),
                       "the profile of " + result.profile.lowest_parameter + " found a cost below the fit's (delta "
                       "chi^2 " + Num(result.profile.lowest_delta_chi2, 3) + "): the fit was restarted from there "
                       "(restart " + std::to_string(restart) + "), cost " + Num(result.final_cost, 7) + " -> " +
                       Num(again.final_cost, 7));
    // the user's start stays the initial point of the result
    for (std::size_t j = 0; j < again.estimates.size() && j < result.estimates.size(); ++j)
      again.estimates[j].initial = result.estimates[j].initial;
    again.initial_cost = result.initial_cost;
    for (std::size_t k = 0; k < again.residuals.size() && k < result.residuals.size(); ++k)
      again.residuals[k].initial_rms = result.residuals[k].initial_rms;
    for (std::size_t k = 0; k < again.features.size() && k < result.features.size(); ++k)
      again.features[k].initial_simulated = result.features[k].initial_simulated;
    for (std::size_t k = 0; k < again.traces.size() && k < result.traces.size(); ++k)
      if (again.traces[k].times.size() == result.traces[k].times.size())
        again.traces[k].initial_simulated = result.traces[k].initial_simulated;
    if (result.multistart.computed) again.multistart = result.multistart;
    again.simulations += result.simulations;
    again.failed_simulations += result.failed_simulations;
    again.wall_time_s += result.wall_time_s;
    result = std::move(again);
  }
  return result;
}

std::string MultiplicativeInterval(double value, double log_standard_error, const std::string& unit) {
  if (!std::isfinite(log_standard_error)) return "× / ÷ ? (95 %: not determined)";
  const double factor = std::exp(1.96 * log_standard_error);  // the 95 % band of a Gaussian ln(value)
  // two significant digits of factor - 1 (at least three of the factor): "× / ÷ 1.0021", not "× / ÷ 1"
  const int digits = factor > 1 ? std::max(3, 2 - static_cast<int>(std::floor(std::log10(factor - 1)))) : 3;
  return "× / ÷ " + Num(factor, digits) + " (95 %: " + Num(value / factor, digits) + " … " +
         Num(value * factor, digits) + (unit.empty() ? "" : " " + unit) + ")";
}

std::string CalibrationResult::BriefReport() const {
  std::ostringstream out;
  out << "calibration: " << CalibrationStatusName(status);
  if (!ceres_termination.empty()) out << " (Ceres " << ceres_termination << ": " << ceres_message << ")";
  out << "\n";
  if (!message.empty() && status != CalibrationStatus::kNoConvergence) out << "  " << message << "\n";
  const int iterations = history.empty() ? 0 : history.back().iteration;
  out << "  " << iterations << " iterations, " << simulations << " simulations (" << failed_simulations
      << " failed), " << Num(wall_time_s, 3) << " s wall\n";
  if (!ok()) return out.str() + (multistart.computed ? multistart.BriefReport() : std::string());
  out << "  cost " << Num(initial_cost, 4) << " -> " << Num(final_cost, 4) << " over " << residual_count
      << " residuals, " << fitted_count << " fitted; s^2 = " << Num(residual_variance, 3) << "\n";
  out << "estimates (+- 1 standard error; log-scaled: × / ÷ the 95 % factor):\n";
  for (const auto& e : estimates) {
    out << "  " << std::left << std::setw(32) << e.name << std::right << std::setw(12) << Num(e.value, 5) << " "
        << e.unit;
    if (std::isinf(e.standard_error))
      out << "  +- (not identifiable)";
    else if (e.log_scale)
      out << "  " << MultiplicativeInterval(e.value, e.log_standard_error, e.unit);
    else
      out << "  +- " << Num(e.standard_error, 3) << " (" << Num(100 * e.relative_standard_error, 3) << " %)";
    out << "   initial " << Num(e.initial, 5) << (e.at_bound ? "  [on a bound]" : "")
        << (e.identifiable ? "" : "  [NOT IDENTIFIABLE]") << "\n";
  }
  for (const auto& o : offsets)
    out << "  offset " << o.channel << " (drop " << o.drop << ") " << Num(o.value, 4) << " +- "
        << Num(o.standard_error, 3) << " " << o.unit << "\n";
  for (const auto& g : gains)
    out << "  gain " << g.channel << " " << Num(g.value, 5) << " +- " << Num(g.standard_error, 3) << "\n";
  for (const auto& t : time_offsets)
    out << "  time offset (drop " << t.drop << (t.drop_name.empty() ? "" : " '" + t.drop_name + "'") << ") "
        << Num(1e3 * t.value, 4) << " +- " << Num(1e3 * t.standard_error, 3) << " ms"
        << (t.at_bound ? "  [on its bound]" : "") << "\n";
  // correlations: every pair of parameters; pairs with an offset only when |correlation| > 0.5
  const auto n_parameters = static_cast<Eigen::Index>(estimates.size());
  std::string pairs;
  for (Eigen::Index a = 0; a < correlation.rows(); ++a)
    for (Eigen::Index b = a + 1; b < correlation.cols(); ++b) {
      if (b >= n_parameters && !(std::abs(correlation(a, b)) > 0.5)) continue;
      pairs += (pairs.empty() ? "" : ", ") + correlation_labels[a] + " / " + correlation_labels[b] + " " +
               Num(correlation(a, b), 3);
    }
  if (!pairs.empty()) out << "correlation: " << pairs << "\n";
  out << profile.BriefReport();
  if (multistart.computed) out << multistart.BriefReport();
  out << posterior.BriefReport();
  out << "identifiable: " << (identifiable ? "yes" : "NO") << "\n";
  for (const auto& warning : warnings) out << "warning: " << warning << "\n";
  for (const auto& note : notes) out << "note: " << note << "\n";
  out << "residual RMS (initial -> fitted):\n";
  for (const auto& r : residuals)
    out << "  drop " << r.drop << (r.drop_name.empty() ? "" : " '" + r.drop_name + "'") << " "
        << (r.feature ? "feature " : "") << r.name << ": " << Num(r.initial_rms, 3) << " -> " << Num(r.rms, 3)
        << " " << r.unit << " (" << Num(r.normalized_rms, 3) << " sigma, " << r.count << " values)\n";
  return out.str();
}

}  // namespace tdb::calibration
