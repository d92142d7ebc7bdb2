// Synthetic drop recordings: simulate at "true" parameter values, sample channels at a rig's rate, add sensor
// noise and a small bias. For the example data set (studies/data/, written by the CLI) and the tests.
#ifndef TDB_CALIBRATION_SYNTHETIC_DATA_H_
#define TDB_CALIBRATION_SYNTHETIC_DATA_H_

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/measured_drop.h"
#include "core/parameters.h"

namespace tdb::calibration {

struct SyntheticChannel {
  std::string name;          // simulated channel, e.g. "z", "axial_force"
  double noise_sigma = 0;    // [channel unit] >= 0; standard deviation of the Gaussian sensor noise
  double bias = 0;           // [channel unit] constant offset added to every sample (a sensor zero error)
  double gain = 1;           // [-] > 0; the sensor reads gain * truth + bias + noise (a sensitivity error)
};

struct SyntheticDropOptions {
  double sample_rate = 10e3;  // [Hz] > 0; samples at t_begin + k / sample_rate
  double t_begin = 0;         // [s] >= 0; first sample
  double t_end = 1e300;       // [s] > t_begin; last sample at or before it, clipped to the duration
  // [s] finite; a trigger delay: the sample at recording time t is the truth at t + trigger_delay (held at the
  // initial value before t = 0); the samples end trigger_delay before the simulated duration when it is > 0
  double trigger_delay = 0;
  std::vector<SyntheticChannel> channels;
  // Seed of the std::mt19937 that draws the noise. Standard normals come from Box-Muller on consecutive pairs
  // of its 32-bit outputs (u = (k + 0.5) / 2^32), both values of a pair in turn, channel by channel in the
  // order given and sample by sample: the same numbers on every platform (std::normal_distribution is not
  // specified exactly).
  std::uint32_t seed = 1;
  bool IsValid(std::string* why) const;
};

struct SyntheticDropResult {
  bool ok = false;
  std::string message;  // empty when ok; else the invalid option or the simulation's failure
  // options = the simulation options used, channels = the noisy samples; name and scenario are the caller's
  MeasuredDrop drop;
  std::vector<MeasuredChannel> clean;  // the same samples without noise, bias and gain error (the delay kept)
};

// Simulates `truth` (the complete model of the drop: scenario and true values applied) and samples the
// channels by linear interpolation of the output grid (keep options.output_interval <= 1 / sample_rate so that
// the interpolation does not smooth the signal).
SyntheticDropResult GenerateSyntheticDrop(const ModelParameters& truth, const SimulationOptions& options,
                                          const SyntheticDropOptions& synthetic);

}  // namespace tdb::calibration

#endif  // TDB_CALIBRATION_SYNTHETIC_DATA_H_
