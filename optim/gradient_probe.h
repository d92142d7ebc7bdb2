// Measuring whether gradients of a design problem are worth their cost (issue 16 item 5): the central-difference
// derivatives of the smooth metrics of every scenario at several step sizes (where they are smooth, where the
// integrator's noise or the drop's chaos dominates), and the same derivatives from the forward sensitivities of
// core/sensitivity_probe.h, each with its cost in drops and wall time.
//
// All in the optimizer's coordinates: the scaled unit box of the design variables (optim/design_problem.h), so a
// step of 1e-3 is a thousandth of each variable's box width (of its decades for a log variable).
#ifndef TDB_OPTIM_GRADIENT_PROBE_H_
#define TDB_OPTIM_GRADIENT_PROBE_H_

#include <string>
#include <vector>

#include "core/sensitivity_probe.h"
#include "optim/design_problem.h"

namespace tdb::optim {

// The metrics measured, in DesignMetrics names: the two KS aggregates, the inner ring's temperature rise, and the
// peak the default objective uses (not smooth: for comparison).
std::vector<std::string> GradientProbeMetrics();

// The SI design of scaled coordinates without clamping to the box (a perturbation of 1e-6 may leave it).
std::vector<double> UnclampedSi(const std::vector<DesignVariable>& variables, const std::vector<double>& scaled);

// d metric / d x_j of one scenario by central differences with step h: (m(x + h e_j) - m(x - h e_j)) / 2h.
struct CentralDifference {
  std::size_t scenario = 0, variable = 0;
  double step = 0;                  // [scaled]
  std::vector<double> derivative;   // per GradientProbeMetrics() [metric unit / scaled unit]; NaN: a drop failed
  std::vector<double> plus, minus;  // the metrics at x + h e_j and x - h e_j
};

struct CentralDifferenceStudy {
  std::vector<double> x;                     // [scaled] the design
  std::vector<std::vector<double>> center;   // per scenario, the metrics at x
  std::vector<double> center_wall_time_s;    // per scenario, the drop's wall time
  std::vector<CentralDifference> rows;       // scenario-major, then variable, then step
  double wall_time_s = 0;                    // [s] every drop (in parallel on `threads`)
};

// Every scenario's metrics at x and at x +- h e_j for every variable j and step h (2 n drops per step and
// scenario), run on `threads` threads. `problem.simulation` sets the tolerance.
CentralDifferenceStudy MeasureCentralDifferences(const DesignProblem& problem, const std::vector<double>& x,
                                                 const std::vector<double>& steps, int threads);

// The forward-sensitivity gradient of one scenario's smooth metrics at x, with the probe's cost, beside the
// plain drop's wall time at the same design.
struct SensitivityGradient {
  std::size_t scenario = 0;
  DropSensitivities sensitivities;  // d/dx_j of the KS aggregates and temperature rises
  double drop_wall_time_s = 0;      // [s] Simulate at x, for the cost ratio
  long drop_steps = 0, drop_rhs_evaluations = 0;  // Simulate's work at x
};

// `parameter_step` [scaled]: the step of the difference quotients df/dp of the right-hand side.
std::vector<SensitivityGradient> MeasureSensitivityGradients(const DesignProblem& problem, const std::vector<double>& x,
                                                             const SensitivityProbeOptions& probe,
                                                             double parameter_step = 1e-6);

}  // namespace tdb::optim

#endif  // TDB_OPTIM_GRADIENT_PROBE_H_
