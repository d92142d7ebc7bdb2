// Internal to tdb_calibration (not a public header; it includes Ceres): the nuisance parameters of a fit, fitted
// with the model parameters but not part of the model: the sensor offsets b (per drop and channel), the gains g
// (per channel) and the time offsets delta (per drop; fit_setup.h for their place in the fitted vector). A
// time-series residual is r = (g simulated(t + delta) + b - measured) / sigma, an event-time feature's
// (simulated - delta - measured) / sigma. Their derivatives are analytic: no simulation beyond the model's.
#ifndef TDB_CALIBRATION_NUISANCE_H_
#define TDB_CALIBRATION_NUISANCE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/problem.h>

#include "calibration/calibration.h"
#include "calibration/fit_evaluation.h"
#include "calibration/fit_setup.h"

namespace tdb::calibration::internal {

// Features whose value is a time on the recording's clock (shifted by the time offset).
bool IsEventTime(FeatureKind kind);

// The samples (times, values) at `t` by cubic Hermite interpolation with centred node slopes (Catmull-Rom on
// the non-uniform grid): the nodes' values as the linear interpolation has them, but continuously
// differentiable, so that a residual read at t + delta has the exact derivative *slope (d value / d t) and
// the cost is smooth in the time offset (the linear interpolant's slope jumps at every output sample). Outside
// the samples the end value is held (slope 0), as InterpolateLinear does. For the drops with a time offset.
double InterpolateSmooth(const std::vector<double>& times, const std::vector<double>& values, double t,
                         double* slope = nullptr);

// The residuals before the robust loss at the fitted vector x, from the raw ones of `point` (simulated at x's
// time offsets, without offsets and gains): r = g raw + (g - 1) measured / sigma + b / sigma. With `jacobian`
// (N x P, P = p + nuisances): the model columns of the point scaled by the gains, and the nuisance columns:
// offsets 1, gains simulated / sigma, time offsets g simulated'(t + delta) bound / sigma for a series (the
// slope of InterpolateSmooth, by which such a drop's series are read) and -bound / sigma for an event time.
void ApplyNuisances(const Setup& setup, const CachedPoint& point, const double* x, Eigen::VectorXd* residuals,
                    Eigen::MatrixXd* jacobian);

// The time offsets' starting values in the fitted vector *x: for each drop that fits one, the shift within its
// bound that minimizes the drop's cost at the evaluated point `initial` (simulated at zero shift), on a grid of
// min(bound / 200, output interval / 4), each series term with its best offset and gain for that shift (linear
// least squares), the event-time features moved with it. No simulation. The cost in a shift is multimodal at
// the period of the signals' fastest oscillation (the contact's ringing after an impact): Levenberg-Marquardt
// from zero stops in the first minimum it meets on the way.
void StartTimeOffsets(const Setup& setup, const CachedPoint& initial, std::vector<double>* x);

// The bounds of the nuisance coordinates in a Ceres problem over the fitted vector x: each time offset within
// its bound (the coordinate in [-1, 1]); offsets and gains are free.
void SetNuisanceBounds(const Setup& setup, double* x, ceres::Problem* problem);

// Appends the labels of the nuisance coordinates, in the order of the fitted vector: "offset z (drop 0 'a')",
// "gain z", "time offset (drop 0 'a')"; and of their fitted coordinates ("... /sigma", "gain z - 1",
// "... /2 ms").
void AppendNuisanceLabels(const CalibrationProblem& problem, const Setup& setup, std::vector<std::string>* labels,
                          std::vector<std::string>* coordinate_labels);

// dx/du of each nuisance coordinate (sigma, 1, the time-offset bound) into dxdu (P entries).
void SetNuisanceScales(const Setup& setup, Eigen::VectorXd* dxdu);

// The nuisance estimates at the fitted vector u from result->covariance (SI, parameters then nuisances), into
// result->offsets, gains and time_offsets; the units from the simulated channels of `results` (per drop).
void CollectNuisanceEstimates(const CalibrationProblem& problem, const Setup& setup, const std::vector<double>& u,
                              const std::vector<std::shared_ptr<const SimulationResult>>& results,
                              CalibrationResult* result);

}  // namespace tdb::calibration::internal

#endif  // TDB_CALIBRATION_NUISANCE_H_
