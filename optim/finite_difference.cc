#include "optim/finite_difference.h"

#include <algorithm>
#include <cmath>

namespace tdb::optim {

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

}  // namespace tdb::optim
