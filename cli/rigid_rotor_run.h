// `tdb run` of a simulate study with rotor.configuration = rigid_rotor (issue 18): one drop of the rigid rotor on
// its two TDBs (core/rigid_rotor_simulation.h), each bearing judged by the drop verdicts, written as
//   timeseries.csv        the upper bearing's plane in the single-plane channels (the journal where the axis crosses it)
//   timeseries_lower.csv  the lower bearing's plane, the same channels
//   rotor.csv             the rotor: the axis at the mass centre, its tilt, axial position, spin, energy audit
//   summary.json          as a single-plane drop's, with "metrics" and "drop" the upper bearing's, and "bearings"
//                         (upper, lower: metrics, drop, verdicts) and "rotor" (tilt, whirl shape) beside them
#ifndef TDB_CLI_RIGID_ROTOR_RUN_H_
#define TDB_CLI_RIGID_ROTOR_RUN_H_

#include <filesystem>

#include "cli/run_study.h"

namespace tdb::cli {

RunOutcome RunRigidRotorDrop(const Study& study, const std::filesystem::path& folder, const RunStudyOptions& options);

}  // namespace tdb::cli

#endif  // TDB_CLI_RIGID_ROTOR_RUN_H_
