#include "cli/rigid_rotor_run.h"

#include <array>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/atomic_file.h"
#include "cli/json_codec.h"
#include "cli/progress_bar.h"
#include "cli/results_writer.h"
#include "core/rigid_rotor_simulation.h"

namespace tdb::cli {
namespace {

constexpr const char* kBearingNames[kPlanes] = {"upper", "lower"};

// The drop verdicts of each bearing, named "upper.<verdict>" and "lower.<verdict>" and titled by the bearing.
std::array<std::vector<study::Verdict>, kPlanes> BearingVerdicts(const Study& study, const RigidRotorResult& result) {
  std::array<std::vector<study::Verdict>, kPlanes> verdicts;
  for (int k = 0; k < kPlanes; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const ModelParameters model = k == 0 ? study.parameters.model : LowerBearingModel(study.parameters.model);
    verdicts[kk] = study::JudgeDrop(model, result.planes[kk].metrics,
                                    study::DropEndOf(result.planes[kk], study.parameters.options),
                                    study.parameters.options);
    for (study::Verdict& v : verdicts[kk]) {
      v.name = std::string(kBearingNames[k]) + "." + v.name;
      v.title = std::string(kBearingNames[k]) + " TDB: " + v.title;
    }
  }
  return verdicts;
}

std::string SummaryJson(const Study& study, const RigidRotorResult& result,
                        const std::array<std::vector<study::Verdict>, kPlanes>& verdicts) {
  Json summary = Json::object();
  AddSummaryHeaderWithStatus(summary, study, DropSummaryStatus(result.status), result.message);
  summary["end_time_s"] = JsonNumber(result.end_time);
  std::vector<study::Verdict> all = verdicts[0];
  all.insert(all.end(), verdicts[1].begin(), verdicts[1].end());
  summary["verdict"] = study::VerdictStateName(study::WorstState(all));
  summary["verdicts"] = VerdictsJson(all);
  // the upper bearing's, where a single-plane drop has its own: what reads a drop's summary reads the upper TDB
  summary["metrics"] = MetricsJson(result.planes[0].metrics);
  summary["drop"] = DropJson(result.planes[0]);
  Json bearings = Json::object();
  for (int k = 0; k < kPlanes; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    bearings[kBearingNames[k]] = {{"verdict", study::VerdictStateName(study::WorstState(verdicts[kk]))},
                                  {"verdicts", VerdictsJson(verdicts[kk])},
                                  {"metrics", MetricsJson(result.planes[kk].metrics)},
                                  {"drop", DropJson(result.planes[kk])}};
  }
  summary["bearings"] = bearings;
  summary["rotor"] = {{"configuration", "rigid_rotor"},
                      {"max_tilt_rad", JsonNumber(result.max_tilt_rad)},
                      {"whirl_shape", WhirlShapeName(result.whirl_shape)},
                      {"whirl_in_phase_index", JsonNumber(result.whirl_in_phase)},
                      {"energy_residual", JsonNumber(result.energy_residual)}};
  return summary.dump(2) + "\n";
}

std::string Brief(const RigidRotorResult& result) {
  std::string out = fmt::format("status: {}{}\n", SimulationStatusName(result.status),
                                result.message.empty() ? "" : " (" + result.message + ")");
  for (int k = 0; k < kPlanes; ++k) {
    const DropMetrics& m = result.planes[static_cast<std::size_t>(k)].metrics;
    out += fmt::format("{} TDB: peak radial force {:.4g} kN, peak axial force {:.4g} kN, peak excursion {:.4g} mm, "
                       "whirl {}, inner ring +{:.3g} K\n",
                       kBearingNames[k], m.peak_radial_force_N * 1e-3, m.peak_axial_force_N * 1e-3,
                       m.peak_excursion_m * 1e3, WhirlStateName(m.whirl_state), m.temperature_rise_K[kNodeInnerRing]);
  }
  out += fmt::format("rotor: largest tilt {:.3g} mrad, whirl shape {} (in-phase index {:.2f}), energy residual {:.2e}, "
                     "{:.3g} s wall time\n",
                     result.max_tilt_rad * 1e3, WhirlShapeName(result.whirl_shape), result.whirl_in_phase,
                     result.energy_residual, result.solver.wall_time_s);
  return out;
}

}  // namespace

RunOutcome RunRigidRotorDrop(const Study& study, const std::filesystem::path& folder, const RunStudyOptions& options) {
  if (options.progress) options.progress->Start("drop", "drop", 1);
  const RigidRotorResult result =
      SimulateRigidRotor(study.parameters.model, study.parameters.options, std::nullopt, options.stop);
  if (options.progress) {
    options.progress->Advance();
    options.progress->Finish();
  }
  const std::array<std::vector<study::Verdict>, kPlanes> verdicts = BearingVerdicts(study, result);
  WriteFileAtomically(folder / "timeseries.csv", TimeSeriesCsv(result.planes[0].series));
  WriteFileAtomically(folder / "timeseries_lower.csv", TimeSeriesCsv(result.planes[1].series));
  WriteFileAtomically(folder / "rotor.csv", TimeSeriesCsv(result.rotor));
  // the summary last: its presence says the run's files are complete
  WriteFileAtomically(folder / "summary.json", SummaryJson(study, result, verdicts));

  RunOutcome outcome;
  std::vector<study::Verdict> all = verdicts[0];
  all.insert(all.end(), verdicts[1].begin(), verdicts[1].end());
  outcome.verdict = study::WorstState(all);
  outcome.brief = Brief(result) + study::VerdictLines(all);
  outcome.files = "study.yaml, summary.json, timeseries.csv (upper TDB), timeseries_lower.csv, rotor.csv";
  switch (result.status) {
    case SimulationStatus::kOk:
      break;
    case SimulationStatus::kInvalidInput:
      outcome.status = RunStatus::kRejected;
      outcome.problem = "the simulator rejected the study: " + result.message;
      break;
    case SimulationStatus::kIntegratorFailure:
      outcome.status = RunStatus::kFailed;
      outcome.problem = "the run failed: " + result.message;
      break;
    case SimulationStatus::kInterrupted:
      outcome.status = RunStatus::kInterrupted;
      outcome.problem = result.message;
      break;
  }
  return outcome;
}

}  // namespace tdb::cli
