// Multi-start calibration: the fit repeated from several starts spread over the bounds, their end points
// clustered into distinct minima, and the minima the data cannot tell from the best named.
//
// A least-squares fit finds the minimum nearest its start. Where the cost has several minima, or a long valley
// whose floor is flat to within the noise, one fit reports one end point with standard errors that describe its
// neighbourhood only: from another start it reports another, just as confidently (issue 17: kappa 0.06-0.10
// from the nominal start, 0.96-0.98 from a start a factor 3-5 off, each "identifiable").
//
// The starts: the given initial values, and starts - 1 points of a Latin hypercube in the bounds in fitted
// coordinates (ln(value) for a log-scaled parameter), the one of kDesignCandidates seeded candidates whose
// smallest distance between two starts (the given one included) is largest. A side without a bound reaches
// kDesignUnboundedReach fitted units from the given start.
//
// Same minimum or not: two end points are one minimum when the linearized delta chi^2 between them,
// d^2 = du^T M du / s^2 with M the parameters' information matrix J^T J at the best end point (the offsets
// profiled out: the Schur complement) and s^2 its residual variance, is below kSameMinimum^2: within one
// standard error of each other in the metric of the covariance itself (the stopping rule leaves each fit within
// 0.1 standard errors of its linearized minimum, the integrator noise ~0.2 more). A flat direction (small
// curvature) merges its end points, as the covariance and the profile would call it not identifiable; a
// curvature the cost does not follow over the distance (distinct end points at equal cost) separates them.
// Each distinct minimum has its delta chi^2 = 2 (cost - cost_best) / s^2 to the best; one below kProfileThreshold95
// (3.84, as the profile's) means "the data do not decide between" them: the estimate stays the lowest, with a
// warning that makes the identifiability review. A start stopped at the iteration limit joins a minimum within
// the same distance, and otherwise is reported as not a minimum; a failed start is reported with its reason.
#ifndef TDB_CALIBRATION_MULTISTART_H_
#define TDB_CALIBRATION_MULTISTART_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/problem.h"

namespace tdb::calibration {

inline constexpr double kSameMinimum = 1.0;     // [standard errors] end points closer than this are one minimum
inline constexpr int kDesignCandidates = 16;    // [-] Latin hypercubes drawn; the maximin one is used
inline constexpr double kDesignUnboundedReach = 2.302585;  // [fitted units] ln(10): a decade either side

// One start's fit.
struct StartOutcome {
  int index = 0;                // 0: the given initial values; 1..: the design's
  int starts = 0;               // [-] of the multi-start, for a progress line "start 2 of 6"
  std::vector<double> initial;  // [SI] per parameter
  std::vector<double> values;   // [SI] the end point; empty when the fit failed
  std::string status;           // CalibrationStatusName: converged, no_convergence, solver_failure, ...
  std::string message;          // Ceres' reason, or what failed
  double cost = std::numeric_limits<double>::quiet_NaN();        // [-] at the end point
  double delta_chi2 = std::numeric_limits<double>::quiet_NaN();  // [-] 2 (cost - cost_best) / s^2
  double distance = std::numeric_limits<double>::quiet_NaN();    // [standard errors] to the best's end point
  int cluster = -1;  // index into MultiStartResult::minima (0: the best's); -1: failed, or not a minimum
  int iterations = 0;
  long simulations = 0;
  double wall_time_s = 0;  // [s] of this fit
  bool ok() const { return !values.empty(); }
};

// A minimum found by one or more starts, at its lowest-cost member.
struct DistinctMinimum {
  std::vector<double> values;  // [SI]
  double cost = 0;             // [-]
  double delta_chi2 = 0;       // [-] to the best (0 for the best)
  double distance = 0;         // [standard errors] to the best
  int start = 0;               // the start whose end point represents it
  std::vector<int> starts;     // every start that ended in it
  bool undecided = false;      // not the best, and delta_chi2 < threshold: the data do not tell it from the best
};

struct MultiStartResult {
  bool computed = false;
  int starts = 0;
  std::uint32_t seed = 0;
  int fits_at_once = 0;    // [-] fits run at the same time
  int threads_per_fit = 0; // [-] simulations each of them runs at once
  double threshold = 0;       // [-] delta chi^2 under which a minimum is not told from the best
  double variance_scale = 1;  // [-] s^2 the cost differences are divided by
  std::vector<std::string> names, units;  // of the parameters
  std::vector<StartOutcome> outcomes;     // by start index
  std::vector<DistinctMinimum> minima;    // the best first, then by cost
  int best_start = -1;                    // the estimate's start; -1 when every start failed
  bool decided = true;  // every other minimum has delta chi^2 above the threshold
  std::string verdict;  // in words: "the data do not decide between ...", or that the best is clearly best
  int failed = 0, not_converged = 0;
  double wall_time_s = 0;  // [s] of all fits
  long simulations = 0;    // [-] of all fits
  // The table of starts and the verdict, for a terminal.
  std::string BriefReport() const;
};

// The design: the given initial values (row 0) and count - 1 further starts [SI], each a row of the parameters.
// Deterministic for a seed; inside the bounds; in each parameter's fitted coordinate, every one of the count - 1
// strata of the design's range holds one start (Latin hypercube).
std::vector<std::vector<double>> DesignStarts(const std::vector<FittedParameter>& parameters, int count,
                                              std::uint32_t seed);

struct CalibrationResult;

namespace internal {
struct Setup;
class Evaluator;
class DropsCostFunction;

// One Ceres fit from the fitted coordinates *u (parameters, then the nuisance coordinates), left at its end point: the piece
// Calibrate runs once, or once per start.
struct FitOutcome {
  std::string termination;  // "CONVERGENCE", "USER_SUCCESS", "NO_CONVERGENCE", "FAILURE", ...
  std::string message;      // Ceres' (USER_SUCCESS: the standard-error stop in words)
  bool failed = false;      // FAILURE or USER_FAILURE: no estimate
  bool converged = false;   // CONVERGENCE or USER_SUCCESS
  double initial_cost = 0, final_cost = 0;
  std::vector<IterationRecord> history;
};
FitOutcome FitFromStart(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                        const Evaluator& evaluator, DropsCostFunction* cost_function, std::vector<double>* u,
                        std::chrono::steady_clock::time_point start,
                        const std::function<void(const IterationRecord&)>& on_iteration);

// The fits of a multi-start: each start with its own evaluator and cost function (whose cache keeps the end
// point's Jacobian for the covariance), options.starts of them, min(starts, threads) at once with
// threads / that many simulation threads each, so that the budget is shared and not multiplied.
class StartRuns {
 public:
  StartRuns(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options, int threads);
  ~StartRuns();
  // Runs every start; u0: the given start's fitted coordinates (offsets 0). Fills result's outcomes.
  void Run(const std::vector<double>& u0, MultiStartResult* result);
  // The estimate's start: the lowest cost of the converged, else of those stopped at the iteration limit;
  // -1 when every start failed.
  int Best() const;
  const FitOutcome& outcome(int k) const;
  const std::vector<double>& u(int k) const;  // end point (parameters, then offsets)
  DropsCostFunction* cost_function(int k) const;
  long simulations() const;
  long failures() const;
  std::string last_failure() const;

 private:
  struct Slot;
  const CalibrationProblem& problem_;
  const Setup& setup_;
  const CalibrationOptions& options_;
  int threads_;
  std::vector<std::unique_ptr<Slot>> runs_;
};

// Clusters the end points (multistart.h's rule) with the Jacobian `jacobian` (N x P, Ceres') at the best end
// point u_best (P) and the residual variance s2 (NaN without dof: 1), fills result's minima, distances, verdict,
// and adds the warning (not decided: result->identifiable false) or the notes to `calibration`.
void ClusterStarts(const CalibrationProblem& problem, std::size_t parameters, const Eigen::MatrixXd& jacobian,
                   double s2, MultiStartResult* result, CalibrationResult* calibration);
}  // namespace internal

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_MULTISTART_H_
