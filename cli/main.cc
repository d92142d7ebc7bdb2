// The `tdb` command: parses the command line (CLI11 lives in this file only: it costs seconds of compile time
// per file that includes it), calls the tdb_cli library and prints what it returns. Exit codes (README):
// 0 success, 2 bad input, 3 the run failed (what was computed is written), 4 results could not be written,
// 5 the folder is being written by another run, 6 a verdict trips --fail-on, 130 (143) a single drop
// interrupted by SIGINT (SIGTERM), 1 internal error.
#include <signal.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <atomic>
#include <cstring>
#include <optional>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/atomic_file.h"
#include "cli/bench.h"
#include "cli/catalog_text.h"
#include "cli/compare_run.h"
#include "cli/effective_study.h"
#include "cli/embedded_study.h"
#include "report/gnuplot.h"
#include "cli/progress_bar.h"
#include "report/report.h"
#include "cli/run_lock.h"
#include "cli/run_study.h"
#include "cli/study_loader.h"
#include "cli/version.h"

namespace tdb::cli {
namespace {


// Builds DIR/report.html (and with `pdf` report.pdf) after a run; the results are already written, so a report
// that cannot be built (gnuplot or Chromium missing) is said on stderr and turns the exit code to 1 without
// losing anything.
int WriteReport(const std::filesystem::path& folder, bool quiet, bool pdf, report::Paper paper, int exit_code) {
  try {
    const report::ReportOutcome outcome = report::BuildReport(folder, paper);
    if (!quiet) std::cout << "report: " << outcome.path.string() << "\n";
    if (pdf) {
      const std::filesystem::path printed = report::PrintReportPdf(outcome.path);
      if (!quiet) std::cout << "report: " << printed.string() << "\n";
    }
    return exit_code;
  } catch (const report::PlotError& e) {
    std::cerr << "tdb: report.html not written: " << e.what() << "\n";
  } catch (const report::PdfError& e) {
    std::cerr << "tdb: report.pdf not written: " << e.what() << "\n";
  } catch (const OutputError& e) {
    std::cerr << "tdb: could not write results: " << e.what() << "\n";
    return kExitWriteFailed;
  }
  return exit_code == kExitOk ? kExitInternal : exit_code;
}

struct RunArguments {
  std::string study;
  std::string output;
  bool output_given = false;  // -o was on the command line (-o '' is refused)
  bool force = false;         // write into a folder of another study
  std::vector<std::string> overrides;
  int threads = 1;
  bool quiet = false;
  bool no_report = false;
  bool pdf = false;
  std::string fail_on;  // "", "fail" or "review": the verdict level that makes the exit code 6
  report::Paper paper = report::Paper::kA4;
};

Study LoadStudyOrDefault(const std::string& path, const std::vector<std::string>& overrides,
                         std::vector<std::string>* warnings) {
  return path.empty() ? LoadEmbeddedDefaultStudy(overrides, warnings) : LoadStudyFile(path, overrides, warnings);
}

// What SIGINT or SIGTERM prints before the run dies as it would have: where the finished cases are. Set before
// the handler is installed; the handler only calls async-signal-safe functions.
char interrupt_message[1024];
std::size_t interrupt_length = 0;

void OnInterrupt(int signal_number) {
  if (::write(STDERR_FILENO, interrupt_message, interrupt_length) < 0) {
    // nothing to do: the run is ending anyway
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

void Install(void (*handler)(int)) {
  struct sigaction action {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

void SetInterruptMessage(const std::string& message) {
  interrupt_length = std::min(message.size(), sizeof interrupt_message);
  std::memcpy(interrupt_message, message.data(), interrupt_length);
}

void SayOnInterrupt(const std::string& message) {
  SetInterruptMessage(message);
  Install(OnInterrupt);
}

// A single drop stops cleanly on the first SIGINT or SIGTERM: the handler sets the flag the simulator reads
// between steps (a lock-free atomic store and write(2) are async-signal-safe) and puts the default action back,
// so that a second signal ends the process at once.
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<bool> stop_requested{false};
volatile sig_atomic_t stop_signal = 0;

void OnStopRequest(int signal_number) {
  stop_signal = signal_number;
  stop_requested.store(true, std::memory_order_relaxed);
  if (::write(STDERR_FILENO, interrupt_message, interrupt_length) < 0) {
    // nothing to do: the run is stopping anyway
  }
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

void StopOnInterrupt(const std::filesystem::path& folder) {
  SetInterruptMessage("\ntdb: interrupted; writing what was computed to " + folder.string() +
                      "/ (interrupt again to stop at once)\n");
  Install(OnStopRequest);
}

// What SIGINT or SIGTERM says of each kind: where the finished part of the run is kept.
std::string InterruptMessage(const Study& study, const std::filesystem::path& folder) {
  switch (study.kind) {
    case StudyKind::kSweep:
      return "\ntdb: interrupted; the finished cases are kept in " + folder.string() +
             "/: run the same command again to compute the rest\n";
    case StudyKind::kOptimize:
      return "\ntdb: interrupted; the evaluations are kept in " + folder.string() +
             "/evaluations.csv: run the same command again to replay them and continue\n";
    case StudyKind::kSimulate:
    case StudyKind::kCalibrate:
      break;
  }
  return "";
}

// Values that are valid but likely mistakes, said before anything runs: the loader's `reading` warnings (a bare
// number that was likely meant in another unit, located), then the values outside their usual span
// (study/model_keys.h).
void WarnAboutUnusualValues(const Study& study, const std::vector<std::string>& reading) {
  for (const std::string& warning : reading) std::cerr << "tdb: warning: " << warning << "\n";
  for (const UnusualValue& unusual : UnusualValues(study.parameters))
    std::cerr << "tdb: warning: " << unusual.Describe() << "; a run may fail or mislead\n";
}

int Run(const RunArguments& arguments) {
  if (arguments.output_given && arguments.output.empty()) {
    std::cerr << "tdb run: -o: the output folder is empty (leave -o out for runs/<study name>/)\n";
    return kExitBadInput;
  }
  std::vector<std::string> warnings;
  const Study study = LoadStudyOrDefault(arguments.study, arguments.overrides, &warnings);
  WarnAboutUnusualValues(study, warnings);
  const std::filesystem::path folder =
      arguments.output_given ? std::filesystem::path(arguments.output) : std::filesystem::path("runs") / study.name;
  // an -o that names a file is the command line's fault; a folder that cannot be made or written is not (exit 4)
  std::error_code error;
  if (std::filesystem::exists(folder, error) && !std::filesystem::is_directory(folder, error)) {
    std::cerr << "tdb: " << folder.string() << ": cannot create the folder: it exists and is not a folder\n";
    return kExitBadInput;
  }
  const bool folder_existed = std::filesystem::exists(folder, error);
  const bool study_file_existed = std::filesystem::exists(folder / "study.yaml", error);
  CreateFolder(folder);
  LockHolder holder;
  std::optional<FolderLock> lock = FolderLock::Take(folder, CommandLine(), &holder);
  if (!lock) {
    std::cerr << "tdb: " << FolderLockedMessage(folder, holder) << "\n";
    return kExitFolderLocked;
  }
  if (!arguments.force) {
    if (const std::string other = OtherStudyInFolder(folder, study); !other.empty()) {
      std::cerr << "tdb: " << other << "\n";
      return kExitBadInput;
    }
  }
  if (study.kind == StudyKind::kSimulate)
    StopOnInterrupt(folder);
  else if (const std::string message = InterruptMessage(study, folder); !message.empty())
    SayOnInterrupt(message);
  // on a terminal, once the run has taken a second
  ProgressBar progress(stderr, !arguments.quiet && ::isatty(STDERR_FILENO) == 1);
  RunStudyOptions options;
  options.threads = arguments.threads;
  options.progress = &progress;
  options.stop = &stop_requested;
  if (!arguments.quiet) options.say = [](const std::string& line) { std::cerr << line; };
  // bad input found while running (an exception) ends here; a run that ended, well or not, gets its report
  RunOutcome outcome;
  try {
    outcome = RunStudy(study, folder, options);
  } catch (const InputError&) {
    // bad input that only running could show (an optimization's baseline): the run leaves nothing behind
    progress.Finish();
    if (!study_file_existed) std::filesystem::remove(folder / "study.yaml", error);
    lock.reset();
    if (!folder_existed) std::filesystem::remove(folder, error);  // only when empty
    throw;
  } catch (const OutputError& e) {
    progress.Finish();
    std::cerr << "tdb: could not write results: " << e.what() << " (the files written before are kept in "
              << folder.string() << "/)\n";
    return kExitWriteFailed;
  }
  progress.Finish();
  if (!arguments.quiet) std::cout << outcome.brief << "results: " << folder.string() << "/ (" << outcome.files << ")\n";
  if (outcome.status == RunStatus::kRejected) std::cerr << "tdb: " << outcome.problem << "\n";
  if (outcome.status == RunStatus::kFailed)
    std::cerr << "tdb: " << outcome.problem << " (everything computed is in " << folder.string() << "/)\n";
  if (outcome.status == RunStatus::kInterrupted)
    std::cerr << "tdb: " << outcome.problem << "; what was computed is in " << folder.string()
              << "/ (timeseries.csv, summary.json with status \"interrupted\""
              << (arguments.no_report ? "" : ", report.html") << ")\n";
  int exit_code = ExitCodeOf(outcome.status);
  if (outcome.status == RunStatus::kInterrupted && stop_signal != 0) exit_code = 128 + stop_signal;
  // a run that ended as asked: its verdicts may still say no (a failed run keeps its own code)
  if (exit_code == kExitOk && !arguments.fail_on.empty()) {
    const study::VerdictState level = *study::VerdictStateFromName(arguments.fail_on);  // CLI11 checked it
    if (study::Trips(outcome.verdict, level)) {
      std::cerr << "tdb: the verdict is " << study::VerdictStateName(outcome.verdict) << " (--fail-on "
                << arguments.fail_on << "); see summary.json \"verdicts\"\n";
      exit_code = kExitVerdict;
    }
  }
  return arguments.no_report ? exit_code : WriteReport(folder, arguments.quiet, arguments.pdf, arguments.paper, exit_code);
}

int Check(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> warnings;
  const Study study = LoadStudyFile(path, overrides, &warnings);
  WarnAboutUnusualValues(study, warnings);
  std::cout << EffectiveStudyYaml(study);
  return kExitOk;
}

int Init(const std::string& path, const std::string& kind_name, bool force) {
  const StudyKind kind = ParseStudyKind(kind_name).value();  // CLI11 checked the name
  std::error_code error;
  if (!force && std::filesystem::exists(path, error)) {
    std::cerr << "tdb init: " << path << ": already exists (use --force to overwrite it)\n";
    return kExitBadInput;
  }
  WriteFileAtomically(path, StudyTemplateYaml(std::filesystem::path(path).stem().string(), kind));
  std::cerr << "tdb: wrote " << path << "; check it with `tdb check " << path << "`\n";
  return kExitOk;
}

int Report(const std::string& folder, bool pdf, report::Paper paper) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    std::cerr << "tdb report: " << folder << ": cannot open: "
              << (std::filesystem::exists(folder, error) ? "Not a directory" : "No such file or directory") << "\n";
    return kExitBadInput;
  }
  // a report of a folder that a run is writing would mix its old and new files
  LockHolder holder;
  const std::optional<FolderLock> lock = FolderLock::Take(folder, CommandLine(), &holder);
  if (!lock) {
    std::cerr << "tdb report: " << FolderLockedMessage(folder, holder) << "\n";
    return kExitFolderLocked;
  }
  try {
    const report::ReportOutcome outcome = report::BuildReport(folder, paper);
    std::cout << "report: " << outcome.path.string() << " (" << outcome.plots << " plots)\n";
    for (const std::string& missing : outcome.missing) std::cerr << "tdb report: the run did not write " << missing << "\n";
    if (pdf) std::cout << "report: " << report::PrintReportPdf(outcome.path).string() << "\n";
    return kExitOk;
  } catch (const report::PlotError& e) {
    std::cerr << "tdb report: " << e.what() << "\n";
    return kExitInternal;
  } catch (const report::PdfError& e) {
    std::cerr << "tdb report: " << e.what() << "\n";
    return kExitInternal;
  }
}

// `tdb compare`: the runs side by side (cli/compare_run.h) on the terminal, in OUT/compare.json and OUT/report.html.
struct CompareArguments {
  std::vector<std::string> folders;
  std::string output = "runs/compare";
  bool output_given = false;
  bool force = false;
  bool pdf = false;
  report::Paper paper = report::Paper::kA4;
};

int Compare(const CompareArguments& arguments) {
  if (arguments.output_given && arguments.output.empty()) {
    std::cerr << "tdb compare: -o: the output folder is empty (leave -o out for runs/compare/)\n";
    return kExitBadInput;
  }
  const std::vector<std::filesystem::path> folders(arguments.folders.begin(), arguments.folders.end());
  const std::filesystem::path out(arguments.output);
  // what cannot be compared first, then where the comparison cannot go
  Comparison comparison;
  try {
    comparison = CompareRuns(folders);
  } catch (const InputError& error) {
    std::cerr << "tdb compare: " << error.what() << "\n";
    return kExitBadInput;
  }
  if (const std::string problem = CompareOutputProblem(out, folders, arguments.force); !problem.empty()) {
    std::cerr << "tdb compare: " << problem << "\n";
    return kExitBadInput;
  }
  CreateFolder(out);
  WriteFileAtomically(out / "compare.json", ComparisonJson(comparison));
  std::cout << ComparisonTable(comparison) << "\ncompare: " << (out / "compare.json").string() << "\n";
  try {
    const report::ReportOutcome outcome = report::BuildCompareReport(comparison, out, arguments.paper);
    std::cout << "report: " << outcome.path.string() << " (" << outcome.plots << " plots)\n";
    for (const std::string& missing : outcome.missing) std::cerr << "tdb compare: " << missing << "\n";
    if (arguments.pdf) std::cout << "report: " << report::PrintReportPdf(outcome.path).string() << "\n";
  } catch (const report::PlotError& e) {
    std::cerr << "tdb compare: report.html not written: " << e.what() << "\n";
    return kExitInternal;
  } catch (const report::PdfError& e) {
    std::cerr << "tdb compare: report.pdf not written: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

int Bench(const std::string& path, int repeat, double duration) {
  const Study study = BenchStudy(DropBenchStudy(path), duration);
  const bool rigid = study.parameters.model.rotor.configuration == RotorConfiguration::kRigidRotor;
  const Study single = rigid ? SinglePlaneOf(study) : study;
  std::vector<BenchRun> runs, single_runs;
  for (int i = 0; i < repeat; ++i) {
    runs.push_back(RunBenchOnce(study));
    std::cerr << "tdb bench: run " << i + 1 << "/" << repeat << ": " << runs.back().wall_time_s << " s"
              << (runs.back().ok ? "" : " (failed: " + runs.back().message + ")") << "\n";
    if (!rigid) continue;
    single_runs.push_back(RunBenchOnce(single));
    std::cerr << "tdb bench: run " << i + 1 << "/" << repeat << " as the single-plane model: "
              << single_runs.back().wall_time_s << " s" << (single_runs.back().ok ? "" : " (failed)") << "\n";
  }
  std::cout << BenchTable(study, runs);
  if (rigid) std::cout << "\n" << BenchTable(single, single_runs) << "\n" << RigidRotorBenchRatio(runs, single_runs);
  for (const BenchRun& run : runs)
    if (!run.ok) return kExitRunFailed;
  return kExitOk;
}

// the sweep on 1 thread and on `threads`, alternately, `repeat` times each
int BenchWaterfall(const std::string& path, int repeat, int threads, const double* duration) {
  Study study = WaterfallBenchStudy(path);
  if (duration) study = BenchStudy(study, *duration);
  std::vector<WaterfallBenchRun> serial, parallel;
  for (int i = 0; i < repeat; ++i) {
    for (const int n : {1, threads}) {
      const WaterfallBenchRun run = RunWaterfallBenchOnce(study, n);
      std::cerr << "tdb bench --waterfall: run " << i + 1 << "/" << repeat << " on " << n << " thread"
                << (n == 1 ? "" : "s") << ": " << run.wall_time_s << " s" << (run.ok ? "" : " (failed)") << "\n";
      (n == 1 ? serial : parallel).push_back(run);
    }
  }
  std::cout << WaterfallBenchTable(study, serial, parallel);
  for (const auto* runs : {&serial, &parallel})
    for (const WaterfallBenchRun& run : *runs)
      if (!run.ok) return kExitRunFailed;
  return kExitOk;
}

// the run-down and the embedded 1 s drop, alternately, `repeat` times each
int BenchRundown(const std::string& path, int repeat) {
  const Study rundown_study = RundownBenchStudy(path);
  const Study drop_study = DropBenchStudy("");
  std::vector<BenchRun> rundowns, drops;
  for (int i = 0; i < repeat; ++i) {
    drops.push_back(RunBenchOnce(drop_study));
    rundowns.push_back(RunBenchOnce(rundown_study));
    const BenchRun& run = rundowns.back();
    std::cerr << "tdb bench --rundown: run " << i + 1 << "/" << repeat << ": " << run.wall_time_s << " s for "
              << run.simulated_time_s << " s simulated (" << run.end << "); the drop " << drops.back().wall_time_s
              << " s\n";
  }
  std::cout << RundownBenchTable(rundown_study, rundowns, drop_study, drops);
  for (const auto* runs : {&rundowns, &drops})
    for (const BenchRun& run : *runs)
      if (!run.ok) return kExitRunFailed;
  return kExitOk;
}

int BenchOptimize(const std::string& path, int repeat, int threads) {
  const Study study = OptimizeBenchStudy(path);
  std::vector<OptimizeBenchRun> runs;
  for (int i = 0; i < repeat; ++i) {
    runs.push_back(RunOptimizeBenchOnce(study, threads));
    std::cerr << "tdb bench --optimize: run " << i + 1 << "/" << repeat << ": " << runs.back().wall_time_s << " s, "
              << runs.back().evaluations << " evaluations (" << runs.back().status << ")\n";
  }
  std::cout << OptimizeBenchTable(study, runs, threads);
  for (const OptimizeBenchRun& run : runs)
    if (!run.ok) return kExitRunFailed;
  return kExitOk;
}

int BenchGradient(const std::string& path, GradientBenchSettings settings) {
  std::cout << GradientBench(GradientBenchStudy(path), settings);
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

// --paper a4|letter: the page of report.pdf and of report.html in print
CLI::Option* AddPaperOption(CLI::App* command, report::Paper* paper) {
  return command
      ->add_option_function<std::string>(
          "--paper", [paper](const std::string& name) { *paper = name == "letter" ? report::Paper::kLetter : report::Paper::kA4; },
          "the paper of report.pdf (and of report.html when printed): a4 (the default) or letter")
      ->transform(CLI::IsMember({"a4", "letter"}, CLI::ignore_case))
      ->type_name("a4|letter");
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
      "Exit codes: 0 success; 2 bad input (study, data file, command line, an -o that is not a folder or holds "
      "another study); 3 the run failed (what was computed is written); 4 results could not be written (the "
      "files written before are kept); 5 the folder is being written by another tdb run (nothing written); "
      "6 the run ended but a verdict trips --fail-on; 130 (143) a single drop interrupted by SIGINT (SIGTERM), what was computed is written; 1 internal "
      "error.\nRun `tdb COMMAND --help` for the options of a command.");

  const std::string set_help =
      "override a study key, validated like the file, e.g. --set tdb.radial_clearance=\"0.3 mm\" (repeatable)";

  RunArguments run_arguments;
  const unsigned cores = std::thread::hardware_concurrency();
  run_arguments.threads = cores > 0 ? static_cast<int>(cores) : 1;
  CLI::App* run = app.add_subcommand(
      "run",
      "Run a study and write study.yaml, summary.json and timeseries.csv to its folder (a sweep: summary.json and "
      "cases/NNN/ per case; rerun with the same -o to resume an interrupted sweep).");
  run->add_option("STUDY", run_arguments.study,
                  "study file (YAML); without it, the embedded default study (the design optimization of "
                  "studies/default_design.yaml)");
  run->add_option("-o,--output", run_arguments.output,
                  "folder for the results (default: runs/<study name>/); refused while another tdb run writes it, "
                  "and when it holds another study's results (unless --force)");
  run->add_flag("--force", run_arguments.force,
                "write into the -o folder even when it holds the results of another study");
  run->add_option("--set", run_arguments.overrides, set_help)->type_name("KEY=VALUE")->allow_extra_args(false);
  run->add_option("--threads", run_arguments.threads,
                  "worker threads for the cases of a sweep (default: all cores; a single drop uses one)")
      ->check(AtLeastOne())
      ->type_name("N");
  run->add_flag("-q,--quiet", run_arguments.quiet, "print nothing but errors");
  run->add_flag("--no-report", run_arguments.no_report, "do not build report.html");
  run->add_flag("--pdf", run_arguments.pdf, "also print the report to report.pdf (needs headless Chromium)")
      ->excludes("--no-report");
  run->add_option("--fail-on", run_arguments.fail_on,
                  "exit with code 6 when a verdict is fail (fail), or anything but pass (review: also review and "
                  "not_judged)")
      ->check(CLI::IsMember({"fail", "review"}))
      ->type_name("fail|review");
  AddPaperOption(run, &run_arguments.paper)->excludes("--no-report");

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
  bool report_pdf = false;
  report->add_flag("--pdf", report_pdf, "also print it to report.pdf (needs headless Chromium)");
  report::Paper report_paper = report::Paper::kA4;
  AddPaperOption(report, &report_paper);

  CompareArguments compare_arguments;
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare finished runs side by side: the inputs that differ, every metric with its difference "
                 "against the first run, every verdict, and the drops overlaid; prints a table and writes "
                 "OUT/report.html and OUT/compare.json. One optimize run alone: its baseline against its optimum.");
  compare->add_option("DIR", compare_arguments.folders,
                      "run folders (simulate or optimize runs; of an optimize run among others its optimum is "
                      "compared)")
      ->required();
  compare->add_option("-o,--output", compare_arguments.output, "folder for report.html and compare.json")
      ->capture_default_str();
  compare->add_flag("--force", compare_arguments.force,
                    "write into the -o folder even when it holds a run or the comparison of other runs");
  compare->add_flag("--pdf", compare_arguments.pdf, "also print the report to report.pdf (needs headless Chromium)");
  AddPaperOption(compare, &compare_arguments.paper);

  std::string keys_pattern;
  CLI::App* keys = app.add_subcommand(
      "keys", "List every model key (unit, default, allowed values, usual span, meaning and source).");
  keys->add_option("PATTERN", keys_pattern, "only the keys whose name contains it, e.g. support or tdb.balls");
  CLI::App* metrics = app.add_subcommand(
      "metrics", "List every metric of a drop (unit, meaning): the names of summary.json, objectives and constraints.");

  std::string bench_study;
  int bench_repeat = 5;
  double bench_duration = 1.0;
  bool bench_waterfall = false;
  bool bench_optimize = false;
  bool bench_rundown = false;
  int bench_threads = 2;
  CLI::App* bench = app.add_subcommand(
      "bench", "Run the performance benchmark (the paper's 3000 r/min drop; with --waterfall the paper's "
               "waterfall sweep on 1 and 2 threads; with --optimize the default design optimization; with --rundown "
               "a whole drop to its end beside the 1 s drop) and print medians.");
  bench->add_option("--study", bench_study,
                    "study file to time instead of the embedded one (with --waterfall: a sweep study, with "
                    "--optimize: an optimize study)")
      ->type_name("FILE");
  CLI::Option* bench_optimize_flag = bench->add_flag(
      "--optimize", bench_optimize,
      "time the default design optimization (the embedded default study) as `tdb run` runs it into a fresh "
      "folder, on --threads threads: time to converge, evaluations per second");
  CLI::Option* bench_waterfall_flag =
      bench->add_flag("--waterfall", bench_waterfall,
                      "time the sweep studies/paper_waterfall.yaml (embedded), as `tdb run` runs it into a fresh "
                      "folder, on 1 thread and on --threads threads; print both medians and the speed-up")
          ->excludes(bench_optimize_flag);
  CLI::Option* bench_rundown_flag =
      bench->add_flag("--rundown", bench_rundown,
                      "time a whole drop to its end (studies/soft_support_6000rpm_rundown.yaml, embedded, or "
                      "--study FILE) alternately with the 1 s drop: the run-down's wall and simulated time, how it "
                      "ended, and the 1 s drop's wall time per simulated second from the same call")
          ->excludes(bench_optimize_flag)
          ->excludes(bench_waterfall_flag);
  // issue 16 item 5: are gradients worth their cost (central differences at several steps, forward sensitivities)
  bool bench_gradient = false;
  GradientBenchSettings gradient;
  bool gradient_no_jumps = false, gradient_no_error_control = false, gradient_no_differences = false,
       gradient_no_sensitivities = false;
  double gradient_tolerance = 0;
  CLI::Option* bench_gradient_flag =
      bench->add_flag("--gradient", bench_gradient,
                      "at the initial design of the default study (or --study FILE, or --at): the smooth metrics' "
                      "central differences at several steps, and the forward sensitivities' gradient with its cost")
          ->excludes(bench_optimize_flag)
          ->excludes(bench_waterfall_flag)
          ->excludes(bench_rundown_flag);
  // issue 17 item 3: the calibration's sensitivity Jacobian against extrapolated differences, and the fit's cost
  bool bench_jacobian = false, jacobian_no_fits = false;
  JacobianBenchSettings jacobian;
  CLI::Option* bench_jacobian_flag =
      bench->add_flag("--jacobian", bench_jacobian,
                      "at the initial values of a calibrate study (studies/paper_calibration.yaml, or --study FILE): "
                      "the residual Jacobian from the forward sensitivities against Richardson-extrapolated central "
                      "differences (--steps, --tolerance), then the fit's wall time by each calibrate.jacobian method")
          ->excludes(bench_optimize_flag)
          ->excludes(bench_waterfall_flag)
          ->excludes(bench_rundown_flag)
          ->excludes(bench_gradient_flag);
  bench->add_flag("--no-fits", jacobian_no_fits, "with --jacobian: the Jacobian comparison only")
      ->needs(bench_jacobian_flag);
  std::vector<double> bench_steps;
  CLI::Option* bench_steps_option =
      bench->add_option("--steps", bench_steps,
                        "with --gradient: the central-difference steps [scaled box units]; with --jacobian: "
                        "descending steps in fitted coordinates (default 0.02,0.01,0.005,0.0025)")
          ->delimiter(',');
  bench->add_option("--at", gradient.at, "with --gradient: the design in scaled box coordinates, e.g. 0.5,0.5,0.5,0.5")
      ->delimiter(',')
      ->needs(bench_gradient_flag);
  CLI::Option* bench_tolerance_option =
      bench->add_option("--tolerance", gradient_tolerance,
                        "with --gradient: simulation.relative_tolerance; with --jacobian: the comparison's (default "
                        "1e-10)")
          ->check(Positive());
  bench->add_flag("--no-jumps", gradient_no_jumps, "with --gradient: carry the sensitivities across events unchanged")
      ->needs(bench_gradient_flag);
  bench->add_flag("--no-sensitivity-error-control", gradient_no_error_control,
                  "with --gradient: leave the sensitivities out of the local error test")
      ->needs(bench_gradient_flag);
  bool gradient_forward = false;
  bench->add_flag("--forward-quotients", gradient_forward,
                  "with --gradient: forward difference quotients of the right-hand side in the sensitivity equations "
                  "(1 evaluation each instead of 2)")
      ->needs(bench_gradient_flag);
  bench->add_flag("--no-differences", gradient_no_differences, "with --gradient: the sensitivities only")
      ->needs(bench_gradient_flag);
  bench->add_flag("--no-sensitivities", gradient_no_sensitivities, "with --gradient: the central differences only")
      ->needs(bench_gradient_flag);
  bench->add_option("--threads", bench_threads,
                    "with --waterfall: the thread count compared with 1; with --optimize: the threads of the run")
      ->check(AtLeastOne())
      ->capture_default_str();
  bench->add_option("--repeat", bench_repeat,
                    "number of runs (with --waterfall: of each thread count; with --waterfall, --optimize and "
                    "--rundown default 3)")
      ->check(AtLeastOne())
      ->capture_default_str();
  bench->add_option("--duration", bench_duration,
                    "simulated time of each run [s] (with --waterfall: of each case; default: the study's)")
      ->check(Positive())
      ->capture_default_str()
      ->excludes(bench_rundown_flag);

  // CLI11 would say "A subcommand is required" for a misspelt command
  const std::vector<std::string> commands = {"run", "check", "init", "report", "compare", "keys", "metrics", "bench"};
  if (argc > 1 && argv[1][0] != '-' && std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
    std::cerr << "tdb: unknown command '" << argv[1] << "' (commands: run, check, init, report, compare, keys, metrics, bench; see tdb --help)\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // help and version are "errors" with status 0; everything else is a bad command line
    const int status = app.exit(error);
    return status == 0 ? kExitOk : kExitBadInput;
  }

  run_arguments.output_given = run->count("-o") > 0;
  compare_arguments.output_given = compare->count("-o") > 0;
  try {
    if (*run) return Run(run_arguments);
    if (*check) return Check(check_study, check_overrides);
    if (*init) return Init(init_file, init_kind, init_force);
    if (*report) return Report(report_folder, report_pdf, report_paper);
    if (*compare) return Compare(compare_arguments);
    if (*keys) {
      const std::string text = KeysText(keys_pattern);
      if (text.empty()) {
        std::cerr << "tdb keys: no key contains '" << keys_pattern << "'";
        if (const std::string suggestion = SuggestKey(keys_pattern); !suggestion.empty())
          std::cerr << "; did you mean '" << suggestion << "'?";
        std::cerr << "\n";
        return kExitBadInput;
      }
      std::cout << text;
      return kExitOk;
    }
    if (*metrics) {
      std::cout << MetricsText();
      return kExitOk;
    }
    if (*bench && bench_waterfall)
      return BenchWaterfall(bench_study, bench->count("--repeat") > 0 ? bench_repeat : 3, bench_threads,
                            bench->count("--duration") > 0 ? &bench_duration : nullptr);
    if (*bench && (bench_steps_option->count() > 0 || bench_tolerance_option->count() > 0) && !bench_gradient &&
        !bench_jacobian) {
      std::cerr << "tdb bench: --steps and --tolerance go with --gradient or --jacobian\n";
      return kExitBadInput;
    }
    if (*bench && bench_jacobian) {
      if (!bench_steps.empty()) jacobian.steps = bench_steps;
      if (bench_tolerance_option->count() > 0) jacobian.tolerance = gradient_tolerance;
      jacobian.fits = !jacobian_no_fits;
      jacobian.repeat = bench->count("--repeat") > 0 ? bench_repeat : 1;
      jacobian.threads = bench_threads;
      std::cout << JacobianBench(JacobianBenchStudy(bench_study), jacobian);
      return kExitOk;
    }
    if (*bench && bench_gradient) {
      if (!bench_steps.empty()) gradient.steps = bench_steps;
      if (bench->count("--tolerance") > 0) gradient.tolerance = gradient_tolerance;
      if (bench->count("--duration") > 0) gradient.duration = bench_duration;
      gradient.probe.jump_conditions = !gradient_no_jumps;
      gradient.probe.error_control = !gradient_no_error_control;
      gradient.probe.central_differences = !gradient_forward;
      gradient.differences = !gradient_no_differences;
      gradient.sensitivities = !gradient_no_sensitivities;
      gradient.threads = bench_threads;
      return BenchGradient(bench_study, gradient);
    }
    if (*bench && bench_rundown) return BenchRundown(bench_study, bench->count("--repeat") > 0 ? bench_repeat : 3);
    if (*bench && bench_optimize)
      return BenchOptimize(bench_study, bench->count("--repeat") > 0 ? bench_repeat : 3, bench_threads);
    if (*bench) return Bench(bench_study, bench_repeat, bench_duration);
  } catch (const InputError& error) {
    std::cerr << error.what() << "\n";
    return kExitBadInput;
  } catch (const OutputError& error) {
    // a folder or file that cannot be written (permission, disk full, no such place): not bad input
    std::cerr << "tdb: could not write results: " << error.what() << "\n";
    return kExitWriteFailed;
  }
  return kExitInternal;
}

// Sweeps, optimizations, calibrations and benchmarks run thousands of drops in one process, each of which
// allocates its time series (a 1 s drop at 0.1 ms: 45 channels of 80 kB) and frees it at the end. glibc returns
// freed memory at the top of the heap to the kernel beyond 128 kB (and maps blocks of 128 kB or more on their
// own), so the next drop faults every page back in: on the shared Debian 12 machine a tenth of a 1 s drop's
// wall time went to those page faults (`perf record`: exc_page_fault under DropRecorder::AppendRow). Kept in the
// process instead, the memory of one drop serves the next; what a process holds stays that of its largest drops.
void KeepFreedMemoryForTheNextDrop() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);   // blocks below 32 MB (glibc's largest) from the heap, reused
  mallopt(M_TRIM_THRESHOLD, 512 << 20);  // the heap given back only beyond 512 MB free at its top
#endif
}

}  // namespace
}  // namespace tdb::cli

int main(int argc, char** argv) {
  tdb::cli::KeepFreedMemoryForTheNextDrop();
  tdb::cli::RecordCommandLine(argc, argv);
  try {
    return tdb::cli::Main(argc, argv);
  } catch (const std::exception& error) {
    std::cerr << "tdb: internal error: " << error.what() << "\n";
    return tdb::cli::kExitInternal;
  }
}
