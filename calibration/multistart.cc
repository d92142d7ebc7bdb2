// Multi-start (multistart.h): the design of the starts, their fits in parallel, and the clustering of the end
// points into minima.
#include "calibration/multistart.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iomanip>
#include <mutex>
#include <random>
#include <sstream>
#include <system_error>
#include <thread>
#include <utility>

#include <Eigen/Dense>

#include "calibration/calibration.h"
#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"
#include "calibration/profile.h"

namespace tdb::calibration {

using internal::FittedLower;
using internal::FittedUpper;
using internal::FromFitted;
using internal::Num;
using internal::ToFitted;

std::vector<std::vector<double>> DesignStarts(const std::vector<FittedParameter>& parameters, int count,
                                              std::uint32_t seed) {
  const std::size_t p = parameters.size();
  std::vector<std::vector<double>> starts(1);
  for (const FittedParameter& parameter : parameters) starts[0].push_back(parameter.initial);
  const int m = count - 1;
  if (m <= 0 || p == 0) return starts;
  // the design's box in fitted coordinates, and the given start in it (unit cube)
  std::vector<double> lo(p), hi(p), given(p);
  for (std::size_t j = 0; j < p; ++j) {
    const double u0 = ToFitted(parameters[j], parameters[j].initial);
    lo[j] = FittedLower(parameters[j]);
    hi[j] = FittedUpper(parameters[j]);
    if (!std::isfinite(lo[j])) lo[j] = u0 - kDesignUnboundedReach;
    if (!std::isfinite(hi[j])) hi[j] = u0 + kDesignUnboundedReach;
    given[j] = hi[j] > lo[j] ? (u0 - lo[j]) / (hi[j] - lo[j]) : 0.5;
  }
  // std::mt19937's outputs are specified exactly; the distributions and std::shuffle are not: the uniforms and
  // the permutation are made here, so that a seed gives the same starts on every platform
  std::mt19937 rng(seed);
  auto uniform = [&rng] { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; };  // in (0, 1)
  std::vector<std::vector<double>> best;
  double best_score = -1;
  for (int candidate = 0; candidate < kDesignCandidates; ++candidate) {
    std::vector<std::vector<double>> design(m, std::vector<double>(p));
    for (std::size_t j = 0; j < p; ++j) {
      std::vector<int> stratum(m);
      for (int i = 0; i < m; ++i) stratum[i] = i;
      for (int i = m - 1; i > 0; --i) std::swap(stratum[i], stratum[rng() % static_cast<std::uint32_t>(i + 1)]);
      for (int i = 0; i < m; ++i) design[i][j] = (stratum[i] + uniform()) / m;
    }
    // maximin: the smallest distance between two starts, the given one included
    double score = std::numeric_limits<double>::infinity();
    auto distance = [p](const std::vector<double>& a, const std::vector<double>& b) {
      double d2 = 0;
      for (std::size_t j = 0; j < p; ++j) d2 += (a[j] - b[j]) * (a[j] - b[j]);
      return std::sqrt(d2);
    };
    for (int a = 0; a < m; ++a) {
      score = std::min(score, distance(design[a], given));
      for (int b = a + 1; b < m; ++b) score = std::min(score, distance(design[a], design[b]));
    }
    if (score > best_score) best_score = score, best = std::move(design);
  }
  for (const std::vector<double>& point : best) {
    std::vector<double> values(p);
    for (std::size_t j = 0; j < p; ++j) {
      const double u = lo[j] + point[j] * (hi[j] - lo[j]);
      values[j] = std::clamp(FromFitted(parameters[j], u), parameters[j].lower, parameters[j].upper);
    }
    starts.push_back(values);
  }
  return starts;
}

namespace {

std::string WithUnit(double value, const std::string& unit, int digits = 4) {
  return Num(value, digits) + (unit.empty() || unit == "-" ? "" : " " + unit);
}

// "contact.kappa = 0.0912 s/m, tdb.support.axial_stiffness = 1e+09 N/m"
std::string PointText(const MultiStartResult& result, const std::vector<double>& values) {
  std::string text;
  for (std::size_t j = 0; j < values.size() && j < result.names.size(); ++j)
    text += (j ? ", " : "") + result.names[j] + " = " + WithUnit(values[j], result.units[j]);
  return text;
}

std::string StartList(const std::vector<int>& starts) {
  std::string text;
  for (std::size_t k = 0; k < starts.size(); ++k) text += (k ? ", " : "") + std::to_string(starts[k]);
  return (starts.size() == 1 ? "start " : "starts ") + text;
}

}  // namespace

std::string MultiStartResult::BriefReport() const {
  std::ostringstream out;
  int converged = 0;
  for (const StartOutcome& o : outcomes) converged += o.status == "converged";
  out << "multi-start: " << starts << " starts (seed " << seed << ", " << fits_at_once << " at once x "
      << threads_per_fit << " thread" << (threads_per_fit == 1 ? "" : "s") << "), " << converged << " converged, "
      << not_converged << " no_convergence, " << failed << " failed; " << minima.size() << " distinct minim"
      << (minima.size() == 1 ? "um" : "a") << ", " << Num(wall_time_s, 3) << " s wall, " << simulations
      << " simulations\n";
  out << "  start  " << std::left << std::setw(16) << "status" << std::right << std::setw(12) << "cost"
      << std::setw(10) << "dchi2" << std::setw(10) << "distance" << std::setw(9) << "minimum"
      << "  end point (start point)\n";
  for (const StartOutcome& o : outcomes) {
    out << "  " << std::left << std::setw(5) << o.index << "  " << std::setw(16) << o.status << std::right;
    if (o.ok()) {
      out << std::setw(12) << Num(o.cost, 7) << std::setw(10) << Num(o.delta_chi2, 3) << std::setw(10)
          << Num(o.distance, 3) << std::setw(9) << (o.cluster >= 0 ? std::to_string(o.cluster) : "-") << "  "
          << PointText(*this, o.values) << "  (from " << PointText(*this, o.initial) << ")\n";
    } else {
      out << "  from " << PointText(*this, o.initial) << ": " << o.message << "\n";
    }
  }
  if (!verdict.empty()) out << "  " << verdict << "\n";
  return out.str();
}

namespace internal {

struct StartRuns::Slot {
  std::unique_ptr<Evaluator> evaluator;
  std::unique_ptr<DropsCostFunction> cost_function;
  std::vector<double> u;
  FitOutcome outcome;
  bool ok = false;  // the fit ran and gave an end point
};

StartRuns::StartRuns(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                     int threads)
    : problem_(problem), setup_(setup), options_(options), threads_(std::max(1, threads)) {}

StartRuns::~StartRuns() = default;

void StartRuns::Run(const std::vector<double>& u0, MultiStartResult* result) {
  const auto begin = std::chrono::steady_clock::now();
  const int n = options_.starts;
  const std::size_t p = problem_.parameters.size();
  const std::vector<std::vector<double>> design = DesignStarts(problem_.parameters, n, options_.multistart_seed);
  // the thread budget shared: fits at once times simulations per fit stays within it
  const int at_once = std::max(1, std::min(n, threads_));
  const int per_fit = std::max(1, threads_ / at_once);
  result->computed = true;
  result->starts = n;
  result->seed = options_.multistart_seed;
  result->fits_at_once = at_once;
  result->threads_per_fit = per_fit;
  result->threshold = kProfileThreshold95;
  result->names.clear();
  result->units.clear();
  for (const FittedParameter& parameter : problem_.parameters) {
    result->names.push_back(parameter.name);
    result->units.push_back(parameter.unit);
  }
  result->outcomes.assign(n, StartOutcome{});
  runs_.clear();
  for (int k = 0; k < n; ++k) {
    auto run = std::make_unique<Slot>();
    run->evaluator = std::make_unique<Evaluator>(problem_, setup_, per_fit);
    run->cost_function = std::make_unique<DropsCostFunction>(problem_, setup_, options_, *run->evaluator);
    run->u = u0;
    if (k > 0)
      for (std::size_t j = 0; j < p; ++j) run->u[j] = ToFitted(problem_.parameters[j], design[k][j]);
    runs_.push_back(std::move(run));
  }
  std::mutex report_mutex;  // the callbacks are called one at a time
  std::function<void(const IterationRecord&)> on_iteration;
  if (options_.on_iteration)
    on_iteration = [&](const IterationRecord& record) {
      std::lock_guard<std::mutex> lock(report_mutex);
      options_.on_iteration(record);
    };
  auto fit = [&](int k) {
    Slot& run = *runs_[k];
    StartOutcome& o = result->outcomes[k];
    o.index = k;
    o.starts = n;
    o.initial = design[k];
    const auto start = std::chrono::steady_clock::now();
    try {
      run.outcome = FitFromStart(problem_, setup_, options_, *run.evaluator, run.cost_function.get(), &run.u, start,
                                 k == 0 ? on_iteration : std::function<void(const IterationRecord&)>());
    } catch (const std::exception& e) {
      run.outcome.failed = true;
      run.outcome.message = e.what();
    }
    o.simulations = run.evaluator->simulations();
    o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    o.iterations = run.outcome.history.empty() ? 0 : run.outcome.history.back().iteration;
    const std::string failure = run.evaluator->last_failure();
    if (run.outcome.failed) {
      // not evaluated at all: its start does not simulate; else Ceres gave up on the way
      const bool at_start = run.outcome.history.empty();
      o.status = CalibrationStatusName(at_start ? CalibrationStatus::kSimulationFailure
                                                : CalibrationStatus::kSolverFailure);
      o.message = at_start ? "at its initial values (the last failed simulation: " +
                                 (failure.empty() ? run.outcome.message : failure) + ")"
                           : "Ceres: " + run.outcome.message +
                                 (failure.empty() ? "" : "; last failed simulation: " + failure);
    } else {
      run.ok = true;
      o.status = CalibrationStatusName(run.outcome.converged ? CalibrationStatus::kConverged
                                                             : CalibrationStatus::kNoConvergence);
      o.message = run.outcome.message;
      o.cost = run.outcome.final_cost;
      for (std::size_t j = 0; j < p; ++j) o.values.push_back(FromFitted(problem_.parameters[j], run.u[j]));
    }
    if (options_.on_start) {
      std::lock_guard<std::mutex> lock(report_mutex);
      options_.on_start(o);
    }
  };
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k = next++; k < n; k = next++) fit(k);
  };
  std::vector<std::thread> workers;
  for (int w = 1; w < at_once; ++w) {
    try {
      workers.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // the system refused a thread: the ones started and this one do the work
    }
  }
  worker();
  for (std::thread& t : workers) t.join();
  result->failed = 0;
  result->not_converged = 0;
  result->simulations = simulations();
  for (const StartOutcome& o : result->outcomes) {
    result->failed += !o.ok();
    result->not_converged += o.status == CalibrationStatusName(CalibrationStatus::kNoConvergence);
  }
  result->best_start = Best();
  result->wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
}

int StartRuns::Best() const {
  int best = -1;
  for (int pass = 0; pass < 2 && best < 0; ++pass)  // the converged first, then those stopped at the limit
    for (int k = 0; k < static_cast<int>(runs_.size()); ++k) {
      const Slot& run = *runs_[k];
      if (!run.ok || run.outcome.converged != (pass == 0)) continue;
      if (best < 0 || run.outcome.final_cost < runs_[best]->outcome.final_cost) best = k;
    }
  return best;
}

const FitOutcome& StartRuns::outcome(int k) const { return runs_[k]->outcome; }
const std::vector<double>& StartRuns::u(int k) const { return runs_[k]->u; }
DropsCostFunction* StartRuns::cost_function(int k) const { return runs_[k]->cost_function.get(); }

long StartRuns::simulations() const {
  long total = 0;
  for (const auto& run : runs_) total += run->evaluator->simulations();
  return total;
}

long StartRuns::failures() const {
  long total = 0;
  for (const auto& run : runs_) total += run->evaluator->failures();
  return total;
}

std::string StartRuns::last_failure() const {
  for (auto it = runs_.rbegin(); it != runs_.rend(); ++it)
    if (std::string failure = (*it)->evaluator->last_failure(); !failure.empty()) return failure;
  return {};
}

void ClusterStarts(const CalibrationProblem& problem, std::size_t parameters, const Eigen::MatrixXd& jacobian,
                   double s2, MultiStartResult* result, CalibrationResult* calibration) {
  const int best = result->best_start;
  if (best < 0) return;
  const std::size_t p = parameters;
  const auto P = static_cast<Eigen::Index>(jacobian.cols()), pp = static_cast<Eigen::Index>(p);
  const double scale = std::isfinite(s2) && s2 > 0 ? s2 : 1.0;
  result->variance_scale = scale;
  // the parameters' information with the offsets profiled out: the Schur complement of the offsets' block
  const Eigen::MatrixXd information = jacobian.transpose() * jacobian;
  Eigen::MatrixXd M = information.topLeftCorner(pp, pp);
  if (P > pp) {
    const Eigen::MatrixXd B = information.topRightCorner(pp, P - pp);
    const Eigen::MatrixXd D = information.bottomRightCorner(P - pp, P - pp);
    M -= B * D.completeOrthogonalDecomposition().solve(B.transpose());
  }
  auto fitted = [&](const std::vector<double>& values) {
    Eigen::VectorXd u(pp);
    for (std::size_t j = 0; j < p; ++j) u(j) = ToFitted(problem.parameters[j], values[j]);
    return u;
  };
  // in standard errors: the square root of the linearized delta chi^2 between the two points
  auto distance = [&](const std::vector<double>& a, const std::vector<double>& b) {
    const Eigen::VectorXd du = fitted(a) - fitted(b);
    return std::sqrt(std::max(0.0, du.dot(M * du) / scale));
  };
  std::vector<StartOutcome>& outcomes = result->outcomes;
  const StartOutcome& best_outcome = outcomes[best];
  for (StartOutcome& o : outcomes) {
    if (!o.ok()) continue;
    o.delta_chi2 = 2 * (o.cost - best_outcome.cost) / scale;
    o.distance = distance(o.values, best_outcome.values);
  }
  // minima: the converged end points (and the best), by cost, each joining the first minimum within
  // kSameMinimum standard errors of its representative or founding a new one
  std::vector<int> order;
  for (int k = 0; k < static_cast<int>(outcomes.size()); ++k)
    if (outcomes[k].ok() && (outcomes[k].status == "converged" || k == best)) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return a == best ? b != best : (b == best ? false : outcomes[a].cost < outcomes[b].cost);
  });
  result->minima.clear();
  auto join = [&](int k) {
    for (std::size_t c = 0; c < result->minima.size(); ++c)
      if (distance(outcomes[k].values, outcomes[result->minima[c].start].values) < kSameMinimum) {
        result->minima[c].starts.push_back(k);
        outcomes[k].cluster = static_cast<int>(c);
        return true;
      }
    return false;
  };
  for (int k : order) {
    if (join(k)) continue;
    DistinctMinimum minimum;
    minimum.values = outcomes[k].values;
    minimum.cost = outcomes[k].cost;
    minimum.delta_chi2 = outcomes[k].delta_chi2;
    minimum.distance = outcomes[k].distance;
    minimum.start = k;
    minimum.starts = {k};
    minimum.undecided = !result->minima.empty() && minimum.delta_chi2 < result->threshold;
    outcomes[k].cluster = static_cast<int>(result->minima.size());
    result->minima.push_back(minimum);
  }
  // a start stopped at its iteration limit is no minimum of its own: it joins one it reached, or stays apart
  for (int k = 0; k < static_cast<int>(outcomes.size()); ++k)
    if (outcomes[k].ok() && outcomes[k].cluster < 0) join(k);
  for (DistinctMinimum& minimum : result->minima) std::sort(minimum.starts.begin(), minimum.starts.end());

  // the verdict, a warning when the data do not decide, notes otherwise
  std::vector<const DistinctMinimum*> undecided;
  for (const DistinctMinimum& minimum : result->minima)
    if (minimum.undecided) undecided.push_back(&minimum);
  result->decided = undecided.empty();
  const DistinctMinimum& lowest = result->minima.front();
  if (!result->decided) {
    std::ostringstream text;
    text << "the data do not decide between " << undecided.size() + 1 << " minima (delta chi^2 to the lowest "
         << "below " << Num(result->threshold, 3) << "): " << PointText(*result, lowest.values) << " (cost "
         << Num(lowest.cost, 7) << ", " << StartList(lowest.starts) << ")";
    for (const DistinctMinimum* minimum : undecided)
      text << "; " << PointText(*result, minimum->values) << " (delta chi^2 " << Num(minimum->delta_chi2, 3) << ", "
           << Num(minimum->distance, 3) << " standard errors away, " << StartList(minimum->starts) << ")";
    text << "; the estimate is the lowest, not clearly the best";
    result->verdict = text.str();
    calibration->warnings.push_back("multi-start: " + result->verdict);
    calibration->identifiable = false;
    // the parameters that differ between them by more than a (conditional) standard error
    for (std::size_t j = 0; j < p && j < calibration->estimates.size(); ++j) {
      const double conditional_se = M(j, j) > 0 ? std::sqrt(scale / M(j, j)) : kInfinity;
      for (const DistinctMinimum* minimum : undecided) {
        const double du = ToFitted(problem.parameters[j], minimum->values[j]) -
                          ToFitted(problem.parameters[j], lowest.values[j]);
        if (std::abs(du) > kSameMinimum * conditional_se) calibration->estimates[j].identifiable = false;
      }
    }
  } else if (result->minima.size() > 1) {
    const DistinctMinimum& next = result->minima[1];
    result->verdict = "the lowest minimum is clearly the best: " + std::to_string(result->minima.size() - 1) +
                      " other minim" + (result->minima.size() == 2 ? "um" : "a") +
                      ", the nearest in cost at delta chi^2 " + Num(next.delta_chi2, 3) + " > " +
                      Num(result->threshold, 3) + " (" + PointText(*result, next.values) + ", " +
                      StartList(next.starts) + ")";
    calibration->notes.push_back("multi-start: " + result->verdict);
  } else {
    result->verdict = "every converged start ended in the estimate's minimum (" + StartList(lowest.starts) +
                      ", within " + Num(kSameMinimum, 2) + " standard error of each other)";
    calibration->notes.push_back("multi-start: " + result->verdict);
  }
  for (const StartOutcome& o : outcomes) {
    if (!o.ok())
      calibration->notes.push_back("multi-start: start " + std::to_string(o.index) + " (from " +
                                   PointText(*result, o.initial) + ") failed, " + o.status + ": " + o.message);
    else if (o.cluster < 0)
      calibration->notes.push_back("multi-start: start " + std::to_string(o.index) + " stopped at the iteration " +
                                   "limit (" + o.status + ") at " + PointText(*result, o.values) +
                                   ", no minimum found there (delta chi^2 " + Num(o.delta_chi2, 3) + ")");
  }
}

}  // namespace internal
}  // namespace tdb::calibration
