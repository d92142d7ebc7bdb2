// A drop recorded on a test rig, as the calibration sees it: the scenario it was measured at, how to simulate
// it, and the measured channels already in SI with the sensor offsets removed. The CLI builds these from the
// measured-data CSV files (column map, units, offsets); the synthetic generator builds them from a simulation.
#ifndef TDB_CALIBRATION_MEASURED_DROP_H_
#define TDB_CALIBRATION_MEASURED_DROP_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/parameters.h"

namespace tdb::calibration {

// One recorded signal. Its name is the simulated channel it is compared with (core/simulation.cc; the README's "What a run writes"):
// x, y, z [m], rotor_speed, ring_speed, whirl_speed [rad/s], radial_force, axial_force [N], orbit_radius [m],
// T_inner_ring [K], ...
struct MeasuredChannel {
  std::string name;
  std::vector<double> times;   // [s] strictly increasing, finite; t = 0 is the release of the magnetic bearings
  std::vector<double> values;  // [SI unit of the channel] finite, one per time; offsets already removed
};

struct MeasuredDrop {
  std::string name;  // label for reports and messages, e.g. the CSV file name; may be empty
  // What differs at this drop from the problem's base model (drop speed, axial clearance, ...), applied before the
  // fitted values; empty = the base model as it is. Must be re-entrant (the fit calls it from several threads).
  std::function<void(ModelParameters*)> scenario;
  // How to simulate the drop. `duration` must reach the last measured time that a residual uses. The fit
  // overrides `relative_tolerance` (CalibrationOptions::relative_tolerance) unless told not to.
  SimulationOptions options;
  std::vector<MeasuredChannel> channels;
  // Fit a time offset delta of the recording's clock against the simulation's (a trigger delay): every
  // time-series sample at recording time t is compared with the simulation at t + delta, and event-time features
  // (first impact, bounce times) with the simulated time - delta. A nuisance parameter with the analytic
  // derivative simulated'(t + delta), |delta| <= time_offset_bound; the drop is simulated the bound longer. Before
  // t = 0 the simulation holds its initial value (the rotor is levitated until the release).
  bool estimate_time_offset = false;
  double time_offset_bound = 2e-3;  // [s] > 0, below the drop's duration

  // The channel named `name`, or nullptr.
  const MeasuredChannel* Find(const std::string& name) const;
  // "drop 1 'rig_0p3mm.csv'" (index as given, name when there is one), for messages.
  std::string Label(std::size_t index) const;
};

// Checks one channel: names it, non-empty, times strictly increasing and finite, values finite, same length.
// Returns false with the reason (channel name, sample index and value) in `why`.
bool IsValidChannel(const MeasuredChannel& channel, std::string* why);

// Linear interpolation of the samples (times, values) at `t`; times must be increasing. Outside the sampled
// range the end value is held.
double InterpolateLinear(const std::vector<double>& times, const std::vector<double>& values, double t);

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_MEASURED_DROP_H_
