#include "cli/effective_study.h"

#include <cmath>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "study/units.h"

namespace tdb::cli {
namespace {

// the column where key comments start, so that a section reads as a table
constexpr std::size_t kCommentColumn = 44;

// what each section is, written beside its name
const char* SectionComment(std::string_view section) {
  struct Comment {
    const char* section;
    const char* text;
  };
  static const Comment comments[] = {
      {"study", "what this study is"},
      {"rotor", "the rigid rotor that drops (paper Table 1)"},
      {"tdb", "the upper touchdown bearing: a pair of 71938AC hybrid angular-contact ball bearings"},
      {"tdb.balls", "ball set between inner and outer ring, linearized (docs/MODEL.md §4)"},
      {"tdb.support", "outer ring to housing (the paper's Figure 2: K_r, C_r, K_a, C_a)"},
      {"tdb.drag", "bearing drag torque on the inner ring (docs/MODEL.md §4)"},
      {"contact", "rotor on inner ring: normal force law (docs/MODEL.md §2) and friction (docs/MODEL.md §3)"},
      {"contact.radial", "journal on the inner-ring bore"},
      {"contact.axial", "rotor shoulder on the inner ring's upper end face"},
      {"materials", "paper Table 2, plus the handbook values it leaves out"},
      {"materials.rotor", "carbon steel"},
      {"materials.ring", "GCr15 (SAE 52100) bearing steel"},
      {"materials.ball", "Si3N4 ceramic"},
      {"thermal", "thermal network (docs/MODEL.md §5)"},
      {"thermal.resistance", "fixed values for the paths of the heat network, where a study overrides the formula"},
      {"gaps", "radial gaps around the rotor that must not close, from the housing axis (docs/MODEL.md §13)"},
      {"braking", "what brakes the rotor in its run-down besides the TDB, drive tripped (docs/MODEL.md §14)"},
      {"environment", "surroundings of the machine"},
      {"simulation", "integration and summary of one drop"},
  };
  for (const Comment& comment : comments)
    if (section == comment.section) return comment.text;
  return "";
}

std::vector<std::string_view> Split(std::string_view key) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

std::string UnitLabel(const KeySpec& spec) {
  std::string label;
  switch (spec.kind) {
    case ValueKind::kBool:
      return "[true | false]";
    case ValueKind::kEnum:
      for (const std::string& name : spec.enum_names) label += (label.empty() ? "" : " | ") + name;
      return "[" + label + "]";
    default:
      return spec.SiUnit().empty() ? "[-]" : "[" + std::string(spec.SiUnit()) + "]";
  }
}

void AddLine(std::string* out, std::string_view left, std::string_view comment) {
  out->append(left);
  if (!comment.empty()) {
    const std::size_t pad = left.size() + 2 > kCommentColumn ? 2 : kCommentColumn - left.size();
    out->append(pad, ' ');
    out->append("# ");
    out->append(comment);
  }
  out->push_back('\n');
}

enum class Mode { kEffective, kTemplate };

bool IsReal(const KeySpec& spec) {
  return spec.kind == ValueKind::kNumber || spec.kind == ValueKind::kDerivedNumber ||
         spec.kind == ValueKind::kOptionalNumber;
}

// A value as a person writes it: a number in its engineering unit ("3000 rpm", "0.3 mm", "20 degC") where that
// reads back to the same double, else as FormatValue writes it (SI, true/false, an enum name, derived).
std::string ReadableText(const KeySpec& spec, const KeyValue& value) {
  if (value && IsReal(spec)) return ExactStudyText(spec.dimension, *value);
  return FormatValue(spec, value);
}

// The SI value of a key in its engineering unit, "3000 rpm"; empty where SI is what a person reads (kg, N/m, ...).
std::string Engineering(const KeySpec& spec, const KeyValue& value) {
  return value && IsReal(spec) ? InEngineeringUnit(spec.dimension, *value) : std::string();
}

// The comment of one key: [SI unit], the value in engineering units (the effective study, whose values are SI),
// the meaning, then how its value relates to the default.
std::string KeyComment(const KeySpec& spec, const StudyParameters& values, Mode mode) {
  const KeyValue value = spec.get(values);
  const std::string engineering = mode == Mode::kEffective ? Engineering(spec, value) : std::string();
  std::string comment = UnitLabel(spec) + (engineering.empty() ? "" : " = " + engineering + ";") + " " + spec.meaning;
  if (spec.kind == ValueKind::kOptionalNumber) {
    if (mode == Mode::kTemplate || !value) return comment + " (default none: " + spec.derived + ")";
    return comment + " (default none)";
  }
  if (spec.kind == ValueKind::kDerivedNumber) {
    if (mode == Mode::kTemplate) return comment + " (default: derived: " + spec.derived + ")";
    // derived when it is what the formula gives from the other values (also after a round trip, where the
    // value is written out explicitly): a property of the values alone, so the text is stable
    StudyParameters underived = values;
    spec.set(underived, std::nullopt);
    const KeyValue derived = spec.get(StudyParameters{ResolveDerivedDefaults(underived.model), underived.options});
    if (value == derived) return comment + "; derived: " + spec.derived;
    // some are derived inside the model (the thermal paths), so the edge has no number to show
    if (!derived) return comment + "; set (default: derived " + spec.derived + ")";
    return comment + "; set (derived default " + ReadableText(spec, derived) + ")";
  }
  const KeyValue fallback = spec.Default();
  if (mode == Mode::kTemplate || value != fallback) comment += " (default " + ReadableText(spec, fallback) + ")";
  return comment;
}

// The line of a table key: its rows (in SI in the effective study, in engineering units in the template) and
// `# [x unit, y unit] meaning`, with the default where it differs or in the template.
std::string TableLine(const TableKeySpec& spec, const StudyParameters& values, Mode mode, std::size_t depth,
                      std::string* comment) {
  const TableRows rows = spec.get(values);
  const std::string name(spec.key.substr(spec.key.rfind('.') + 1));
  *comment = fmt::format("[[{}, {}]]", SiUnitName(spec.x.dimension), SiUnitName(spec.y.dimension));
  // the effective study's SI rows as a person reads them, "= [[3000 rpm, 120 N*m], ...];"
  if (mode == Mode::kEffective && !rows.empty()) {
    auto reading = [](const TableColumn& column, double si) {
      const std::string engineering = InEngineeringUnit(column.dimension, si);
      if (!engineering.empty()) return engineering;
      const std::string_view unit = SiUnitName(column.dimension);
      return fmt::format("{:.5g}", si) + (unit.empty() ? "" : " " + std::string(unit));
    };
    std::string readings;
    for (const auto& [x, y] : rows)
      readings += fmt::format("{}[{}, {}]", readings.empty() ? "" : ", ", reading(spec.x, x), reading(spec.y, y));
    *comment += " = [" + readings + "];";
  }
  *comment += " " + spec.meaning;
  if (mode == Mode::kTemplate || rows != spec.Default())
    *comment += " (default []: " + spec.empty_means + ")";
  return std::string(2 * depth, ' ') + name + ": " + FormatTable(spec, rows, mode == Mode::kTemplate);
}

// {} is the value in r/min in the effective study (" = 25 rpm;"), nothing in the template
constexpr char kToleranceComment[] = "[rad/s]{} bisection tolerance of the limit speed (default 25 rpm)";
constexpr char kSpectrumComment[] =
    "[rad/s]{} waterfall lines kept: |whirl speed| <= this (default: 1.5 x the largest drop speed)";

// ---- the optimize section

// A value of the model key `key` in a section of a kind: the example of the template in its engineering unit
// (exactly), the effective study's in SI.
std::string SectionValue(const std::string& key, double value, bool example) {
  const KeySpec* spec = FindKey(key);
  return example && spec ? ReadableText(*spec, value) : FormatNumber(value);
}

// The engineering readings of the effective study's SI values of `key`, "0.15 mm, 0.5 mm, 0.3 mm" (empty in the
// template, whose values are in engineering units, and for keys read in SI).
std::string EngineeringList(const std::string& key, const std::vector<double>& values, bool example) {
  const KeySpec* spec = FindKey(key);
  if (example || !spec) return "";
  std::string list;
  for (const double value : values) {
    const std::string engineering = Engineering(*spec, value);
    if (engineering.empty()) return "";
    list += (list.empty() ? "" : ", ") + engineering;
  }
  return list;
}

// `optimize.uncertain` of a robust design, in SI (written only when the study has one: it is part of the study's
// fingerprint, so that a changed sample set is not replayed from an earlier run's evaluations)
std::string UncertainSectionYaml(const OptimizeUncertaintyDef& u) {
  std::string out;
  auto line = [&](const std::string& text, const std::string& comment) {
    out += comment.empty() ? text + "\n" : fmt::format("{:<60} # {}\n", text, comment);
  };
  auto bound = [](double value) { return std::isfinite(value) ? FormatNumber(value) : std::string(); };
  line("  uncertain:", "robust design: every design judged over a fixed sample set of these keys");
  line("    parameters:", "[SI] {key, lower, upper} uniform, or {key, mean, std} normal (lower/upper: truncation)");
  for (const OptimizeUncertainDef& p : u.parameters) {
    std::string fields = "key: " + p.key;
    if (p.normal) fields += ", mean: " + FormatNumber(p.mean) + ", std: " + FormatNumber(p.std_dev);
    if (std::isfinite(p.lower)) fields += ", lower: " + bound(p.lower);
    if (std::isfinite(p.upper)) fields += ", upper: " + bound(p.upper);
    line("      - {" + fields + "}", "");
  }
  line("    samples: " + std::to_string(u.samples), "the sample set's size");
  line(std::string("    sampling: ") + optim::SamplingName(u.sampling), "lhs (Latin hypercube) | sobol (digitally shifted)");
  line("    seed: " + std::to_string(u.seed), "the same seed, the same samples");
  line(fmt::format("    aggregate: {{objective: {}, constraints: {}}}", optim::SampleAggregationName(u.objective.aggregation),
                   optim::SampleAggregationName(u.constraints.aggregation)),
       "worst | mean | quantile, over the samples");
  if (u.objective.aggregation == optim::SampleAggregation::kQuantile ||
      u.constraints.aggregation == optim::SampleAggregation::kQuantile)
    line("    quantile: " + FormatNumber(u.objective.quantile), "[-] the level of aggregate: quantile");
  return out;
}

std::string OptimizeSectionYaml(const OptimizeDefinition& d, bool example) {
  std::string out = "\n";
  auto line = [&](const std::string& text, const std::string& comment) {
    out += comment.empty() ? text + "\n" : fmt::format("{:<60} # {}\n", text, comment);
  };
  line("optimize:", example ? "the design optimization: every design is judged on the scenarios below"
                            : "the design optimization, every value in SI");
  line("  scenarios:", "the drops every design is judged on: a name and model-key overrides");
  for (const OptimizeScenarioDef& s : d.scenarios) {
    std::string set, readings;
    for (const auto& [key, value] : s.set) {
      set += (set.empty() ? "" : ", ") + key + ": " + SectionValue(key, value, example);
      const std::string engineering = EngineeringList(key, {value}, example);
      if (!engineering.empty()) readings += (readings.empty() ? "" : ", ") + key + " " + engineering;
    }
    line(fmt::format("    - {{name: {}, set: {{{}}}}}", QuoteYaml(s.name), set), readings);
  }
  line("  design_variables:", example ? "any numeric model key, bounds, initial value (the baseline), linear | log"
                                      : "[SI] any numeric model key, bounds, initial value (the baseline), linear | log");
  for (const OptimizeVariableDef& v : d.variables) {
    const std::string readings = EngineeringList(v.key, {v.lower, v.upper, v.initial}, example);
    line(fmt::format("    - {{key: {}, lower: {}, upper: {}, initial: {}, scale: {}}}", v.key,
                     SectionValue(v.key, v.lower, example), SectionValue(v.key, v.upper, example),
                     SectionValue(v.key, v.initial, example), v.log_scale ? "log" : "linear"),
         readings.empty() ? "" : "lower, upper, initial: " + readings);
  }
  line("  objective:", "J = sum of weight * aggregate(metric) / reference; reference default: the baseline's");
  line("    terms:", "");
  for (const OptimizeTermDef& t : d.terms)
    line(fmt::format("      - {{metric: {}, weight: {}{}}}", t.metric, FormatNumber(t.weight),
                     t.reference ? ", reference: " + FormatNumber(*t.reference) : std::string()),
         "");
  line(std::string("    aggregate: ") + optim::AggregationName(d.aggregate), "[max | mean] over the scenarios");
  if (d.constraints.empty()) {
    line("  constraints: []", "metric aggregate <= max: or >= min: a limit");
  } else {
    line("  constraints:", "metric aggregate <= max: or >= min: a limit [metric's unit]; aggregate default: worst");
    for (const OptimizeConstraintDef& c : d.constraints)
      line(fmt::format("    - {{metric: {}, {}: {}{}}}", c.metric, c.at_most ? "max" : "min", FormatNumber(c.limit),
                       c.aggregate ? std::string(", aggregate: ") + optim::AggregationName(*c.aggregate) : std::string()),
           "");
  }
  if (!d.uncertain.parameters.empty()) out += UncertainSectionYaml(d.uncertain);
  if (example)  // robust design, documented but off: every design would cost S x (1 + samples) drops
    line("  # uncertain: {parameters: [{key: contact.friction, lower: 0.1, upper: 0.3}], samples: 6, seed: 1}",
         "robust design (README): {key, lower, upper} or {key, mean, std}; sampling lhs | sobol; aggregate "
         "worst | mean | quantile (quantile: 0.9)");
  if (d.pareto)
    line(fmt::format("  pareto: {{metric: {}, aggregate: {}, points: {}}}", d.pareto->metric,
                     optim::AggregationName(d.pareto->aggregate), d.pareto->points),
         "a front of the objective against this metric (epsilon-constraint solves)");
  line("  optimizer:", "LN_COBYLA | LN_BOBYQA | LN_SBPLX | LN_NELDERMEAD | GN_DIRECT_L | GN_CRS2_LM | GN_ISRES | "
                       "GN_MLSL_LDS | AUGLAG | IPOPT");
  line(std::string("    algorithm: ") + optim::AlgorithmName(d.algorithm), "");
  line(std::string("    local_algorithm: ") + optim::AlgorithmName(d.local_algorithm), "of GN_MLSL_LDS and AUGLAG");
  line("    max_evaluations: " + std::to_string(d.max_evaluations), "distinct designs, the baseline included");
  line("    max_time: " + FormatNumber(d.max_time_s), "[s] wall time; 0: unlimited");
  line("    xtol_rel: " + FormatNumber(d.xtol_rel), "[-] relative change of the scaled design");
  line("    ftol_rel: " + FormatNumber(d.ftol_rel), "[-] relative change of the objective");
  line("    initial_step: " + FormatNumber(d.initial_step), "[-] fraction of each box width; 0: NLopt's choice");
  line("    feasibility_tolerance: " + FormatNumber(d.feasibility_tolerance), "[-] on the normalized constraints");
  return out;
}

OptimizeDefinition ExampleOptimizeDefinition() {
  OptimizeDefinition d;
  d.scenarios = {{"drop_3000rpm", {{"rotor.drop_speed", 3000 * kRpm}}},
                 {"drop_6000rpm", {{"rotor.drop_speed", 6000 * kRpm}}}};
  d.variables = {{"tdb.radial_clearance", 0.15e-3, 0.5e-3, 0.3e-3, false},
                 {"tdb.support.radial_stiffness", 1e8, 2e9, 8.335e8, true}};
  d.terms = {{"peak_radial_force_N", 1, std::nullopt}};
  d.constraints = {{"temperature_rise_K.inner_ring", true, 60, std::nullopt}};
  return d;
}

// ---- the calibrate section

namespace cal = tdb::calibration;

std::string Num(double value) { return std::isfinite(value) ? FormatNumber(value) : (value > 0 ? ".inf" : ".nan"); }

std::string ResidualYaml(const std::string& head, const cal::TimeSeriesResidual& s,
                         const std::vector<CalibrateDrop>& drops) {
  std::string out = fmt::format("{}{{channel: {}, sigma: {}, from: {}", head, s.channel, Num(s.sigma), Num(s.t_begin));
  if (std::isfinite(s.t_end)) out += ", until: " + Num(s.t_end);
  out += fmt::format(", estimate_offset: {}", s.estimate_offset ? "true" : "false");
  if (s.estimate_gain) out += ", estimate_gain: true";
  if (s.drop != cal::kEveryDrop) out += fmt::format(", drop: {}", s.drop);
  if (!s.windows.empty()) {
    // each drop by its name, or its index when it has none (a name is never another drop's index)
    std::string windows;
    for (const cal::TimeSeriesResidual::DropWindow& w : s.windows) {
      const std::string& name = w.drop < drops.size() ? drops[w.drop].name : std::string();
      windows += fmt::format("{}{}: [{}, {}]", windows.empty() ? "" : ", ",
                             name.empty() ? std::to_string(w.drop) : QuoteYaml(name), Num(w.t_begin), Num(w.t_end));
    }
    out += ", windows: {" + windows + "}";
  }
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
      # name: ca02                           # optional: the drop's name in messages and the report (default: the file's)
      # duration: 60 ms                      # simulated time; default: the recording's length (its last sample)
      # estimate_time_offset: true           # fit the recording's trigger delay (its sample at t is the model at
      # time_offset_bound: 2 ms              #   t + delay), |delay| <= the bound (default 2 ms)
  parameters:                                # the fitted keys: any numeric model key, bounds in its units
    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.3 s/m}
    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 3e9 N/m, scale: log}
  time_series:                               # (simulated - measured) / sigma at every sample in [from, until]
    - {channel: z, sigma: 1 um, until: 60 ms, estimate_offset: true}           # sigma: the sensor noise
    - {channel: axial_force, sigma: 200 N, until: 60 ms, estimate_offset: true}
    # - {channel: z, sigma: 1 um, estimate_gain: true, windows: {ca02: [0 ms, 40 ms], 1: [5 ms, 60 ms]}}
    #   estimate_gain: one gain per channel, all drops; windows: a drop's own [from, until], by name or index
  features:                                  # first_axial_impact_time, peak_axial_force, bounce_times,
    - {kind: first_axial_impact_time, sigma: 0.05 ms}   # ring_spinup_time, settled_whirl_speed, settled_orbit_radius
  loss: {kind: none}                         # none | huber | cauchy (with scale: in sigmas) against outliers
  max_iterations: 30                         # Levenberg-Marquardt iterations
  relative_tolerance: 1e-6                   # integrator tolerance of every fitted simulation (smooth differences)
  validation: {kind: leave_one_drop_out, samples: 32}   # or none: fit on all but one drop, predict the held-out one
  jacobian: central_differences              # | sensitivities | sensitivities_at_estimate (the covariance's exact)
  profile: {points_per_side: 6}              # profile likelihood of each parameter (false: none)
  multistart: {starts: 4}                    # fits from a space-filling design of starts (false: the given one)
  # posterior: {steps: 400}                  # optional Bayesian posterior by MCMC (walkers x steps simulations)
)";

std::string CalibrateSectionYaml(const CalibrateDefinition* definition) {
  if (!definition) return kTemplateSection;
  std::string out =
      "\n# The calibration (SI; file paths absolute): the sections above are the base model, each fitted key starts "
      "at `initial`.\ncalibrate:\n  drops:\n";
  for (const CalibrateDrop& drop : definition->drops) {
    out += "    - file: " + QuoteYaml(drop.file) + "\n";
    if (!drop.name.empty()) out += "      name: " + QuoteYaml(drop.name) + "\n";
    if (!drop.set.empty()) {
      std::string set, readings;
      for (const auto& [key, value] : drop.set) {
        set += (set.empty() ? "" : ", ") + key + ": " + Num(value);
        const std::string engineering = EngineeringList(key, {value}, false);
        if (!engineering.empty()) readings += (readings.empty() ? "" : ", ") + key + " " + engineering;
      }
      out += "      set: {" + set + "}" + (readings.empty() ? "" : "  # " + readings) + "\n";
    }
    out += "      columns:\n";
    std::vector<ColumnMap> maps = {drop.time};
    maps.insert(maps.end(), drop.channels.begin(), drop.channels.end());
    for (const ColumnMap& map : maps)
      out += fmt::format("        {}: {{column: {}, unit: {}, offset: {}}}\n", map.channel, QuoteYaml(map.column),
                         QuoteYaml(map.unit), Num(map.offset_si));
    out += "      duration: " + Num(drop.duration) + "\n";
    if (drop.estimate_time_offset)
      out += "      estimate_time_offset: true\n      time_offset_bound: " + Num(drop.time_offset_bound) + "\n";
  }
  out += "  parameters:\n";
  for (const CalibrateParameter& p : definition->parameters) {
    const std::string readings = EngineeringList(p.key, {p.lower, p.upper, p.initial}, false);
    out += fmt::format("    - {{key: {}, lower: {}, upper: {}, initial: {}, scale: {}}}{}\n", p.key, Num(p.lower),
                       Num(p.upper), Num(p.initial), p.log_scale ? "log" : "linear",
                       readings.empty() ? "" : "  # lower, upper, initial: " + readings);
  }
  if (!definition->time_series.empty()) out += "  time_series:\n";
  for (const cal::TimeSeriesResidual& s : definition->time_series) out += ResidualYaml("    - ", s, definition->drops);
  if (!definition->features.empty()) out += "  features:\n";
  for (const cal::FeatureResidual& f : definition->features) out += FeatureYaml("    - ", f);
  const cal::CalibrationOptions& o = definition->options;
  out += fmt::format("  loss: {{kind: {}, scale: {}}}\n", cal::RobustLossName(o.loss), Num(o.loss_scale));
  out += fmt::format("  max_iterations: {}\n", o.max_iterations);
  out += "  relative_tolerance: " + Num(o.relative_tolerance) + "\n";
  out += fmt::format("  threads: {}\n", o.threads);
  if (o.profile_points > 0)
    out += fmt::format("  profile: {{points_per_side: {}, max_iterations: {}}}\n", o.profile_points,
                       o.profile_max_iterations);
  else
    out += "  profile: false\n";
  out += fmt::format("  multistart: {{starts: {}, seed: {}}}\n", o.starts, o.multistart_seed);
  if (o.posterior.steps > 0)
    out += fmt::format("  posterior: {{steps: {}, walkers: {}, burn_in: {}, seed: {}}}\n", o.posterior.steps,
                       o.posterior.walkers, Num(o.posterior.burn_in), o.posterior.seed);
  const cal::ValidationOptions& v = definition->validation;
  out += fmt::format("  validation: {{kind: {}, samples: {}, seed: {}}}\n", cal::ValidationModeName(v.mode), v.samples, v.seed);
  out += fmt::format("  jacobian: {}\n", cal::JacobianMethodName(o.jacobian));
  return out;
}

// The sweep section: in the effective study every value of the grid in SI, in the template an example range.
void WriteSweepSection(const Study& study, Mode mode, std::string* out) {
  const SweepDefinition& sweep = study.sweep;
  out->append("\n");
  if (mode == Mode::kTemplate) {
    AddLine(out, "sweep:", "the cases: a grid over one or two model keys; the sections above are the base case");
    AddLine(out, "  parameters:", "one or two keys; the grid is their product, the first varying slowest");
    AddLine(out, "    - key: rotor.drop_speed", "any numeric model key");
    AddLine(out, "      from: 1000 rpm", "a range: from and to (both included) and step or count,");
    AddLine(out, "      to: 8000 rpm", "or a list of values instead: values: [1000 rpm, 3000 rpm, 6000 rpm]");
    AddLine(out, "      count: 15", "[-] number of values (or step: 500 rpm)");
    AddLine(out, "  limit_speed_tolerance: 25 rpm", fmt::format(kToleranceComment, ""));
    AddLine(out, "  spectrum_max_frequency: derived", fmt::format(kSpectrumComment, ""));
    return;
  }
  AddLine(out, "sweep:",
          fmt::format("{} cases: the grid of the keys below over the base case above", sweep.CaseCount()));
  AddLine(out, "  parameters:", "the grid is their product, the first varying slowest");
  for (const SweepParameter& parameter : sweep.parameters) {
    const KeySpec* spec = FindKey(parameter.key);
    AddLine(out, "    - key: " + parameter.key, spec ? UnitLabel(*spec) + " " + spec->meaning : "");
    AddLine(out, "      values:", fmt::format("{} values", parameter.values.size()));
    for (const double value : parameter.values)
      AddLine(out, "        - " + (spec ? FormatValue(*spec, value) : FormatNumber(value)),
              spec ? Engineering(*spec, value) : std::string());
  }
  auto speed = [](double value) { return " = " + InEngineeringUnit(Dimension::kAngularSpeed, value) + ";"; };
  AddLine(out, "  limit_speed_tolerance: " + FormatNumber(sweep.limit_speed_tolerance),
          fmt::format(kToleranceComment, speed(sweep.limit_speed_tolerance)));
  AddLine(out, "  spectrum_max_frequency: " + FormatNumber(sweep.spectrum_max_frequency),
          fmt::format(kSpectrumComment, speed(sweep.spectrum_max_frequency)));
}

std::string WriteStudy(const Study& study, Mode mode) {
  std::string out;
  if (mode == Mode::kEffective) {
    out +=
        "# The effective study: every model key in SI units, defaults filled in and derived values resolved.\n"
        "# `tdb run` on this file repeats the run. Each key's comment: [SI unit] = the value in engineering units;\n"
        "# meaning.\n";
  } else {
    out +=
        "# A tdb study, written by `tdb init`: every model key at its default, grouped by section.\n"
        "# Change what your case needs and delete the rest: a key left out keeps its default.\n"
        "# A bare number is SI; a string \"<number> <unit>\" converts, e.g. 0.3 mm, 3000 rpm, 190 mm, 8.335e8 N/m.\n"
        "# Values are in engineering units (rpm, mm, deg, degC, GPa); each comment's [unit] is the SI unit that a\n"
        "# bare number is read in. Units: ";
    std::string units;
    for (const Unit& unit : AllUnits()) units += (units.empty() ? "" : ", ") + std::string(unit.name);
    out += units + ".\n";
    out +=
        "# A key at `derived` is computed from the others (the comment says how) unless you give a number.\n"
        "# `tdb check FILE` validates it and prints the effective study; `tdb run FILE` runs it.\n";
    if (study.kind == StudyKind::kSweep)
      out +=
          "# A sweep: the model sections are the base case; the sweep section at the end says which keys vary.\n"
          "# Each case is one drop, written to DIR/cases/NNN/; DIR/summary.json has every case and the limit\n"
          "# speed, waterfall and force/heating trends along the drop speed. A rerun with the same -o resumes.\n";
  }

  out += "\n";
  AddLine(&out, "study:", SectionComment("study"));
  AddLine(&out, "  name: " + QuoteYaml(study.name), "the run writes to runs/<name>/ unless -o says otherwise");
  static const char* kKindMeaning[] = {"simulate: one drop", "sweep: a grid of drops",
                                       "optimize: the design that minimizes the objective over the scenarios",
                                       "calibrate: model keys fitted to measured drops"};
  AddLine(&out, std::string("  kind: ") + StudyKindName(study.kind),
          std::string("[simulate | sweep | optimize | calibrate] what the study does; ") +
              kKindMeaning[static_cast<int>(study.kind)]);
  AddLine(&out, "  description: " + QuoteYaml(study.description), "free text");

  const StudyParameters values =
      mode == Mode::kEffective
          ? StudyParameters{ResolveDerivedDefaults(study.parameters.model), study.parameters.options}
          : study.parameters;
  // a table key is written after the last number key of its section
  std::vector<std::pair<std::size_t, const TableKeySpec*>> tables_after;
  for (const TableKeySpec& table : TableKeys()) {
    const std::string section = table.key.substr(0, table.key.rfind('.') + 1);
    std::size_t last = 0;
    for (std::size_t i = 0; i < ModelKeys().size(); ++i)
      if (ModelKeys()[i].key.compare(0, section.size(), section) == 0) last = i;
    tables_after.emplace_back(last, &table);
  }
  std::vector<std::string_view> open;  // the sections of the previous key
  const bool single_plane = values.model.rotor.configuration == RotorConfiguration::kSinglePlane;
  for (std::size_t index = 0; index < ModelKeys().size(); ++index) {
    const KeySpec& spec = ModelKeys()[index];
    // the rigid rotor's keys mean nothing to a single-plane study (read back, they take their defaults)
    if (single_plane && RigidRotorOnlyKey(spec.key)) continue;
    const std::vector<std::string_view> parts = Split(spec.key);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    if (common == 0) out += "\n";  // a blank line between top-level sections
    for (std::size_t depth = common; depth + 1 < parts.size(); ++depth) {
      const std::string section(spec.key.substr(0, parts[depth].data() + parts[depth].size() - spec.key.data()));
      AddLine(&out, std::string(2 * depth, ' ') + std::string(parts[depth]) + ":", SectionComment(section));
    }
    open.assign(parts.begin(), parts.end() - 1);
    // the template in engineering units (exactly the default), the effective study in SI
    const KeyValue value = spec.get(values);
    const std::string left = std::string(2 * (parts.size() - 1), ' ') + std::string(parts.back()) + ": " +
                             (mode == Mode::kTemplate ? ReadableText(spec, value) : FormatValue(spec, value));
    AddLine(&out, left, KeyComment(spec, values, mode));
    for (const auto& [after, table] : tables_after) {
      if (after != index) continue;
      std::string comment;
      const std::string line = TableLine(*table, values, mode, parts.size() - 1, &comment);
      AddLine(&out, line, comment);
    }
  }
  if (study.kind == StudyKind::kSweep) WriteSweepSection(study, mode, &out);
  if (study.kind == StudyKind::kOptimize)
    out += OptimizeSectionYaml(mode == Mode::kTemplate ? ExampleOptimizeDefinition() : study.optimize,
                               mode == Mode::kTemplate);
  if (study.kind == StudyKind::kCalibrate)
    out += CalibrateSectionYaml(mode == Mode::kTemplate ? nullptr : study.calibrate.get());
  return out;
}

}  // namespace

std::string QuoteYaml(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': quoted += "\\\""; break;
      case '\\': quoted += "\\\\"; break;
      case '\n': quoted += "\\n"; break;
      case '\t': quoted += "\\t"; break;
      case '\r': quoted += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          quoted += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
        } else {
          quoted += c;
        }
    }
  }
  return quoted + "\"";
}

std::string EffectiveStudyYaml(const Study& study) { return WriteStudy(study, Mode::kEffective); }

std::string StudyTemplateYaml(const std::string& name, StudyKind kind) {
  Study study;
  study.name = name;
  study.kind = kind;
  study.description = "";
  return WriteStudy(study, Mode::kTemplate);
}

}  // namespace tdb::cli
