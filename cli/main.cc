// The `tdb` command: parses the command line (CLI11 lives in this file only: it costs seconds of compile time
// per file that includes it), calls the tdb_cli library and prints what it returns. Exit codes (INTERFACE.md):
// 0 success, 2 bad input, 3 the run failed (what was computed is written), 1 internal error.
#include <algorithm>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/atomic_file.h"
#include "cli/bench.h"
#include "cli/effective_study.h"
#include "cli/results_writer.h"
#include "cli/study_loader.h"
#include "cli/version.h"
#include "core/simulation.h"

namespace tdb::cli {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;

constexpr char kNoReportLine[] =
    "tdb: report.html not written: the design-review report is not in this version yet (use --no-report to "
    "silence)";

struct RunArguments {
  std::string study;
  std::string output;
  std::vector<std::string> overrides;
  int threads = 1;
  bool quiet = false;
  bool no_report = false;
};

Study LoadStudyOrDefault(const std::string& path, const std::vector<std::string>& overrides) {
  return path.empty() ? LoadEmbeddedDefaultStudy(overrides) : LoadStudyFile(path, overrides);
}

int Run(const RunArguments& arguments) {
  const Study study = LoadStudyOrDefault(arguments.study, arguments.overrides);
  const std::filesystem::path folder =
      arguments.output.empty() ? std::filesystem::path("runs") / study.name : std::filesystem::path(arguments.output);
  CreateFolder(folder);
  // the effective study first: an interrupted run can be repeated from its folder
  WriteEffectiveStudy(folder, study);

  // only simulate gets this far in this version (the loader rejects the other kinds)
  const SimulationResult result =
      Simulate(ResolveDerivedDefaults(study.parameters.model), study.parameters.options);
  WriteSimulationResults(folder, study, result);
  if (!arguments.quiet) {
    std::string report = result.BriefReport();
    if (!report.empty() && report.back() != '\n') report += '\n';
    std::cout << report << "results: " << folder.string() << "/ (study.yaml, summary.json, timeseries.csv)\n";
  }
  if (!arguments.no_report) std::cerr << kNoReportLine << "\n";
  switch (result.status) {
    case SimulationStatus::kOk:
      return kExitOk;
    case SimulationStatus::kInvalidInput:
      std::cerr << "tdb: the simulator rejected the study: " << result.message << "\n";
      return kExitBadInput;
    case SimulationStatus::kIntegratorFailure:
      break;
  }
  std::cerr << "tdb: the run failed: " << result.message << " (what was computed is in " << folder.string()
            << "/)\n";
  return kExitRunFailed;
}

int Check(const std::string& path, const std::vector<std::string>& overrides) {
  std::cout << EffectiveStudyYaml(LoadStudyFile(path, overrides));
  return kExitOk;
}

int Init(const std::string& path, const std::string& kind_name, bool force) {
  const StudyKind kind = ParseStudyKind(kind_name).value();  // CLI11 checked the name
  if (kind != StudyKind::kSimulate) {
    std::cerr << "tdb init: --kind " << kind_name << " is not available in this version of tdb (it arrives with "
              << StudyKindArrivesWith(kind) << ")\n";
    return kExitBadInput;
  }
  std::error_code error;
  if (!force && std::filesystem::exists(path, error)) {
    std::cerr << "tdb init: " << path << ": already exists (use --force to overwrite it)\n";
    return kExitBadInput;
  }
  WriteFileAtomically(path, StudyTemplateYaml(std::filesystem::path(path).stem().string()));
  std::cerr << "tdb: wrote " << path << "; check it with `tdb check " << path << "`\n";
  return kExitOk;
}

int Report(const std::string& folder) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    std::cerr << "tdb report: " << folder << ": cannot open: "
              << (std::filesystem::exists(folder, error) ? "Not a directory" : "No such file or directory") << "\n";
    return kExitBadInput;
  }
  std::cerr << "tdb report: the design-review report is not in this version of tdb yet (it arrives with the "
               "report issue); the run's results are in "
            << folder << " (study.yaml, summary.json, timeseries.csv)\n";
  return kExitInternal;
}

int Bench(const std::string& path, int repeat, double duration) {
  const Study study = BenchStudy(LoadStudyOrDefault(path, {}), duration);
  std::vector<BenchRun> runs;
  for (int i = 0; i < repeat; ++i) {
    runs.push_back(RunBenchOnce(study));
    std::cerr << "tdb bench: run " << i + 1 << "/" << repeat << ": " << runs.back().wall_time_s << " s"
              << (runs.back().ok ? "" : " (failed: " + runs.back().message + ")") << "\n";
  }
  std::cout << BenchTable(study, runs);
  for (const BenchRun& run : runs)
    if (!run.ok) return kExitRunFailed;
  return kExitOk;
}

// CLI11's own range messages print the largest double; say the rule instead
CLI::Validator AtLeastOne() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        long value = 0;
        std::size_t used = 0;
        try {
          value = std::stol(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        return used == text.size() && value >= 1 ? "" : "must be an integer >= 1, got '" + text + "'";
      },
      "N>=1");
}

CLI::Validator Positive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        return used == text.size() && value > 0 ? "" : "must be a number > 0, got '" + text + "'";
      },
      ">0");
}

int Main(int argc, char** argv) {
  CLI::App app{"tdb: design tool for touchdown bearings of magnetically levitated rotors. It simulates the drop "
               "of a rotor onto its touchdown bearing (a study file says what to simulate) and writes the "
               "results.",
               "tdb"};
  app.set_version_flag("--version", VersionLine(), "print the version and git revision, then exit");
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success; 2 bad input (study, data file, command line); 3 the run failed (what was computed "
      "is written); 1 internal error.\nRun `tdb COMMAND --help` for the options of a command.");

  const std::string set_help =
      "override a study key, validated like the file, e.g. --set tdb.radial_clearance=\"0.3 mm\" (repeatable)";

  RunArguments run_arguments;
  const unsigned cores = std::thread::hardware_concurrency();
  run_arguments.threads = cores > 0 ? static_cast<int>(cores) : 1;
  CLI::App* run = app.add_subcommand(
      "run", "Run a study and write study.yaml, summary.json and timeseries.csv to its folder.");
  run->add_option("STUDY", run_arguments.study,
                  "study file (YAML); without it, the embedded default study (the paper's 3000 r/min drop)");
  run->add_option("-o,--output", run_arguments.output, "folder for the results (default: runs/<study name>/)");
  run->add_option("--set", run_arguments.overrides, set_help)->type_name("KEY=VALUE")->allow_extra_args(false);
  run->add_option("--threads", run_arguments.threads, "worker threads (default: all cores; a single drop uses one)")
      ->check(AtLeastOne())
      ->type_name("N");
  run->add_flag("-q,--quiet", run_arguments.quiet, "print nothing but errors");
  run->add_flag("--no-report", run_arguments.no_report, "do not build report.html");

  std::string check_study;
  std::vector<std::string> check_overrides;
  CLI::App* check = app.add_subcommand(
      "check", "Validate a study and print the effective study: every key in SI, defaults filled in.");
  check->add_option("STUDY", check_study, "study file (YAML)")->required();
  check->add_option("--set", check_overrides, set_help)->type_name("KEY=VALUE")->allow_extra_args(false);

  std::string init_file = "study.yaml";
  std::string init_kind = "simulate";
  bool init_force = false;
  CLI::App* init = app.add_subcommand(
      "init", "Write a commented starting study: every key with its unit, meaning and default.");
  init->add_option("FILE", init_file, "the file to write")->capture_default_str();
  init->add_option("--kind", init_kind, "what the study does")
      ->check(CLI::IsMember({"simulate", "sweep", "optimize", "calibrate"}))
      ->capture_default_str();
  init->add_flag("--force", init_force, "overwrite FILE if it exists");

  std::string report_folder;
  CLI::App* report = app.add_subcommand("report", "(Re)build report.html of a finished or interrupted run.");
  report->add_option("DIR", report_folder, "the run's folder")->required();

  std::string bench_study;
  int bench_repeat = 5;
  double bench_duration = 1.0;
  CLI::App* bench = app.add_subcommand(
      "bench", "Run the performance benchmark (the paper's 3000 r/min drop) and print medians.");
  bench->add_option("--study", bench_study, "study file to time instead of the embedded default study")
      ->type_name("FILE");
  bench->add_option("--repeat", bench_repeat, "number of runs")->check(AtLeastOne())->capture_default_str();
  bench->add_option("--duration", bench_duration, "simulated time of each run [s]")
      ->check(Positive())
      ->capture_default_str();

  // CLI11 would say "A subcommand is required" for a misspelt command
  const std::vector<std::string> commands = {"run", "check", "init", "report", "bench"};
  if (argc > 1 && argv[1][0] != '-' && std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
    std::cerr << "tdb: unknown command '" << argv[1] << "' (commands: run, check, init, report, bench; see tdb --help)\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // help and version are "errors" with status 0; everything else is a bad command line
    const int status = app.exit(error);
    return status == 0 ? kExitOk : kExitBadInput;
  }

  try {
    if (*run) return Run(run_arguments);
    if (*check) return Check(check_study, check_overrides);
    if (*init) return Init(init_file, init_kind, init_force);
    if (*report) return Report(report_folder);
    if (*bench) return Bench(bench_study, bench_repeat, bench_duration);
  } catch (const InputError& error) {
    std::cerr << error.what() << "\n";
    return kExitBadInput;
  } catch (const OutputError& error) {
    // an output folder that cannot be written is a problem of the command line, not of tdb
    std::cerr << "tdb: " << error.what() << "\n";
    return kExitBadInput;
  }
  return kExitInternal;
}

}  // namespace
}  // namespace tdb::cli

int main(int argc, char** argv) {
  try {
    return tdb::cli::Main(argc, argv);
  } catch (const std::exception& error) {
    std::cerr << "tdb: internal error: " << error.what() << "\n";
    return tdb::cli::kExitInternal;
  }
}
