// How exact the forward-sensitivity Jacobian of a calibration is, and what it costs (issue 17 item 3): at a
// point of a calibration problem, the residual Jacobian from the simulator's sensitivities (JacobianMethod::
// kSensitivities) against central differences of the simulations at a ladder of steps and their Richardson
// extrapolations, and the sensitivities at a 10x tighter integrator tolerance (how far they are converged
// themselves; 100x reaches round-off: at rtol 1e-12 CVODES stalls on paper_calibration's drops). `tdb bench
// --jacobian` prints it beside the wall time of the fit by each method.
#ifndef TDB_CALIBRATION_JACOBIAN_CHECK_H_
#define TDB_CALIBRATION_JACOBIAN_CHECK_H_

#include <functional>
#include <string>
#include <vector>

#include "calibration/problem.h"

namespace tdb::calibration {

// One model parameter's column of the Jacobian; every figure is |a - S| / |S| (2-norms over the residual rows),
// S the sensitivities' column at the problem's tolerance.
struct JacobianColumnAgreement {
  std::string parameter;
  std::vector<double> differences;    // central differences at each step
  std::vector<double> extrapolated;   // Richardson (h^2) from each pair of neighbouring steps
  double twice_extrapolated = 0;      // Richardson (h^2 and h^4) from the three finest steps; NaN with fewer
  // the extrapolations' own spread: |R2 - R1(finest pair)| / |S|, NaN with fewer than three steps. The
  // agreement is proven to the larger of this and the best figure, not better.
  double reference_spread = 0;
  double tighter_tolerance = 0;       // the sensitivities at relative_tolerance / 10
  double norm = 0;                    // |S|, in residual units per fitted coordinate
  // per residual term (a channel of a drop, "drop 2 axial_force"): |R - S| / |S| over its rows, R the
  // extrapolation that agrees best with the whole column (Best), and the measured time [s] of its row with the
  // largest |R - S|: where a disagreement comes from
  struct Term {
    std::string name;
    double error = 0;
    double worst_time = 0;
    double share = 0;  // [-] |S| over its rows / |S| of the column
  };
  std::vector<Term> by_term;
  // the best agreement with a difference reference: the smallest of `extrapolated` and `twice_extrapolated`
  double Best() const;
};

struct JacobianAgreement {
  std::vector<double> steps;  // [fitted coordinate] descending
  double relative_tolerance = 0;
  std::size_t rows = 0;                 // residuals
  std::size_t drops_by_sensitivities = 0;  // drops whose rows the sensitivities differentiate (the others: differences)
  std::vector<double> at;               // [SI] the parameter values of the point
  std::vector<JacobianColumnAgreement> columns;
  double sensitivities_time_s = 0;      // [s] wall time of the sensitivity Jacobian (every drop)
  std::vector<double> differences_time_s;  // [s] of each step's difference Jacobian
};

// Called as each Jacobian of the comparison is done: what it was ("sensitivities", "central differences at step
// 0.01", ...) and its wall time [s].
using JacobianCheckProgress = std::function<void(const std::string& what, double wall_time_s)>;

// The comparison at the parameters' initial values, every simulation at options.relative_tolerance (> 0). Steps:
// at least two, descending, each in (0, 0.5]. Throws std::invalid_argument for bad steps or an invalid problem
// and std::runtime_error when a simulation of the comparison fails.
JacobianAgreement CompareSensitivityJacobian(const CalibrationProblem& problem, const CalibrationOptions& options,
                                             const std::vector<double>& steps,
                                             const JacobianCheckProgress& progress = {});

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_JACOBIAN_CHECK_H_
