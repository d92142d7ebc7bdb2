#include "cli/results_writer.h"

#include <algorithm>
#include <cmath>

#include <fmt/compile.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/effective_study.h"
#include "cli/json_codec.h"
#include "cli/version.h"
#include "core/thermal_network.h"

namespace tdb::cli {
std::vector<study::Verdict> DropVerdicts(const Study& study, const SimulationResult& result) {
  return study::JudgeDrop(study.parameters.model, result.metrics,
                          study::DropEndOf(result, study.parameters.options), study.parameters.options);
}

const char* DropSummaryStatus(SimulationStatus status) {
  return status == SimulationStatus::kOk ? "ok" : status == SimulationStatus::kInterrupted ? "interrupted" : "failed";
}

std::string SimulationSummaryJson(const Study& study, const SimulationResult& result) {
  Json summary = Json::object();
  AddSummaryHeaderWithStatus(summary, study, DropSummaryStatus(result.status), result.message);
  summary["end_time_s"] = JsonNumber(result.end_time);
  const std::vector<study::Verdict> verdicts = DropVerdicts(study, result);
  summary["verdict"] = study::VerdictStateName(study::WorstState(verdicts));
  summary["verdicts"] = VerdictsJson(verdicts);
  summary["metrics"] = MetricsJson(result.metrics);
  summary["drop"] = DropJson(result);
  return summary.dump(2) + "\n";
}

Json DropJson(const SimulationResult& result) {
  const DropMetrics& m = result.metrics;
  Json drop = Json::object();
  // how it ended is meaningful only for a run that ran without error (status says the rest)
  drop["end"] = result.ok() ? Json(DropEndName(result.end)) : Json(nullptr);
  drop["end_description"] = result.end_description;
  drop["end_time_s"] = JsonNumber(result.end_time);
  drop["valid_until_s"] = JsonNumber(result.valid_until_s);  // +inf (valid throughout) is null
  drop["validity_limit"] = result.validity_limit;
  drop["time_to_standstill_s"] = JsonNumber(m.time_to_standstill_s);
  drop["end_rotor_speed_rad_s"] = JsonNumber(m.end_rotor_speed_rad_s);
  drop["whip_to_synchronous_time_s"] = JsonNumber(m.whip_to_synchronous_time_s);
  drop["whip_to_synchronous_speed_rad_s"] = JsonNumber(m.whip_to_synchronous_speed_rad_s);
  drop["max_speedup"] = JsonNumber(m.max_speedup);
  Json transitions = Json::array();
  for (const WhirlTransition& t : result.transitions)
    transitions.push_back({{"time_s", JsonNumber(t.time_s)},
                           {"rotor_speed_rad_s", JsonNumber(t.rotor_speed_rad_s)},
                           {"from", WhirlStateName(t.from)},
                           {"to", WhirlStateName(t.to)}});
  drop["transitions"] = transitions;
  Json windows = Json::array();
  for (const TimeWindow& w : result.windows)
    windows.push_back({{"start_s", JsonNumber(w.start_s)}, {"end_s", JsonNumber(w.end_s)}, {"what", w.what}});
  drop["windows"] = windows;
  // the peak of each temperature and when it came, per node as metrics.max_temperature_K
  Json peak = Json::object(), when = Json::object();
  for (int node = 0; node < kThermalNodes; ++node) {
    const auto n = static_cast<std::size_t>(node);
    peak[ThermalNodeName(node)] = JsonNumber(m.max_temperature_K[n]);
    when[ThermalNodeName(node)] = JsonNumber(m.max_temperature_time_s[n]);
  }
  drop["max_temperature_K"] = peak;
  drop["max_temperature_time_s"] = when;
  return drop;
}

namespace {

// The CSV text appended to `out`. A 1 s drop writes ~6 MB: the buffer is reserved once (growing it step by step
// copied it a dozen times and cost more than the drop's integration) and numbers go straight into it.
//
// A decimated series (a long drop) has, after the value columns as an undecimated one has them, the column
// full_resolution [-] (1 or 0) and per channel but t the envelope NAME_min and NAME_max, left empty in a
// full-resolution row (there they equal the value). Its size, with the 36 channels of a thermal multiscale run and
// numbers of all their digits (~23 characters, the worst case of the shortest round-trip form): a full-resolution
// row ~0.9 kB, an envelope row ~2.5 kB. A 400 s drop at the defaults (1 s of impact phase at 0.1 ms: 10,001 rows;
// 5000 envelope rows of 0.08 s) writes ~22 MB, and every second of transition window at full resolution adds
// ~9 MB (results_writer_test measures 30 MB with two windows of 0.5 s).
void AppendTimeSeriesCsv(const TimeSeries& series, fmt::memory_buffer& out) {
  const std::size_t rows = series.size();
  const std::size_t channels = series.channels.size();
  const bool decimated = series.decimated();
  std::size_t envelope_rows = 0;
  if (decimated)
    for (std::size_t i = 0; i < rows; ++i) envelope_rows += i < series.full_resolution.size() && !series.full_resolution[i];
  out.reserve(out.size() + (rows + 1) * std::max<std::size_t>(channels, 1) * (decimated ? 21 : 20) +
              envelope_rows * 2 * channels * 20);
  auto header = [&](const std::string& name, const std::string& unit, const char* suffix, bool first) {
    fmt::format_to(fmt::appender(out), "{}{}{} [{}]", first ? "" : ",", name, suffix, unit.empty() ? "-" : unit);
  };
  for (std::size_t c = 0; c < channels; ++c)
    header(series.channels[c].name, series.channels[c].unit, "", c == 0);
  if (decimated) {
    header("full_resolution", "", "", false);
    for (std::size_t c = 1; c < channels; ++c) {
      header(series.channels[c].name, series.channels[c].unit, "_min", false);
      header(series.channels[c].name, series.channels[c].unit, "_max", false);
    }
  }
  out.push_back('\n');
  // the shortest digits that read back to the same double, written straight into the buffer; a cell past the
  // end of its vector (a channel shorter than the time grid: the run stopped early) is left empty
  auto cell = [&](const std::vector<double>& values, std::size_t i) {
    out.push_back(',');
    if (i < values.size()) fmt::format_to(fmt::appender(out), FMT_COMPILE("{}"), values[i]);
  };
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < channels; ++c) {
      const std::vector<double>& values = series.channels[c].values;
      if (c == 0) {
        if (i < values.size()) fmt::format_to(fmt::appender(out), FMT_COMPILE("{}"), values[i]);
      } else {
        cell(values, i);
      }
    }
    if (decimated) {
      // a row past the end of the flags is taken as full resolution: it claims no envelope
      const bool full = i >= series.full_resolution.size() || series.full_resolution[i];
      out.push_back(',');
      out.push_back(full ? '1' : '0');
      for (std::size_t c = 1; c < channels; ++c) {
        if (full) {
          out.push_back(',');
          out.push_back(',');
        } else {
          cell(series.channels[c].min, i);
          cell(series.channels[c].max, i);
        }
      }
    }
    out.push_back('\n');
  }
}

}  // namespace

std::string TimeSeriesCsv(const TimeSeries& series) {
  fmt::memory_buffer out;
  AppendTimeSeriesCsv(series, out);
  return fmt::to_string(out);
}

void WriteEffectiveStudy(const std::filesystem::path& folder, const Study& study) {
  WriteFileAtomically(folder / "study.yaml", EffectiveStudyYaml(study));
}

void WriteSimulationResults(const std::filesystem::path& folder, const Study& study,
                            const SimulationResult& result) {
  // one buffer per thread, kept from one drop to the next of a sweep: its pages are touched once
  thread_local fmt::memory_buffer csv;
  csv.clear();
  AppendTimeSeriesCsv(result.series, csv);
  WriteFileAtomically(folder / "timeseries.csv", std::string_view(csv.data(), csv.size()));
  // the summary last: its presence says the run's files are complete
  WriteFileAtomically(folder / "summary.json", SimulationSummaryJson(study, result));
}

}  // namespace tdb::cli
