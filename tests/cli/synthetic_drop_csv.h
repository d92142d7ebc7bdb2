// A measured-drop CSV for the calibration tests: a 40 ms drop of the default model (the truth: contact.kappa
// 0.1 s/m, tdb.support.axial_stiffness 1e9 N/m) sampled at 10 kHz with sensor noise (1 um on z, 200 N on the
// axial force) and an optional bias on z, columns time, z, Fa in SI.
#ifndef TDB_TESTS_CLI_SYNTHETIC_DROP_CSV_H_
#define TDB_TESTS_CLI_SYNTHETIC_DROP_CSV_H_

#include <algorithm>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "calibration/synthetic_data.h"
#include "study/model_keys.h"
#include "core/parameters.h"

namespace tdb_test {

// With a trigger delay (the recording's sample at t is the truth at t + delay, calibration/synthetic_data.h), a
// gain on the axial force and another seed: the recordings of the time-offset and gain tests.
inline std::string SyntheticDropCsv(double z_bias_m, double trigger_delay, double force_gain, std::uint32_t seed) {
  tdb::SimulationOptions options;
  options.duration = 0.04 + std::max(trigger_delay, 0.0);  // the last sample at 40 ms still has a truth
  options.output_interval = 1e-4;
  options.relative_tolerance = 1e-6;
  tdb::calibration::SyntheticDropOptions synthetic;
  synthetic.sample_rate = 10e3;
  synthetic.channels = {{"z", 1e-6, z_bias_m, 1.0}, {"axial_force", 200.0, 0.0, force_gain}};
  synthetic.seed = seed;
  synthetic.trigger_delay = trigger_delay;
  const tdb::calibration::SyntheticDropResult result =
      tdb::calibration::GenerateSyntheticDrop(tdb::ModelParameters{}, options, synthetic);
  EXPECT_TRUE(result.ok) << result.message;
  std::string csv = "# SYNTHETIC: default model, seed " + std::to_string(seed) + ", delay " +
                    tdb::study::FormatNumber(trigger_delay) + " s, force gain " + tdb::study::FormatNumber(force_gain) +
                    "\ntime,z,Fa\n";
  const auto* z = result.drop.Find("z");
  const auto* force = result.drop.Find("axial_force");
  for (std::size_t i = 0; i < z->times.size(); ++i)
    csv += tdb::study::FormatNumber(z->times[i]) + "," + tdb::study::FormatNumber(z->values[i]) + "," +
           tdb::study::FormatNumber(force->values[i]) + "\n";
  return csv;
}

inline std::string SyntheticDropCsv(double z_bias_m) { return SyntheticDropCsv(z_bias_m, 0.0, 1.0, 7); }

}  // namespace tdb_test

#endif  // TDB_TESTS_CLI_SYNTHETIC_DROP_CSV_H_
