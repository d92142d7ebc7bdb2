// Central finite differences of an evaluator's objective and constraints over the cache, for the gradient-based
// solver (Ipopt) and for checking the smooth metrics: the step that balances truncation against noise, and the
// stencil that never leaves the box.
#ifndef TDB_OPTIM_FINITE_DIFFERENCE_H_
#define TDB_OPTIM_FINITE_DIFFERENCE_H_

#include <string>
#include <vector>

#include "optim/evaluator.h"
#include "optim/optimizer_options.h"

namespace tdb::optim {

// Automatic central finite-difference step [fraction of each box width]: h = cbrt(noise), the step that
// balances the truncation error O(h^2) of a central difference against the noise error O(noise / h);
// clamped to [1e-8, 0.1]. For the simulator the noise is CVODES's rtol: rtol 1e-4 gives h = 0.046.
double FiniteDifferenceStep(double relative_noise);

struct FiniteDifferenceResult {
  bool ok = false;
  std::string message;                             // why not ok
  std::vector<double> objective_gradient;          // df/dx_j in the optimizer's coordinates
  std::vector<std::vector<double>> constraint_jacobian;  // [i][j] = dg_i/dx_j
  int perturbed_points = 0;                        // points of the stencil (evaluated or from the cache)
};

// Gradient of the objective and Jacobian of the constraints at x (which must evaluate ok) by central
// differences with step h_j = step * (upper_j - lower_j), every perturbed point evaluated in parallel through
// the cache. Within h of a bound: the one-sided second-order stencil (-3 f0 + 4 f(x+h) - f(x+2h)) / 2h (or its
// mirror), so no point leaves the box. A failed perturbed point: first order on the other side; both: not ok.
FiniteDifferenceResult FiniteDifferenceGradient(EvaluationCache& cache, const SearchSpace& space,
                                                const std::vector<double>& x, double step);

}  // namespace tdb::optim

#endif  // TDB_OPTIM_FINITE_DIFFERENCE_H_
