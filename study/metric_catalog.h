// What every metric of a drop is: its unit and meaning, for `tdb metrics`, objectives and constraints (the names
// are those of optim::DesignMetricNames(): the summary.json metrics, per-node and per-mechanism entries as
// "group.member", and the whirl-state indicators "is_<state>").
#ifndef TDB_STUDY_METRIC_CATALOG_H_
#define TDB_STUDY_METRIC_CATALOG_H_

#include <string>
#include <string_view>
#include <vector>

namespace tdb::study {

struct MetricInfo {
  std::string name;     // "peak_radial_force_N", "temperature_rise_K.balls", "is_subsynchronous_whip"
  std::string unit;     // SI: "N", "K", "-"
  std::string meaning;  // one line, with the docs/MODEL.md section
};

// Every metric, in the order of optim::DesignMetricNames().
const std::vector<MetricInfo>& MetricCatalog();

// The entry of a metric, or nullptr.
const MetricInfo* FindMetricInfo(std::string_view name);

// A metric's value as a person reads it (4 significant digits): lengths in mm, forces in kN, pressures in MPa,
// absolute temperatures (max_temperature_K.*) in degC, rises and other units as they are; "n/a" when not finite.
std::string ReadableMetricValue(std::string_view name, double si);

}  // namespace tdb::study

#endif  // TDB_STUDY_METRIC_CATALOG_H_
