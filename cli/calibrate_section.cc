#include "cli/calibrate_section.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <vector>

#include <fmt/format.h>

#include "cli/input_error.h"
#include "cli/measured_data.h"
#include "study/calibrate_problem.h"
#include "study/model_keys.h"
#include "study/units.h"

namespace tdb::cli {

using namespace ::tdb::study;  // the key registry and the units, throughout this file
namespace {

namespace cal = tdb::calibration;

// what a fitted parameter, and a drop's set, may be
const ModelKeyUse kFitKey{/*integers=*/false, /*simulation=*/false, "the fit varies real numbers"};
const ModelKeyUse kDropKey{/*integers=*/false, /*simulation=*/false, "a drop's set takes real numbers"};

// the simulated channels a column may be mapped to (besides T_<node>)
const std::vector<std::string> kChannels = {"t",           "x",           "y",           "z",
                                            "rotor_speed", "ring_speed",  "whirl_speed", "radial_force",
                                            "axial_force", "orbit_radius"};

const std::vector<std::string> kFeatures = {"first_axial_impact_time", "peak_axial_force",    "bounce_times",
                                            "ring_spinup_time",        "settled_whirl_speed", "settled_orbit_radius"};

// "0 'ca02'" for a named drop, "0 (data/drop.csv)" otherwise: how messages name a drop
std::string DropLabel(const CalibrateDrop& drop, std::size_t index) {
  return drop.name.empty() ? fmt::format("{} ({})", index, drop.display_file)
                           : fmt::format("{} '{}'", index, drop.name);
}

CalibrateDrop ReadDrop(const YamlNode& node, const std::filesystem::path& folder, const StudyParameters& base) {
  CheckKeys(node, {"file", "set", "columns", "duration", "name", "estimate_time_offset", "time_offset_bound"},
            {"file", "columns"});
  CalibrateDrop drop;
  std::filesystem::path file = Text(node.Get("file"));
  if (file.is_relative()) file = folder / file;
  drop.display_file = file.lexically_normal().string();
  drop.file = std::filesystem::absolute(file).lexically_normal().string();
  if (const YamlNode* set = node.Find("set")) {
    if (!set->IsMap()) set->Fail(fmt::format("expected a map of model keys, got {}", Describe(*set)));
    StudyParameters check = base;
    for (const YamlNode& entry : ModelKeyEntries(*set)) {
      const KeySpec& spec = NumericModelKey(KeyOf(entry), kDropKey);
      const double value = ModelValue(spec, entry);
      spec.set(check, value);
      drop.set.emplace_back(spec.key, value);
    }
    if (auto problem = FindProblem(check.model))
      set->Fail(fmt::format("the drop's scenario is not a valid model: {}: {}", problem->key, problem->message));
  }
  const YamlNode& columns = node.Get("columns");
  if (!columns.IsMap())
    columns.Fail(fmt::format("expected a map channel -> {{column, unit, offset}}, e.g. {{t: {{column: time, unit: "
                             "ms}}, z: {{column: z_um, unit: um}}}}; got {}",
                             Describe(columns)));
  bool have_time = false;
  for (const YamlNode& entry : columns.children) {
    const std::string& channel = entry.name;
    const std::optional<Dimension> dimension = ChannelDimension(channel);
    if (!dimension) {
      const std::string suggestion = ClosestName(channel, kChannels);
      Fail(entry.key_where, entry.key,
           fmt::format("unknown channel;{} the simulated channels are {}, T_<node>",
                       suggestion.empty() ? "" : fmt::format(" did you mean '{}'?", suggestion), Join(kChannels)));
    }
    CheckKeys(entry, {"column", "unit", "offset"}, {"column", "unit"});
    ColumnMap map;
    map.channel = channel;
    map.column = Text(entry.Get("column"));
    const YamlNode& unit_node = entry.Get("unit");
    map.unit = Text(unit_node);
    map.where = unit_node.where.Prefix();
    const Unit* unit = FindUnit(map.unit);
    if (!unit || unit->dimension != *dimension)
      unit_node.Fail(fmt::format("unit '{}' {}; channel '{}' is {}, in {}", map.unit,
                                 unit ? "has the wrong dimension" : "is not known", channel,
                                 DimensionDescription(*dimension), JoinedUnitNamesFor(*dimension)));
    // a sensor offset is a difference: K, not degC
    if (const YamlNode* offset = entry.Find("offset")) map.offset_si = Difference(*offset, *dimension);
    if (channel == "t") {
      drop.time = map;
      have_time = true;
    } else {
      drop.channels.push_back(map);
    }
  }
  if (!have_time)
    Fail(columns.where, columns.key + ".t", "is missing: the time column, e.g. t: {column: time, unit: s}");
  if (drop.channels.empty()) columns.Fail("maps no measured channel besides t");
  if (const YamlNode* duration = node.Find("duration")) drop.duration = Quantity(*duration, Dimension::kTime, Positive());
  if (const YamlNode* name = node.Find("name")) {
    drop.name = Text(*name);
    if (drop.name.empty()) name->Fail("must not be empty: the drop's name in messages, summary.json and the report");
  }
  // the recording's trigger delay, fitted within +- the bound (checked against the drop's length below)
  if (const YamlNode* estimate = node.Find("estimate_time_offset")) drop.estimate_time_offset = Bool(*estimate);
  if (const YamlNode* bound = node.Find("time_offset_bound")) {
    if (!drop.estimate_time_offset)
      bound->Fail("is given but estimate_time_offset is not true: the bound limits a fitted time offset");
    drop.time_offset_bound = Quantity(*bound, Dimension::kTime, Positive());
  }
  return drop;
}

// calibrate.profile: false (no profiles), true (the defaults) or {points_per_side, max_iterations}. On by
// default in a study: its intervals are the ones to trust where the covariance's are not (calibration/profile.h).
constexpr int kDefaultProfilePoints = 6;
void ParseProfileKeys(const YamlNode& section, cal::CalibrationOptions* options) {
  options->profile_points = kDefaultProfilePoints;
  const YamlNode* profile = section.Find("profile");
  if (!profile) return;
  if (!profile->IsMap()) {
    const std::optional<bool> on = profile->IsScalar() ? ParseBool(profile->text) : std::nullopt;
    if (!on)
      profile->Fail(fmt::format("expected true, false or {{points_per_side: N, max_iterations: M}}, got {}",
                                Describe(*profile)));
    if (!*on) options->profile_points = 0;
    return;
  }
  CheckKeys(*profile, {"points_per_side", "max_iterations"}, {});
  if (const YamlNode* n = profile->Find("points_per_side")) options->profile_points = static_cast<int>(Integer(*n, 1, 50));
  if (const YamlNode* n = profile->Find("max_iterations"))
    options->profile_max_iterations = static_cast<int>(Integer(*n, 1, 1000));
}

// calibrate.posterior: false (the default: none), true (kDefaultPosteriorSteps steps, the other settings at
// their defaults) or {steps, walkers, burn_in, seed} (calibration/posterior.h).
constexpr int kDefaultPosteriorSteps = 400;
void ParsePosteriorKeys(const YamlNode& section, cal::CalibrationOptions* options) {
  const YamlNode* posterior = section.Find("posterior");
  if (!posterior) return;
  cal::PosteriorOptions& o = options->posterior;
  if (!posterior->IsMap()) {
    const std::optional<bool> on = posterior->IsScalar() ? ParseBool(posterior->text) : std::nullopt;
    if (!on)
      posterior->Fail(fmt::format("expected true, false or {{steps: N, walkers: W, burn_in: F, seed: S}}, got {}",
                                  Describe(*posterior)));
    o.steps = *on ? kDefaultPosteriorSteps : 0;
    return;
  }
  CheckKeys(*posterior, {"steps", "walkers", "burn_in", "seed"}, {});
  o.steps = kDefaultPosteriorSteps;
  if (const YamlNode* n = posterior->Find("steps")) o.steps = static_cast<int>(Integer(*n, 0, 1000000));
  if (const YamlNode* n = posterior->Find("walkers")) {
    o.walkers = static_cast<int>(Integer(*n, 0, 10000));
    if (o.walkers != 0 && (o.walkers < 4 || o.walkers % 2 != 0))
      n->Fail(fmt::format("is {}; allowed: 0 (automatic: 2 p + 2, at least 8) or an even number >= 4", o.walkers));
  }
  if (const YamlNode* n = posterior->Find("burn_in"))
    o.burn_in = Quantity(*n, Dimension::kDimensionless, Range{0.0, false, 0.9, false, "in [0, 0.9] (a fraction of the steps)"});
  if (const YamlNode* n = posterior->Find("seed")) o.seed = static_cast<std::uint32_t>(Integer(*n, 0, 4294967295L));
}

// calibrate.validation: leave_one_drop_out (the default: a no-op with one drop), none, or {kind, samples, seed}
// (calibration/validation.h).
void ParseValidationKeys(const YamlNode& section, cal::ValidationOptions* validation) {
  const YamlNode* node = section.Find("validation");
  if (!node) return;
  const std::vector<std::string> kinds = {"leave_one_drop_out", "none"};
  if (node->IsScalar()) {
    validation->mode = *cal::ValidationModeFromName(OneOf(*node, kinds));
    return;
  }
  if (!node->IsMap())
    node->Fail(fmt::format("expected leave_one_drop_out, none or {{kind: leave_one_drop_out, samples: N, seed: S}}, got {}",
                           Describe(*node)));
  CheckKeys(*node, {"kind", "samples", "seed"}, {});
  if (const YamlNode* kind = node->Find("kind")) validation->mode = *cal::ValidationModeFromName(OneOf(*kind, kinds));
  if (const YamlNode* n = node->Find("samples")) validation->samples = static_cast<int>(Integer(*n, 2, 10000));
  if (const YamlNode* n = node->Find("seed")) validation->seed = static_cast<std::uint64_t>(Integer(*n, 0));
}

// calibrate.multistart: false (the given start only), true (the defaults) or {starts, seed}. On by default in a
// study: a single fit reports the minimum nearest its start (calibration/multistart.h). 4 starts: measured on
// studies/paper_calibration.yaml (README, "Multi-start").
constexpr int kDefaultStarts = 4;
void ParseMultiStartKeys(const YamlNode& section, cal::CalibrationOptions* options) {
  options->starts = kDefaultStarts;
  const YamlNode* multistart = section.Find("multistart");
  if (!multistart) return;
  if (!multistart->IsMap()) {
    const std::optional<bool> on = multistart->IsScalar() ? ParseBool(multistart->text) : std::nullopt;
    if (!on)
      multistart->Fail(fmt::format("expected true, false or {{starts: N, seed: S}}, got {}", Describe(*multistart)));
    if (!*on) options->starts = 1;
    return;
  }
  CheckKeys(*multistart, {"starts", "seed"}, {});
  if (const YamlNode* n = multistart->Find("starts")) options->starts = static_cast<int>(Integer(*n, 1, 64));
  if (const YamlNode* n = multistart->Find("seed"))
    options->multistart_seed = static_cast<std::uint32_t>(Integer(*n, 0, 4294967295L));
}

}  // namespace

const std::vector<std::string>& CalibrateSectionKeys() {
  static const std::vector<std::string> keys = {"drops",    "parameters",     "time_series",        "features",
                                                "loss",     "max_iterations", "relative_tolerance", "threads",
                                                "profile",  "multistart",     "posterior",
                                                "validation", "jacobian"};
  return keys;
}

std::shared_ptr<const CalibrateDefinition> ParseCalibrateSection(const YamlNode& section, const std::string& source,
                                                                 const StudyParameters& base) {
  const std::filesystem::path folder = std::filesystem::path(source).parent_path();
  CheckSection(section, CalibrateSectionKeys(), {"drops", "parameters"});
  auto definition = std::make_shared<CalibrateDefinition>();

  const YamlNode& drops = section.Get("drops");
  if (!drops.IsSequence() || drops.size() == 0)
    drops.Fail(fmt::format("expected a list of one or more drops, got {}", Describe(drops)));
  for (const YamlNode& drop : drops.children) definition->drops.push_back(ReadDrop(drop, folder, base));
  for (std::size_t i = 0; i < definition->drops.size(); ++i) {
    // drop: and windows: name a drop by its name or its index: a name must not be another drop's index
    const std::string& name = definition->drops[i].name;
    if (!name.empty() && name.size() < 10 &&
        std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
        std::stoul(name) < definition->drops.size() && std::stoul(name) != i)
      drops.children[i].Get("name").Fail(
          fmt::format("'{}' is the index of drop {}: a drop's name must not be another drop's index", name,
                      std::stoul(name)));
  }
  for (std::size_t i = 0; i < definition->drops.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (!definition->drops[i].name.empty() && definition->drops[i].name == definition->drops[j].name)
        drops.children[i].Get("name").Fail(fmt::format("'{}' names drops {} and {}: a drop's name must be unique",
                                                      definition->drops[i].name, j, i));

  const YamlNode& parameters = section.Get("parameters");
  if (!parameters.IsSequence() || parameters.size() == 0)
    parameters.Fail(
        fmt::format("expected a list of one or more parameters, e.g. [{{key: contact.kappa, lower: 0.01 s/m, upper: "
                    "1 s/m, initial: 0.3 s/m}}]; got {}",
                    Describe(parameters)));
  std::set<std::string> seen;
  for (const YamlNode& p : parameters.children) {
    CheckKeys(p, {"key", "lower", "upper", "initial", "scale"}, {"key", "lower", "upper"});
    const YamlNode& key = p.Get("key");
    const KeySpec& spec = NumericModelKey(key, kFitKey);
    if (!seen.insert(spec.key).second) key.Fail(fmt::format("'{}' is fitted twice", spec.key));
    CalibrateParameter parameter;
    parameter.key = spec.key;
    parameter.lower = ModelValue(spec, p.Get("lower"));
    parameter.upper = ModelValue(spec, p.Get("upper"));
    if (!(parameter.upper > parameter.lower))
      p.Get("upper").Fail(fmt::format("must be above lower ({}), got {}: the bounds are in the wrong order",
                                      WithSiUnit(spec, parameter.lower), WithSiUnit(spec, parameter.upper)));
    const YamlNode* initial = p.Find("initial");
    const Location& initial_at = initial ? initial->where : p.where;
    if (initial) {
      parameter.initial = ModelValue(spec, *initial);
    } else {
      // the base model's value (derived ones resolved), else the middle of the bounds
      const KeyValue current = spec.get(StudyParameters{ResolveDerivedDefaults(base.model), base.options});
      parameter.initial = current.value_or(0.5 * (parameter.lower + parameter.upper));
      if (!spec.range.Contains(parameter.initial))
        Fail(initial_at, p.key + ".initial",
             fmt::format("must be {}, got {}", spec.range.Describe(spec.SiUnit()), WithSiUnit(spec, parameter.initial)));
    }
    if (!(parameter.initial >= parameter.lower && parameter.initial <= parameter.upper))
      Fail(initial_at, p.key + ".initial",
           fmt::format("must be within [lower, upper] = [{}, {}], got {}", WithSiUnit(spec, parameter.lower),
                       WithSiUnit(spec, parameter.upper), WithSiUnit(spec, parameter.initial)));
    if (const YamlNode* scale = p.Find("scale")) {
      parameter.log_scale = OneOf(*scale, {"linear", "log"}) == "log";
      if (parameter.log_scale && !(parameter.lower >= 0 && parameter.initial > 0))
        scale->Fail("log scaling needs lower >= 0 and initial > 0");
    }
    definition->parameters.push_back(parameter);
  }

  // a drop by its name (drops[].name) or its index; `node` is the value (drop:) or the key (windows:) naming it
  std::vector<std::string> drop_names;
  for (const CalibrateDrop& drop : definition->drops)
    if (!drop.name.empty()) drop_names.push_back(drop.name);
  auto find_drop = [&](const std::string& text, const Location& where, const std::string& key) -> std::size_t {
    for (std::size_t d = 0; d < definition->drops.size(); ++d)
      if (!definition->drops[d].name.empty() && definition->drops[d].name == text) return d;
    const bool digits = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (digits && text.size() < 10 && std::stoul(text) < definition->drops.size()) return std::stoul(text);
    const std::string suggestion = ClosestName(text, drop_names);
    Fail(where, key,
         fmt::format("'{}' is no drop;{} a drop is named by its name ({}) or its index, 0 to {}", text,
                     suggestion.empty() ? "" : fmt::format(" did you mean '{}'?", suggestion),
                     drop_names.empty() ? std::string("no drop has one") : Join(drop_names),
                     definition->drops.size() - 1));
  };
  auto read_drop_index = [&](const YamlNode& entry) -> std::size_t {
    const YamlNode* drop = entry.Find("drop");
    if (!drop) return cal::kEveryDrop;
    if (!drop->IsScalar()) drop->Fail(fmt::format("expected a drop's name or index, got {}", Describe(*drop)));
    return find_drop(drop->text, drop->where, drop->key);
  };
  // A window end must lie within the simulated length of every drop it reads (the drop's duration, by default
  // its recording's length): beyond it the simulation has no samples, and clipping it silently would hide a typo.
  // `channel`: a time series' (a drop that does not record it is not read); "" for a feature
  // (checked once the recordings are read, below: the section's own mistakes are reported first)
  struct WindowEnd {
    const YamlNode* until;
    double t_end;
    std::size_t drop;
    std::string channel;
  };
  std::vector<WindowEnd> window_ends;
  auto check_window_end = [&](const YamlNode& until, double t_end, std::size_t drop_index,
                              const std::string& channel) {
    for (std::size_t d = 0; d < definition->drops.size(); ++d) {
      if (drop_index != cal::kEveryDrop && d != drop_index) continue;
      const CalibrateDrop& drop = definition->drops[d];
      if (!channel.empty() && std::none_of(drop.channels.begin(), drop.channels.end(),
                                           [&](const ColumnMap& map) { return map.channel == channel; }))
        continue;
      const double length = drop.duration;
      if (t_end > length * (1 + 1e-9))
        until.Fail(fmt::format("is {} ms, beyond drop {}, simulated for {} ms ({}); allowed: up to {} ms "
                               "(or set drops[{}].duration)",
                               FormatNumber(1e3 * t_end), DropLabel(drop, d), FormatNumber(1e3 * length),
                               drops.children[d].Find("duration") ? "its duration" : "its recording's last sample",
                               FormatNumber(1e3 * length), d));
    }
  };
  // windows: {DROP: [from, until], ...}: the drops listed read their own window instead of the entry's
  auto read_windows = [&](const YamlNode& windows, cal::TimeSeriesResidual* residual) {
    if (!windows.IsMap() || windows.size() == 0)
      windows.Fail(fmt::format("expected a map drop -> [from, until], e.g. {{ca02: [0 ms, 40 ms], 1: [5 ms, 60 ms]}}; "
                               "got {}",
                               Describe(windows)));
    for (const YamlNode& entry : windows.children) {
      const std::size_t d = find_drop(entry.name, entry.key_where, entry.key);
      const CalibrateDrop& drop = definition->drops[d];
      for (const cal::TimeSeriesResidual::DropWindow& earlier : residual->windows)
        if (earlier.drop == d)
          Fail(entry.key_where, entry.key, fmt::format("names drop {} a second time", DropLabel(drop, d)));
      if (residual->drop != cal::kEveryDrop && residual->drop != d)
        Fail(entry.key_where, entry.key,
             fmt::format("is drop {}, but the entry reads only drop {} (drop:)", DropLabel(drop, d),
                         DropLabel(definition->drops[residual->drop], residual->drop)));
      if (std::none_of(drop.channels.begin(), drop.channels.end(),
                       [&](const ColumnMap& map) { return map.channel == residual->channel; }))
        Fail(entry.key_where, entry.key,
             fmt::format("drop {} records no '{}' (drops[{}].columns)", DropLabel(drop, d), residual->channel, d));
      if (!entry.IsSequence() || entry.size() != 2)
        entry.Fail(fmt::format("expected [from, until], e.g. [0 ms, 40 ms]; got {}", Describe(entry)));
      cal::TimeSeriesResidual::DropWindow window;
      window.drop = d;
      window.t_begin = Quantity(entry[0], Dimension::kTime);
      window.t_end = Quantity(entry[1], Dimension::kTime, Positive());
      if (!(window.t_end > window.t_begin))
        entry[1].Fail(fmt::format("is {} ms, not after from = {} ms: the window is reversed or empty",
                                  FormatNumber(1e3 * window.t_end), FormatNumber(1e3 * window.t_begin)));
      window_ends.push_back({&entry[1], window.t_end, d, residual->channel});
      residual->windows.push_back(window);
    }
  };
  if (const YamlNode* series = section.Find("time_series")) {
    if (!series->IsSequence()) series->Fail(fmt::format("expected a list, got {}", Describe(*series)));
    for (const YamlNode& s : series->children) {
      CheckKeys(s, {"channel", "sigma", "from", "until", "estimate_offset", "estimate_gain", "drop", "windows"},
                {"channel", "sigma"});
      cal::TimeSeriesResidual residual;
      const YamlNode& channel = s.Get("channel");
      residual.channel = Text(channel);
      const std::optional<Dimension> dimension = ChannelDimension(residual.channel);
      if (!dimension || residual.channel == "t") channel.Fail(fmt::format("unknown channel '{}'", residual.channel));
      bool mapped = false;
      for (const CalibrateDrop& drop : definition->drops)
        for (const ColumnMap& map : drop.channels) mapped = mapped || map.channel == residual.channel;
      if (!mapped)
        channel.Fail(fmt::format("no drop maps a column to channel '{}' (drops[].columns)", residual.channel));
      residual.drop = read_drop_index(s);
      residual.sigma = Quantity(s.Get("sigma"), *dimension, Positive());
      if (const YamlNode* from = s.Find("from")) residual.t_begin = Quantity(*from, Dimension::kTime);
      if (const YamlNode* until = s.Find("until")) {
        residual.t_end = Quantity(*until, Dimension::kTime, Positive());
        if (!(residual.t_end > residual.t_begin)) until->Fail("must be > from");
        window_ends.push_back({until, residual.t_end, residual.drop, residual.channel});
      }
      if (const YamlNode* estimate = s.Find("estimate_offset")) residual.estimate_offset = Bool(*estimate);
      if (const YamlNode* estimate = s.Find("estimate_gain")) residual.estimate_gain = Bool(*estimate);
      if (const YamlNode* windows = s.Find("windows")) read_windows(*windows, &residual);
      definition->time_series.push_back(residual);
    }
  }
  if (const YamlNode* features = section.Find("features")) {
    if (!features->IsSequence()) features->Fail(fmt::format("expected a list, got {}", Describe(*features)));
    for (const YamlNode& f : features->children) {
      CheckKeys(f, {"kind", "sigma", "from", "until", "contact_threshold", "max_events", "drop", "measured"},
                {"kind", "sigma"});
      cal::FeatureResidual residual;
      const YamlNode& kind = f.Get("kind");
      const std::optional<cal::FeatureKind> parsed = cal::FeatureKindFromName(Text(kind));
      if (!parsed) kind.Fail(NotOneOfMessage(kind.text, kFeatures));
      residual.kind = *parsed;
      const std::string unit = cal::FeatureUnit(residual.kind);
      const Dimension dimension = unit == "s"     ? Dimension::kTime
                                  : unit == "N"   ? Dimension::kForce
                                  : unit == "m"   ? Dimension::kLength
                                                  : Dimension::kAngularSpeed;
      residual.drop = read_drop_index(f);
      residual.sigma = Quantity(f.Get("sigma"), dimension, Positive());
      if (const YamlNode* from = f.Find("from")) residual.t_begin = Quantity(*from, Dimension::kTime);
      if (const YamlNode* until = f.Find("until")) {
        residual.t_end = Quantity(*until, Dimension::kTime, Positive());
        window_ends.push_back({until, *residual.t_end, residual.drop, ""});
      }
      if (const YamlNode* threshold = f.Find("contact_threshold"))
        residual.contact_threshold = Quantity(*threshold, Dimension::kForce);
      if (const YamlNode* events = f.Find("max_events")) residual.max_events = static_cast<int>(Integer(*events, 0));
      if (const YamlNode* measured = f.Find("measured")) {
        if (measured->IsSequence()) {
          for (const YamlNode& value : measured->children) residual.measured.push_back(Quantity(value, dimension));
        } else {
          residual.measured.push_back(Quantity(*measured, dimension));
        }
      }
      definition->features.push_back(residual);
    }
  }
  if (definition->time_series.empty() && definition->features.empty())
    section.Fail("has no residuals: give time_series, features, or both");

  cal::CalibrationOptions& options = definition->options;
  if (const YamlNode* loss = section.Find("loss")) {
    CheckKeys(*loss, {"kind", "scale"}, {"kind"});
    options.loss = *cal::RobustLossFromName(OneOf(loss->Get("kind"), {"none", "huber", "cauchy"}));
    if (const YamlNode* scale = loss->Find("scale")) options.loss_scale = Quantity(*scale, Dimension::kDimensionless, Positive());
  }
  if (const YamlNode* n = section.Find("max_iterations")) options.max_iterations = static_cast<int>(Integer(*n, 1));
  if (const YamlNode* n = section.Find("relative_tolerance"))
    options.relative_tolerance =
        Quantity(*n, Dimension::kDimensionless,
                 Range{0.0, false, 1e-2, false, "in [0, 1e-2] (0: the study's simulation.relative_tolerance)"});
  if (const YamlNode* n = section.Find("threads")) options.threads = static_cast<int>(Integer(*n, 0));
  if (const YamlNode* n = section.Find("jacobian"))
    options.jacobian = *cal::JacobianMethodFromName(OneOf(*n, {"central_differences", "sensitivities", "sensitivities_at_estimate"}));
  ParseProfileKeys(section, &options);
  ParsePosteriorKeys(section, &options);
  ParseValidationKeys(section, &definition->validation);
  ParseMultiStartKeys(section, &options);

  // the recordings, and how far each drop is simulated: its explicit duration, else the recording's length (its
  // last time sample), never a window of one of its series (which would cut the others of that drop)
  for (CalibrateDrop& drop : definition->drops) {
    const CsvTable table = ReadCsvTable(drop.display_file);  // messages name the path as the study gives it
    drop.measured = BuildChannels(table, drop.time, drop.channels);
    if (drop.duration <= 0) drop.duration = drop.measured.front().times.back();
  }
  for (const WindowEnd& end : window_ends) check_window_end(*end.until, end.t_end, end.drop, end.channel);
  for (std::size_t d = 0; d < definition->drops.size(); ++d) {
    const CalibrateDrop& drop = definition->drops[d];
    if (drop.estimate_time_offset && !(drop.time_offset_bound < drop.duration))
      Fail(drops.children[d].Find("time_offset_bound") ? drops.children[d].Get("time_offset_bound").where
                                                        : drops.children[d].where,
           drops.children[d].key + ".time_offset_bound",
           fmt::format("is {} ms, not below drop {}'s simulated length {} ms: a shift must leave samples to compare",
                       FormatNumber(1e3 * drop.time_offset_bound), DropLabel(drop, d), FormatNumber(1e3 * drop.duration)));
  }
  std::string why;
  if (!BuildCalibrationProblem(*definition, base).IsValid(&why)) Fail(section.key_where, "calibrate", why);
  if (!options.IsValid(&why)) Fail(section.key_where, "calibrate", why);
  return definition;
}

}  // namespace tdb::cli
