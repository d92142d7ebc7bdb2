#include "cli/sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/effective_study.h"
#include "cli/progress_bar.h"
#include "cli/results_writer.h"
#include "cli/study_schema.h"
#include "cli/version.h"
#include "core/simulation.h"
#include "core/whirl_spectrum.h"

namespace tdb::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;  // keeps the order of the contract, so the files read top-down

constexpr char kDropSpeedKey[] = "rotor.drop_speed";
constexpr char kRecordFile[] = "case.json";
// a tolerance > 0 ends the bisection after log2(bracket / tolerance) steps; this only guards against a NaN
constexpr std::size_t kMaxBisectionSteps = 64;

// not applicable (NaN) and non-finite values are null in JSON
Json Number(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

// r/min for the summary's readers, to 1e-6 r/min so that 1500 r/min does not read 1499.9999999999998 (the SI
// values, exact, are in the overrides)
double Rpm(double rad_s) { return std::round(rad_s / kRpm * 1e6) / 1e6; }

std::string RpmText(double rad_s) { return fmt::format("{:.1f}", Rpm(rad_s)); }

std::string ValueText(const std::string& key, double value) {
  const KeySpec* spec = FindKey(key);
  if (!spec) return FormatNumber(value);
  std::string text = FormatValue(*spec, value);
  if (!spec->SiUnit().empty()) text += " " + std::string(spec->SiUnit());
  return text;
}

std::string OverridesText(const Overrides& overrides) {
  std::string text;
  for (const auto& [key, value] : overrides) text += (text.empty() ? "" : ", ") + key + " = " + ValueText(key, value);
  return text;
}

std::optional<std::string> ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return text.str();
}

// ---- running drops on threads

// Runs job(0) .. job(count - 1) on up to `threads` threads (this one included), each index once. The first
// exception stops handing out indices and is rethrown once every thread has finished.
void ForEachInParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    while (!failed) {
      const std::size_t index = next++;
      if (index >= count) return;
      try {
        job(index);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), count);
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < workers; ++i) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

// ---- one drop: its study, its files, its record

struct DropJob {
  std::string drop;  // "case" or "refinement"
  std::size_t index = 0;  // the case index, or the step of the bisection
  Overrides overrides;
  Study study;
  std::string study_yaml;  // the effective study text: the drop's inputs
  fs::path folder;
  std::string relative_folder;  // "cases/003"
};

// what a drop's results depend on: its effective study (the spectrum is kept whole and cut to the sweep's
// spectrum_max_frequency in the summary, so that a faster case added to the grid leaves the others valid)
Json InputsJson(const DropJob& job) { return {{"study_yaml_fnv1a64", Fingerprint(job.study_yaml)}}; }

SimulationResult SimulateDrop(const Study& study) {
  return Simulate(ResolveDerivedDefaults(study.parameters.model), study.parameters.options);
}

// The record of a finished drop, as it reads back from case.json: a fresh drop and a reused one give the same
// JSON, so the sweep summary cannot tell them apart.
Json MakeRecord(const DropJob& job, const SimulationResult& result) {
  Json record = Json::object();
  record["tool"] = {{"version", ToolVersion()}, {"git", GitRevision()}};
  record["drop"] = job.drop;
  record["index"] = job.index;
  record["inputs"] = InputsJson(job);
  Json overrides = Json::object();
  for (const auto& [key, value] : job.overrides) overrides[key] = Number(value);
  record["overrides"] = overrides;
  record["status"] = result.ok() ? "ok" : "failed";
  record["message"] = result.message;
  record["metrics"] = MetricsJson(result.metrics);
  // the drop's column of the waterfall: the full orbit spectrum over the settle window, every line
  const OrbitSpectrum spectrum = FullOrbitSpectrum(result.series, job.study.parameters.options.settle_fraction,
                                                   std::numeric_limits<double>::infinity());
  Json frequency = Json::array();
  Json amplitude = Json::array();
  for (const double f : spectrum.frequency_rad_s) frequency.push_back(Number(f));
  for (const double a : spectrum.amplitude_m) amplitude.push_back(Number(a));
  record["spectrum"] = {{"resolution_rad_s", Number(spectrum.resolution_rad_s)},
                        {"frequency_rad_s", frequency},
                        {"amplitude_m", amplitude}};
  return Json::parse(record.dump());
}

// Before a drop runs: its folder, without a record of an earlier run (the drop is not finished until its new
// record is written) nor the temporary files a killed run left, and its study.yaml.
void PrepareFolder(const DropJob& job) {
  CreateFolder(job.folder);
  std::error_code error;
  fs::remove(job.folder / kRecordFile, error);
  for (const fs::directory_entry& entry : fs::directory_iterator(job.folder, error)) {
    const std::string name = entry.path().filename().string();
    if (!name.empty() && name[0] == '.' && name.find(".tmp-") != std::string::npos) fs::remove(entry.path(), error);
  }
  WriteFileAtomically(job.folder / "study.yaml", job.study_yaml);
}

// After a drop ran: timeseries.csv and summary.json as a simulate run writes them, then the record.
void WriteDropResults(const DropJob& job, const SimulationResult& result, const Json& record) {
  WriteSimulationResults(job.folder, job.study, result);
  WriteFileAtomically(job.folder / kRecordFile, record.dump(2) + "\n");
}

// The record of a finished drop of an earlier run in the drop's folder, when its inputs are this drop's and
// its files are all there.
std::optional<Json> ReusableRecord(const DropJob& job) {
  const std::optional<std::string> text = ReadText(job.folder / kRecordFile);
  if (!text) return std::nullopt;
  Json record;
  try {
    record = Json::parse(*text);
  } catch (const Json::exception&) {
    return std::nullopt;
  }
  if (!record.is_object() || !record.contains("inputs") || record["inputs"] != InputsJson(job))
    return std::nullopt;
  if (!record.contains("status") || !record["status"].is_string() || !record.contains("message") ||
      !record["message"].is_string() || !record.contains("metrics") ||
      !record["metrics"].is_object() || !record.contains("spectrum") || !record["spectrum"].is_object())
    return std::nullopt;
  std::error_code error;
  for (const char* file : {"study.yaml", "summary.json", "timeseries.csv"})
    if (!fs::is_regular_file(job.folder / file, error)) return std::nullopt;
  return record;
}

// a member of a JSON object, or null when it has none (a record may come from a file someone edited)
Json Field(const Json& object, const char* name) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(name);
  return it == object.end() ? Json(nullptr) : *it;
}

bool RecordOk(const Json& record) { return Field(record, "status") == "ok"; }

std::string TextOf(const Json& value) { return value.is_string() ? value.get<std::string>() : ""; }

std::string WhirlStateOf(const Json& record) { return TextOf(Field(Field(record, "metrics"), "whirl_state")); }

// ---- the drop-speed axis

using Line = DropSpeedLine;

double DropSpeedOf(const SweepCase& c) {
  for (const auto& [key, value] : c.overrides)
    if (key == kDropSpeedKey) return value;
  return c.study.parameters.model.rotor.drop_speed;
}

std::vector<Line> LinesAlongDropSpeed(const Study& study, const std::vector<SweepCase>& cases) {
  const std::vector<SweepParameter>& parameters = study.sweep.parameters;
  std::vector<Line> lines;
  const auto drop = std::find_if(parameters.begin(), parameters.end(),
                                 [](const SweepParameter& p) { return p.key == kDropSpeedKey; });
  if (drop == parameters.end()) return lines;
  if (parameters.size() == 1) {
    lines.emplace_back();
    for (const SweepCase& c : cases) lines.back().cases.push_back(c.index);
  } else {
    const std::size_t drop_position = static_cast<std::size_t>(drop - parameters.begin());
    const std::size_t other = 1 - drop_position;
    const std::size_t inner = parameters[1].values.size();
    for (std::size_t v = 0; v < parameters[other].values.size(); ++v) {
      Line line;
      line.fixed = std::make_pair(parameters[other].key, parameters[other].values[v]);
      for (std::size_t d = 0; d < drop->values.size(); ++d)
        line.cases.push_back(drop_position == 0 ? d * inner + v : v * inner + d);
      lines.push_back(std::move(line));
    }
  }
  for (Line& line : lines)
    std::stable_sort(line.cases.begin(), line.cases.end(),
                     [&](std::size_t a, std::size_t b) { return DropSpeedOf(cases[a]) < DropSpeedOf(cases[b]); });
  return lines;
}

// The bisection of one line between a synchronous drop (lo) and a whipping one (hi).
struct Search {
  std::size_t line = 0;
  double lo = 0, hi = 0;  // [rad/s]
  bool active = false;
  std::size_t steps = 0;  // extra drops taken so far
  Json path = Json::array();
  std::string stop_note;  // why it stopped before the tolerance, when it did
};

// An extra drop computed on a thread that the bisection has not reached (yet): kept in memory, written when
// the bisection takes it.
struct ComputedDrop {
  Json record;
  std::optional<SimulationResult> unwritten;
  bool used = false;
};

using DropKey = std::tuple<std::size_t, std::size_t, double>;  // line, step, drop speed

class SweepRunner {
 public:
  SweepRunner(const Study& study, const fs::path& folder, const SweepRunOptions& options)
      : study_(study),
        folder_(folder),
        options_(options),
        spectrum_max_(study.sweep.spectrum_max_frequency),
        cases_(SweepCases(study)) {}

  SweepRunOutcome Run();

 private:
  DropJob CaseJob(const SweepCase& c) const;
  DropJob RefinementJob(const Line& line, std::size_t line_index, std::size_t step, double speed) const;
  void RunCases();
  void Refine(std::vector<Search>* searches);
  void TakeKnownSteps(Search* search);
  Json LineResults(const Line& line, const Search* search) const;
  Json CaseOrderResults() const;
  Json Waterfall(const std::vector<std::size_t>& indices) const;
  Json Figure8(const std::vector<std::size_t>& indices) const;
  std::string StateRuns(const std::vector<std::size_t>& ok) const;

  const Study& study_;
  const fs::path folder_;
  const SweepRunOptions options_;
  const double spectrum_max_;
  const std::vector<SweepCase> cases_;
  std::vector<Line> lines_;
  std::vector<Json> records_;  // per case, in case order
  std::map<DropKey, ComputedDrop> extra_;
  SweepRunOutcome outcome_;
};

DropJob SweepRunner::CaseJob(const SweepCase& c) const {
  DropJob job;
  job.drop = "case";
  job.index = c.index;
  job.overrides = c.overrides;
  job.study = c.study;
  job.study_yaml = EffectiveStudyYaml(c.study);
  job.relative_folder = "cases/" + CaseFolderName(c.index, cases_.size());
  job.folder = folder_ / job.relative_folder;
  return job;
}

DropJob SweepRunner::RefinementJob(const Line& line, std::size_t line_index, std::size_t step, double speed) const {
  DropJob job;
  job.drop = "refinement";
  job.index = step;
  // in the order of the sweep's parameters
  for (const SweepParameter& parameter : study_.sweep.parameters) {
    if (parameter.key == kDropSpeedKey) {
      job.overrides.emplace_back(kDropSpeedKey, speed);
    } else if (line.fixed) {
      job.overrides.push_back(*line.fixed);
    }
  }
  const std::string step_name = CaseFolderName(step, 0);
  const std::string id = lines_.size() > 1 ? CaseFolderName(line_index, lines_.size()) + "/" + step_name : step_name;
  job.relative_folder = "refinement/" + id;
  job.folder = folder_ / job.relative_folder;
  std::string name_id = id;
  std::replace(name_id.begin(), name_id.end(), '/', '_');
  job.study = DropStudy(study_, job.overrides, study_.name + "_refinement_" + name_id,
                        fmt::format("Extra drop {} of the limit-speed bisection of the sweep {}: {}", step_name,
                                    study_.name, OverridesText(job.overrides)));
  job.study_yaml = EffectiveStudyYaml(job.study);
  return job;
}

void SweepRunner::RunCases() {
  std::vector<DropJob> jobs;
  std::vector<std::optional<Json>> records(cases_.size());
  std::vector<std::size_t> to_compute;
  for (const SweepCase& c : cases_) {
    jobs.push_back(CaseJob(c));
    records[c.index] = ReusableRecord(jobs.back());
    if (!records[c.index]) to_compute.push_back(c.index);
  }
  outcome_.cases = cases_.size();
  outcome_.cases_computed = to_compute.size();
  outcome_.cases_reused = cases_.size() - to_compute.size();
  if (options_.progress)
    options_.progress->Start("sweep", "cases", static_cast<int>(cases_.size()),
                             static_cast<int>(outcome_.cases_reused));
  // each thread fills its own slots of `records`
  ForEachInParallel(to_compute.size(), options_.threads, [&](std::size_t k) {
    const DropJob& job = jobs[to_compute[k]];
    PrepareFolder(job);
    const SimulationResult result = SimulateDrop(job.study);
    Json record = MakeRecord(job, result);
    WriteDropResults(job, result, record);
    records[to_compute[k]] = std::move(record);
    if (options_.progress) options_.progress->Advance();
  });
  if (options_.progress) options_.progress->Finish();
  for (std::optional<Json>& record : records) records_.push_back(std::move(*record));
}

// Takes the bisection steps whose drop is known: computed ahead, or finished in an earlier run.
void SweepRunner::TakeKnownSteps(Search* search) {
  const Line& line = lines_[search->line];
  const double tolerance = study_.sweep.limit_speed_tolerance;
  while (search->active) {
    if (!(search->hi - search->lo > tolerance) || search->steps >= kMaxBisectionSteps) {
      search->active = false;
      break;
    }
    const double speed = 0.5 * (search->lo + search->hi);
    const DropJob job = RefinementJob(line, search->line, search->steps, speed);
    Json record;
    const auto known = extra_.find({search->line, search->steps, speed});
    if (known != extra_.end()) {
      ComputedDrop& drop = known->second;
      if (drop.unwritten) {
        PrepareFolder(job);
        WriteDropResults(job, *drop.unwritten, drop.record);
        drop.unwritten.reset();
      }
      drop.used = true;
      record = drop.record;
      ++outcome_.extra_computed;
      if (options_.progress) options_.progress->Advance();
    } else if (std::optional<Json> reused = ReusableRecord(job)) {
      record = std::move(*reused);
      ++outcome_.extra_reused;
      if (options_.progress) options_.progress->Advance(/*reused=*/true);
    } else {
      break;  // to be computed
    }
    ++outcome_.extra_drops;
    ++search->steps;
    const std::string state = WhirlStateOf(record);
    search->path.push_back({{"step", job.index},
                            {"folder", job.relative_folder},
                            {"drop_speed_rpm", Number(Rpm(speed))},
                            {"whirl_state", state},
                            {"status", Field(record, "status")},
                            {"message", Field(record, "message")}});
    if (!RecordOk(record)) {
      ++outcome_.extra_failed;
      search->stop_note = fmt::format(
          "the extra drop at {} r/min failed ({}): the limit speed is the middle of the bracket found before it",
          RpmText(speed), TextOf(Field(record, "message")));
      search->active = false;
    } else if (state == WhirlStateName(WhirlState::kSynchronousWhirl)) {
      search->lo = speed;
    } else if (state == WhirlStateName(WhirlState::kSubsynchronousWhip)) {
      search->hi = speed;
    } else {
      search->stop_note = fmt::format(
          "the extra drop at {} r/min settled into {}, neither synchronous whirl nor sub-synchronous whip: the "
          "limit speed is the middle of the bracket found before it",
          RpmText(speed), state);
      search->active = false;
    }
  }
}

// Bisection of every line at once. Each round computes the next midpoint of every line that needs one, and
// fills the idle threads with the midpoints the following steps may need (breadth first): the path of each
// bisection, and so every result, is the same on any number of threads; only the time changes.
void SweepRunner::Refine(std::vector<Search>* searches) {
  const double tolerance = study_.sweep.limit_speed_tolerance;
  int expected = 0;
  for (const Search& search : *searches)
    if (search.hi - search.lo > tolerance)
      expected += static_cast<int>(std::ceil(std::log2((search.hi - search.lo) / tolerance)));
  if (expected == 0) return;
  if (options_.progress) options_.progress->Start("limit speed", "drops", expected);
  for (Search& search : *searches) TakeKnownSteps(&search);

  struct Task {
    std::size_t line, step;
    double speed;
    bool certain;  // the next step of its line: written at once
  };
  const std::size_t slots = static_cast<std::size_t>(std::max(options_.threads, 1));
  for (;;) {
    std::vector<Task> tasks;
    struct Node {
      double lo, hi;
      std::size_t step;
    };
    std::vector<std::vector<Node>> frontier;  // per active line: the nodes below its next midpoint, breadth first
    for (const Search& search : *searches) {
      if (!search.active) continue;
      const double speed = 0.5 * (search.lo + search.hi);
      tasks.push_back({search.line, search.steps, speed, true});
      std::vector<Node> below;
      if (speed - search.lo > tolerance) {
        below.push_back({search.lo, speed, search.steps + 1});
        below.push_back({speed, search.hi, search.steps + 1});
      }
      frontier.push_back(std::move(below));
    }
    if (tasks.empty()) break;
    // speculative drops on the idle threads, one line after the other
    std::vector<std::size_t> next(frontier.size(), 0);
    for (bool more = true; more && tasks.size() < slots;) {
      more = false;
      for (std::size_t f = 0; f < frontier.size() && tasks.size() < slots; ++f) {
        std::vector<Node>& nodes = frontier[f];
        if (next[f] >= nodes.size()) continue;
        more = true;
        const Node node = nodes[next[f]++];
        const double speed = 0.5 * (node.lo + node.hi);
        if (speed - node.lo > tolerance && node.step + 1 < kMaxBisectionSteps) {
          nodes.push_back({node.lo, speed, node.step + 1});
          nodes.push_back({speed, node.hi, node.step + 1});
        }
        const std::size_t line = tasks[f].line;
        if (extra_.count({line, node.step, speed})) continue;
        if (ReusableRecord(RefinementJob(lines_[line], line, node.step, speed))) continue;
        tasks.push_back({line, node.step, speed, false});
      }
    }

    std::vector<ComputedDrop> computed(tasks.size());
    ForEachInParallel(tasks.size(), options_.threads, [&](std::size_t k) {
      const Task& task = tasks[k];
      const DropJob job = RefinementJob(lines_[task.line], task.line, task.step, task.speed);
      if (task.certain) PrepareFolder(job);
      SimulationResult result = SimulateDrop(job.study);
      computed[k].record = MakeRecord(job, result);
      if (task.certain) {
        WriteDropResults(job, result, computed[k].record);
      } else {
        computed[k].unwritten = std::move(result);
      }
    });
    for (std::size_t k = 0; k < tasks.size(); ++k)
      extra_.emplace(DropKey{tasks[k].line, tasks[k].step, tasks[k].speed}, std::move(computed[k]));
    for (Search& search : *searches) TakeKnownSteps(&search);
  }
  for (const auto& [key, drop] : extra_)
    if (!drop.used) ++outcome_.extra_unused;
  if (options_.progress) options_.progress->Finish();
}

Json SweepRunner::Waterfall(const std::vector<std::size_t>& indices) const {
  Json waterfall = Json::array();
  for (const std::size_t i : indices) {
    // the lines up to spectrum_max_frequency, and the strongest of them (as FullOrbitSpectrum picks it)
    const Json spectrum = Field(records_[i], "spectrum");
    const Json all_frequencies = Field(spectrum, "frequency_rad_s");
    const Json all_amplitudes = Field(spectrum, "amplitude_m");
    Json frequency = Json::array(), amplitude = Json::array(), dominant = nullptr;
    double strongest = -1;
    if (all_frequencies.is_array() && all_amplitudes.is_array() && all_frequencies.size() == all_amplitudes.size()) {
      for (std::size_t k = 0; k < all_frequencies.size(); ++k) {
        if (!all_frequencies[k].is_number() || !all_amplitudes[k].is_number()) continue;
        const double f = all_frequencies[k].get<double>();
        const double a = all_amplitudes[k].get<double>();
        if (std::abs(f) > spectrum_max_) continue;
        frequency.push_back(all_frequencies[k]);
        amplitude.push_back(all_amplitudes[k]);
        if (a > strongest) strongest = a, dominant = all_frequencies[k];
      }
    }
    waterfall.push_back({{"index", i},
                         {"drop_speed_rpm", Number(Rpm(DropSpeedOf(cases_[i])))},
                         {"frequency_rad_s", frequency},
                         {"amplitude_m", amplitude},
                         {"dominant_rad_s", dominant}});
  }
  return waterfall;
}

Json SweepRunner::Figure8(const std::vector<std::size_t>& indices) const {
  Json index = Json::array(), speed = Json::array(), force = Json::array(), heating = Json::array(),
       whirl = Json::array(), state = Json::array();
  for (const std::size_t i : indices) {
    const Json metrics = Field(records_[i], "metrics");
    index.push_back(i);
    speed.push_back(Number(Rpm(DropSpeedOf(cases_[i]))));
    force.push_back(Field(metrics, "peak_radial_force_N"));
    heating.push_back(Field(metrics, "inner_ring_heating_rate_K_per_s"));
    whirl.push_back(Field(metrics, "whirl_speed_rad_s"));
    state.push_back(Field(metrics, "whirl_state"));
  }
  return {{"index", index},
          {"drop_speed_rpm", speed},
          {"peak_radial_force_N", force},
          {"inner_ring_heating_rate_K_per_s", heating},
          {"whirl_speed_rad_s", whirl},
          {"whirl_state", state}};
}

// "synchronous_whirl at 1000..3500 r/min, subsynchronous_whip at 4000..8000 r/min"
std::string SweepRunner::StateRuns(const std::vector<std::size_t>& ok) const {
  std::vector<std::string> runs;
  for (std::size_t a = 0; a < ok.size();) {
    std::size_t b = a;
    while (b + 1 < ok.size() && WhirlStateOf(records_[ok[b + 1]]) == WhirlStateOf(records_[ok[a]])) ++b;
    const std::string from = RpmText(DropSpeedOf(cases_[ok[a]]));
    const std::string to = RpmText(DropSpeedOf(cases_[ok[b]]));
    runs.push_back(fmt::format("{} at {} r/min", WhirlStateOf(records_[ok[a]]), a == b ? from : from + ".." + to));
    a = b + 1;
  }
  std::string text;
  for (const std::string& run : runs) text += (text.empty() ? "" : ", ") + run;
  return text;
}

// limit speed, waterfall and Figure 8 along one line
Json SweepRunner::LineResults(const Line& line, const Search* search) const {
  std::vector<std::size_t> ok, failed;
  for (const std::size_t i : line.cases) (RecordOk(records_[i]) ? ok : failed).push_back(i);
  int changes = 0;
  for (std::size_t k = 0; k + 1 < ok.size(); ++k)
    if (WhirlStateOf(records_[ok[k]]) != WhirlStateOf(records_[ok[k + 1]])) ++changes;

  Json results = Json::object();
  if (line.fixed) {
    results["key"] = line.fixed->first;
    results["value"] = Number(line.fixed->second);
  }
  std::string note;
  if (search) {
    const double tolerance = study_.sweep.limit_speed_tolerance;
    results["limit_speed_rpm"] = Number(Rpm(0.5 * (search->lo + search->hi)));
    results["limit_speed_bracket_rpm"] = {Number(Rpm(search->lo)), Number(Rpm(search->hi))};
    note = search->stop_note.empty()
               ? fmt::format("synchronous_whirl below, subsynchronous_whip above; {} extra drops narrowed the bracket "
                             "to {}..{} r/min (tolerance {} r/min)",
                             search->steps, RpmText(search->lo), RpmText(search->hi), RpmText(tolerance))
               : search->stop_note;
  } else {
    results["limit_speed_rpm"] = nullptr;
    results["limit_speed_bracket_rpm"] = nullptr;
    note = ok.size() < 2 ? "fewer than two drops ran to their end: no pair of drops to compare"
                         : "no adjacent pair of drops goes from synchronous_whirl to subsynchronous_whip along "
                           "increasing drop speed; the states: " +
                               StateRuns(ok);
  }
  if (!failed.empty()) {
    std::string list;
    for (const std::size_t i : failed) list += (list.empty() ? "" : ", ") + CaseFolderName(i, cases_.size());
    note += fmt::format(" (failed cases left out: {})", list);
  }
  results["limit_speed_note"] = note;
  results["whirl_state_changes"] = changes;
  results["limit_speed_refinement"] = search ? search->path : Json::array();
  results["waterfall"] = Waterfall(ok);
  results["figure8"] = Figure8(ok);
  return results;
}

// without the drop speed among the sweep's keys: no limit speed; waterfall and trends in case order
Json SweepRunner::CaseOrderResults() const {
  std::vector<std::size_t> ok;
  for (const SweepCase& c : cases_)
    if (RecordOk(records_[c.index])) ok.push_back(c.index);
  Json results = Json::object();
  results["limit_speed_rpm"] = nullptr;
  results["limit_speed_bracket_rpm"] = nullptr;
  results["limit_speed_note"] =
      "rotor.drop_speed is not a key of this sweep: the limit speed is found along the drop speed";
  results["whirl_state_changes"] = nullptr;
  results["limit_speed_refinement"] = Json::array();
  results["waterfall"] = Waterfall(ok);
  results["figure8"] = Figure8(ok);
  return results;
}

SweepRunOutcome SweepRunner::Run() {
  CreateFolder(folder_ / "cases");
  RunCases();

  // the first step from synchronous whirl to whip along each line, then the bisection between its drops
  lines_ = LinesAlongDropSpeed(study_, cases_);
  std::vector<Search> searches;
  std::vector<int> search_of_line(lines_.size(), -1);
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    std::vector<std::size_t> ok;
    for (const std::size_t i : lines_[l].cases)
      if (RecordOk(records_[i])) ok.push_back(i);
    for (std::size_t k = 0; k + 1 < ok.size(); ++k) {
      if (WhirlStateOf(records_[ok[k]]) == WhirlStateName(WhirlState::kSynchronousWhirl) &&
          WhirlStateOf(records_[ok[k + 1]]) == WhirlStateName(WhirlState::kSubsynchronousWhip)) {
        Search search;
        search.line = l;
        search.lo = DropSpeedOf(cases_[ok[k]]);
        search.hi = DropSpeedOf(cases_[ok[k + 1]]);
        search.active = true;
        search_of_line[l] = static_cast<int>(searches.size());
        searches.push_back(std::move(search));
        break;
      }
    }
  }
  Refine(&searches);

  // the summary, from the records alone
  std::vector<std::size_t> failed;
  for (const SweepCase& c : cases_)
    if (!RecordOk(records_[c.index])) failed.push_back(c.index);
  outcome_.cases_failed = failed.size();
  std::string message;
  if (!failed.empty()) {
    std::string list;
    for (const std::size_t i : failed) list += (list.empty() ? "" : ", ") + CaseFolderName(i, cases_.size());
    message = fmt::format("{} of {} cases failed ({}); case {}: {}", failed.size(), cases_.size(), list,
                          CaseFolderName(failed.front(), cases_.size()),
                          TextOf(Field(records_[failed.front()], "message")));
  }
  if (outcome_.extra_failed > 0)
    message += fmt::format("{}{} extra drop{} of the limit-speed bisection failed", message.empty() ? "" : "; ",
                           outcome_.extra_failed, outcome_.extra_failed == 1 ? "" : "s");
  outcome_.ok = failed.empty() && outcome_.extra_failed == 0;
  outcome_.message = message;
  Json summary = Json::object();
  AddSummaryHeader(summary, study_, outcome_.ok, message);

  Json cases = Json::array();
  for (const SweepCase& c : cases_) {
    const Json& record = records_[c.index];
    Json overrides = Json::object();
    for (const auto& [key, value] : c.overrides) overrides[key] = Number(value);
    cases.push_back({{"index", c.index},
                     {"folder", "cases/" + CaseFolderName(c.index, cases_.size())},
                     {"overrides", overrides},
                     {"status", Field(record, "status")},
                     {"message", Field(record, "message")},
                     {"metrics", Field(record, "metrics")}});
  }
  summary["cases"] = cases;

  Json sweep = Json::object();
  Json parameters = Json::array();
  for (const SweepParameter& parameter : study_.sweep.parameters) {
    Json values = Json::array();
    for (const double value : parameter.values) values.push_back(Number(value));
    parameters.push_back({{"key", parameter.key}, {"values", values}});
  }
  sweep["parameters"] = parameters;
  sweep["limit_speed_tolerance_rpm"] = Number(Rpm(study_.sweep.limit_speed_tolerance));
  sweep["spectrum_max_frequency_rad_s"] = Number(spectrum_max_);
  auto search_for = [&](std::size_t l) -> const Search* {
    return search_of_line[l] < 0 ? nullptr : &searches[static_cast<std::size_t>(search_of_line[l])];
  };
  if (lines_.empty()) {
    sweep.update(CaseOrderResults());
  } else if (lines_.size() == 1 && !lines_.front().fixed) {
    sweep.update(LineResults(lines_.front(), search_for(0)));
  } else {
    Json lines = Json::array();
    for (std::size_t l = 0; l < lines_.size(); ++l) lines.push_back(LineResults(lines_[l], search_for(l)));
    sweep["lines"] = lines;
  }
  summary["sweep"] = sweep;
  outcome_.summary_json = summary.dump(2) + "\n";
  WriteFileAtomically(folder_ / "summary.json", outcome_.summary_json);

  // for the terminal
  std::string brief = fmt::format("sweep {}: {} cases ({} computed, {} reused), {} failed\n", study_.name,
                                  outcome_.cases, outcome_.cases_computed, outcome_.cases_reused,
                                  outcome_.cases_failed);
  auto limit_line = [&](const Json& results, const std::string& where) {
    std::string line = "limit speed" + where + ": ";
    if (results["limit_speed_rpm"].is_null()) return line + "none: " + results["limit_speed_note"].get<std::string>() + "\n";
    line += fmt::format("{:.1f} r/min (bracket {:.1f}..{:.1f} r/min", results["limit_speed_rpm"].get<double>(),
                        results["limit_speed_bracket_rpm"][0].get<double>(),
                        results["limit_speed_bracket_rpm"][1].get<double>());
    return line + fmt::format(", {} extra drops)\n", results["limit_speed_refinement"].size());
  };
  if (sweep.contains("lines")) {
    for (const Json& line : sweep["lines"])
      brief += limit_line(line, fmt::format(" at {} = {}", line["key"].get<std::string>(),
                                            ValueText(line["key"].get<std::string>(), line["value"].get<double>())));
  } else {
    brief += limit_line(sweep, "");
  }
  if (outcome_.extra_drops > 0 || outcome_.extra_unused > 0) {
    brief += fmt::format("extra drops: {} ({} computed, {} reused)", outcome_.extra_drops, outcome_.extra_computed,
                         outcome_.extra_reused);
    if (outcome_.extra_unused > 0)
      brief += fmt::format("; {} more computed ahead on idle threads and not needed", outcome_.extra_unused);
    brief += "\n";
  }
  outcome_.brief = brief;
  return outcome_;
}

}  // namespace

std::vector<DropSpeedLine> DropSpeedLines(const Study& sweep, const std::vector<SweepCase>& cases) {
  return LinesAlongDropSpeed(sweep, cases);
}

std::string CaseFolderName(std::size_t index, std::size_t count) {
  std::size_t digits = 3;
  for (std::size_t largest = count > 0 ? count - 1 : 0; largest >= 1000; largest /= 10) ++digits;
  return fmt::format("{:0{}}", index, digits);
}

std::string Fingerprint(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return fmt::format("{:016x}", hash);
}

Study DropStudy(const Study& sweep, const Overrides& overrides, const std::string& name,
                const std::string& description) {
  Study study;
  study.name = name;
  study.kind = StudyKind::kSimulate;
  study.description = description;
  study.parameters = sweep.parameters;
  for (const auto& [key, value] : overrides) {
    const KeySpec* spec = FindKey(key);
    if (!spec) throw std::logic_error("sweep key '" + key + "' is not a model key");
    spec->set(study.parameters, value);
  }
  return study;
}

std::vector<SweepCase> SweepCases(const Study& sweep) {
  const std::vector<SweepParameter>& parameters = sweep.sweep.parameters;
  std::vector<SweepCase> cases;
  if (parameters.empty()) return cases;
  const std::size_t count = sweep.sweep.CaseCount();
  const std::size_t inner = parameters.size() > 1 ? parameters[1].values.size() : 1;
  for (std::size_t index = 0; index < count; ++index) {
    SweepCase c;
    c.index = index;
    c.overrides.emplace_back(parameters[0].key, parameters[0].values[index / inner]);
    if (parameters.size() > 1) c.overrides.emplace_back(parameters[1].key, parameters[1].values[index % inner]);
    const std::string number = CaseFolderName(index, count);
    c.study = DropStudy(sweep, c.overrides, sweep.name + "_case_" + number,
                        fmt::format("Case {} of {} of the sweep {}: {}", number, count, sweep.name,
                                    OverridesText(c.overrides)));
    cases.push_back(std::move(c));
  }
  return cases;
}

SweepRunOutcome RunSweep(const Study& study, const fs::path& folder, const SweepRunOptions& options) {
  SweepRunner runner(study, folder, options);
  return runner.Run();
}

}  // namespace tdb::cli
