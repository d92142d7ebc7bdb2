#include "cli/calibrate_section.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cli/effective_study.h"
#include "cli/measured_data.h"
#include "study/calibrate_problem.h"
#include "study/model_keys.h"
#include "study/units.h"

namespace tdb::cli {
namespace {

namespace cal = tdb::calibration;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- reading the section

struct Reader {
  std::string source;
  std::filesystem::path folder;  // of the study file: CSV paths are relative to it

  std::string Where(const YAML::Node& node, int line = 0, int column = 0) const {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) return fmt::format("{}:{}:{}", source, mark.line + 1, mark.column + 1);
    return fmt::format("{}:{}:{}", source, std::max(line, 1), std::max(column, 1));
  }
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key, const std::string& message) const {
    throw InputError(fmt::format("{}: {}: {}", Where(node), key, message));
  }

  std::string Describe(const YAML::Node& node) const {
    if (node.IsMap()) return "a map";
    if (node.IsSequence()) return "a list";
    if (node.IsScalar()) return "'" + node.Scalar() + "'";
    return "nothing";
  }

  // a map with only the allowed keys; `required` must be present
  void CheckKeys(const YAML::Node& map, const std::string& key, const std::vector<std::string>& allowed,
                 const std::vector<std::string>& required) const {
    if (!map.IsMap()) Fail(map, key, fmt::format("expected a map ({}), got {}", Join(allowed), Describe(map)));
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string name = it->first.IsScalar() ? it->first.Scalar() : "";
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
        Fail(it->first, key + "." + name, fmt::format("unknown key; {} has: {}", key, Join(allowed)));
    }
    for (const std::string& name : required)
      if (!map[name]) Fail(map, key + "." + name, fmt::format("is missing ({} needs: {})", key, Join(required)));
  }

  static std::string Join(const std::vector<std::string>& items) {
    std::string joined;
    for (const std::string& item : items) joined += (joined.empty() ? "" : ", ") + item;
    return joined;
  }

  std::string Text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, fmt::format("expected a name, got {}", Describe(node)));
    return node.Scalar();
  }

  bool Bool(const YAML::Node& node, const std::string& key) const {
    const std::string text = Text(node, key);
    if (text == "true") return true;
    if (text == "false") return false;
    Fail(node, key, fmt::format("expected true or false, got '{}'", text));
  }

  long Integer(const YAML::Node& node, const std::string& key, long low) const {
    const std::string text = Text(node, key);
    const std::optional<double> value = ParseNumber(text);
    if (!value || *value != std::floor(*value) || *value < static_cast<double>(low) || *value > 1e9)
      Fail(node, key, fmt::format("expected an integer >= {}, got '{}'", low, text));
    return static_cast<long>(*value);
  }

  static bool Accepts(Dimension key, Dimension unit) {
    if (key == unit) return true;
    return key == Dimension::kContactStiffness &&
           (unit == Dimension::kStiffness || unit == Dimension::kHertzStiffness);
  }

  // a number in SI: bare (SI) or "<number> <unit>" of the dimension
  double Quantity(const YAML::Node& node, const std::string& key, Dimension dimension) const {
    if (!node.IsScalar())
      Fail(node, key, fmt::format("expected a number, got {}", Describe(node)));
    const std::optional<NumberWithUnit> parsed = SplitNumberAndUnit(node.Scalar());
    if (!parsed)
      Fail(node, key, fmt::format("expected a number with an optional unit ({}), got '{}'",
                                  JoinedUnitNamesFor(dimension), node.Scalar()));
    if (parsed->unit.empty()) return parsed->number;
    const Unit* unit = FindUnit(parsed->unit);
    if (!unit || !Accepts(dimension, unit->dimension))
      Fail(node, key,
           fmt::format("unit '{}' {}: this is {}, in {}", parsed->unit, unit ? "has the wrong dimension" : "is not known",
                       DimensionDescription(dimension), JoinedUnitNamesFor(dimension)));
    const std::optional<double> si = ToSi(*unit, parsed->number_text);
    if (!si) Fail(node, key, fmt::format("'{}' is not a finite number", node.Scalar()));
    return *si;
  }

  double Positive(const YAML::Node& node, const std::string& key, Dimension dimension) const {
    const double value = Quantity(node, key, dimension);
    if (!(value > 0)) Fail(node, key, fmt::format("must be > 0, got {}", FormatNumber(value)));
    return value;
  }

  const KeySpec& NumericModelKey(const YAML::Node& node, const std::string& key) const {
    const std::string name = Text(node, key);
    const KeySpec* spec = FindKey(name);
    if (!spec) {
      const std::string suggestion = SuggestKey(name);
      Fail(node, key,
           fmt::format("unknown model key '{}'{}", name,
                       suggestion.empty() ? "" : fmt::format("; did you mean '{}'?", suggestion)));
    }
    if (spec->kind != ValueKind::kNumber && spec->kind != ValueKind::kDerivedNumber)
      Fail(node, key, fmt::format("'{}' is not a numeric model key", name));
    if (name.rfind("simulation.", 0) == 0)
      Fail(node, key, fmt::format("'{}' is a simulation option, not a model parameter", name));
    return *spec;
  }
};

std::string IndexKey(const std::string& list, std::size_t i) { return fmt::format("calibrate.{}[{}]", list, i); }

CalibrateDrop ReadDrop(const Reader& r, const YAML::Node& node, std::size_t index, const StudyParameters& base) {
  const std::string key = IndexKey("drops", index);
  r.CheckKeys(node, key, {"file", "set", "columns", "duration", "name"}, {"file", "columns"});
  CalibrateDrop drop;
  std::filesystem::path file = r.Text(node["file"], key + ".file");
  if (file.is_relative()) file = r.folder / file;
  drop.display_file = file.lexically_normal().string();
  drop.file = std::filesystem::absolute(file).lexically_normal().string();
  if (const YAML::Node set = node["set"]) {
    if (!set.IsMap()) r.Fail(set, key + ".set", fmt::format("expected a map of model keys, got {}", r.Describe(set)));
    StudyParameters check = base;
    for (auto it = set.begin(); it != set.end(); ++it) {
      const KeySpec& spec = r.NumericModelKey(it->first, key + ".set");
      const std::string item = key + ".set." + spec.key;
      const double value = r.Quantity(it->second, item, spec.dimension);
      if (!spec.range.Contains(value))
        r.Fail(it->second, item, fmt::format("must be {}, got {}", spec.range.Describe(spec.SiUnit()), FormatNumber(value)));
      spec.set(check, value);
      drop.set.emplace_back(spec.key, value);
    }
    if (auto problem = FindProblem(check.model))
      r.Fail(set, key + ".set", fmt::format("the drop's scenario is not a valid model: {}: {}", problem->key, problem->message));
  }
  const YAML::Node columns = node["columns"];
  if (!columns.IsMap())
    r.Fail(columns, key + ".columns",
           fmt::format("expected a map channel -> {{column, unit, offset}}, e.g. {{t: {{column: time, unit: ms}}, "
                       "z: {{column: z_um, unit: um}}}}; got {}",
                       r.Describe(columns)));
  bool have_time = false;
  for (auto it = columns.begin(); it != columns.end(); ++it) {
    const std::string channel = r.Text(it->first, key + ".columns");
    const std::string item = key + ".columns." + channel;
    const std::optional<Dimension> dimension = ChannelDimension(channel);
    if (!dimension)
      r.Fail(it->first, item,
             "unknown channel; the simulated channels are t, x, y, z, rotor_speed, ring_speed, whirl_speed, "
             "radial_force, axial_force, orbit_radius, T_<node>");
    ColumnMap map;
    map.channel = channel;
    map.where = r.Where(it->second);
    const YAML::Node spec = it->second;
    r.CheckKeys(spec, item, {"column", "unit", "offset"}, {"column", "unit"});
    map.column = r.Text(spec["column"], item + ".column");
    map.unit = r.Text(spec["unit"], item + ".unit");
    map.where = r.Where(spec["unit"]);
    const Unit* unit = FindUnit(map.unit);
    if (!unit || unit->dimension != *dimension)
      r.Fail(spec["unit"], item + ".unit",
             fmt::format("unit '{}' {}; channel '{}' is {}, in {}", map.unit,
                         unit ? "has the wrong dimension" : "is not known", channel,
                         DimensionDescription(*dimension), JoinedUnitNamesFor(*dimension)));
    if (spec["offset"]) {
      if (*dimension == Dimension::kTemperature) {
        // an offset is a difference: K, not degC
        map.offset_si = r.Quantity(spec["offset"], item + ".offset", Dimension::kTemperature);
      } else {
        map.offset_si = r.Quantity(spec["offset"], item + ".offset", *dimension);
      }
    }
    if (channel == "t") {
      drop.time = map;
      have_time = true;
    } else {
      drop.channels.push_back(map);
    }
  }
  if (!have_time) r.Fail(columns, key + ".columns.t", "is missing: the time column, e.g. t: {column: time, unit: s}");
  if (drop.channels.empty()) r.Fail(columns, key + ".columns", "maps no measured channel besides t");
  if (const YAML::Node duration = node["duration"]) drop.duration = r.Positive(duration, key + ".duration", Dimension::kTime);
  return drop;
}

}  // namespace

std::shared_ptr<const CalibrateDefinition> ParseCalibrateSection(const YAML::Node& node, const std::string& source,
                                                                 int line, int column, const StudyParameters& base) {
  Reader r{source, std::filesystem::path(source).parent_path()};
  if (!node.IsMap())
    throw InputError(fmt::format("{}:{}:{}: calibrate: expected a map (drops, parameters, time_series, features, "
                                 "loss, max_iterations, relative_tolerance, threads), got {}",
                                 source, line, column, r.Describe(node)));
  r.CheckKeys(node, "calibrate",
              {"drops", "parameters", "time_series", "features", "loss", "max_iterations", "relative_tolerance",
               "threads"},
              {"drops", "parameters"});
  auto definition = std::make_shared<CalibrateDefinition>();

  const YAML::Node drops = node["drops"];
  if (!drops.IsSequence() || drops.size() == 0)
    r.Fail(drops, "calibrate.drops", fmt::format("expected a list of one or more drops, got {}", r.Describe(drops)));
  for (std::size_t i = 0; i < drops.size(); ++i) definition->drops.push_back(ReadDrop(r, drops[i], i, base));

  const YAML::Node parameters = node["parameters"];
  if (!parameters.IsSequence() || parameters.size() == 0)
    r.Fail(parameters, "calibrate.parameters",
           fmt::format("expected a list of one or more parameters, e.g. [{{key: contact.kappa, lower: 0.01 s/m, "
                       "upper: 1 s/m, initial: 0.3 s/m}}]; got {}",
                       r.Describe(parameters)));
  std::set<std::string> seen;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const std::string key = IndexKey("parameters", i);
    const YAML::Node p = parameters[i];
    r.CheckKeys(p, key, {"key", "lower", "upper", "initial", "scale"}, {"key", "lower", "upper"});
    const KeySpec& spec = r.NumericModelKey(p["key"], key + ".key");
    if (!seen.insert(spec.key).second) r.Fail(p["key"], key + ".key", fmt::format("'{}' is fitted twice", spec.key));
    CalibrateParameter parameter;
    parameter.key = spec.key;
    parameter.lower = r.Quantity(p["lower"], key + ".lower", spec.dimension);
    parameter.upper = r.Quantity(p["upper"], key + ".upper", spec.dimension);
    if (!(parameter.upper > parameter.lower))
      r.Fail(p["upper"], key + ".upper",
             fmt::format("must be > lower ({}), got {}", FormatNumber(parameter.lower), FormatNumber(parameter.upper)));
    const KeyValue current = spec.get(StudyParameters{ResolveDerivedDefaults(base.model), base.options});
    parameter.initial = p["initial"] ? r.Quantity(p["initial"], key + ".initial", spec.dimension)
                                     : current.value_or(0.5 * (parameter.lower + parameter.upper));
    if (!(parameter.initial >= parameter.lower && parameter.initial <= parameter.upper))
      r.Fail(p["initial"] ? p["initial"] : p, key + ".initial",
             fmt::format("must lie in [lower, upper] = [{}, {}], got {}", FormatNumber(parameter.lower),
                         FormatNumber(parameter.upper), FormatNumber(parameter.initial)));
    if (!spec.range.Contains(parameter.initial))
      r.Fail(p["initial"] ? p["initial"] : p, key + ".initial",
             fmt::format("must be {}, got {}", spec.range.Describe(spec.SiUnit()), FormatNumber(parameter.initial)));
    if (p["scale"]) {
      const std::string scale = r.Text(p["scale"], key + ".scale");
      if (scale != "linear" && scale != "log")
        r.Fail(p["scale"], key + ".scale", fmt::format("expected linear or log, got '{}'", scale));
      parameter.log_scale = scale == "log";
      if (parameter.log_scale && !(parameter.lower >= 0 && parameter.initial > 0))
        r.Fail(p["scale"], key + ".scale", "log scaling needs lower >= 0 and initial > 0");
    }
    definition->parameters.push_back(parameter);
  }

  auto read_drop_index = [&](const YAML::Node& entry, const std::string& key) -> std::size_t {
    if (!entry["drop"]) return cal::kEveryDrop;
    const long index = r.Integer(entry["drop"], key + ".drop", 0);
    if (static_cast<std::size_t>(index) >= definition->drops.size())
      r.Fail(entry["drop"], key + ".drop",
             fmt::format("is the index of a drop, 0 to {}; got {}", definition->drops.size() - 1, index));
    return static_cast<std::size_t>(index);
  };
  double latest_window = 0;  // the latest finite window end: how far the drops are simulated by default
  if (const YAML::Node series = node["time_series"]) {
    if (!series.IsSequence())
      r.Fail(series, "calibrate.time_series", fmt::format("expected a list, got {}", r.Describe(series)));
    for (std::size_t i = 0; i < series.size(); ++i) {
      const std::string key = IndexKey("time_series", i);
      const YAML::Node s = series[i];
      r.CheckKeys(s, key, {"channel", "sigma", "from", "until", "estimate_offset", "drop"}, {"channel", "sigma"});
      cal::TimeSeriesResidual residual;
      residual.channel = r.Text(s["channel"], key + ".channel");
      const std::optional<Dimension> dimension = ChannelDimension(residual.channel);
      if (!dimension || residual.channel == "t")
        r.Fail(s["channel"], key + ".channel", fmt::format("unknown channel '{}'", residual.channel));
      bool mapped = false;
      for (const CalibrateDrop& drop : definition->drops)
        for (const ColumnMap& map : drop.channels) mapped = mapped || map.channel == residual.channel;
      if (!mapped)
        r.Fail(s["channel"], key + ".channel",
               fmt::format("no drop maps a column to channel '{}' (drops[].columns)", residual.channel));
      residual.drop = read_drop_index(s, key);
      residual.sigma = r.Positive(s["sigma"], key + ".sigma", *dimension);
      if (s["from"]) residual.t_begin = r.Quantity(s["from"], key + ".from", Dimension::kTime);
      if (s["until"]) {
        residual.t_end = r.Positive(s["until"], key + ".until", Dimension::kTime);
        if (!(residual.t_end > residual.t_begin)) r.Fail(s["until"], key + ".until", "must be > from");
        latest_window = std::max(latest_window, residual.t_end);
      }
      if (s["estimate_offset"]) residual.estimate_offset = r.Bool(s["estimate_offset"], key + ".estimate_offset");
      definition->time_series.push_back(residual);
    }
  }
  if (const YAML::Node features = node["features"]) {
    if (!features.IsSequence())
      r.Fail(features, "calibrate.features", fmt::format("expected a list, got {}", r.Describe(features)));
    for (std::size_t i = 0; i < features.size(); ++i) {
      const std::string key = IndexKey("features", i);
      const YAML::Node f = features[i];
      r.CheckKeys(f, key, {"kind", "sigma", "from", "until", "contact_threshold", "max_events", "drop", "measured"},
                  {"kind", "sigma"});
      cal::FeatureResidual residual;
      const std::string kind = r.Text(f["kind"], key + ".kind");
      const std::optional<cal::FeatureKind> parsed = cal::FeatureKindFromName(kind);
      if (!parsed)
        r.Fail(f["kind"], key + ".kind",
               fmt::format("unknown feature '{}'; the features are: first_axial_impact_time, peak_axial_force, "
                           "bounce_times, ring_spinup_time, settled_whirl_speed, settled_orbit_radius",
                           kind));
      residual.kind = *parsed;
      const std::string unit = cal::FeatureUnit(residual.kind);
      const Dimension dimension = unit == "s"     ? Dimension::kTime
                                  : unit == "N"   ? Dimension::kForce
                                  : unit == "m"   ? Dimension::kLength
                                                  : Dimension::kAngularSpeed;
      residual.drop = read_drop_index(f, key);
      residual.sigma = r.Positive(f["sigma"], key + ".sigma", dimension);
      if (f["from"]) residual.t_begin = r.Quantity(f["from"], key + ".from", Dimension::kTime);
      if (f["until"]) {
        residual.t_end = r.Positive(f["until"], key + ".until", Dimension::kTime);
        latest_window = std::max(latest_window, *residual.t_end);
      }
      if (f["contact_threshold"])
        residual.contact_threshold = r.Quantity(f["contact_threshold"], key + ".contact_threshold", Dimension::kForce);
      if (f["max_events"]) residual.max_events = static_cast<int>(r.Integer(f["max_events"], key + ".max_events", 0));
      if (const YAML::Node measured = f["measured"]) {
        if (measured.IsSequence()) {
          for (std::size_t k = 0; k < measured.size(); ++k)
            residual.measured.push_back(r.Quantity(measured[k], fmt::format("{}.measured[{}]", key, k), dimension));
        } else {
          residual.measured.push_back(r.Quantity(measured, key + ".measured", dimension));
        }
      }
      definition->features.push_back(residual);
    }
  }
  if (definition->time_series.empty() && definition->features.empty())
    r.Fail(node, "calibrate", "has no residuals: give time_series, features, or both");

  cal::CalibrationOptions& options = definition->options;
  if (const YAML::Node loss = node["loss"]) {
    r.CheckKeys(loss, "calibrate.loss", {"kind", "scale"}, {"kind"});
    const std::string kind = r.Text(loss["kind"], "calibrate.loss.kind");
    const std::optional<cal::RobustLoss> parsed = cal::RobustLossFromName(kind);
    if (!parsed) r.Fail(loss["kind"], "calibrate.loss.kind", fmt::format("expected none, huber or cauchy, got '{}'", kind));
    options.loss = *parsed;
    if (loss["scale"]) options.loss_scale = r.Positive(loss["scale"], "calibrate.loss.scale", Dimension::kDimensionless);
  }
  if (const YAML::Node n = node["max_iterations"])
    options.max_iterations = static_cast<int>(r.Integer(n, "calibrate.max_iterations", 1));
  if (const YAML::Node n = node["relative_tolerance"]) {
    options.relative_tolerance = r.Quantity(n, "calibrate.relative_tolerance", Dimension::kDimensionless);
    if (!(options.relative_tolerance >= 0 && options.relative_tolerance <= 1e-2))
      r.Fail(n, "calibrate.relative_tolerance", "must be in [0, 1e-2] (0 = the study's simulation.relative_tolerance)");
  }
  if (const YAML::Node n = node["threads"]) options.threads = static_cast<int>(r.Integer(n, "calibrate.threads", 0));

  // the measured data, and how far each drop is simulated
  for (std::size_t i = 0; i < definition->drops.size(); ++i) {
    CalibrateDrop& drop = definition->drops[i];
    const CsvTable table = ReadCsvTable(drop.display_file);  // messages name the path as the study gives it
    drop.measured = BuildChannels(table, drop.time, drop.channels);
    const double last = drop.measured.front().times.back();
    if (drop.duration <= 0) drop.duration = latest_window > 0 ? std::min(latest_window, last) : last;
  }
  std::string why;
  if (!BuildCalibrationProblem(*definition, base).IsValid(&why))
    throw InputError(fmt::format("{}:{}:{}: calibrate: {}", source, line, column, why));
  if (!options.IsValid(&why)) throw InputError(fmt::format("{}:{}:{}: calibrate: {}", source, line, column, why));
  return definition;
}

namespace {

std::string Num(double value) { return std::isfinite(value) ? FormatNumber(value) : (value > 0 ? ".inf" : ".nan"); }

std::string ResidualYaml(const std::string& head, const cal::TimeSeriesResidual& s) {
  std::string out = fmt::format("{}{{channel: {}, sigma: {}, from: {}", head, s.channel, Num(s.sigma), Num(s.t_begin));
  if (std::isfinite(s.t_end)) out += ", until: " + Num(s.t_end);
  out += fmt::format(", estimate_offset: {}", s.estimate_offset ? "true" : "false");
  if (s.drop != cal::kEveryDrop) out += fmt::format(", drop: {}", s.drop);
  return out + "}\n";
}

std::string FeatureYaml(const std::string& head, const cal::FeatureResidual& f) {
  std::string out = fmt::format("{}{{kind: {}, sigma: {}", head, cal::FeatureKindName(f.kind), Num(f.sigma));
  if (f.t_begin) out += ", from: " + Num(*f.t_begin);
  if (f.t_end) out += ", until: " + Num(*f.t_end);
  out += ", contact_threshold: " + Num(f.contact_threshold);
  out += fmt::format(", max_events: {}", f.max_events);
  if (f.drop != cal::kEveryDrop) out += fmt::format(", drop: {}", f.drop);
  if (!f.measured.empty()) {
    std::string values;
    for (double v : f.measured) values += (values.empty() ? "" : ", ") + Num(v);
    out += ", measured: [" + values + "]";
  }
  return out + "}\n";
}

constexpr char kTemplateSection[] = R"(
# The calibration: which model keys to fit to which measured drops. The sections above are the base model and
# hold the values that are not fitted; each fitted key starts at `initial`.
calibrate:
  drops:                                     # one entry per measured drop (a CSV file); fitted jointly
    - file: data/drop_ca0.2mm.csv            # relative to this study file; '#' comment lines at the top are allowed
      set: {tdb.axial_clearance: 0.2 mm}     # the scenario it was measured at (any model keys)
      columns:                               # channel -> CSV column, its unit, and a sensor offset to subtract
        t: {column: time, unit: ms}          # the time column: strictly increasing, t = 0 at the release
        z: {column: z_um, unit: um, offset: 0 um}
        axial_force: {column: Fa_kN, unit: kN}
      # duration: 60 ms                      # simulated time; default: the latest `until` below (or the last sample)
  parameters:                                # the fitted keys: any numeric model key, bounds in its units
    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.3 s/m}
    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 3e9 N/m, scale: log}
  time_series:                               # (simulated - measured) / sigma at every sample in [from, until]
    - {channel: z, sigma: 1 um, until: 60 ms, estimate_offset: true}           # sigma: the sensor noise
    - {channel: axial_force, sigma: 200 N, until: 60 ms, estimate_offset: true}
  features:                                  # first_axial_impact_time, peak_axial_force, bounce_times,
    - {kind: first_axial_impact_time, sigma: 0.05 ms}   # ring_spinup_time, settled_whirl_speed, settled_orbit_radius
  loss: {kind: none}                         # none | huber | cauchy (with scale: in sigmas) against outliers
  max_iterations: 30                         # Levenberg-Marquardt iterations
  relative_tolerance: 1e-6                   # integrator tolerance of every fitted simulation (smooth differences)
)";

}  // namespace

std::string CalibrateSectionYaml(const CalibrateDefinition* definition) {
  if (!definition) return kTemplateSection;
  std::string out =
      "\n# The calibration (SI; file paths absolute): the sections above are the base model, each fitted key starts "
      "at `initial`.\ncalibrate:\n  drops:\n";
  for (const CalibrateDrop& drop : definition->drops) {
    out += "    - file: " + QuoteYaml(drop.file) + "\n";
    if (!drop.set.empty()) {
      std::string set;
      for (const auto& [key, value] : drop.set) set += (set.empty() ? "" : ", ") + key + ": " + Num(value);
      out += "      set: {" + set + "}\n";
    }
    out += "      columns:\n";
    std::vector<ColumnMap> maps = {drop.time};
    maps.insert(maps.end(), drop.channels.begin(), drop.channels.end());
    for (const ColumnMap& map : maps)
      out += fmt::format("        {}: {{column: {}, unit: {}, offset: {}}}\n", map.channel, QuoteYaml(map.column),
                         QuoteYaml(map.unit), Num(map.offset_si));
    out += "      duration: " + Num(drop.duration) + "\n";
  }
  out += "  parameters:\n";
  for (const CalibrateParameter& p : definition->parameters)
    out += fmt::format("    - {{key: {}, lower: {}, upper: {}, initial: {}, scale: {}}}\n", p.key, Num(p.lower),
                       Num(p.upper), Num(p.initial), p.log_scale ? "log" : "linear");
  if (!definition->time_series.empty()) out += "  time_series:\n";
  for (const cal::TimeSeriesResidual& s : definition->time_series) out += ResidualYaml("    - ", s);
  if (!definition->features.empty()) out += "  features:\n";
  for (const cal::FeatureResidual& f : definition->features) out += FeatureYaml("    - ", f);
  const cal::CalibrationOptions& o = definition->options;
  out += fmt::format("  loss: {{kind: {}, scale: {}}}\n", cal::RobustLossName(o.loss), Num(o.loss_scale));
  out += fmt::format("  max_iterations: {}\n", o.max_iterations);
  out += "  relative_tolerance: " + Num(o.relative_tolerance) + "\n";
  out += fmt::format("  threads: {}\n", o.threads);
  return out;
}

}  // namespace tdb::cli
