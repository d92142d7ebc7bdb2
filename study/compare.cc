#include "study/compare.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include <fmt/format.h>

#include "core/metrics.h"
#include "study/metric_catalog.h"

namespace tdb::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::fabs(a - b) <= kSameRelative * std::max(std::fabs(a), std::fabs(b));
}

bool IsReal(const KeySpec& spec) {
  return spec.kind == ValueKind::kNumber || spec.kind == ValueKind::kDerivedNumber ||
         spec.kind == ValueKind::kOptionalNumber;
}

// A key's value as a person reads it: in its engineering unit where it has one ("0.3 mm", "3000 r/min"), else
// the number with its SI unit ("1e+08 N/m"), an enum by its name, "derived" or "none" as the study writes them.
std::string Readable(const KeySpec& spec, const KeyValue& value) {
  if (!value || !IsReal(spec)) return FormatValue(spec, value);
  std::string text = InEngineeringUnit(spec.dimension, *value);
  if (text.empty()) {
    const std::string_view unit = spec.SiUnit();
    return fmt::format("{:.5g}{}{}", *value, unit.empty() ? "" : " ", unit);
  }
  // rpm as the rest of tdb prints it
  const std::string rpm = " rpm";
  if (text.size() > rpm.size() && text.compare(text.size() - rpm.size(), rpm.size(), rpm) == 0)
    text = text.substr(0, text.size() - rpm.size()) + " r/min";
  return text;
}

// Whether the key's value is the one its rule derives from the other keys of these parameters.
bool IsDerivedValue(const KeySpec& spec, const StudyParameters& parameters) {
  const KeyValue value = spec.get(parameters);
  if (spec.derived.empty() || !value) return false;
  StudyParameters unset = parameters;
  spec.set(unset, std::nullopt);
  unset.model = ResolveDerivedDefaults(unset.model);
  const KeyValue rederived = spec.get(unset);
  return rederived && std::fabs(*rederived - *value) <= 1e-12 * std::fabs(*value);
}

std::vector<InputDifference> DifferingInputs(const std::vector<ComparedDrop>& drops) {
  std::vector<InputDifference> out;
  for (const KeySpec& spec : ModelKeys()) {
    InputDifference d;
    bool differs = false, derived = true;
    for (const ComparedDrop& drop : drops) {
      const KeyValue value = spec.get(drop.parameters);
      d.si.push_back(FormatValue(spec, value));
      d.values.push_back(Readable(spec, value));
      differs = differs || d.si.back() != d.si.front();
      derived = derived && IsDerivedValue(spec, drop.parameters);
    }
    if (!differs) continue;
    d.key = spec.key;
    d.si_unit = spec.SiUnit().empty() ? "-" : std::string(spec.SiUnit());
    d.derived = derived;
    out.push_back(std::move(d));
  }
  for (const TableKeySpec& spec : TableKeys()) {
    InputDifference d;
    bool differs = false;
    for (const ComparedDrop& drop : drops) {
      const TableRows rows = spec.get(drop.parameters);
      d.si.push_back(FormatTable(spec, rows));
      d.values.push_back(FormatTable(spec, rows, true));
      differs = differs || d.si.back() != d.si.front();
    }
    if (!differs) continue;
    d.key = spec.key;
    d.si_unit = fmt::format("[{}, {}]", SiUnitName(spec.x.dimension), SiUnitName(spec.y.dimension));
    out.push_back(std::move(d));
  }
  return out;
}

// The metrics a comparison shows: the whirl-state indicators repeat whirl_state, and the solver's counts and wall
// time describe the integration, not the design.
bool Compared(const std::string& name) { return name.rfind("is_", 0) != 0 && name.rfind("solver.", 0) != 0; }

std::string WhirlStateText(double index) {
  if (!std::isfinite(index)) return "n/a";
  const long i = std::lround(index);
  if (i < 0 || i > static_cast<long>(WhirlState::kBackwardWhirl)) return "n/a";
  return WhirlStateName(static_cast<WhirlState>(i));
}

MetricComparison CompareMetric(const MetricInfo& info, const std::vector<ComparedDrop>& drops) {
  MetricComparison m;
  m.name = info.name;
  m.meaning = info.meaning;
  m.categorical = info.name == "whirl_state";
  m.headline = IsHeadlineMetric(info.name);
  const MetricUnit unit = MetricDisplayUnit(info.name);
  m.unit = m.categorical ? "" : unit.unit;
  for (const ComparedDrop& drop : drops) {
    const double si = optim::FindMetric(drop.metrics, info.name).value_or(kNaN);
    m.si.push_back(si);
    m.shown.push_back(si * unit.scale + unit.offset);
  }
  const double first = m.si.front();
  for (std::size_t i = 0; i < m.si.size(); ++i) {
    m.differs = m.differs || !Same(m.si[i], first);
    if (m.categorical) {
      m.text.push_back(WhirlStateText(m.si[i]));
      m.difference.push_back(kNaN);
      m.percent.push_back(kNaN);
      continue;
    }
    m.text.push_back(CompareNumber(m.shown[i]));
    // a difference of degrees Celsius is one of kelvin: the offset cancels
    m.difference.push_back((m.si[i] - first) * unit.scale);
    m.percent.push_back(unit.offset == 0.0 && first != 0.0 ? 100.0 * (m.si[i] - first) / std::fabs(first) : kNaN);
  }
  return m;
}

std::vector<VerdictComparison> CompareVerdicts(const std::vector<ComparedDrop>& drops) {
  std::vector<VerdictComparison> out;
  for (const ComparedDrop& drop : drops)
    for (const Verdict& v : drop.verdicts) {
      const bool known = std::any_of(out.begin(), out.end(), [&](const VerdictComparison& c) { return c.name == v.name; });
      if (known) continue;
      VerdictComparison c;
      c.name = v.name;
      c.title = v.title;
      c.limit_text = v.limit_text;
      out.push_back(c);
    }
  for (VerdictComparison& c : out) {
    for (const ComparedDrop& drop : drops) {
      const auto it = std::find_if(drop.verdicts.begin(), drop.verdicts.end(), [&](const Verdict& v) { return v.name == c.name; });
      c.state.push_back(it == drop.verdicts.end() ? "" : VerdictStateName(it->state));
      c.value_text.push_back(it == drop.verdicts.end() ? "" : it->value_text);
    }
    c.differs = std::any_of(c.state.begin(), c.state.end(), [&](const std::string& s) { return s != c.state.front(); });
  }
  return out;
}

}  // namespace

bool IsHeadlineMetric(const std::string& metric) {
  static const char* const kHeadline[] = {
      "peak_radial_force_N", "peak_axial_force_N", "settled_radial_force_N", "peak_contact_stress_Pa",
      "orbit_radius_m", "whirl_speed_rad_s", "whirl_ratio", "whirl_state", "ring_spinup_time_s",
      "min_static_safety", "peak_raceway_pressure_Pa", "rolling_damage", "peak_excursion_m", "peak_bore_excursion_m",
      "peak_end_face_pv_Pa_m_s", "peak_end_face_power_density_W_m2", "temperature_rise_K.inner_ring",
      "temperature_rise_K.balls", "max_temperature_K.inner_ring", "max_temperature_K.balls",
      "inner_ring_heating_rate_K_per_s", "thermal_runaway", "time_to_standstill_s", "end_rotor_speed_rad_s"};
  return std::find(std::begin(kHeadline), std::end(kHeadline), metric) != std::end(kHeadline);
}

MetricUnit MetricDisplayUnit(const std::string& metric) {
  const MetricInfo* info = FindMetricInfo(metric);
  const std::string si = info ? info->unit : "-";
  if (si == "N") return {"kN", 1e-3};
  if (si == "Pa") return {"MPa", 1e-6};
  if (si == "m") return {"mm", 1e3};
  if (si == "rad/s") return {"r/min", 1.0 / kRpm};
  if (si == "Pa*m/s") return {"MPa*m/s", 1e-6};
  if (si == "W/m^2") return {"MW/m^2", 1e-6};
  // the highest temperatures as the verdicts and the reports give them; the rises stay in K
  if (metric.rfind("max_temperature_K.", 0) == 0) return {"degC", 1.0, -273.15};
  // the impact phase is milliseconds long; a run-down's times are seconds
  for (const char* impact : {"first_axial_impact_s", "peak_axial_force_time_s", "peak_radial_force_time_s",
                             "ring_spinup_time_s", "peak_excursion_time_s"})
    if (metric == impact) return {"ms", 1e3};
  return {si, 1.0};
}

bool HeadingsAreLetters(const CompareGroup& group) {
  constexpr std::size_t kShortLabel = 16;
  return std::any_of(group.drops.begin(), group.drops.end(),
                     [&](const ComparedDrop& d) { return d.label.size() > kShortLabel; });
}

std::vector<std::string> ColumnHeadings(const CompareGroup& group) {
  std::vector<std::string> headings;
  const bool letters = HeadingsAreLetters(group);
  for (std::size_t i = 0; i < group.drops.size(); ++i)
    headings.push_back(letters ? std::string(1, static_cast<char>('A' + i % 26)) : group.drops[i].label);
  return headings;
}

GroupComparison CompareDrops(const CompareGroup& group) {
  GroupComparison out;
  out.group = group;
  if (group.drops.empty()) return out;
  out.inputs = DifferingInputs(group.drops);
  for (const MetricInfo& info : MetricCatalog()) {
    if (!Compared(info.name)) continue;
    MetricComparison m = CompareMetric(info, group.drops);
    if (std::all_of(m.si.begin(), m.si.end(), [](double v) { return std::isnan(v); })) continue;
    out.metrics.push_back(std::move(m));
  }
  out.verdicts = CompareVerdicts(group.drops);
  return out;
}

std::string CompareNumber(double value) { return std::isfinite(value) ? fmt::format("{:.4g}", value) : "n/a"; }

std::string CompareDifference(double value) {
  if (!std::isfinite(value)) return "n/a";
  if (value == 0.0) return "0";
  return fmt::format("{:+.4g}", value);
}

std::string ComparePercent(double percent) {
  return std::isfinite(percent) ? fmt::format("{:+.1f} %", percent) : "n/a";
}

}  // namespace tdb::study
