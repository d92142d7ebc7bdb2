#include "calibration/fit_evaluation.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <system_error>
#include <thread>
#include <utility>

#include <Eigen/Dense>

#include "calibration/nuisance.h"
#include "core/channel_sensitivities.h"
#include "core/parallel_for.h"
#include "core/sensitivity_probe.h"

namespace tdb::calibration::internal {
namespace {

std::string ChannelList(const TimeSeries& series) {
  std::string list;
  for (const auto& channel : series.channels) list += (list.empty() ? "" : ", ") + channel.name;
  return list;
}

}  // namespace

Evaluator::Evaluator(const CalibrationProblem& problem, const Setup& setup, int threads)
    : problem_(problem), setup_(setup), threads_(threads) {}

bool Evaluator::BuildModel(std::size_t d, const double* u, ModelParameters* model, std::string* why) const {
  try {
    *model = problem_.model;
    if (problem_.drops[d].scenario) problem_.drops[d].scenario(model);
    for (std::size_t j = 0; j < problem_.parameters.size(); ++j)
      problem_.parameters[j].apply(model, FromFitted(problem_.parameters[j], u[j]));
    return true;
  } catch (const std::exception& e) {
    *why = std::string("setting the model threw: ") + e.what();
  } catch (...) {
    *why = "setting the model threw an unknown exception";
  }
  return false;
}

SimulationOutcome Evaluator::Run(std::size_t d, const std::vector<double>& u) const {
  SimulationOutcome outcome;
  ++simulations_;
  try {
    ModelParameters model;
    std::string why;
    if (BuildModel(d, u.data(), &model, &why)) {
      auto result = std::make_shared<SimulationResult>(Simulate(model, setup_.drops[d].options));
      if (result->ok()) {
        outcome.residuals = Residuals(d, result->series, setup_.TimeOffset(d, u), &why);
        outcome.ok = why.empty();
        outcome.result = std::move(result);
      } else {
        why = std::string(SimulationStatusName(result->status)) + ": " + result->message;
      }
    }
    if (!outcome.ok) outcome.failure = Describe(d, u) + ": " + why;
  } catch (const std::exception& e) {
    outcome.ok = false;
    outcome.failure = Describe(d, u) + ": " + e.what();
  } catch (...) {
    outcome.ok = false;
    outcome.failure = Describe(d, u) + ": unknown exception";
  }
  if (!outcome.ok) {
    ++failures_;
    std::lock_guard<std::mutex> lock(mutex_);
    last_failure_ = outcome.failure;
  }
  return outcome;
}

std::vector<double> Evaluator::Residuals(std::size_t d, const TimeSeries& series, double time_offset,
                                         std::string* why) const {
  const DropSetup& drop = setup_.drops[d];
  std::vector<double> r(drop.count, 0.0);
  const Channel* time = series.Find("t");
  for (std::size_t index : drop.series) {
    const SeriesTerm& term = setup_.series[index];
    const Channel* channel = series.Find(term.channel);
    if (!channel || !time) {
      *why = "'" + term.channel + "' is not a simulated channel (" + ChannelList(series) + ")";
      return {};
    }
    const double end = time->values.back();
    // a drop with a fitted time offset is read smoothly in t (calibration/nuisance.h), the others linearly
    const bool smooth = drop.time_offset >= 0;
    for (std::size_t i = 0; i < term.times.size(); ++i) {
      // the recording's time t is the simulation's t + time_offset (held at the initial value before t = 0)
      const double t = term.times[i] + time_offset;
      if (t > end + 1e-12) {
        *why = "the simulation ended at " + Num(end) + " s, before the measured time " + Num(t);
        return {};
      }
      const double simulated = smooth ? InterpolateSmooth(time->values, channel->values, t)
                                      : InterpolateLinear(time->values, channel->values, t);
      r[term.first - drop.first + i] = (simulated - term.measured[i]) / term.sigma;
    }
  }
  for (std::size_t index : drop.features) {
    const FeatureTerm& term = setup_.features[index];
    // the window on the simulation's clock; event times back on the recording's
    FeatureTerm shifted = term;
    shifted.t_begin += time_offset;
    shifted.t_end += time_offset;
    const double shift = IsEventTime(term.kind) ? time_offset : 0.0;
    const std::vector<double> simulated =
        ExtractFeature(shifted, term.measured.size(), SimulatedGetter(series), true);
    for (std::size_t i = 0; i < term.measured.size(); ++i)
      r[term.first - drop.first + i] = (simulated[i] - shift - term.measured[i]) / term.sigma;
  }
  for (double value : r)
    if (!std::isfinite(value)) {
      *why = "a residual is not finite";
      return {};
    }
  return r;
}

bool Evaluator::SensitivitiesApply(std::size_t d) const {
  const DropSetup& drop = setup_.drops[d];
  if (!drop.features.empty() || drop.series.empty()) return false;
  // a fitted time offset reads the series shifted and smoothly interpolated (calibration/nuisance.h): its rows
  // keep central differences, taken at the current shift
  if (drop.time_offset >= 0) return false;
  for (std::size_t index : drop.series)
    if (!StateChannelIndex(setup_.series[index].channel)) return false;
  return true;
}

SensitivityOutcome Evaluator::RunSensitivities(std::size_t d, const std::vector<double>& u) const {
  SensitivityOutcome outcome;
  ++simulations_;
  const std::size_t p = problem_.parameters.size();
  const DropSetup& drop = setup_.drops[d];
  std::string why;
  try {
    ModelParameters nominal;
    std::vector<ParameterPerturbation> perturbations(p);
    bool built = BuildModel(d, u.data(), &nominal, &why);
    for (std::size_t j = 0; j < p && built; ++j) {
      std::vector<double> shifted = u;
      shifted[j] = u[j] + kSensitivityStep;
      built = BuildModel(d, shifted.data(), &perturbations[j].plus, &why);
      shifted[j] = u[j] - kSensitivityStep;
      built = built && BuildModel(d, shifted.data(), &perturbations[j].minus, &why);
      perturbations[j].name = problem_.parameters[j].name;
      perturbations[j].step = kSensitivityStep;
    }
    if (built) {
      SensitivityProbeOptions probe;
      for (std::size_t index : drop.series) {
        const std::string& channel = setup_.series[index].channel;
        if (std::find(probe.channels.begin(), probe.channels.end(), channel) == probe.channels.end())
          probe.channels.push_back(channel);
      }
      const DropSensitivities s = SimulateSensitivities(nominal, perturbations, drop.options, probe);
      if (s.ok()) {
        outcome.jacobian.resize(static_cast<Eigen::Index>(drop.count), static_cast<Eigen::Index>(p));
        outcome.jacobian.setZero();
        const double end = s.times.empty() ? 0.0 : s.times.back();
        for (std::size_t index : drop.series) {
          const SeriesTerm& term = setup_.series[index];
          const auto channel = std::find_if(s.channels.begin(), s.channels.end(),
                                            [&](const ChannelSensitivity& c) { return c.name == term.channel; });
          for (std::size_t i = 0; i < term.times.size() && why.empty(); ++i) {
            if (term.times[i] > end + 1e-12) {
              why = "the sensitivities ended at " + Num(end) + " s, before the measured time " + Num(term.times[i]);
              break;
            }
            for (std::size_t j = 0; j < p; ++j)
              outcome.jacobian(static_cast<Eigen::Index>(term.first - drop.first + i), static_cast<Eigen::Index>(j)) =
                  InterpolateLinear(s.times, channel->derivatives[j], term.times[i]) / term.sigma;
          }
        }
        if (why.empty() && !outcome.jacobian.allFinite()) why = "a sensitivity is not finite";
        outcome.ok = why.empty();
        outcome.times = s.times;
      } else {
        why = std::string(SimulationStatusName(s.status)) + ": " + s.message;
      }
    }
  } catch (const std::exception& e) {
    outcome.ok = false;
    why = e.what();
  } catch (...) {
    outcome.ok = false;
    why = "unknown exception";
  }
  if (!outcome.ok) {
    outcome.failure = Describe(d, u) + " (sensitivities): " + why;
    ++failures_;
    std::lock_guard<std::mutex> lock(mutex_);
    last_failure_ = outcome.failure;
  }
  return outcome;
}

std::string Evaluator::Describe(std::size_t d, const std::vector<double>& u) const {
  std::ostringstream out;
  out << problem_.drops[d].Label(d) << " at ";
  for (std::size_t j = 0; j < problem_.parameters.size(); ++j)
    out << (j ? ", " : "") << problem_.parameters[j].name << " = "
        << Num(FromFitted(problem_.parameters[j], u[j]), 6);
  return out.str();
}

std::string Evaluator::last_failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_failure_;
}

DropsCostFunction::DropsCostFunction(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                  const Evaluator& evaluator)
    : problem_(problem), setup_(setup), options_(options), evaluator_(evaluator) {
  set_num_residuals(static_cast<int>(setup.residuals));
  mutable_parameter_block_sizes()->push_back(static_cast<int>(setup.parameters + setup.nuisances()));
  sensitivities_ = options.jacobian == JacobianMethod::kSensitivities;
  if (options.loss == RobustLoss::kHuber) loss_ = std::make_unique<ceres::HuberLoss>(options.loss_scale);
  if (options.loss == RobustLoss::kCauchy) loss_ = std::make_unique<ceres::CauchyLoss>(options.loss_scale);
}

bool DropsCostFunction::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  try {
    return EvaluateImpl(parameters[0], residuals, jacobians && jacobians[0] ? jacobians[0] : nullptr);
  } catch (...) {
    // nothing may cross into Ceres; the evaluator already catches simulation errors
    return false;
  }
}

double DropsCostFunction::GaussNewtonStepInStandardErrors() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Eigen::Index n = last_jacobian_.rows(), m = last_jacobian_.cols();
  if (n == 0 || n <= m) return kNaN;
  const Eigen::VectorXd step = last_jacobian_.colPivHouseholderQr().solve(last_residuals_);
  const double decrement = 0.5 * (last_jacobian_ * step).squaredNorm();
  const double s2 = last_residuals_.squaredNorm() / static_cast<double>(n - m);
  return s2 > 0 ? std::sqrt(2 * decrement / s2) : 0.0;
}

void DropsCostFunction::BeginEstimate() {
  if (options_.jacobian != JacobianMethod::kSensitivitiesAtEstimate) return;
  std::lock_guard<std::mutex> lock(mutex_);
  sensitivities_ = true;
  for (CachedPoint& point : cache_) point.jacobian.resize(0, 0);
}

const CachedPoint* DropsCostFunction::Point(const std::vector<double>& u, bool with_jacobian) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return PointLocked(u, with_jacobian);
}

bool DropsCostFunction::EvaluateImpl(const double* x, double* residuals, double* jacobian) const {
  const std::size_t p = setup_.parameters, q = setup_.nuisances(), n = setup_.residuals;
  const std::vector<double> u = setup_.SimulationKey(x);  // model coordinates and time offsets
  std::lock_guard<std::mutex> lock(mutex_);
  const CachedPoint* point = PointLocked(u, jacobian != nullptr && !hold_model_);
  if (!point) return false;
  CachedPoint held;  // with the model held: the centre with zero model columns
  if (jacobian && hold_model_ && point->jacobian.size() == 0) {
    held = *point;
    held.jacobian = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p));
    point = &held;
  }
  // offsets, gains, and the time offsets' columns (calibration/nuisance.h)
  Eigen::VectorXd r;
  Eigen::MatrixXd full_jacobian;
  ApplyNuisances(setup_, *point, x, &r, jacobian ? &full_jacobian : nullptr);
  // robust loss per residual
  Eigen::VectorXd factor = Eigen::VectorXd::Ones(n);
  if (loss_) {
    for (std::size_t i = 0; i < n; ++i) {
      const double s = r(i) * r(i);
      double rho[3];
      loss_->Evaluate(s, rho);
      const double root = std::sqrt(std::max(rho[0], 0.0));
      factor(i) = s > 1e-300 && root > 0 ? rho[1] * std::abs(r(i)) / root : 1.0;
      r(i) = std::copysign(root, r(i));
    }
  }
  for (std::size_t i = 0; i < n; ++i) residuals[i] = r(i);
  if (jacobian) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
        jacobian, static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p + q));
    J = factor.asDiagonal() * full_jacobian;
    last_residuals_ = r;
    last_jacobian_ = J;
  }
  return true;
}

const CachedPoint* DropsCostFunction::PointLocked(const std::vector<double>& u, bool with_jacobian) const {
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->u != u) continue;
    cache_.splice(cache_.begin(), cache_, it);  // most recent first
    if (!with_jacobian || cache_.front().jacobian.size() > 0) return &cache_.front();
    return Complete(&cache_.front(), true) ? &cache_.front() : nullptr;
  }
  CachedPoint fresh;
  fresh.u = u;
  if (!Complete(&fresh, with_jacobian)) return nullptr;
  cache_.push_front(std::move(fresh));
  // evict the oldest entry, but keep the newest point with a Jacobian (the current iterate of the fit, which
  // the covariance asks for again after rejected candidates have pushed it back)
  if (cache_.size() > kCacheSize) {
    auto newest_with_jacobian = std::find_if(cache_.begin(), cache_.end(),
                                             [](const CachedPoint& c) { return c.jacobian.size() > 0; });
    auto victim = std::prev(cache_.end());
    if (victim == newest_with_jacobian) --victim;
    cache_.erase(victim);
  }
  return &cache_.front();
}

// fills the centre (when empty) and, when asked, the Jacobian: all simulations of this point at once
bool DropsCostFunction::Complete(CachedPoint* point, bool with_jacobian) const {
  const std::size_t p = setup_.parameters, n_drops = setup_.drops.size();
  const bool need_centre = point->results.empty();
  // the drops whose rows come from forward sensitivities (the others, and any whose sensitivities fail, from
  // differences)
  std::vector<bool> by_sensitivity(n_drops, false);
  if (with_jacobian && sensitivities_)
    for (std::size_t d = 0; d < n_drops; ++d) by_sensitivity[d] = evaluator_.SensitivitiesApply(d);
  // the differences per coordinate: +h and -h, or one side at a bound
  std::vector<double> plus_step(p, 0.0), minus_step(p, 0.0);
  if (with_jacobian) {
    for (std::size_t j = 0; j < p; ++j) {
      const FittedParameter& parameter = problem_.parameters[j];
      const double h = options_.difference_step, lo = FittedLower(parameter), hi = FittedUpper(parameter);
      const double room_up = hi - point->u[j], room_down = point->u[j] - lo;
      if (room_up >= h && room_down >= h) {
        plus_step[j] = h, minus_step[j] = h;
      } else if (room_up >= h) {
        plus_step[j] = h;  // forward difference at the lower bound
      } else if (room_down >= h) {
        minus_step[j] = h;  // backward difference at the upper bound
      } else {
        plus_step[j] = std::max(room_up, 0.0), minus_step[j] = std::max(room_down, 0.0);
      }
    }
  }
  // the task list: the sensitivity integrations first (the longest), the centre per drop, then per coordinate
  // and drop the + and - points of the differences
  struct Task {
    std::size_t drop;
    int coordinate;  // -1 = centre, -2 = sensitivities
    double step;     // signed
  };
  constexpr int kCentre = -1, kSensitivities = -2;
  std::vector<Task> tasks;
  auto add_differences = [&](std::size_t d) {
    for (std::size_t j = 0; j < p; ++j) {
      if (plus_step[j] > 0) tasks.push_back({d, static_cast<int>(j), plus_step[j]});
      if (minus_step[j] > 0) tasks.push_back({d, static_cast<int>(j), -minus_step[j]});
    }
  };
  for (std::size_t d = 0; d < n_drops; ++d)
    if (by_sensitivity[d]) tasks.push_back({d, kSensitivities, 0.0});
  for (std::size_t d = 0; d < n_drops && need_centre; ++d) tasks.push_back({d, kCentre, 0.0});
  if (with_jacobian)
    for (std::size_t d = 0; d < n_drops; ++d)
      if (!by_sensitivity[d]) add_differences(d);
  std::vector<SimulationOutcome> outcomes(tasks.size());
  std::vector<SensitivityOutcome> sensitivities(n_drops);
  auto run = [&](std::size_t first) {
    ParallelFor(tasks.size() - first, evaluator_.threads(), [&](std::size_t i) {
      const Task& task = tasks[first + i];
      if (task.coordinate == kSensitivities) {
        sensitivities[task.drop] = evaluator_.RunSensitivities(task.drop, point->u);
        return;
      }
      std::vector<double> u = point->u;
      if (task.coordinate >= 0) u[task.coordinate] += task.step;
      outcomes[first + i] = evaluator_.Run(task.drop, u);
    });
  };
  run(0);
  // centre
  if (need_centre) {
    point->results.resize(n_drops);
    point->residuals.resize(static_cast<Eigen::Index>(setup_.residuals));
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      if (tasks[k].coordinate != kCentre) continue;
      if (!outcomes[k].ok) {
        point->results.clear();
        return false;
      }
      const DropSetup& drop = setup_.drops[tasks[k].drop];
      point->results[tasks[k].drop] = outcomes[k].result;
      for (std::size_t i = 0; i < drop.count; ++i) point->residuals(drop.first + i) = outcomes[k].residuals[i];
    }
  }
  if (!with_jacobian) return true;
  // a drop whose sensitivities failed, or ran on another output grid than the centre's (a decimated record):
  // differences after all
  const std::size_t first_fallback = tasks.size();
  for (std::size_t d = 0; d < n_drops; ++d) {
    if (!by_sensitivity[d]) continue;
    const Channel* time = point->results[d] ? point->results[d]->series.Find("t") : nullptr;
    const std::vector<double>& grid = sensitivities[d].times;
    bool same_grid = time && time->values.size() == grid.size();
    for (std::size_t i = 0; same_grid && i < grid.size(); ++i)
      same_grid = std::abs(time->values[i] - grid[i]) <= 1e-12 * std::max(1.0, std::abs(grid[i]));
    if (sensitivities[d].ok && same_grid) continue;
    by_sensitivity[d] = false;
    add_differences(d);
  }
  outcomes.resize(tasks.size());
  if (tasks.size() > first_fallback) run(first_fallback);
  // differences: pair up + and - per (coordinate, drop); one-sided with the centre when a side is missing
  Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(setup_.residuals), static_cast<Eigen::Index>(p));
  for (std::size_t d = 0; d < n_drops; ++d) {
    const DropSetup& drop = setup_.drops[d];
    if (by_sensitivity[d]) {
      jacobian.middleRows(static_cast<Eigen::Index>(drop.first), static_cast<Eigen::Index>(drop.count)) =
          sensitivities[d].jacobian;
      continue;
    }
    for (std::size_t j = 0; j < p; ++j) {
      const SimulationOutcome *plus = nullptr, *minus = nullptr;
      double h_plus = 0, h_minus = 0;
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        if (tasks[k].coordinate != static_cast<int>(j) || tasks[k].drop != d || !outcomes[k].ok) continue;
        if (tasks[k].step > 0) plus = &outcomes[k], h_plus = tasks[k].step;
        if (tasks[k].step < 0) minus = &outcomes[k], h_minus = -tasks[k].step;
      }
      for (std::size_t i = 0; i < drop.count; ++i) {
        const double centre = point->residuals(drop.first + i);
        double derivative;
        if (plus && minus)
          derivative = (plus->residuals[i] - minus->residuals[i]) / (h_plus + h_minus);
        else if (plus)
          derivative = (plus->residuals[i] - centre) / h_plus;
        else if (minus)
          derivative = (centre - minus->residuals[i]) / h_minus;
        else
          return false;  // neither side simulated: this evaluation fails
        jacobian(drop.first + i, j) = derivative;
      }
    }
  }
  point->jacobian = std::move(jacobian);
  return true;
}

}  // namespace tdb::calibration::internal
