#include "cli/compare_run.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>

#include <fmt/format.h>

#include "cli/input_error.h"
#include "cli/json_codec.h"
#include "cli/version.h"
#include "core/metrics.h"

namespace tdb::cli {
namespace {

namespace fs = std::filesystem;

// A folder as the user gave it, without a trailing separator: the drops' column headings.
std::string Shown(const fs::path& folder) {
  std::string text = folder.generic_string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text;
}

std::optional<std::string> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// summary.json of a finished run, or the InputError that says why the folder holds none.
Json ReadSummary(const fs::path& folder) {
  std::error_code error;
  if (!fs::exists(folder, error)) throw InputError(Shown(folder) + ": cannot open: No such file or directory");
  if (!fs::is_directory(folder, error))
    throw InputError(Shown(folder) + ": not a run folder (it is a file); give the folder tdb run wrote");
  const fs::path path = folder / "summary.json";
  const std::optional<std::string> text = ReadFile(path);
  if (!text)
    throw InputError(Shown(path) + ": cannot open: no finished run in " + Shown(folder) +
                     " (tdb run writes summary.json when the run ends; a run still going or killed has none)");
  Json summary = Json::parse(*text, nullptr, false);
  if (summary.is_discarded() || !summary.is_object())
    throw InputError(Shown(path) + ": not a summary.json of tdb run (not a JSON object)");
  return summary;
}

std::string Text(const Json& object, const char* name) {
  const Json value = Field(object, name);
  return value.is_string() ? value.get<std::string>() : std::string();
}

// A run's "verdicts" array (cli/json_codec.h VerdictsJson) read back.
std::vector<study::Verdict> VerdictsFromJson(const Json& list) {
  std::vector<study::Verdict> verdicts;
  if (!list.is_array()) return verdicts;
  for (const Json& item : list) {
    study::Verdict v;
    v.name = Text(item, "name");
    v.title = Text(item, "title");
    v.state = study::VerdictStateFromName(Text(item, "state")).value_or(study::VerdictState::kNotJudged);
    v.value = NumberFromJson(Field(item, "value"));
    v.limit = NumberFromJson(Field(item, "limit"));
    v.unit = Text(item, "unit");
    v.margin = NumberFromJson(Field(item, "margin"));
    v.value_text = Text(item, "value_text");
    v.limit_text = Text(item, "limit_text");
    v.reason = Text(item, "reason");
    if (!v.name.empty()) verdicts.push_back(std::move(v));
  }
  return verdicts;
}

// study.yaml of the run, which every finished run has.
Study LoadRunStudy(const fs::path& folder) {
  const fs::path path = folder / "study.yaml";
  std::error_code error;
  if (!fs::exists(path, error))
    throw InputError(Shown(path) + ": cannot open: the run's effective study is missing (tdb run writes it first)");
  return LoadStudyFile(path.string());
}

std::string TimeSeriesPath(const fs::path& file) {
  std::error_code error;
  return fs::exists(file, error) ? file.string() : std::string();
}

std::string StatusNote(const std::string& status) { return status == "ok" ? "" : ", status " + status; }

study::ComparedDrop SimulateDrop(const fs::path& folder, const Study& study, const Json& summary) {
  study::ComparedDrop drop;
  drop.label = Shown(folder);
  drop.source = fmt::format("simulate run {} (study {}{})", Shown(folder), study.name, StatusNote(Text(summary, "status")));
  drop.parameters = study.parameters;
  const std::optional<DropMetrics> metrics = MetricsFromJson(Field(summary, "metrics"));
  if (!metrics)
    throw InputError(Shown(folder / "summary.json") +
                     ": metrics: not readable as this tdb writes them (an earlier tdb wrote the folder? run it again)");
  drop.metrics = optim::DesignMetrics(*metrics);
  drop.verdicts = VerdictsFromJson(Field(summary, "verdicts"));
  drop.verdict = Text(summary, "verdict");
  drop.timeseries = TimeSeriesPath(folder / "timeseries.csv");
  return drop;
}

// The design of an optimization's point ("baseline" or "optimum") in one scenario: the study's model with the
// design variables and then the scenario's overrides, as the optimization simulated it (optim::DesignProblem::ModelAt).
study::ComparedDrop OptimizeDrop(const fs::path& folder, const Study& study, const Json& summary,
                                 const std::string& point_name, const OptimizeScenarioDef& scenario) {
  const Json point = Field(Field(summary, "optimize"), point_name.c_str());
  const Json x = Field(point, "x");
  Overrides overrides;
  for (const OptimizeVariableDef& v : study.optimize.variables) {
    const double value = NumberFromJson(Field(x, v.key.c_str()));
    if (!std::isfinite(value))
      throw InputError(fmt::format("{}: optimize.{}.x: no value of design variable {} (the optimization has no {}; "
                                   "status {}: {})",
                                   Shown(folder / "summary.json"), point_name, v.key, point_name,
                                   Text(summary, "status"), Text(summary, "message")));
    overrides.emplace_back(v.key, value);
  }
  for (const auto& set : scenario.set) overrides.push_back(set);
  study::ComparedDrop drop;
  drop.parameters = WithOverrides(study.parameters, overrides);
  const Json outcome = Field(Field(point, "scenarios"), scenario.name.c_str());
  const Json metrics = Field(outcome, "metrics");
  if (metrics.is_object())
    for (const auto& [name, value] : metrics.items()) drop.metrics.emplace_back(name, NumberFromJson(value));
  drop.verdicts = VerdictsFromJson(Field(outcome, "verdicts"));
  drop.verdict = drop.verdicts.empty() ? "" : study::VerdictStateName(study::WorstState(drop.verdicts));
  drop.timeseries = TimeSeriesPath(folder / "scenarios" / scenario.name / (point_name + "_timeseries.csv"));
  drop.source = fmt::format("the {} of optimize run {} (study {}{}), scenario {}", point_name, Shown(folder),
                            study.name, StatusNote(Text(summary, "status")), scenario.name);
  return drop;
}

struct LoadedRun {
  fs::path folder;
  Study study;
  Json summary;
};

LoadedRun LoadRun(const fs::path& folder) {
  LoadedRun run{folder, {}, ReadSummary(folder)};
  const std::string kind = Text(run.summary, "kind");
  if (kind == "sweep")
    throw InputError(fmt::format("{}: a sweep run: tdb compare compares drops (simulate runs) and designs (optimize "
                                 "runs); a sweep's cases are simulate runs: compare them, e.g. tdb compare {}/cases/000 "
                                 "{}/cases/001",
                                 Shown(folder), Shown(folder), Shown(folder)));
  if (kind == "calibrate")
    throw InputError(fmt::format("{}: a calibration run: tdb compare compares drops (simulate runs) and designs "
                                 "(optimize runs); to compare the calibrated model with another, run {}/calibrated.yaml "
                                 "(tdb run) and compare that run",
                                 Shown(folder), Shown(folder)));
  if (kind != "simulate" && kind != "optimize")
    throw InputError(fmt::format("{}: kind '{}': not a run tdb compare knows (simulate or optimize)",
                                 Shown(folder / "summary.json"), kind));
  run.study = LoadRunStudy(folder);
  if (StudyKindName(run.study.kind) != kind)
    throw InputError(fmt::format("{}: kind {} but summary.json says {}: the folder mixes two runs; run it again",
                                 Shown(folder / "study.yaml"), StudyKindName(run.study.kind), kind));
  return run;
}

void AddGroup(Comparison* comparison, study::CompareGroup group) {
  comparison->groups.push_back(study::CompareDrops(group));
}

}  // namespace

Comparison CompareRuns(const std::vector<fs::path>& folders) {
  if (folders.empty()) throw InputError("no run folder given: tdb compare DIR_A DIR_B [...]");
  std::vector<LoadedRun> runs;
  for (const fs::path& folder : folders) runs.push_back(LoadRun(folder));
  Comparison comparison;
  // a run that did not finish is compared by what it computed: say so
  for (const LoadedRun& r : runs)
    if (const std::string status = Text(r.summary, "status"); status != "ok")
      comparison.notes.push_back(fmt::format("{} did not finish (status {}{}): its metrics are those of what it computed, "
                                             "its verdicts say what was not judged",
                                             Shown(r.folder), status.empty() ? "not recorded" : status,
                                             Text(r.summary, "message").empty() ? "" : ": " + Text(r.summary, "message")));
  const bool all_optimize = std::all_of(runs.begin(), runs.end(), [](const LoadedRun& r) { return r.study.kind == StudyKind::kOptimize; });
  for (const LoadedRun& r : runs) {
    ComparedRun c{r.folder, StudyKindName(r.study.kind), r.study.name, Text(r.summary, "status"), "its drop"};
    if (r.study.kind == StudyKind::kOptimize)
      c.compared = runs.size() == 1 ? "its baseline against its optimum, in each scenario" : "its optimum, in each scenario";
    comparison.runs.push_back(c);
  }

  if (runs.size() == 1) {
    const LoadedRun& r = runs.front();
    if (r.study.kind != StudyKind::kOptimize)
      throw InputError(Shown(r.folder) + ": one simulate run is compared with nothing: give two or more run folders, "
                                         "or one optimize run (its baseline against its optimum)");
    for (const OptimizeScenarioDef& s : r.study.optimize.scenarios) {
      study::CompareGroup group{"scenario " + s.name + " of " + Shown(r.folder), {}};
      for (const char* point : {"baseline", "optimum"}) {
        group.drops.push_back(OptimizeDrop(r.folder, r.study, r.summary, point, s));
        group.drops.back().label = point;
      }
      AddGroup(&comparison, group);
    }
    return comparison;
  }

  if (all_optimize) {
    // the optima per scenario name, in the order the first run lists them, then those the others add
    std::vector<std::string> names;
    for (const LoadedRun& r : runs)
      for (const OptimizeScenarioDef& s : r.study.optimize.scenarios)
        if (std::find(names.begin(), names.end(), s.name) == names.end()) names.push_back(s.name);
    for (const std::string& name : names) {
      study::CompareGroup group{"scenario " + name, {}};
      std::vector<std::string> holders;
      for (const LoadedRun& r : runs)
        for (const OptimizeScenarioDef& s : r.study.optimize.scenarios) {
          if (s.name != name) continue;
          group.drops.push_back(OptimizeDrop(r.folder, r.study, r.summary, "optimum", s));
          group.drops.back().label = Shown(r.folder) + " optimum";
          holders.push_back(Shown(r.folder));
        }
      if (group.drops.size() < 2) {
        comparison.notes.push_back(fmt::format("scenario {} is only in {}: not compared", name, holders.front()));
        continue;
      }
      AddGroup(&comparison, group);
    }
    if (comparison.groups.empty())
      throw InputError("the optimize runs share no scenario name: nothing to compare scenario by scenario (" +
                       comparison.notes.front() + ")");
    comparison.notes.push_back("each optimize run is compared by its optimum, scenario by scenario; its baseline "
                               "against its optimum: tdb compare DIR with that one folder");
    return comparison;
  }

  // simulate runs, with the optima of any optimize runs among them: every drop against the first
  study::CompareGroup group{"every run", {}};
  for (const LoadedRun& r : runs) {
    if (r.study.kind == StudyKind::kSimulate) {
      group.drops.push_back(SimulateDrop(r.folder, r.study, r.summary));
      continue;
    }
    for (const OptimizeScenarioDef& s : r.study.optimize.scenarios) {
      group.drops.push_back(OptimizeDrop(r.folder, r.study, r.summary, "optimum", s));
      group.drops.back().label = Shown(r.folder) + " optimum, " + s.name;
    }
  }
  if (std::any_of(runs.begin(), runs.end(), [](const LoadedRun& r) { return r.study.kind == StudyKind::kOptimize; }))
    comparison.notes.push_back("an optimize run is compared by its optimum, in each of its scenarios (one column "
                               "each); its baseline against its optimum: tdb compare DIR with that one folder");
  AddGroup(&comparison, group);
  return comparison;
}

std::string CompareOutputProblem(const fs::path& out, const std::vector<fs::path>& inputs, bool force) {
  std::error_code error;
  if (!fs::exists(out, error)) return "";
  if (!fs::is_directory(out, error)) return Shown(out) + ": cannot create the folder: it exists and is not a folder";
  for (const fs::path& input : inputs)
    if (fs::equivalent(out, input, error))
      return Shown(out) + ": is the compared run folder " + Shown(input) +
             " (its report.html would be replaced): use another -o";
  if (force) return "";
  if (fs::exists(out / "study.yaml", error))
    return Shown(out) + ": holds the results of a run (study.yaml); use another -o or --force to write the "
                        "comparison into it";
  if (const std::optional<std::string> text = ReadFile(out / "compare.json")) {
    const Json previous = Json::parse(*text, nullptr, false);
    std::vector<std::string> before, now;
    if (!previous.is_discarded())
      for (const Json& run : Field(previous, "runs")) before.push_back(fs::weakly_canonical(Text(run, "folder"), error).string());
    for (const fs::path& input : inputs) now.push_back(fs::weakly_canonical(input, error).string());
    if (before != now)
      return Shown(out) + ": holds the comparison of other runs (compare.json); use another -o or --force to "
                          "replace it";
  }
  return "";
}

namespace {

Json Numbers(const std::vector<double>& values) {
  Json list = Json::array();
  for (const double v : values) list.push_back(JsonNumber(v));
  return list;
}

}  // namespace

std::string ComparisonJson(const Comparison& comparison) {
  Json j;
  j["tool"] = {{"version", ToolVersion()}, {"git", GitRevision()}};
  j["provenance"] = {{"date", RunStartDate()}, {"command_line", CommandLine()}};
  j["runs"] = Json::array();
  std::error_code error;
  for (const ComparedRun& r : comparison.runs)
    j["runs"].push_back({{"folder", fs::absolute(r.folder, error).lexically_normal().string()},
                         {"given_as", Shown(r.folder)},
                         {"kind", r.kind},
                         {"study", r.study},
                         {"status", r.status},
                         {"compared", r.compared}});
  j["notes"] = comparison.notes;
  j["groups"] = Json::array();
  for (const study::GroupComparison& g : comparison.groups) {
    Json group;
    group["title"] = g.group.title;
    group["drops"] = Json::array();
    for (const study::ComparedDrop& d : g.group.drops)
      group["drops"].push_back({{"label", d.label}, {"source", d.source}, {"verdict", d.verdict}, {"timeseries", d.timeseries}});
    group["inputs_equal"] = g.inputs.empty();
    group["inputs"] = Json::array();
    for (const study::InputDifference& d : g.inputs)
      group["inputs"].push_back({{"key", d.key}, {"si_unit", d.si_unit}, {"values", d.values}, {"si", d.si}, {"derived", d.derived}});
    group["metrics"] = Json::array();
    for (const study::MetricComparison& m : g.metrics)
      group["metrics"].push_back({{"name", m.name},
                                  {"unit", m.unit},
                                  {"meaning", m.meaning},
                                  {"differs", m.differs},
                                  {"headline", m.headline},
                                  {"text", m.text},
                                  {"si", Numbers(m.si)},
                                  {"shown", Numbers(m.shown)},
                                  {"difference", Numbers(m.difference)},
                                  {"percent", Numbers(m.percent)}});
    group["verdicts"] = Json::array();
    for (const study::VerdictComparison& v : g.verdicts)
      group["verdicts"].push_back({{"name", v.name},
                                   {"title", v.title},
                                   {"limit_text", v.limit_text},
                                   {"differs", v.differs},
                                   {"states", v.state},
                                   {"value_text", v.value_text}});
    j["groups"].push_back(group);
  }
  return j.dump(2) + "\n";
}

namespace {

std::size_t Width(const std::string& utf8) {
  std::size_t n = 0;
  for (const char c : utf8) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

// Rows of cells as aligned text: the first column left-aligned, the others right-aligned, two spaces apart.
std::string Aligned(const std::vector<std::vector<std::string>>& rows, const std::string& indent) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (widths.size() <= c) widths.push_back(0);
      widths[c] = std::max(widths[c], Width(row[c]));
    }
  std::string text;
  for (const auto& row : rows) {
    std::string line = indent;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(widths[c] - Width(row[c]), ' ');
      line += (c == 0 ? row[c] + pad : "  " + pad + row[c]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    text += line + "\n";
  }
  return text;
}

std::string VerdictCell(const std::string& state) { return state.empty() ? "-" : state; }

}  // namespace

std::string ComparisonTable(const Comparison& comparison) {
  std::string text;
  for (const ComparedRun& r : comparison.runs)
    text += fmt::format("compare: {} ({} run of study {}{}): {}\n", Shown(r.folder), r.kind, r.study,
                        r.status == "ok" ? "" : ", status " + r.status, r.compared);
  for (const std::string& note : comparison.notes) text += "note: " + note + "\n";
  for (const study::GroupComparison& g : comparison.groups) {
    const std::vector<study::ComparedDrop>& drops = g.group.drops;
    const std::vector<std::string> heads = study::ColumnHeadings(g.group);
    text += fmt::format("\n== {}: {} drops, each against {} ==\n", g.group.title, drops.size(), heads.front());
    if (study::HeadingsAreLetters(g.group))
      for (std::size_t i = 0; i < drops.size(); ++i) text += fmt::format("{}: {}\n", heads[i], drops[i].source);
    // the inputs
    if (g.inputs.empty()) {
      text += "inputs: all equal (every model key and simulation option)\n";
    } else {
      std::vector<std::vector<std::string>> rows{{"input that differs"}};
      for (const std::string& h : heads) rows[0].push_back(h);
      for (const study::InputDifference& d : g.inputs) {
        rows.push_back({d.key + (d.derived ? " (derived)" : "")});
        for (const std::string& v : d.values) rows.back().push_back(v);
      }
      text += Aligned(rows, "");
    }
    // the headline metrics, each drop's value, difference and % against the first
    std::vector<std::vector<std::string>> rows{{"headline metric", "unit", heads.front()}};
    for (std::size_t i = 1; i < drops.size(); ++i) {
      rows[0].push_back(heads[i]);
      rows[0].push_back("difference");
      rows[0].push_back("%");
    }
    std::size_t others = 0, others_differ = 0;
    for (const study::MetricComparison& m : g.metrics) {
      if (!m.headline) {
        ++others;
        others_differ += m.differs;
        continue;
      }
      rows.push_back({m.name, m.unit.empty() ? "-" : m.unit, m.text.front()});
      for (std::size_t i = 1; i < drops.size(); ++i) {
        rows.back().push_back(m.text[i]);
        rows.back().push_back(m.categorical ? (m.text[i] == m.text.front() ? "same" : "changed") : study::CompareDifference(m.difference[i]));
        rows.back().push_back(m.categorical ? "" : study::ComparePercent(m.percent[i]));
      }
    }
    text += "\n" + Aligned(rows, "");
    text += fmt::format("({} further metrics in report.html and compare.json, {} of them differ)\n", others, others_differ);
    // every verdict
    std::vector<std::vector<std::string>> verdicts{{"verdict"}};
    for (const std::string& h : heads) verdicts[0].push_back(h);
    verdicts.push_back({"worst"});
    for (const auto& d : drops) verdicts.back().push_back(VerdictCell(d.verdict));
    for (const study::VerdictComparison& v : g.verdicts) {
      verdicts.push_back({v.name + (v.differs ? " *" : "")});
      for (const std::string& s : v.state) verdicts.back().push_back(VerdictCell(s));
    }
    text += "\n" + Aligned(verdicts, "") + "(* the verdicts differ)\n";
  }
  return text;
}

}  // namespace tdb::cli
