// Internal to tdb_calibration (not a public header): the fitted coordinates, and the residual terms of a
// CalibrationProblem resolved against its drops.
#ifndef TDB_CALIBRATION_FIT_SETUP_H_
#define TDB_CALIBRATION_FIT_SETUP_H_

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "calibration/problem.h"
#include "core/time_series.h"

namespace tdb::calibration::internal {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// `value` with `digits` significant digits, for messages
std::string Num(double value, int digits = 4);

// Fitted coordinates: u = ln(x) when log-scaled, else u = x / scale with scale = |initial| (1 for 0).
double CoordinateScale(const FittedParameter& p);
double ToFitted(const FittedParameter& p, double x);
double FromFitted(const FittedParameter& p, double u);
double FittedDerivative(const FittedParameter& p, double u);  // dx/du at u
double FittedLower(const FittedParameter& p);                 // -inf when unbounded
double FittedUpper(const FittedParameter& p);                 // +inf when unbounded
// "ln(contact.kappa)" or "contact.kappa/0.1", for directions in fitted coordinates
std::string CoordinateLabel(const FittedParameter& p);

// One time-series residual term of one drop: (gain simulated(t + time offset) + offset - measured) / sigma at
// each sample.
struct SeriesTerm {
  std::size_t source = 0;  // index in CalibrationProblem::time_series
  std::size_t drop = 0;
  std::string channel;
  double sigma = 1;
  std::vector<double> times, measured;  // the measured samples inside the window (the recording's clock)
  int offset = -1;                      // index of the offset coordinate in the fitted vector, or -1
  int gain = -1;                        // index of its channel's gain coordinate, or -1
  std::size_t first = 0;                // its first residual
};

// One feature residual term of one drop: (simulated - measured) / sigma per value.
struct FeatureTerm {
  std::size_t source = 0;  // index in CalibrationProblem::features
  std::size_t drop = 0;
  FeatureKind kind = FeatureKind::kFirstAxialImpactTime;
  double sigma = 1;
  double t_begin = 0, t_end = 0;  // [s] resolved window
  double threshold = 0;           // [N] contact level (impact, bounce, spin-up)
  double half_width = 0;          // [s] peak parabola
  std::vector<double> measured;   // one value, or the event times
  std::size_t first = 0;          // its first residual
};

struct DropSetup {
  // relative tolerance overridden, duration shortened to what the residuals read (plus the time-offset bound)
  SimulationOptions options;
  std::size_t first = 0, count = 0;           // its residuals: [first, first + count)
  std::vector<std::size_t> series, features;  // indices into Setup::series / Setup::features
  int time_offset = -1;            // index of its time-offset coordinate in the fitted vector, or -1
  double time_offset_bound = 0;    // [s] the coordinate is delta / bound, in [-1, 1]
};

// The fitted vector: the p model coordinates, then the nuisance coordinates: the sensor offsets (b / sigma, one
// per series term that fits one), the gains (g - 1, one per channel), the time offsets (delta / bound, one per
// drop). The simulations depend on the model coordinates and the time offsets (a drop's residuals are read at
// shifted times), the rest is applied to their residuals (calibration/nuisance.h).
struct Setup {
  std::vector<SeriesTerm> series;
  std::vector<FeatureTerm> features;
  std::vector<DropSetup> drops;
  std::size_t residuals = 0;     // N
  std::size_t parameters = 0;    // model parameters p (fitted coordinates 0 .. p-1)
  std::size_t offsets = 0;       // sensor offset coordinates (from p)
  std::size_t gains = 0;         // gain coordinates (from p + offsets)
  std::size_t time_offsets = 0;  // time-offset coordinates (from p + offsets + gains)
  std::vector<std::string> gain_channels;  // the channel of each gain coordinate
  std::size_t nuisances() const { return offsets + gains + time_offsets; }
  // The coordinates a simulation depends on, the cache key of an evaluated point: x[0, p) and the time offsets.
  std::vector<double> SimulationKey(const double* x) const;
  // [s] drop d's time offset at a simulation key (0 when not fitted).
  double TimeOffset(std::size_t d, const std::vector<double>& key) const;
};

// Resolves the residual terms against the drops (expanding kEveryDrop, clipping windows, numbering residuals
// drop by drop) and extracts the measured features. False with a located message for a missing channel, an
// empty window or a feature not found in the measured data.
bool BuildSetup(const CalibrationProblem& problem, const CalibrationOptions& options, Setup* setup,
                std::string* why);

// A channel by name: (times, values), false when absent.
using ChannelGetter =
    std::function<bool(const std::string&, const std::vector<double>**, const std::vector<double>**)>;
ChannelGetter MeasuredGetter(const MeasuredDrop& drop);
ChannelGetter SimulatedGetter(const TimeSeries& series);

// The feature of `term` from the channels `get` finds. `count` = number of values wanted (bounce times; 0 =
// all found). With `penalize_missing` (the simulated side) a missing event scores the window's end and the
// result always has `count` finite values; otherwise missing values are NaN.
std::vector<double> ExtractFeature(const FeatureTerm& term, std::size_t count, const ChannelGetter& get,
                                   bool penalize_missing);

}  // namespace tdb::calibration::internal

#endif  // TDB_CALIBRATION_FIT_SETUP_H_
