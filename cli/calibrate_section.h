// `kind: calibrate`: the calibrate section of a study, read strictly with located errors, its recordings loaded
// (cli/effective_study.h writes it back).
//
//   calibrate:
//     drops:                    # one per measured drop, fitted jointly
//       - file: data/drop.csv   # relative to the study file (the effective study writes it absolute)
//         set: {tdb.axial_clearance: 0.2 mm}   # the scenario it was measured at (model keys)
//         columns: {t: {column: time, unit: ms}, z: {column: z_um, unit: um, offset: 0 um}, ...}
//         name: ca02            # optional: the drop's name in messages, summary.json, the report (unique)
//         duration: 60 ms       # optional: simulated time (default: the recording's last sample); every
//                               # window (until) must end within it
//         estimate_time_offset: true  # optional: fit the recording's trigger delay (calibration/measured_drop.h)
//         time_offset_bound: 2 ms     # its bound (default 2 ms), below the drop's simulated length
//     parameters: [{key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.3 s/m, scale: linear|log}]
//     time_series: [{channel: z, sigma: 1 um, from: 0 s, until: 60 ms, estimate_offset: true, drop: 0}]
//                  # also estimate_gain: true (one gain per channel, every term of the channel must say so) and
//                  # windows: {ca02: [0 ms, 40 ms], 1: [5 ms, 60 ms]} (a drop's own window, by name or index);
//                  # drop: takes a name too
//     features: [{kind: first_axial_impact_time, sigma: 0.05 ms, drop: 0}]
//     loss: {kind: none | huber | cauchy, scale: 3}
//     max_iterations: 30
//     relative_tolerance: 1e-6
//     threads: 0                # simulations at once; 0: one per core
//     validation: {kind: leave_one_drop_out | none, samples: 32, seed: 1}   # or the kind alone
#ifndef TDB_CLI_CALIBRATE_SECTION_H_
#define TDB_CLI_CALIBRATE_SECTION_H_

#include <memory>
#include <string>
#include <vector>

#include "cli/yaml_reader.h"
#include "study/study.h"

namespace tdb::cli {

// The keys of the calibrate section.
const std::vector<std::string>& CalibrateSectionKeys();

// Reads the calibrate section (`section`, with --set overrides applied) of the study file `source` (CSV paths
// are relative to its folder) against the study's base parameters; loads every CSV. Throws InputError with
// `FILE:LINE:COL: KEY: what is wrong`.
std::shared_ptr<const study::CalibrateDefinition> ParseCalibrateSection(const YamlNode& section,
                                                                        const std::string& source,
                                                                        const study::StudyParameters& base);

}  // namespace tdb::cli

#endif  // TDB_CLI_CALIBRATE_SECTION_H_
