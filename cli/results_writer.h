// The files a run writes in its folder (the README's "What a run writes"): study.yaml, summary.json and
// timeseries.csv, each written atomically.
#ifndef TDB_CLI_RESULTS_WRITER_H_
#define TDB_CLI_RESULTS_WRITER_H_

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/json_codec.h"
#include "cli/study_loader.h"
#include "cli/version.h"
#include "core/simulation.h"
#include "study/verdicts.h"

namespace tdb::cli {

// The fields every summary.json opens with: "tool" (version, git), "provenance" (run start date, command
// line; the report shows them), "study", "kind", "status" ("ok" | "failed" | "interrupted") and "message". J is
// nlohmann::json or nlohmann::ordered_json.
template <class J>
void AddSummaryHeaderWithStatus(J& summary, const Study& study, const char* status, const std::string& message) {
  summary["tool"] = {{"version", ToolVersion()}, {"git", GitRevision()}};
  summary["provenance"] = {{"date", RunStartDate()}, {"command_line", CommandLine()}};
  summary["study"] = study.name;
  summary["kind"] = StudyKindName(study.kind);
  summary["status"] = status;
  summary["message"] = message;
}

// The same with status "ok" or "failed".
template <class J>
void AddSummaryHeader(J& summary, const Study& study, bool ok, const std::string& message) {
  AddSummaryHeaderWithStatus(summary, study, ok ? "ok" : "failed", message);
}

// The verdicts of a simulated drop of `study` (study/verdicts.h).
std::vector<study::Verdict> DropVerdicts(const Study& study, const SimulationResult& result);

// summary.json of a simulate study: tool, study, kind, status ("ok", "failed", or "interrupted" for a drop
// stopped on request, with the metrics of what was computed), message, end_time_s, the worst verdict state
// ("verdict") and the verdicts, and the metrics under their contract names (the DropMetrics field names); NaN
// ("not applicable") is written as null; then "drop", DropJson.
std::string SimulationSummaryJson(const Study& study, const SimulationResult& result);

// summary.json's "status" of a drop: "ok", "interrupted" or "failed".
const char* DropSummaryStatus(SimulationStatus status);

// The "drop" object of summary.json (docs/MODEL.md §14): end (DropEndName; null for a run that failed),
// end_description, end_time_s, valid_until_s (null when valid throughout) and validity_limit,
// time_to_standstill_s, end_rotor_speed_rad_s, whip_to_synchronous_time_s and _speed_rad_s, max_speedup,
// transitions [{time_s, rotor_speed_rad_s, from, to}], windows [{start_s, end_s, what}], and per node the peak
// temperature max_temperature_K with its time max_temperature_time_s. SI; NaN as null.
Json DropJson(const SimulationResult& result);

// timeseries.csv: a header of `name [unit]` per channel in channel order, then one row per output time, each
// number with the shortest digits that read back to the same double. A decimated series (TimeSeries::decimated)
// adds the column `full_resolution [-]` (1 or 0) and per channel but t `NAME_min [unit]` and `NAME_max [unit]`,
// its envelope since the previous row, empty in a full-resolution row; an undecimated one has neither.
std::string TimeSeriesCsv(const TimeSeries& series);

// DIR/study.yaml: the effective study. Written before the run, so that an interrupted run can be repeated.
void WriteEffectiveStudy(const std::filesystem::path& folder, const Study& study);

// DIR/timeseries.csv, then DIR/summary.json. Throws OutputError naming the file that failed; a file written
// before it is kept.
void WriteSimulationResults(const std::filesystem::path& folder, const Study& study,
                            const SimulationResult& result);

}  // namespace tdb::cli

#endif  // TDB_CLI_RESULTS_WRITER_H_
