#include "cli/results_writer.h"

#include <algorithm>
#include <cmath>

#include <fmt/compile.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/effective_study.h"
#include "cli/version.h"
#include "core/thermal_network.h"

namespace tdb::cli {
namespace {

using Json = nlohmann::ordered_json;  // keeps the order of the contract, so the file reads top-down

// not applicable (NaN) and non-finite values are null in JSON
Json Number(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

}  // namespace

Json MetricsJson(const DropMetrics& m) {
  Json metrics = Json::object();
  // the JSON name is the field's name by construction: the struct's names are the contract's
#define TDB_METRIC(field) metrics[#field] = Number(m.field)
  TDB_METRIC(first_axial_impact_s);
  TDB_METRIC(peak_axial_force_N);
  TDB_METRIC(peak_axial_force_time_s);
  TDB_METRIC(peak_radial_force_N);
  TDB_METRIC(peak_radial_force_time_s);
  TDB_METRIC(settled_radial_force_N);
  TDB_METRIC(settled_radial_force_min_N);
  TDB_METRIC(settled_radial_force_max_N);
  TDB_METRIC(orbit_radius_m);
  TDB_METRIC(whirl_speed_rad_s);
  TDB_METRIC(rotor_speed_rad_s);
  TDB_METRIC(ring_speed_rad_s);
  TDB_METRIC(whirl_ratio);
  metrics["whirl_state"] = WhirlStateName(m.whirl_state);
  TDB_METRIC(directivity_index);
  TDB_METRIC(radial_contact_fraction);
  TDB_METRIC(ring_spinup_time_s);
  TDB_METRIC(peak_radial_contact_stress_Pa);
  TDB_METRIC(peak_axial_contact_pressure_Pa);
  TDB_METRIC(peak_contact_stress_Pa);
  TDB_METRIC(ks_radial_force_N);
  TDB_METRIC(ks_axial_force_N);
  // INTERFACE.md names the object dissipated_energy_J (the suffix is the unit of its entries)
  Json dissipated = Json::object();
  for (const auto& [mechanism, joules] : m.dissipated_energy.Named()) dissipated[mechanism] = Number(joules);
  metrics["dissipated_energy_J"] = dissipated;
  // per thermal node (null when the thermal model is off)
  Json rise = Json::object();
  Json highest = Json::object();
  for (int node = 0; node < kThermalNodes; ++node) {
    rise[ThermalNodeName(node)] = Number(m.temperature_rise_K[static_cast<std::size_t>(node)]);
    highest[ThermalNodeName(node)] = Number(m.max_temperature_K[static_cast<std::size_t>(node)]);
  }
  metrics["temperature_rise_K"] = rise;
  metrics["max_temperature_K"] = highest;
  TDB_METRIC(inner_ring_heating_rate_K_per_s);
  TDB_METRIC(peak_thermal_load_N);
  metrics["thermal_runaway"] = m.thermal_runaway;
  TDB_METRIC(thermal_runaway_time_s);
  TDB_METRIC(energy_residual);

#undef TDB_METRIC

  const SolverStatistics& s = m.solver;
  Json solver = Json::object();
#define TDB_SOLVER(field) solver[#field] = s.field
  TDB_SOLVER(steps);
  TDB_SOLVER(rhs_evaluations);
  TDB_SOLVER(jacobian_evaluations);
  TDB_SOLVER(newton_iterations);
  TDB_SOLVER(newton_convergence_failures);
  TDB_SOLVER(error_test_failures);
  TDB_SOLVER(events);
#undef TDB_SOLVER
  solver["wall_time_s"] = Number(s.wall_time_s);
  metrics["solver"] = solver;
  return metrics;
}

std::string SimulationSummaryJson(const Study& study, const SimulationResult& result) {
  Json summary = Json::object();
  AddSummaryHeader(summary, study, result.ok(), result.message);
  summary["end_time_s"] = Number(result.end_time);
  summary["metrics"] = MetricsJson(result.metrics);
  return summary.dump(2) + "\n";
}

namespace {

// The CSV text appended to `out`. A 1 s drop writes ~6 MB: the buffer is reserved once (growing it step by step
// copied it a dozen times and cost more than the drop's integration) and numbers go straight into it.
void AppendTimeSeriesCsv(const TimeSeries& series, fmt::memory_buffer& out) {
  const std::size_t rows = series.size();
  out.reserve(out.size() + (rows + 1) * std::max<std::size_t>(series.channels.size(), 1) * 20);
  for (std::size_t c = 0; c < series.channels.size(); ++c) {
    const Channel& channel = series.channels[c];
    fmt::format_to(fmt::appender(out), "{}{} [{}]", c == 0 ? "" : ",", channel.name,
                   channel.unit.empty() ? "-" : channel.unit);
  }
  out.push_back('\n');
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < series.channels.size(); ++c) {
      const std::vector<double>& values = series.channels[c].values;
      if (c > 0) out.push_back(',');
      // a channel shorter than the time grid (the run stopped early) leaves its cells empty; the shortest
      // digits that read back to the same double, written straight into the buffer
      if (i < values.size()) fmt::format_to(fmt::appender(out), FMT_COMPILE("{}"), values[i]);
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
