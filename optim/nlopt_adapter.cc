// NLopt through its C API: the callbacks are plain C functions, so this file owns the rule that no exception
// crosses them (catch, store, force-stop, rethrow in Minimize).
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "optim/solver_adapters.h"

namespace tdb::optim {
namespace {

nlopt_algorithm ToNlopt(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kLnCobyla: return NLOPT_LN_COBYLA;
    case Algorithm::kLnBobyqa: return NLOPT_LN_BOBYQA;
    case Algorithm::kLnSbplx: return NLOPT_LN_SBPLX;
    case Algorithm::kLnNelderMead: return NLOPT_LN_NELDERMEAD;
    case Algorithm::kGnDirectL: return NLOPT_GN_DIRECT_L;
    case Algorithm::kGnCrs2Lm: return NLOPT_GN_CRS2_LM;
    case Algorithm::kGnIsres: return NLOPT_GN_ISRES;
    case Algorithm::kGnMlslLds: return NLOPT_GN_MLSL_LDS;
    case Algorithm::kAuglag: return NLOPT_AUGLAG;
    case Algorithm::kIpopt: break;
  }
  return NLOPT_LN_COBYLA;
}

const char* ResultName(nlopt_result result) {
  switch (result) {
    case NLOPT_SUCCESS: return "NLOPT_SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "NLOPT_STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "NLOPT_FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "NLOPT_XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "NLOPT_MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "NLOPT_MAXTIME_REACHED";
    case NLOPT_FAILURE: return "NLOPT_FAILURE";
    case NLOPT_INVALID_ARGS: return "NLOPT_INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "NLOPT_OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "NLOPT_ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "NLOPT_FORCED_STOP";
    default: break;
  }
  return "NLOPT_UNKNOWN";
}

// one nlopt_opt, destroyed with its scope
struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using Opt = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

// what the C callbacks share: the cache, the penalty for failed points, the first exception
struct CallbackContext {
  EvaluationCache* cache = nullptr;
  nlopt_opt root = nullptr;
  std::exception_ptr error;
  int max_distinct = 0;         // distinct points the run may ask for
  bool budget_reached = false;  // a new point beyond max_distinct was asked for
  double worst_objective = -std::numeric_limits<double>::infinity();  // over the ok points seen
  double worst_constraint = 1.0;  // [-] >= 1: the value every constraint of a failed point gets

  void Learn(const PointEvaluation& value) {
    if (!value.ok) return;
    worst_objective = std::max(worst_objective, value.objective);
    for (double g : value.constraints) worst_constraint = std::max(worst_constraint, g);
  }
  // a failed point looks worse than every ok point seen: finite, so that the model-based methods stay sane
  double PenaltyObjective() const {
    const double worst = std::isfinite(worst_objective) ? worst_objective : 0.0;
    return worst + std::max(1.0, std::fabs(worst));
  }
  const EvaluatedPoint* Evaluate(unsigned n, const double* x) {
    if (error || budget_reached) return nullptr;
    try {
      std::vector<double> point_x(x, x + n);
      // the budget counts distinct points: a new one beyond it is not evaluated, the run stops
      if (cache->distinct_points() >= max_distinct && !cache->Knows(point_x)) {
        budget_reached = true;
        nlopt_force_stop(root);
        return nullptr;
      }
      const EvaluatedPoint& point = cache->Evaluate(point_x);
      Learn(point.value);
      return &point;
    } catch (...) {
      error = std::current_exception();
      nlopt_force_stop(root);
      return nullptr;
    }
  }
};

double ObjectiveCallback(unsigned n, const double* x, double* /*gradient: derivative-free only*/, void* data) {
  CallbackContext& context = *static_cast<CallbackContext*>(data);
  const EvaluatedPoint* point = context.Evaluate(n, x);
  return point && point->value.ok ? point->value.objective : context.PenaltyObjective();
}

void ConstraintCallback(unsigned m, double* result, unsigned n, const double* x, double* /*gradient*/, void* data) {
  CallbackContext& context = *static_cast<CallbackContext*>(data);
  const EvaluatedPoint* point = context.Evaluate(n, x);
  for (unsigned i = 0; i < m; ++i)
    result[i] = point && point->value.ok ? point->value.constraints[i] : context.worst_constraint;
}

}  // namespace

SolverOutcome MinimizeWithNlopt(EvaluationCache& cache, const SearchSpace& space, const OptimizerOptions& options,
                                std::chrono::steady_clock::time_point start) {
  SolverOutcome outcome;
  const unsigned n = static_cast<unsigned>(space.initial.size());
  const unsigned m = static_cast<unsigned>(cache.evaluator().ConstraintCount());
  std::vector<std::string> notes;
  auto note = [&notes](const std::string& text) {
    if (std::find(notes.begin(), notes.end(), text) == notes.end()) notes.push_back(text);
  };

  // BOBYQA needs two variables or more: a one-variable problem gets COBYLA, which also models linearly
  auto usable = [&](Algorithm algorithm) {
    if (algorithm == Algorithm::kLnBobyqa && n < 2) {
      note("LN_BOBYQA needs >= 2 variables: LN_COBYLA used instead");
      return Algorithm::kLnCobyla;
    }
    return algorithm;
  };
  // which algorithm is the main one, and whether AUGLAG wraps it
  const Algorithm chosen = options.algorithm;
  bool auglag = false;
  Algorithm main = chosen;
  if (chosen == Algorithm::kAuglag) {
    auglag = true;
    main = usable(options.local_algorithm);
  } else if (m > 0 && !HandlesConstraints(chosen)) {
    auglag = true;
    note(std::string(AlgorithmName(chosen)) + " has no nonlinear constraints: run inside AUGLAG (augmented Lagrangian)");
    main = usable(chosen);
  } else {
    main = usable(chosen);
  }
  const Algorithm local = usable(options.local_algorithm);

  // stopping rules; steps as a fraction of the box.
  // a global algorithm gets no x/f tolerance: NLopt's DIRECT takes one iteration without a better point for
  // ftol convergence (it stopped after 4 of 12 evaluations on a drop problem), so it runs to its budget
  std::vector<double> steps(n);
  for (unsigned j = 0; j < n; ++j) steps[j] = options.initial_step * (space.upper[j] - space.lower[j]);
  auto configure = [&](nlopt_opt opt, Algorithm algorithm) {
    nlopt_set_lower_bounds(opt, space.lower.data());
    nlopt_set_upper_bounds(opt, space.upper.data());
    if (!IsGlobal(algorithm)) {
      nlopt_set_xtol_rel(opt, options.xtol_rel);
      nlopt_set_ftol_rel(opt, options.ftol_rel);
    }
    if (IsLocalDerivativeFree(algorithm) && options.initial_step > 0) nlopt_set_initial_step(opt, steps.data());
  };
  auto make = [&](Algorithm algorithm) {
    Opt opt(nlopt_create(ToNlopt(algorithm), n));
    configure(opt.get(), algorithm);
    if (algorithm == Algorithm::kGnMlslLds) {
      Opt local_opt(nlopt_create(ToNlopt(local), n));
      configure(local_opt.get(), local);
      nlopt_set_local_optimizer(opt.get(), local_opt.get());  // copies
    }
    return opt;
  };
  std::string description = AlgorithmName(main);
  if (main == Algorithm::kGnMlslLds) description += std::string("(") + AlgorithmName(local) + ")";
  if (auglag) description = "AUGLAG(" + description + ")";
  outcome.algorithm = description;

  // the callbacks, primed with every ok point already known (the penalty must exceed them)
  CallbackContext context;
  context.cache = &cache;
  context.max_distinct = options.max_evaluations;
  for (const EvaluatedPoint* point : cache.History()) context.Learn(point->value);

  // one run: AUGLAG around `main` with `share` evaluations per global subproblem, or `main` alone
  auto run = [&](int share, int max_requests, std::vector<double>* x) {
    Opt root;
    if (auglag) {
      root = make(Algorithm::kAuglag);
      Opt sub = make(main);
      if (IsGlobal(main)) nlopt_set_maxeval(sub.get(), share);
      nlopt_set_local_optimizer(root.get(), sub.get());  // copies
    } else {
      root = make(main);
    }
    nlopt_set_maxeval(root.get(), max_requests);
    if (options.max_time_s > 0) {
      const double used = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      nlopt_set_maxtime(root.get(), std::max(1e-3, options.max_time_s - used));
    }
    context.root = root.get();
    nlopt_set_min_objective(root.get(), ObjectiveCallback, &context);
    if (m > 0) {
      const std::vector<double> tolerances(m, options.feasibility_tolerance);
      nlopt_add_inequality_mconstraint(root.get(), m, ConstraintCallback, &context, tolerances.data());
    }
    nlopt_srand(options.seed);
    *x = space.initial;
    double f = 0;
    const nlopt_result result = nlopt_optimize(root.get(), x->data(), &f);
    const char* why = nlopt_get_errmsg(root.get());
    if (result < 0 && why) outcome.message = why;
    return result;
  };

  // a global subproblem only ends on its budget: each gets a share, so that AUGLAG can update its multipliers
  const int share = std::max(1, static_cast<int>(options.global_subproblem_fraction * options.max_evaluations));
  if (auglag && IsGlobal(main))
    note("each AUGLAG subproblem of " + std::string(AlgorithmName(main)) + " gets " + std::to_string(share) +
         " evaluations");
  std::vector<double> x;
  const int requests_before = cache.requests();
  nlopt_result result = run(share, options.max_evaluations, &x);
  // AUGLAG stops as soon as a subproblem's answer leaves every constraint inactive (its multipliers stay 0), so
  // a global search would end on a fraction of its budget: continue that same search with the whole budget.
  // The same seed and start repeat the first subproblem, whose points come back from the cache.
  const bool converged_early = result == NLOPT_SUCCESS || result == NLOPT_FTOL_REACHED || result == NLOPT_XTOL_REACHED;
  if (auglag && IsGlobal(main) && converged_early && !context.error && share < options.max_evaluations &&
      cache.distinct_points() < options.max_evaluations) {
    const int replays = cache.requests() - requests_before;
    note("constraints inactive after the first subproblem: its global search continued with the rest of the budget");
    result = run(options.max_evaluations, options.max_evaluations + replays, &x);
  }
  std::string notes_text;
  for (const std::string& text : notes) notes_text += (notes_text.empty() ? "" : "; ") + text;
  outcome.algorithm_note = notes_text;

  outcome.solver_x = x;
  outcome.termination_reason = ResultName(result);
  outcome.error = context.error;
  switch (result) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      outcome.status = OptimizationStatus::kConverged;
      break;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      outcome.status = OptimizationStatus::kBudgetExhausted;
      outcome.message = result == NLOPT_MAXEVAL_REACHED ? "evaluation budget reached" : "time budget reached";
      break;
    case NLOPT_ROUNDOFF_LIMITED:
      outcome.status = OptimizationStatus::kStopped;
      outcome.message = "NLopt stopped: roundoff limited the progress";
      break;
    case NLOPT_FORCED_STOP:
      if (context.error) {
        outcome.status = OptimizationStatus::kFailed;
        outcome.message = "stopped by an exception in an evaluation callback";
      } else if (context.budget_reached) {
        outcome.status = OptimizationStatus::kBudgetExhausted;
        outcome.message = "evaluation budget reached (" + std::to_string(options.max_evaluations) + " distinct points)";
      } else {
        outcome.status = OptimizationStatus::kStopped;
        outcome.message = "forced stop";
      }
      break;
    default:
      outcome.status = OptimizationStatus::kFailed;
      outcome.message = std::string("NLopt failed: ") + ResultName(result) +
                        (outcome.message.empty() ? "" : ": " + outcome.message);
      break;
  }
  return outcome;
}

}  // namespace tdb::optim
