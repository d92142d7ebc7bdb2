#include "optim/optimizer_options.h"

#include <cctype>
#include <cmath>
#include <sstream>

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

}  // namespace tdb::optim
