// OptimizeDesign: the whole design optimization of a DesignProblem — baseline, optimizer run through the cache,
// optimum, improvement and constraint activity — with a per-evaluation observer (for evaluations.csv) and
// seeds (replaying that file on a rerun). Pure: the caller writes files and prints.
//
//   DesignProblem problem = ...;                       // variables with setters, scenarios, objective, constraints
//   OptimizerOptions options;  options.algorithm = Algorithm::kLnCobyla;  options.max_evaluations = 60;
//   std::vector<DesignSeed> seeds = ...;               // parsed from an earlier evaluations.csv, or empty
//   DesignResult result = OptimizeDesign(problem, options, seeds,
//                                        [&](const DesignEvaluationRecord& r) { if (!r.replayed) AppendCsv(r); });
//   std::cerr << result.BriefReport();
#ifndef TDB_OPTIM_OPTIMIZE_DESIGN_H_
#define TDB_OPTIM_OPTIMIZE_DESIGN_H_

#include <functional>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "optim/design_problem.h"
#include "optim/design_review.h"
#include "optim/optimizer.h"
#include "optim/sensitivity.h"

namespace tdb::optim {

// One evaluated design, as the observer sees it and as evaluations.csv stores it.
struct DesignEvaluationRecord {
  int index = 0;          // 0 = the baseline (initial design), then in request order
  bool replayed = false;  // from a seed: already in evaluations.csv, do not append it again
  std::vector<double> x_si;      // [SI] per variable; write it so that it reads back exactly (it is the cache key)
  std::vector<double> x_scaled;  // [-] in [0, 1] per variable
  bool ok = false;               // every scenario simulated and every metric needed is finite
  std::string message;           // why not ok
  double objective = kNaN;       // [-] J (NaN when not ok)
  std::vector<double> objective_terms;      // A[m_i] per term [metric's unit]
  std::vector<double> constraint_values;    // A[metric] per constraint [metric's unit]
  std::vector<double> constraint_residuals; // g per constraint [-], <= 0 satisfied
  bool feasible = false;                    // ok and every g <= feasibility_tolerance
  // every scenario's status and metrics; not null, valid during the observer call (copy what you keep)
  const std::vector<ScenarioOutcome>* scenarios = nullptr;
};
using DesignObserver = std::function<void(const DesignEvaluationRecord&)>;

// A record of an earlier run to replay: the design in SI (exactly as recorded) and every scenario's outcome
// (matched by scenario name). Objective and constraints are recomputed from the metrics, so a seed replays
// exactly what the evaluation gave as long as the metrics round-trip (shortest round-trip numbers).
struct DesignSeed {
  std::vector<double> x_si;
  std::vector<ScenarioOutcome> scenarios;
};

// A design point in the result.
struct DesignPoint {
  std::vector<double> x_si;      // [SI]
  std::vector<double> x_scaled;  // [-]
  bool ok = false;
  std::string message;
  double objective = kNaN;                  // [-]
  std::vector<double> objective_terms;      // [metric's unit] A[m_i] per term
  std::vector<double> constraint_values;    // [metric's unit] A[metric] per constraint
  bool feasible = false;
  std::vector<ScenarioOutcome> scenarios;   // every scenario's metrics
};

enum class ConstraintState { kActive, kInactive, kViolated };
const char* ConstraintStateName(ConstraintState state);  // "active", "inactive", "violated"

struct ConstraintActivity {
  std::string metric;
  ConstraintSense sense = ConstraintSense::kAtMost;
  double limit = 0;            // [metric's unit]
  double value = kNaN;         // [metric's unit] the aggregate at the optimum
  double margin = kNaN;        // [metric's unit] limit - value for <=, value - limit for >=; < 0: violated
  double relative_margin = kNaN;  // [-] margin / scale (= -g)
  ConstraintState state = ConstraintState::kViolated;  // violated: -g > feasibility tolerance; active: margin
                                                       // <= active_constraint_tolerance; else inactive
};

// Robust design (a problem with samples, optim/uncertainty.h): the nominal optimum — the optimum of the same
// problem without the uncertainty (NominalProblem: the study's scenarios at the model's values), found in the same
// run with the same optimizer from the same baseline — and that design evaluated over the sample set through the
// robust run's cache, so that it stands beside the robust optimum on the same samples.
struct RobustComparison {
  bool computed = false;  // the nominal run ended with an optimum and it was evaluated over the samples
  std::string message;    // why not
  OptimizationStatus nominal_status = OptimizationStatus::kFailed;
  std::string nominal_algorithm;
  int nominal_evaluations = 0;  // designs of the nominal run (the baseline included)
  int nominal_simulated = 0;    // of which simulated (the rest replayed from the robust run's nominal cases)
  double nominal_wall_time_s = 0;  // [s]
  double nominal_objective = kNaN;  // [-] the nominal problem's J at its optimum
  // the nominal optimum judged on the robust problem (every case); after the optimizer's and the sensitivity's
  // designs, the last of evaluations.csv when it is new
  DesignPoint nominal_optimum;
  int nominal_optimum_simulated = 0;  // 1 when that design was new to the robust run
};

struct DesignResult {
  OptimizationStatus status = OptimizationStatus::kFailed;
  std::string message;             // one line: what happened
  // kInvalidInput: the part of the problem at fault, as DesignProblem's keys name it ("objective.terms[0]",
  // "scenarios[1]", ...; "" when it is not one part), for the caller to locate in its input
  std::string invalid_key;
  std::string termination_reason;  // the solver's code
  std::string algorithm;           // what ran, e.g. "AUGLAG(LN_BOBYQA)"
  std::string algorithm_note;      // automatic choices (AUGLAG wrapping, substitutions)
  std::vector<std::string> variable_names;
  std::vector<std::string> scenario_names;
  std::vector<std::string> term_metrics;  // the metric of each objective term
  std::string aggregation;                // of the objective terms over the scenarios: "max" or "mean"
  std::vector<double> references;         // the reference of each objective term [metric's unit]
  DesignPoint baseline;            // the initial design
  DesignPoint optimum;             // the best evaluated design (feasible first); never worse than the baseline
  ModelParameters optimum_model;   // base model with the optimal design applied (no scenario): for best.yaml
  double improvement_percent = kNaN;  // 100 (J_baseline - J_optimum) / |J_baseline|
  std::vector<ConstraintActivity> constraints;  // at the optimum
  // what holds the optimum: the variables on a bound, the active constraints, and what relaxing each would buy
  // (optim/sensitivity.h); computed when the run ended ok with an ok optimum. Its extra designs are asked for
  // after the optimizer's, through the same cache and observer (evaluations.csv lists them last), and are not
  // counted in `evaluations`/`simulated` below: `sensitivity.points`/`.evaluated` count them.
  OptimumSensitivity sensitivity;
  RobustComparison robust;  // robust design only (computed false otherwise)
  WhirlReview whirl;  // per scenario: the limit-speed estimate and the whirl state, baseline against optimum
  int evaluations = 0;       // distinct designs the run asked for, the baseline included
  int simulated = 0;         // of which simulated in this run (the rest replayed from seeds)
  int replayed = 0;
  int simulations = 0;       // Simulate calls in this run (= simulated x scenarios)
  double wall_time_s = 0;    // [s]
  double evaluations_per_second = 0;  // simulated / wall time
  bool ok() const { return status == OptimizationStatus::kConverged || status == OptimizationStatus::kBudgetExhausted; }
  std::string BriefReport() const;  // a few lines for a terminal: status, baseline vs optimum, constraints
};

// The activity of each of the problem's constraints at `point` (its constraint_values, in the problem's order).
std::vector<ConstraintActivity> ConstraintActivities(const DesignProblem& problem, const DesignPoint& point,
                                                     const OptimizerOptions& options);

// Runs the optimization. Order: validate (kInvalidInput with the located problem), evaluate the baseline
// (replayed when a seed has it; a failed baseline ends the run: kFailed, or kInvalidInput when a scenario's
// parameters are invalid), fix the references, replay the seeds into the cache, run the optimizer from the
// baseline in scaled coordinates, report the best design evaluated. The observer gets every distinct design
// once, the baseline first (index 0), never concurrently; an exception from it stops the optimizer and is
// rethrown here. After the optimizer: the sensitivity at the optimum (at most one extra design per variable)
// and the whirl review (of the study's scenarios; for a robust problem its nominal cases). A robust problem first
// runs its nominal problem (RobustComparison; seeded with the nominal cases of `seeds`, observed by nobody),
// then itself, and evaluates the nominal optimum over the samples last. Nothing else throws.
DesignResult OptimizeDesign(const DesignProblem& problem, const OptimizerOptions& options,
                            const std::vector<DesignSeed>& seeds = {}, const DesignObserver& observer = {});

}  // namespace tdb::optim

#endif  // TDB_OPTIM_OPTIMIZE_DESIGN_H_
