// Profile likelihood (profile.h): per parameter and side, a geometric grid from the estimate out to the bound
// in fitted coordinates, each point a Ceres fit of the other coordinates with this one held (SubsetManifold),
// warm-started from its inner neighbour; the threshold crossing refined by regula falsi on sqrt(delta chi^2),
// which is linear in the distance where the cost is quadratic.
#include "calibration/profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <thread>

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include "calibration/calibration.h"
#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"

namespace tdb::calibration {

int DigitsToTellApart(double low, double high) {
  const double width = high - low, size = std::max(std::abs(low), std::abs(high));
  return width > 0 && std::isfinite(width) ? std::clamp(3 + static_cast<int>(std::ceil(std::log10(size / width))), 3, 9)
                                           : 4;
}

std::string IntervalText(double low, double high, const std::string& unit) {
  const int digits = DigitsToTellApart(low, high);
  return "[" + internal::Num(low, digits) + ", " + internal::Num(high, digits) + "] " + unit;
}

const char* ProfileIntervalKindName(ProfileIntervalKind kind) {
  switch (kind) {
    case ProfileIntervalKind::kTwoSided:
      return "two_sided";
    case ProfileIntervalKind::kLowerOnly:
      return "one_sided_lower";
    case ProfileIntervalKind::kUpperOnly:
      return "one_sided_upper";
    case ProfileIntervalKind::kUnbounded:
      return "unbounded";
  }
  return "unknown";
}

namespace internal {
namespace {

// Re-crossing refinements per side: each is one re-optimization; two bring |delta chi^2 - 3.84| below ~0.1
// on a smooth profile.
constexpr int kRefinements = 2;
// A side with no bound is profiled out to this many covariance standard errors (or fitted units when the
// covariance gives none).
constexpr double kUnboundedReach = 10;
constexpr double kZ95 = 1.959964;  // two-sided 95 % quantile of the normal distribution

struct SideResult {
  std::vector<ProfilePoint> points;
  double distance = 0;  // [fitted] of the crossing, or of the farthest point when not crossed
  bool crossed = false;
  bool reached_bound = false;  // not crossed, and profiled up to a finite bound
  int failed = 0;
};

// One side (dir = +1 above, -1 below) of parameter j's profile.
class SideProfiler {
 public:
  SideProfiler(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
               const Evaluator& evaluator, const std::vector<double>& u_hat, double cost_min, double scale,
               std::size_t j, int dir)
      : problem_(problem),
        setup_(setup),
        options_(options),
        cost_function_(problem, setup, options, evaluator),
        u_hat_(u_hat),
        cost_min_(cost_min),
        scale_(scale),
        j_(j),
        dir_(dir) {}

  SideResult Run(double reach, bool bounded, double first_step, int n, double threshold) {
    bounded_ = bounded;
    SideResult side;
    if (!(reach > 0)) return side;  // the estimate sits on this bound
    std::vector<double> distances;
    const double d1 = std::min(first_step, reach);
    for (int k = 0; k < n; ++k)
      distances.push_back(n == 1 || d1 >= reach ? reach : d1 * std::pow(reach / d1, static_cast<double>(k) / (n - 1)));
    distances.back() = reach;  // exactly: the bound, not pow's rounding of it
    distances.erase(std::unique(distances.begin(), distances.end()), distances.end());
    std::vector<double> warm = u_hat_;
    double inner_d = 0, inner_delta = 0;
    for (double d : distances) {
      std::vector<double> u = warm;
      double delta = 0;
      const bool ok = Optimize(d, &u, &delta);
      side.points.push_back({Value(d), ok ? delta : kNaN, ok, false, ok ? u : std::vector<double>{}});
      if (!ok) {
        ++side.failed;
        continue;
      }
      side.distance = d;
      if (delta >= threshold) {
        side.crossed = true;
        side.distance = Refine(inner_d, inner_delta, d, delta, warm, threshold, &side);
        return side;
      }
      warm = u, inner_d = d, inner_delta = delta;
    }
    side.reached_bound = bounded_ && side.distance == reach;
    return side;
  }

 private:
  double Value(double d) const { return FromFitted(problem_.parameters[j_], u_hat_[j_] + dir_ * d); }

  // Holds coordinate j at distance d from the estimate and fits the others from *u; the profile's delta chi^2.
  bool Optimize(double d, std::vector<double>* u, double* delta) {
    (*u)[j_] = u_hat_[j_] + dir_ * d;
    const std::size_t P = u->size(), p = setup_.parameters;
    double cost = 0;
    if (P == 1) {
      const double* blocks[] = {u->data()};
      std::vector<double> r(setup_.residuals);
      if (!cost_function_.Evaluate(blocks, r.data(), nullptr)) return false;
      for (double x : r) cost += 0.5 * x * x;
    } else {
      ceres::Problem::Options problem_options;
      problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      ceres::Problem ceres_problem(problem_options);
      ceres_problem.AddResidualBlock(&cost_function_, nullptr, u->data());
      ceres_problem.SetManifold(u->data(), new ceres::SubsetManifold(static_cast<int>(P), {static_cast<int>(j_)}));
      for (std::size_t k = 0; k < p; ++k) {
        if (k == j_) continue;
        const double lo = FittedLower(problem_.parameters[k]), hi = FittedUpper(problem_.parameters[k]);
        if (std::isfinite(lo)) ceres_problem.SetParameterLowerBound(u->data(), static_cast<int>(k), lo);
        if (std::isfinite(hi)) ceres_problem.SetParameterUpperBound(u->data(), static_cast<int>(k), hi);
      }
      ceres::Solver::Options solver_options;
      solver_options.minimizer_type = ceres::TRUST_REGION;
      solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
      solver_options.linear_solver_type = ceres::DENSE_QR;
      solver_options.max_num_iterations = options_.profile_max_iterations;
      // the profile needs its cost to ~0.01 in delta chi^2, not the fit's relative 1e-8: an absolute
      // tolerance of 0.005 s^2 on the cost, as a relative one
      solver_options.function_tolerance =
          std::max(options_.function_tolerance, 0.005 * scale_ / std::max(cost_min_, 1e-300));
      solver_options.parameter_tolerance = options_.parameter_tolerance;
      solver_options.gradient_tolerance = options_.gradient_tolerance;
      solver_options.logging_type = ceres::SILENT;
      solver_options.num_threads = 1;
      solver_options.max_num_line_search_step_size_iterations = 0;
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &ceres_problem, &summary);
      if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE ||
          !std::isfinite(summary.final_cost))
        return false;
      cost = summary.final_cost;
    }
    *delta = 2 * (cost - cost_min_) / scale_;
    return true;
  }

  // The crossing between (d_in, delta_in) below the threshold and (d_out, delta_out) above it.
  double Refine(double d_in, double delta_in, double d_out, double delta_out, std::vector<double> warm,
                double threshold, SideResult* side) {
    const double target = std::sqrt(threshold);
    auto root = [](double delta) { return std::sqrt(std::max(delta, 0.0)); };
    auto interpolate = [&]() {
      const double a = root(delta_in), b = root(delta_out);
      return b > a ? d_in + (target - a) / (b - a) * (d_out - d_in) : 0.5 * (d_in + d_out);
    };
    for (int k = 0; k < kRefinements; ++k) {
      const double d = interpolate();
      std::vector<double> u = warm;
      double delta = 0;
      if (!Optimize(d, &u, &delta)) {
        ++side->failed;
        break;
      }
      side->points.push_back({Value(d), delta, true, true, u});
      if (std::abs(delta - threshold) < 0.02 * threshold) return d;
      if (delta < threshold)
        d_in = d, delta_in = delta, warm = u;
      else
        d_out = d, delta_out = delta;
    }
    return interpolate();
  }

  const CalibrationProblem& problem_;
  const Setup& setup_;
  const CalibrationOptions& options_;
  DropsCostFunction cost_function_;  // its own cache: the sides run at once
  const std::vector<double>& u_hat_;
  double cost_min_, scale_;
  std::size_t j_;
  int dir_;
  bool bounded_ = false;
};

}  // namespace

void ProfileParameters(const CalibrationProblem& problem, const Setup& setup, const CalibrationOptions& options,
                       const Evaluator& evaluator, const std::vector<double>& u, double cost_min, double s2,
                       CalibrationResult* result) {
  const auto start = std::chrono::steady_clock::now();
  const long simulations_before = evaluator.simulations();
  ProfileLikelihood& profile = result->profile;
  profile.computed = true;
  profile.points_per_side = options.profile_points;
  profile.scaled_by_residual_variance = std::isfinite(s2) && s2 > 0;
  profile.variance_scale = profile.scaled_by_residual_variance ? s2 : 1.0;
  const double threshold = profile.threshold;
  const std::size_t p = setup.parameters;

  // the standard error of each coordinate in fitted units (the covariance's), for the grid's first step
  std::vector<double> se_u(p);
  for (std::size_t j = 0; j < p; ++j) {
    const ParameterEstimate& e = result->estimates[j];
    se_u[j] = e.log_scale ? e.log_standard_error : e.standard_error / CoordinateScale(problem.parameters[j]);
  }

  std::vector<SideResult> sides(2 * p);
  std::vector<std::thread> threads;
  for (std::size_t j = 0; j < p; ++j)
    for (int s = 0; s < 2; ++s)
      threads.emplace_back([&, j, s]() {
        const int dir = s ? +1 : -1;
        const FittedParameter& parameter = problem.parameters[j];
        const double bound = dir > 0 ? FittedUpper(parameter) : FittedLower(parameter);
        const bool se_finite = std::isfinite(se_u[j]) && se_u[j] > 0;
        double reach = dir * (bound - u[j]);
        const bool bounded = std::isfinite(reach);
        if (!bounded) reach = kUnboundedReach * (se_finite ? se_u[j] : 1.0);
        // half a standard error first, so that a well-determined parameter crosses within a few points; the
        // grid then widens geometrically to the bound
        const double first = se_finite ? std::min(0.5 * se_u[j], reach / options.profile_points)
                                       : reach / options.profile_points;
        SideProfiler profiler(problem, setup, options, evaluator, u, cost_min, profile.variance_scale, j, dir);
        sides[2 * j + s] = profiler.Run(reach, bounded, first, options.profile_points, threshold);
      });
  for (std::thread& thread : threads) thread.join();

  for (std::size_t j = 0; j < p; ++j) {
    const FittedParameter& parameter = problem.parameters[j];
    ParameterEstimate& estimate = result->estimates[j];
    const SideResult &below = sides[2 * j], &above = sides[2 * j + 1];
    ParameterProfile pr;
    pr.name = parameter.name;
    pr.unit = parameter.unit;
    pr.log_scale = parameter.log_scale;
    pr.estimate = estimate.value;
    pr.lower_bound = parameter.lower;
    pr.upper_bound = parameter.upper;
    pr.points = below.points;
    pr.points.push_back({estimate.value, 0.0, true, false, u});
    pr.points.insert(pr.points.end(), above.points.begin(), above.points.end());
    std::sort(pr.points.begin(), pr.points.end(),
              [](const ProfilePoint& a, const ProfilePoint& b) { return a.value < b.value; });
    pr.failed_points = below.failed + above.failed;
    for (const ProfilePoint& point : pr.points)
      if (point.ok) pr.lowest_delta_chi2 = std::min(pr.lowest_delta_chi2, point.delta_chi2);
    pr.lower_crossed = below.crossed;
    pr.upper_crossed = above.crossed;
    pr.lower = FromFitted(parameter, u[j] - below.distance);
    pr.upper = FromFitted(parameter, u[j] + above.distance);
    // the bound itself, not its round trip through the fitted coordinates
    if (below.reached_bound) pr.lower = parameter.lower;
    if (above.reached_bound) pr.upper = parameter.upper;
    pr.kind = below.crossed && above.crossed ? ProfileIntervalKind::kTwoSided
              : below.crossed                ? ProfileIntervalKind::kLowerOnly
              : above.crossed                ? ProfileIntervalKind::kUpperOnly
                                             : ProfileIntervalKind::kUnbounded;
    pr.identifiable = pr.kind == ProfileIntervalKind::kTwoSided;

    // the covariance interval in the same coordinates, and whether its half-widths match the profile's
    const double half = kZ95 * se_u[j];
    const bool finite = std::isfinite(half);
    pr.covariance_lower = finite ? FromFitted(parameter, u[j] - half) : -kInfinity;
    pr.covariance_upper = finite ? FromFitted(parameter, u[j] + half) : kInfinity;
    if (parameter.log_scale && !finite) pr.covariance_lower = 0;
    std::vector<std::string> why;
    // a covariance interval narrower than the profile's (or none where the profile has an end) understates what the
    // data leave open: that is a warning. One wider than the profile's is conservative: flagged, not warned about
    // (on very tight parameters it is often the integrator's noise in the cost at the profile's first points).
    bool understates = false;
    const struct {
      const SideResult& side;
      const char* name;
    } checks[] = {{below, "below"}, {above, "above"}};
    for (const auto& check : checks) {
      const double h = check.side.distance;
      if (!finite) {
        if (check.side.crossed) {
          why.push_back(std::string("the covariance gives no interval, the profile a finite end ") + check.name);
          understates = true;
        }
        continue;
      }
      if (h <= 0) continue;  // on a bound: nothing to compare on this side
      const double ratio = half / h;
      if (ratio < 0.5) {
        why.push_back(std::string("the covariance interval ") + check.name + " the estimate is " + Num(ratio, 2) +
                      " of the profile's" + (check.side.crossed ? "" : " (which reaches the bound)"));
        understates = true;
      }
      else if (check.side.crossed && ratio > 2)
        why.push_back(std::string("the covariance interval ") + check.name + " the estimate is " + Num(ratio, 2) +
                      " times the profile's");
    }
    pr.agrees = why.empty();
    for (std::size_t k = 0; k < why.size(); ++k) pr.disagreement += (k ? "; " : "") + why[k];

    if (!pr.identifiable) {
      estimate.identifiable = false;
      std::string sides_text = !below.crossed && !above.crossed ? "on both sides"
                               : !below.crossed                 ? "below the estimate"
                                                                : "above the estimate";
      result->warnings.push_back("not identifiable from these data: " + parameter.name + " (the profile stays within " +
                                 "delta chi^2 = " + Num(threshold, 3) + " " + sides_text +
                                 " up to the bound); the data allow " + IntervalText(pr.lower, pr.upper, pr.unit));
    }
    if (!pr.agrees && understates)
      result->warnings.push_back("the covariance interval of " + parameter.name + " " +
                                 IntervalText(pr.covariance_lower, pr.covariance_upper, pr.unit) +
                                 " disagrees with the profile's " + IntervalText(pr.lower, pr.upper, pr.unit) + ": " +
                                 pr.disagreement + "; trust the profile");
    for (const ProfilePoint& point : pr.points)
      if (point.ok && point.delta_chi2 < profile.lowest_delta_chi2 && !point.coordinates.empty()) {
        profile.lowest_delta_chi2 = point.delta_chi2;
        profile.lowest_coordinates = point.coordinates;
        profile.lowest_parameter = parameter.name;
      }
    if (pr.lowest_delta_chi2 < -0.5 * threshold)
      result->warnings.push_back("the profile of " + parameter.name + " found a cost lower than the fit's (delta chi^2 " +
                                 Num(pr.lowest_delta_chi2, 3) + "): the fit did not reach the minimum");
    if (pr.failed_points > 0)
      result->warnings.push_back(std::to_string(pr.failed_points) + " profile points of " + parameter.name +
                                 " failed to re-optimize");
    profile.parameters.push_back(std::move(pr));
  }
  profile.found_lower_minimum = profile.lowest_delta_chi2 < -0.5 * threshold;
  // intervals read from a cost that is not the minimum's are not the data's: nothing is established
  result->identifiable = result->identifiable && !profile.found_lower_minimum &&
                         std::all_of(profile.parameters.begin(), profile.parameters.end(),
                                     [](const ParameterProfile& pr) { return pr.identifiable; });
  profile.simulations = evaluator.simulations() - simulations_before;
  profile.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace internal

std::string ProfileLikelihood::BriefReport() const {
  if (!computed) return "";
  std::ostringstream out;
  out << "profile likelihood (95 %: delta chi^2 = " << internal::Num(threshold, 3)
      << (scaled_by_residual_variance ? ", cost differences / s^2 = " + internal::Num(variance_scale, 3) +
                                            " as the standard errors"
                                      : ", sigmas as given (no residual dof)")
      << "; " << points_per_side << " points per side, " << simulations << " simulations, "
      << internal::Num(wall_time_s, 3) << " s):\n";
  for (const ParameterProfile& pr : parameters) {
    out << "  " << pr.name << ": " << IntervalText(pr.lower, pr.upper, pr.unit) << " " << ProfileIntervalKindName(pr.kind);
    if (!pr.identifiable) out << ", not identifiable from these data: the data allow " << IntervalText(pr.lower, pr.upper, pr.unit);
    out << "; covariance " << IntervalText(pr.covariance_lower, pr.covariance_upper, pr.unit)
        << (pr.agrees ? " (agrees)" : " (DISAGREES: " + pr.disagreement + ")") << "\n";
  }
  return out.str();
}

}  // namespace tdb::calibration
