#include "optim/optimizer.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <sstream>

#include "optim/solver_adapters.h"

namespace tdb::optim {
namespace {

struct AlgorithmInfo {
  Algorithm algorithm;
  const char* name;
  bool global;
  bool local_derivative_free;
  bool constraints;
};

constexpr AlgorithmInfo kAlgorithms[] = {
    {Algorithm::kLnCobyla, "LN_COBYLA", false, true, true},
    {Algorithm::kLnBobyqa, "LN_BOBYQA", false, true, false},
    {Algorithm::kLnSbplx, "LN_SBPLX", false, true, false},
    {Algorithm::kLnNelderMead, "LN_NELDERMEAD", false, true, false},
    {Algorithm::kGnDirectL, "GN_DIRECT_L", true, false, false},
    {Algorithm::kGnCrs2Lm, "GN_CRS2_LM", true, false, false},
    {Algorithm::kGnIsres, "GN_ISRES", true, false, true},
    {Algorithm::kGnMlslLds, "GN_MLSL_LDS", true, false, false},
    {Algorithm::kAuglag, "AUGLAG", false, false, true},
    {Algorithm::kIpopt, "IPOPT", false, false, true},
};

const AlgorithmInfo& Info(Algorithm algorithm) {
  for (const AlgorithmInfo& info : kAlgorithms)
    if (info.algorithm == algorithm) return info;
  return kAlgorithms[0];
}

std::string Upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

std::string Number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

bool Fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

}  // namespace

const char* AlgorithmName(Algorithm algorithm) { return Info(algorithm).name; }

std::optional<Algorithm> AlgorithmFromName(const std::string& name) {
  const std::string upper = Upper(name);
  for (const AlgorithmInfo& info : kAlgorithms)
    if (upper == info.name) return info.algorithm;
  return std::nullopt;
}

std::vector<Algorithm> AllAlgorithms() {
  std::vector<Algorithm> all;
  for (const AlgorithmInfo& info : kAlgorithms) all.push_back(info.algorithm);
  return all;
}

bool IsGlobal(Algorithm algorithm) { return Info(algorithm).global; }
bool IsLocalDerivativeFree(Algorithm algorithm) { return Info(algorithm).local_derivative_free; }
bool HandlesConstraints(Algorithm algorithm) { return Info(algorithm).constraints; }

bool OptimizerOptions::IsValid(std::string* why) const {
  if (!IsLocalDerivativeFree(local_algorithm))
    return Fail(why, std::string("local_algorithm = ") + AlgorithmName(local_algorithm) +
                         ": must be a local derivative-free algorithm (LN_COBYLA, LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD)");
  if (!(max_evaluations > 0))
    return Fail(why, "max_evaluations = " + std::to_string(max_evaluations) + ": must be > 0");
  if (!(max_time_s >= 0) || !std::isfinite(max_time_s))
    return Fail(why, "max_time_s = " + Number(max_time_s) + ": must be finite and >= 0 (0: unlimited)");
  if (!(xtol_rel >= 0)) return Fail(why, "xtol_rel = " + Number(xtol_rel) + ": must be >= 0");
  if (!(ftol_rel >= 0)) return Fail(why, "ftol_rel = " + Number(ftol_rel) + ": must be >= 0");
  if (!(initial_step >= 0 && initial_step <= 0.5))
    return Fail(why, "initial_step = " + Number(initial_step) + ": must be in [0, 0.5] (a fraction of the box width)");
  if (!(feasibility_tolerance > 0) || !std::isfinite(feasibility_tolerance))
    return Fail(why, "feasibility_tolerance = " + Number(feasibility_tolerance) + ": must be finite and > 0");
  if (!(global_subproblem_fraction > 0 && global_subproblem_fraction <= 1))
    return Fail(why, "global_subproblem_fraction = " + Number(global_subproblem_fraction) + ": must be in (0, 1]");
  if (!(ipopt_tolerance > 0)) return Fail(why, "ipopt_tolerance = " + Number(ipopt_tolerance) + ": must be > 0");
  if (!(ipopt_acceptable_tolerance > 0))
    return Fail(why, "ipopt_acceptable_tolerance = " + Number(ipopt_acceptable_tolerance) + ": must be > 0");
  if (!(ipopt_max_iterations > 0))
    return Fail(why, "ipopt_max_iterations = " + std::to_string(ipopt_max_iterations) + ": must be > 0");
  if (!(finite_difference_step >= 0 && finite_difference_step <= 0.25))
    return Fail(why, "finite_difference_step = " + Number(finite_difference_step) +
                         ": must be in [0, 0.25] (a fraction of the box width; 0: automatic)");
  if (!(active_constraint_tolerance >= 0) || !std::isfinite(active_constraint_tolerance))
    return Fail(why, "active_constraint_tolerance = " + Number(active_constraint_tolerance) + ": must be finite and >= 0");
  return true;
}

const char* OptimizationStatusName(OptimizationStatus status) {
  switch (status) {
    case OptimizationStatus::kConverged: return "converged";
    case OptimizationStatus::kBudgetExhausted: return "budget_exhausted";
    case OptimizationStatus::kStopped: return "stopped";
    case OptimizationStatus::kInfeasible: return "infeasible";
    case OptimizationStatus::kFailed: return "failed";
    case OptimizationStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

bool SearchSpace::IsValid(std::size_t dimension, std::string* why) const {
  if (lower.size() != dimension || upper.size() != dimension || initial.size() != dimension)
    return Fail(why, "search space: lower, upper and initial need " + std::to_string(dimension) +
                         " entries each (have " + std::to_string(lower.size()) + ", " + std::to_string(upper.size()) +
                         ", " + std::to_string(initial.size()) + ")");
  if (dimension == 0) return Fail(why, "search space: no variables");
  for (std::size_t j = 0; j < dimension; ++j) {
    if (!std::isfinite(lower[j]) || !std::isfinite(upper[j]) || !(lower[j] < upper[j]))
      return Fail(why, "search space: variable " + std::to_string(j) + ": bounds [" + Number(lower[j]) + ", " +
                           Number(upper[j]) + "] must be finite with lower < upper");
    if (!(initial[j] >= lower[j] && initial[j] <= upper[j]))
      return Fail(why, "search space: variable " + std::to_string(j) + ": initial value " + Number(initial[j]) +
                           " is outside [" + Number(lower[j]) + ", " + Number(upper[j]) + "]");
  }
  return true;
}

std::string MinimizeResult::BriefReport() const {
  std::ostringstream out;
  out.precision(6);
  out << algorithm << ": " << OptimizationStatusName(status);
  if (!termination_reason.empty()) out << " (" << termination_reason << ")";
  out << "\n";
  if (!message.empty()) out << "  " << message << "\n";
  if (!algorithm_note.empty()) out << "  note: " << algorithm_note << "\n";
  out << "  evaluations: " << evaluations << " distinct (" << evaluated << " evaluated, " << replayed
      << " replayed), " << solver_requests << " solver requests";
  if (iterations > 0) out << ", " << iterations << " iterations";
  out << ", " << wall_time_s << " s\n";
  auto point = [&](const char* label, const EvaluatedPoint& p) {
    out << "  " << label << ": f = " << p.value.objective << (p.feasible ? " feasible" : " infeasible") << " at x = [";
    for (std::size_t j = 0; j < p.x.size(); ++j) out << (j ? ", " : "") << p.x[j];
    out << "]\n";
  };
  point("initial", initial);
  point("best   ", best);
  return out.str();
}

double FiniteDifferenceStep(double relative_noise) {
  if (!(relative_noise > 0)) relative_noise = std::numeric_limits<double>::epsilon();
  return std::clamp(std::cbrt(relative_noise), 1e-8, 0.1);
}

FiniteDifferenceResult FiniteDifferenceGradient(EvaluationCache& cache, const SearchSpace& space,
                                                const std::vector<double>& x, double step) {
  FiniteDifferenceResult result;
  const std::size_t n = x.size();
  const std::size_t m = cache.evaluator().ConstraintCount();
  const EvaluatedPoint& center = cache.Evaluate(x);
  if (!center.value.ok) {
    result.message = "the point itself fails: " + center.value.message;
    return result;
  }
  // the stencil of each coordinate: central inside the box, one-sided second order within h of a bound
  enum class Stencil { kCentral, kForward, kBackward };
  std::vector<Stencil> stencils(n);
  std::vector<std::vector<double>> points;
  points.reserve(2 * n);
  for (std::size_t j = 0; j < n; ++j) {
    const double h = step * (space.upper[j] - space.lower[j]);
    std::vector<double> a = x, b = x;
    if (x[j] - h >= space.lower[j] && x[j] + h <= space.upper[j]) {
      stencils[j] = Stencil::kCentral;
      a[j] = x[j] + h;
      b[j] = x[j] - h;
    } else if (x[j] - h < space.lower[j]) {
      stencils[j] = Stencil::kForward;
      a[j] = x[j] + h;
      b[j] = x[j] + 2 * h;
    } else {
      stencils[j] = Stencil::kBackward;
      a[j] = x[j] - h;
      b[j] = x[j] - 2 * h;
    }
    points.push_back(std::move(a));
    points.push_back(std::move(b));
  }
  const std::vector<const EvaluatedPoint*> values = cache.EvaluateMany(points);
  result.perturbed_points = static_cast<int>(points.size());

  // component k of an evaluation: 0 the objective, 1..m the constraints
  auto component = [](const PointEvaluation& value, std::size_t k) {
    return k == 0 ? value.objective : value.constraints[k - 1];
  };
  result.objective_gradient.assign(n, 0.0);
  result.constraint_jacobian.assign(m, std::vector<double>(n, 0.0));
  for (std::size_t j = 0; j < n; ++j) {
    const PointEvaluation& a = values[2 * j]->value;
    const PointEvaluation& b = values[2 * j + 1]->value;
    // the steps actually taken (x + h is rounded)
    const double ha = points[2 * j][j] - x[j];
    const double hb = points[2 * j + 1][j] - x[j];
    for (std::size_t k = 0; k <= m; ++k) {
      const double f0 = component(center.value, k);
      double derivative = 0;
      if (stencils[j] == Stencil::kCentral) {
        if (a.ok && b.ok) derivative = (component(a, k) - component(b, k)) / (ha - hb);
        else if (a.ok) derivative = (component(a, k) - f0) / ha;
        else if (b.ok) derivative = (component(b, k) - f0) / hb;
      } else {
        // one-sided: f'(x) = (-3 f0 + 4 f(x+h) - f(x+2h)) / 2h with h signed (negative: backward)
        if (a.ok && b.ok) derivative = (-3 * f0 + 4 * component(a, k) - component(b, k)) / (2 * ha);
        else if (a.ok) derivative = (component(a, k) - f0) / ha;
      }
      const bool have = stencils[j] == Stencil::kCentral ? (a.ok || b.ok) : a.ok;
      if (!have) {
        const std::string& why = a.ok ? b.message : a.message;
        result.message = "no usable perturbed point for variable " + std::to_string(j) + ": " + why;
        return result;
      }
      if (k == 0) result.objective_gradient[j] = derivative;
      else result.constraint_jacobian[k - 1][j] = derivative;
    }
  }
  result.ok = true;
  return result;
}

MinimizeResult Minimize(EvaluationCache& cache, const SearchSpace& space, const OptimizerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MinimizeResult result;
  result.algorithm = AlgorithmName(options.algorithm);
  std::string why;
  if (!options.IsValid(&why) || !space.IsValid(cache.evaluator().Dimension(), &why)) {
    result.status = OptimizationStatus::kInvalidInput;
    result.message = why;
    return result;
  }
  // the initial point first: a failure there ends the run before any solver is set up
  result.initial = cache.Evaluate(space.initial);
  SolverOutcome outcome;
  if (!result.initial.value.ok) {
    outcome.status = OptimizationStatus::kFailed;
    outcome.message = "the initial point fails: " + result.initial.value.message;
  } else if (options.algorithm == Algorithm::kIpopt) {
    outcome = MinimizeWithIpopt(cache, space, options, start);
  } else {
    outcome = MinimizeWithNlopt(cache, space, options, start);
  }

  // the best point of the run decides, whatever the solver returned
  result.status = outcome.status;
  result.message = outcome.message;
  result.termination_reason = outcome.termination_reason;
  if (!outcome.algorithm.empty()) result.algorithm = outcome.algorithm;
  result.algorithm_note = outcome.algorithm_note;
  result.solver_x = outcome.solver_x;
  result.iterations = outcome.iterations;
  const EvaluatedPoint* best = cache.Best();
  result.best = best ? *best : result.initial;
  result.solver_requests = cache.requests();
  result.evaluations = cache.distinct_points();
  result.evaluated = cache.evaluated();
  result.replayed = cache.replayed();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // the solver's infeasibility verdict is about its own iterates; the best point of the run may still be feasible
  if (result.status == OptimizationStatus::kInfeasible && result.best.feasible) {
    result.status = OptimizationStatus::kStopped;
    result.message += "; a feasible point was evaluated earlier and is reported";
  }
  const bool usable = result.status != OptimizationStatus::kFailed && result.status != OptimizationStatus::kInvalidInput;
  if (usable && cache.evaluator().ConstraintCount() > 0 && !result.best.feasible) {
    result.status = OptimizationStatus::kInfeasible;
    result.message = "no evaluated point satisfies the constraints (least violation " +
                     Number(TotalViolation(result.best.value)) + ")" +
                     (result.message.empty() ? "" : "; " + result.message);
  }
  if (outcome.error) std::rethrow_exception(outcome.error);
  return result;
}

}  // namespace tdb::optim
