#include "calibration/jacobian_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Core>

#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"

namespace tdb::calibration {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

struct TimedJacobian {
  Eigen::MatrixXd jacobian;
  double wall_time_s = 0;
  std::size_t drops_by_sensitivities = 0;
};

// The raw residual Jacobian d r / d u over the model coordinates at the initial values by `method`.
TimedJacobian Jacobian(const CalibrationProblem& problem, CalibrationOptions options, JacobianMethod method,
                       double step) {
  options.jacobian = method;
  options.difference_step = step;
  internal::Setup setup;
  std::string why;
  if (!internal::BuildSetup(problem, options, &setup, &why)) throw std::invalid_argument(why);
  const internal::Evaluator evaluator(problem, setup, options.threads);
  const internal::DropsCostFunction cost(problem, setup, options, evaluator);
  std::vector<double> u;
  for (const FittedParameter& p : problem.parameters) u.push_back(internal::ToFitted(p, p.initial));
  // the key also carries the time offsets (at 0): Setup::SimulationKey
  u.resize(setup.parameters + setup.time_offsets, 0.0);
  TimedJacobian out;
  const Clock::time_point start = Clock::now();
  const internal::CachedPoint* point = cost.Point(u, true);
  out.wall_time_s = Seconds(start);
  if (!point) throw std::runtime_error("the Jacobian's simulations failed: " + evaluator.last_failure());
  out.jacobian = point->jacobian.leftCols(static_cast<Eigen::Index>(setup.parameters));
  for (std::size_t d = 0; d < problem.drops.size(); ++d) out.drops_by_sensitivities += evaluator.SensitivitiesApply(d);
  return out;
}

double Relative(const Eigen::VectorXd& a, const Eigen::VectorXd& reference) {
  const double norm = reference.norm();
  return norm > 0 ? (a - reference).norm() / norm : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double JacobianColumnAgreement::Best() const {
  double best = std::numeric_limits<double>::infinity();
  for (double e : extrapolated) best = std::min(best, e);
  if (std::isfinite(twice_extrapolated)) best = std::min(best, twice_extrapolated);
  return best;
}

JacobianAgreement CompareSensitivityJacobian(const CalibrationProblem& problem, const CalibrationOptions& options,
                                             const std::vector<double>& steps,
                                             const JacobianCheckProgress& progress) {
  auto done = [&progress](const std::string& what, double seconds) {
    if (progress) progress(what, seconds);
  };
  if (steps.size() < 2) throw std::invalid_argument("the Jacobian check needs at least two difference steps");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (!(steps[k] > 0 && steps[k] <= 0.5))
      throw std::invalid_argument("a difference step must lie in (0, 0.5], got " + std::to_string(steps[k]));
    if (k > 0 && !(steps[k] < steps[k - 1]))
      throw std::invalid_argument("the difference steps must descend");
  }
  if (!(options.relative_tolerance > 0))
    throw std::invalid_argument("the Jacobian check needs an integrator tolerance (relative_tolerance > 0)");
  std::string why;
  if (!problem.IsValid(&why)) throw std::invalid_argument(why);

  JacobianAgreement out;
  out.steps = steps;
  out.relative_tolerance = options.relative_tolerance;
  for (const FittedParameter& p : problem.parameters) out.at.push_back(p.initial);

  const TimedJacobian exact = Jacobian(problem, options, JacobianMethod::kSensitivities, options.difference_step);
  out.sensitivities_time_s = exact.wall_time_s;
  out.drops_by_sensitivities = exact.drops_by_sensitivities;
  out.rows = static_cast<std::size_t>(exact.jacobian.rows());
  done("sensitivities", exact.wall_time_s);
  CalibrationOptions tighter = options;
  tighter.relative_tolerance = options.relative_tolerance / 10;
  const TimedJacobian converged_timed = Jacobian(problem, tighter, JacobianMethod::kSensitivities, options.difference_step);
  const Eigen::MatrixXd& converged = converged_timed.jacobian;
  done("sensitivities at the tighter tolerance", converged_timed.wall_time_s);
  std::vector<Eigen::MatrixXd> differences;
  for (double h : steps) {
    const TimedJacobian d = Jacobian(problem, options, JacobianMethod::kCentralDifferences, h);
    differences.push_back(d.jacobian);
    out.differences_time_s.push_back(d.wall_time_s);
    done("central differences at step " + std::to_string(h), d.wall_time_s);
  }
  // D(h) = D + c2 h^2 + c4 h^4 + ...: R1(h1, h2) = (h1^2 D(h2) - h2^2 D(h1)) / (h1^2 - h2^2) = D - c4 h1^2 h2^2 + ...,
  // and from two of those R2 = (e_a R1_b - e_b R1_a) / (e_a - e_b) with e = h1^2 h2^2 (central differences carry
  // even powers only)
  std::vector<Eigen::MatrixXd> once;
  std::vector<double> once_error;  // h1^2 h2^2
  for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
    const double a = steps[k] * steps[k], b = steps[k + 1] * steps[k + 1];
    once.push_back((a * differences[k + 1] - b * differences[k]) / (a - b));
    once_error.push_back(a * b);
  }
  Eigen::MatrixXd twice;
  if (once.size() >= 2) {
    const std::size_t k = once.size() - 2;
    const double ea = once_error[k], eb = once_error[k + 1];
    twice = (ea * once[k + 1] - eb * once[k]) / (ea - eb);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  internal::Setup setup;
  std::string setup_why;
  if (!internal::BuildSetup(problem, options, &setup, &setup_why)) throw std::invalid_argument(setup_why);
  for (Eigen::Index j = 0; j < exact.jacobian.cols(); ++j) {
    JacobianColumnAgreement column;
    column.parameter = problem.parameters[static_cast<std::size_t>(j)].name;
    const Eigen::VectorXd s = exact.jacobian.col(j);
    column.norm = s.norm();
    for (const Eigen::MatrixXd& d : differences) column.differences.push_back(Relative(d.col(j), s));
    for (const Eigen::MatrixXd& r : once) column.extrapolated.push_back(Relative(r.col(j), s));
    column.twice_extrapolated = twice.size() ? Relative(twice.col(j), s) : nan;
    column.reference_spread =
        twice.size() ? (twice.col(j) - once.back().col(j)).norm() / std::max(column.norm, 1e-300) : nan;
    column.tighter_tolerance = Relative(converged.col(j), s);
    // the reference of the terms: the extrapolation that agrees best with the column
    Eigen::VectorXd reference = once.front().col(j);
    for (const Eigen::MatrixXd& r : once)
      if (Relative(r.col(j), s) < Relative(reference, s)) reference = r.col(j);
    if (twice.size() && Relative(twice.col(j), s) < Relative(reference, s)) reference = twice.col(j);
    for (std::size_t k = 0; k < setup.series.size(); ++k) {
      const internal::SeriesTerm& term = setup.series[k];
      const Eigen::Index first = static_cast<Eigen::Index>(term.first), count = static_cast<Eigen::Index>(term.times.size());
      if (count == 0 || first + count > s.size()) continue;
      const std::string& name = problem.drops[term.drop].name;
      const Eigen::VectorXd gap = reference.segment(first, count) - s.segment(first, count);
      Eigen::Index worst = 0;
      gap.cwiseAbs().maxCoeff(&worst);
      column.by_term.push_back({"drop " + (name.empty() ? std::to_string(term.drop + 1) : "'" + name + "'") + " " +
                                    term.channel,
                                Relative(reference.segment(first, count), s.segment(first, count)),
                                term.times[static_cast<std::size_t>(worst)],
                                s.segment(first, count).norm() / std::max(column.norm, 1e-300)});
    }
    out.columns.push_back(std::move(column));
  }
  return out;
}

}  // namespace tdb::calibration
