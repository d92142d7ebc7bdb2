#include "optim/evaluator.h"

#include <cmath>
#include <exception>
#include <utility>

#include "core/parallel_for.h"

namespace tdb::optim {
namespace {

// an exception from an evaluator is a failed evaluation, never a crash and never a solver callback unwound
PointEvaluation GuardedEvaluate(Evaluator& evaluator, const std::vector<double>& x) {
  try {
    return evaluator.Evaluate(x);
  } catch (const std::exception& error) {
    PointEvaluation failed;
    failed.message = std::string("evaluation threw: ") + error.what();
    return failed;
  } catch (...) {
    PointEvaluation failed;
    failed.message = "evaluation threw a non-standard exception";
    return failed;
  }
}

// an ok evaluation must carry finite numbers of the right count; anything else is a failure
void Sanitize(PointEvaluation& value, std::size_t constraint_count) {
  if (!value.ok) {
    if (value.message.empty()) value.message = "evaluation failed";
    return;
  }
  std::string problem;
  if (!std::isfinite(value.objective)) problem = "objective is not finite";
  if (value.constraints.size() != constraint_count)
    problem = "gave " + std::to_string(value.constraints.size()) + " constraint values, expected " +
              std::to_string(constraint_count);
  for (std::size_t i = 0; problem.empty() && i < value.constraints.size(); ++i)
    if (!std::isfinite(value.constraints[i])) problem = "constraint " + std::to_string(i) + " is not finite";
  if (!problem.empty()) {
    value.ok = false;
    value.message = problem;
  }
}

}  // namespace

std::vector<PointEvaluation> Evaluator::EvaluateMany(const std::vector<std::vector<double>>& points,
                                                     int max_threads) {
  std::vector<PointEvaluation> values(points.size());
  ParallelFor(points.size(), max_threads, [&](std::size_t i) { values[i] = GuardedEvaluate(*this, points[i]); });
  return values;
}

double TotalViolation(const PointEvaluation& value) {
  if (!value.ok) return std::numeric_limits<double>::infinity();
  double violation = 0;
  for (double g : value.constraints) violation += std::max(0.0, g);
  return violation;
}

bool IsBetter(const EvaluatedPoint& candidate, const EvaluatedPoint& incumbent) {
  if (!candidate.value.ok) return false;
  if (!incumbent.value.ok) return true;
  if (candidate.feasible != incumbent.feasible) return candidate.feasible;
  if (candidate.feasible) return candidate.value.objective < incumbent.value.objective;
  return TotalViolation(candidate.value) < TotalViolation(incumbent.value);
}

EvaluationCache::EvaluationCache(Evaluator& evaluator, double feasibility_tolerance, int max_threads,
                                 Observer observer)
    : evaluator_(evaluator),
      feasibility_tolerance_(feasibility_tolerance),
      max_threads_(ResolveThreadCount(max_threads)),
      observer_(std::move(observer)) {}

void EvaluationCache::Seed(const std::vector<double>& natural, PointEvaluation value) {
  Sanitize(value, evaluator_.ConstraintCount());
  std::lock_guard<std::mutex> lock(mutex_);
  Entry& entry = entries_[natural];
  if (entry.pending || entry.requested) return;  // already known to this run: keep what it saw
  entry.value = std::move(value);
  entry.seeded = true;
}

const EvaluatedPoint& EvaluationCache::Request(const std::vector<double>& x, const std::vector<double>& natural,
                                               Entry& entry) {
  ++requests_;
  if (entry.requested) return *entry.requested;
  auto point = std::make_unique<EvaluatedPoint>();
  point->index = static_cast<int>(history_.size());
  point->replayed = entry.seeded;
  point->x = x;
  point->natural = natural;
  point->value = entry.value;
  point->feasible = point->value.ok;
  for (double g : point->value.constraints) point->feasible = point->feasible && g <= feasibility_tolerance_;
  entry.requested = point.get();
  history_.push_back(std::move(point));
  const EvaluatedPoint& recorded = *history_.back();
  if (entry.seeded) ++replayed_;
  if (!best_ || IsBetter(recorded, *best_)) best_ = &recorded;
  if (observer_) observer_(recorded);
  return recorded;
}

const EvaluatedPoint& EvaluationCache::Insert(const std::vector<double>& x, PointEvaluation value) {
  Sanitize(value, evaluator_.ConstraintCount());
  const std::vector<double> natural = evaluator_.Natural(x);
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait(lock, [&] {
    auto found = entries_.find(natural);
    return found == entries_.end() || !found->second.pending;
  });
  Entry& entry = entries_[natural];
  if (!entry.requested) {
    entry.value = std::move(value);
    entry.seeded = false;
    ++evaluated_;
  }
  return Request(x, natural, entry);
}

const EvaluatedPoint& EvaluationCache::Evaluate(const std::vector<double>& x) {
  const std::vector<double> natural = evaluator_.Natural(x);
  std::unique_lock<std::mutex> lock(mutex_);
  auto found = entries_.find(natural);
  // another thread is evaluating this point: wait for its value
  while (found != entries_.end() && found->second.pending) {
    ready_.wait(lock);
    found = entries_.find(natural);
  }
  if (found != entries_.end()) return Request(x, natural, found->second);
  // new point: evaluate it without holding the lock
  entries_[natural].pending = true;
  lock.unlock();
  PointEvaluation value = GuardedEvaluate(evaluator_, x);
  Sanitize(value, evaluator_.ConstraintCount());
  lock.lock();
  Entry& entry = entries_[natural];
  entry.value = std::move(value);
  entry.pending = false;
  ++evaluated_;
  ready_.notify_all();
  return Request(x, natural, entry);
}

std::vector<const EvaluatedPoint*> EvaluationCache::EvaluateMany(const std::vector<std::vector<double>>& points) {
  std::vector<std::vector<double>> naturals;
  naturals.reserve(points.size());
  for (const std::vector<double>& x : points) naturals.push_back(evaluator_.Natural(x));
  // claim the points nobody has (once each, even when listed twice)
  std::vector<std::size_t> claimed;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < points.size(); ++i) {
      auto [entry, inserted] = entries_.try_emplace(naturals[i]);
      if (inserted) {
        entry->second.pending = true;
        claimed.push_back(i);
      }
    }
  }
  // evaluate them together (the evaluator decides how to spread them over threads)
  if (!claimed.empty()) {
    std::vector<std::vector<double>> batch;
    batch.reserve(claimed.size());
    for (std::size_t i : claimed) batch.push_back(points[i]);
    std::vector<PointEvaluation> values;
    try {
      values = evaluator_.EvaluateMany(batch, max_threads_);
    } catch (const std::exception& error) {
      values.assign(batch.size(), PointEvaluation{});
      for (PointEvaluation& value : values) value.message = std::string("evaluation threw: ") + error.what();
    } catch (...) {
      values.assign(batch.size(), PointEvaluation{});
      for (PointEvaluation& value : values) value.message = "evaluation threw a non-standard exception";
    }
    if (values.size() != batch.size()) {
      values.assign(batch.size(), PointEvaluation{});
      for (PointEvaluation& value : values) value.message = "EvaluateMany returned the wrong number of values";
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t k = 0; k < claimed.size(); ++k) {
      Sanitize(values[k], evaluator_.ConstraintCount());
      Entry& entry = entries_[naturals[claimed[k]]];
      entry.value = std::move(values[k]);
      entry.pending = false;
      ++evaluated_;
    }
    ready_.notify_all();
  }
  // record the requests in the order given
  std::vector<const EvaluatedPoint*> result;
  result.reserve(points.size());
  std::unique_lock<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ready_.wait(lock, [&] { return !entries_[naturals[i]].pending; });
    result.push_back(&Request(points[i], naturals[i], entries_[naturals[i]]));
  }
  return result;
}

bool EvaluationCache::Knows(const std::vector<double>& x) const {
  const std::vector<double> natural = evaluator_.Natural(x);
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = entries_.find(natural);
  return found != entries_.end() && !found->second.pending;
}

std::vector<const EvaluatedPoint*> EvaluationCache::History() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<const EvaluatedPoint*> points;
  points.reserve(history_.size());
  for (const auto& point : history_) points.push_back(point.get());
  return points;
}

const EvaluatedPoint* EvaluationCache::Best() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return best_;
}

int EvaluationCache::requests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requests_;
}

int EvaluationCache::distinct_points() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(history_.size());
}

int EvaluationCache::evaluated() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return evaluated_;
}

int EvaluationCache::replayed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return replayed_;
}

}  // namespace tdb::optim
