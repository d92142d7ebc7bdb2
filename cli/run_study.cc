#include "cli/run_study.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cli/atomic_file.h"
#include "cli/calibrate_run.h"
#include "cli/optimize_run.h"
#include "cli/progress_bar.h"
#include "cli/results_writer.h"
#include "cli/rigid_rotor_run.h"
#include "cli/sweep_store.h"
#include "core/simulation.h"

namespace tdb::cli {
namespace {

namespace cal = tdb::calibration;

RunOutcome RunSimulate(const Study& study, const std::filesystem::path& folder, const RunStudyOptions& options) {
  if (study.parameters.model.rotor.configuration == RotorConfiguration::kRigidRotor)
    return RunRigidRotorDrop(study, folder, options);
  if (options.progress) options.progress->Start("drop", "drop", 1);
  const SimulationResult result =
      Simulate(ResolveDerivedDefaults(study.parameters.model), study.parameters.options, options.stop);
  if (options.progress) {
    options.progress->Advance();
    options.progress->Finish();
  }
  WriteSimulationResults(folder, study, result);
  RunOutcome outcome;
  const std::vector<study::Verdict> verdicts = DropVerdicts(study, result);
  outcome.verdict = study::WorstState(verdicts);
  outcome.brief = result.BriefReport();
  if (!outcome.brief.empty() && outcome.brief.back() != '\n') outcome.brief += '\n';
  outcome.brief += study::VerdictLines(verdicts);
  outcome.files = "study.yaml, summary.json, timeseries.csv";
  switch (result.status) {
    case SimulationStatus::kOk:
      break;
    case SimulationStatus::kInvalidInput:
      outcome.status = RunStatus::kRejected;
      outcome.problem = "the simulator rejected the study: " + result.message;
      break;
    case SimulationStatus::kIntegratorFailure: {
      outcome.status = RunStatus::kFailed;
      outcome.problem = "the run failed: " + result.message;
      const std::vector<UnusualValue> unusual = UnusualValues(study.parameters);
      for (std::size_t i = 0; i < unusual.size(); ++i)
        outcome.problem += (i == 0 ? "; the likely cause: " : "; ") + unusual[i].Describe();
      break;
    }
    case SimulationStatus::kInterrupted:
      outcome.status = RunStatus::kInterrupted;
      outcome.problem = result.message;
      break;
  }
  return outcome;
}

RunOutcome RunSweep(const Study& study, const std::filesystem::path& folder, const RunStudyOptions& options) {
  const SweepRun sweep = RunSweepInFolder(study, folder, options.threads, options.progress);
  RunOutcome outcome;
  outcome.brief = sweep.result.BriefReport(study.name);
  outcome.verdict = study::WorstState(sweep.result.verdicts);
  outcome.files = "study.yaml, summary.json, cases/NNN/ with each case's study.yaml, summary.json, timeseries.csv";
  if (!sweep.result.ok) {
    outcome.status = RunStatus::kFailed;
    outcome.problem = "the sweep ran with failures: " + sweep.result.message;
  }
  return outcome;
}

RunOutcome RunOptimizeStudy(const Study& study, const std::filesystem::path& folder,
                            const RunStudyOptions& options) {
  OptimizeRunOptions run_options;
  run_options.threads = options.threads > 1 ? options.threads : 0;
  run_options.on_evaluation = options.say;
  const OptimizeRunOutcome result = RunOptimize(study, folder, run_options);
  RunOutcome outcome;
  outcome.brief = result.brief;
  outcome.verdict = result.verdict;
  outcome.files = "study.yaml, evaluations.csv with evaluations.meta.json, summary.json, best.yaml, scenarios/NAME/ with "
                  "the baseline and optimum drops";
  if (study.optimize.pareto) outcome.files += ", pareto.csv and pareto/point_K.yaml";
  if (!result.ok) {
    outcome.status = RunStatus::kFailed;
    outcome.problem = "the optimization failed: " + result.message;
  }
  return outcome;
}

RunOutcome RunCalibrateStudy(const Study& study, const std::filesystem::path& folder,
                             const RunStudyOptions& options) {
  if (options.say)
    options.say(fmt::format("tdb: fitting {} parameter(s) to {} drop(s)...\n", study.calibrate->parameters.size(),
                            study.calibrate->drops.size()));
  const CalibrateRun run = RunCalibrate(study, folder, options.say);
  const cal::CalibrationResult& result = run.result;
  RunOutcome outcome;
  outcome.verdict = study::WorstState(run.verdicts);
  outcome.brief = result.BriefReport();
  if (!outcome.brief.empty() && outcome.brief.back() != '\n') outcome.brief += '\n';
  outcome.brief += run.validation.BriefReport();
  outcome.brief += study::VerdictLines(run.verdicts);
  outcome.files = std::string("study.yaml, summary.json, traces.csv") + (run.validation.computed ? ", validation.csv" : "") +
                  (result.posterior.draws.rows() > 0 ? ", posterior.csv" : "") + (result.ok() ? ", calibrated.yaml" : "");
  if (result.status == cal::CalibrationStatus::kInvalidInput) {
    outcome.status = RunStatus::kRejected;
    outcome.problem = "the calibration rejected the study: " + result.message;
  } else if (!result.ok()) {
    outcome.status = RunStatus::kFailed;
    outcome.problem = "the fit failed: " + result.message;
  }
  return outcome;
}

}  // namespace

RunOutcome RunStudy(const Study& study, const std::filesystem::path& folder, const RunStudyOptions& options) {
  CreateFolder(folder);
  WriteEffectiveStudy(folder, study);
  RunOutcome outcome;
  switch (study.kind) {
    case StudyKind::kSimulate:
      outcome = RunSimulate(study, folder, options);
      break;
    case StudyKind::kSweep:
      outcome = RunSweep(study, folder, options);
      break;
    case StudyKind::kOptimize:
      outcome = RunOptimizeStudy(study, folder, options);
      break;
    case StudyKind::kCalibrate:
      outcome = RunCalibrateStudy(study, folder, options);
      break;
  }
  if (!outcome.brief.empty() && outcome.brief.back() != '\n') outcome.brief += '\n';
  return outcome;
}

std::string OtherStudyInFolder(const std::filesystem::path& folder, const Study& study) {
  const std::filesystem::path file = folder / "study.yaml";
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return "";
  std::string name, kind;
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    const YAML::Node section = root.IsMap() ? root["study"] : YAML::Node();
    if (section.IsMap()) {
      if (section["name"].IsScalar()) name = section["name"].as<std::string>();
      // the effective study always says its kind; a study file without one is a simulation
      kind = section["kind"].IsScalar() ? section["kind"].as<std::string>() : "simulate";
    }
  } catch (const YAML::Exception&) {
    name.clear();
  }
  if (name.empty())
    return fmt::format("{} holds a study.yaml that is not a tdb study; use another -o or --force to overwrite",
                       folder.string());
  if (name == study.name && kind == StudyKindName(study.kind)) return "";
  return fmt::format("{} holds the results of study '{}' (kind {}); use another -o or --force to overwrite",
                     folder.string(), name, kind);
}

int ExitCodeOf(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return kExitOk;
    case RunStatus::kRejected:
      return kExitBadInput;
    case RunStatus::kFailed:
      return kExitRunFailed;
    case RunStatus::kInterrupted:
      return kExitInterrupted;
  }
  return kExitInternal;
}

}  // namespace tdb::cli
