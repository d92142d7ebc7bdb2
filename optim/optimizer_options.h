// What an optimizer run is asked to do: the algorithm (NLopt's or Ipopt), its budgets and tolerances, the box it
// searches, and how a run can end. Shared by Minimize (optim/optimizer.h) and the solver adapters behind it.
#ifndef TDB_OPTIM_OPTIMIZER_OPTIONS_H_
#define TDB_OPTIM_OPTIMIZER_OPTIONS_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace tdb::optim {

enum class Algorithm {
  kLnCobyla,      // NLopt local, derivative-free, nonlinear constraints natively
  kLnBobyqa,      // NLopt local, quadratic models, bounds only (n >= 2)
  kLnSbplx,       // NLopt local, subplex (Nelder-Mead on subspaces), bounds only
  kLnNelderMead,  // NLopt local, Nelder-Mead simplex, bounds only
  kGnDirectL,     // NLopt global, locally biased DIRECT, bounds only; deterministic; ends on the budget
  kGnCrs2Lm,      // NLopt global, controlled random search with local mutation, bounds only; ends on the budget
  kGnIsres,       // NLopt global, evolution strategy, nonlinear constraints natively; ends on the budget
  kGnMlslLds,     // NLopt global, multi-level single-linkage with a local optimizer (local_algorithm)
  kAuglag,        // NLopt augmented Lagrangian around local_algorithm (constraints into the objective)
  kIpopt,         // Ipopt interior point, central finite-difference gradients, limited-memory Hessian
};
// "LN_COBYLA", "LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES",
// "GN_MLSL_LDS", "AUGLAG", "IPOPT"
const char* AlgorithmName(Algorithm algorithm);
std::optional<Algorithm> AlgorithmFromName(const std::string& name);  // the names above, any case
std::vector<Algorithm> AllAlgorithms();
bool IsGlobal(Algorithm algorithm);                 // GN_*: need finite bounds and a budget
bool IsLocalDerivativeFree(Algorithm algorithm);   // LN_*: usable as local_algorithm
bool HandlesConstraints(Algorithm algorithm);       // natively: LN_COBYLA, GN_ISRES, AUGLAG, IPOPT

struct OptimizerOptions {
  Algorithm algorithm = Algorithm::kLnCobyla;
  // local optimizer of GN_MLSL_LDS and subproblem optimizer of an explicit AUGLAG; must be an LN_* algorithm.
  // LN_SBPLX: the most robust of the four on the analytic tests (tests/optim/optimizer_test.cc).
  Algorithm local_algorithm = Algorithm::kLnSbplx;

  // budgets: whichever is hit first ends the run
  // [-] > 0; distinct points the run may ask for, the initial point (and, in a design run, the baseline)
  // included; replayed points count. NLopt: also its maxeval (requests); a new point beyond the budget is not
  // evaluated and the run stops. Ipopt: checked once per iteration, so it can overrun by one iteration's points
  // (1 + 2n for the gradient, plus the line search).
  int max_evaluations = 200;
  double max_time_s = 0;      // [s] >= 0; wall time; 0: unlimited
  // convergence: relative change of x (in the optimizer's coordinates) / of the objective between iterates, for
  // the local algorithms, MLSL's local searches and AUGLAG's outer loop. The GN_* algorithms themselves run to
  // their budget (NLopt's DIRECT would take one iteration without progress for convergence).
  double xtol_rel = 1e-4;  // [-] >= 0; NLopt xtol_rel (0: off)
  double ftol_rel = 1e-8;  // [-] >= 0; NLopt ftol_rel (0: off)
  // [-] >= 0, <= 0.5; initial step of the local NLopt algorithms as a fraction of each box width; 0: NLopt's
  // own choice
  double initial_step = 0;
  // [-] > 0; g_i <= tolerance counts as satisfied (best-point choice, NLopt constraint tolerance, Ipopt
  // constr_viol_tol)
  double feasibility_tolerance = 1e-6;
  // AUGLAG around a global algorithm (GN_DIRECT_L, GN_CRS2_LM, GN_MLSL_LDS with constraints): evaluations per
  // subproblem as a fraction of max_evaluations; (0, 1]. A global algorithm only stops on its budget, so without
  // a share the first subproblem would take all and the multipliers would never be updated. When the first
  // subproblem leaves every constraint inactive (AUGLAG then stops), its search continues with the whole budget.
  double global_subproblem_fraction = 0.25;
  unsigned seed = 20240601;  // [-] NLopt's random seed (GN_CRS2_LM, GN_ISRES; MLSL's random starts)

  // Ipopt
  double ipopt_tolerance = 1e-7;             // [-] > 0; Ipopt `tol` (scaled KKT error)
  double ipopt_acceptable_tolerance = 1e-5;  // [-] > 0; Ipopt `acceptable_tol`
  int ipopt_max_iterations = 200;            // [-] > 0; Ipopt `max_iter`
  // [-] >= 0, <= 0.25; central finite-difference step as a fraction of each box width (the scaled unit
  // coordinates of a design space); 0: automatic, h = cbrt(Evaluator::RelativeNoise()) (FiniteDifferenceStep)
  double finite_difference_step = 0;

  int max_threads = 0;  // [-] threads for parallel evaluations (finite differences, scenarios); <= 0: all cores

  // [-] >= 0; design runs: a constraint whose relative margin is <= this is reported active
  double active_constraint_tolerance = 1e-2;

  bool IsValid(std::string* why) const;  // why: the field, its value and the rule broken
};

enum class OptimizationStatus {
  kConverged,        // the solver's convergence test passed (x/f tolerance, Ipopt's KKT test or acceptable level)
  kBudgetExhausted,  // max_evaluations or max_time_s reached: the normal end of a global algorithm
  kStopped,          // the solver stopped short of convergence (roundoff-limited, search direction too small,
                     // restoration failed); the best point is still the best evaluated
  kInfeasible,       // no evaluated point satisfies the constraints
  kFailed,           // the solver failed, or the initial point could not be evaluated
  kInvalidInput,     // the options or the problem are invalid; nothing was evaluated
};
// "converged", "budget_exhausted", "stopped", "infeasible", "failed", "invalid_input"
const char* OptimizationStatusName(OptimizationStatus status);

// The box the solver searches, in the optimizer's coordinates, and where it starts.
struct SearchSpace {
  std::vector<double> lower;
  std::vector<double> upper;    // > lower
  std::vector<double> initial;  // in [lower, upper]
  bool IsValid(std::size_t dimension, std::string* why) const;
};

}  // namespace tdb::optim

#endif  // TDB_OPTIM_OPTIMIZER_OPTIONS_H_
