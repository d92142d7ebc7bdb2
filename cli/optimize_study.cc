#include "cli/optimize_study.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cli/effective_study.h"
#include "cli/study_loader.h"
#include "study/model_keys.h"
#include "study/units.h"
#include "optim/design_problem.h"
#include "optim/optimizer.h"
#include "study/optimize_problem.h"

namespace tdb::cli {
namespace {

struct Parser {
  std::string source;
  int line = 1, column = 1;
  std::map<std::string, std::string> where;  // key path below "optimize." -> "FILE:LINE:COL"

  std::string At(const YAML::Node& node) const {
    if (node.IsDefined() && node.Mark().line >= 0)
      return fmt::format("{}:{}:{}", source, node.Mark().line + 1, node.Mark().column + 1);
    return fmt::format("{}:{}:{}", source, line, column);
  }
  [[noreturn]] void Fail(const std::string& at, const std::string& key, const std::string& message) const {
    throw InputError(fmt::format("{}: {}: {}", at, key, message));
  }
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key, const std::string& message) const {
    Fail(At(node), key, message);
  }
  void Note(const std::string& path, const YAML::Node& node) { where[path] = At(node); }

  // the map's keys must be among `known`
  void CheckKeys(const YAML::Node& map, const std::string& key, const std::vector<std::string>& known) {
    if (!map.IsMap()) Fail(map, key, "expected a map");
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(it->first, key + "." + name, fmt::format("unknown key; the keys of '{}' are: {}", key, list));
      }
    }
  }

  std::string Text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected a scalar");
    return node.Scalar();
  }

  // a number with an optional unit; `dimension` checked when given
  double Quantity(const YAML::Node& node, const std::string& key, std::optional<Dimension> dimension) const {
    const std::string text = Text(node, key);
    const auto split = SplitNumberAndUnit(text);
    if (!split) Fail(node, key, fmt::format("expected a number, got '{}'", text));
    if (split->unit.empty()) return split->number;
    const Unit* unit = FindUnit(split->unit);
    if (!unit) Fail(node, key, fmt::format("unknown unit '{}'", split->unit));
    if (dimension && unit->dimension != *dimension &&
        !(*dimension == Dimension::kContactStiffness &&
          (unit->dimension == Dimension::kStiffness || unit->dimension == Dimension::kHertzStiffness)))
      Fail(node, key,
           fmt::format("'{}' is not a unit of {} (use {})", split->unit, DimensionDescription(*dimension),
                       JoinedUnitNamesFor(*dimension)));
    const auto si = ToSi(*unit, split->number_text);
    if (!si) Fail(node, key, fmt::format("'{}' is not a finite number", text));
    return *si;
  }

  const KeySpec& ModelKey(const YAML::Node& node, const std::string& key) const {
    const std::string name = Text(node, key);
    const KeySpec* spec = FindKey(name);
    if (!spec) {
      const std::string suggestion = SuggestKey(name);
      Fail(node, key,
           fmt::format("'{}' is not a model key{}", name,
                       suggestion.empty() ? std::string(" (`tdb init` lists every key)")
                                          : fmt::format("; did you mean '{}'?", suggestion)));
    }
    if (spec->kind != ValueKind::kNumber && spec->kind != ValueKind::kDerivedNumber)
      Fail(node, key, fmt::format("'{}' is not a numeric model key", name));
    if (name.rfind("simulation.", 0) == 0)
      Fail(node, key, fmt::format("'{}' is a simulation setting shared by every design, not a design key", name));
    return *spec;
  }

  double ModelValue(const KeySpec& spec, const YAML::Node& node, const std::string& key) const {
    const double value = Quantity(node, key, spec.dimension);
    if (!spec.range.Contains(value))
      Fail(node, key, fmt::format("{} must be {}", FormatNumber(value), spec.range.Describe(spec.SiUnit())));
    return value;
  }
};

// The location of a library key path: the path, or its nearest recorded parent.
std::string Locate(const std::map<std::string, std::string>& where, std::string path, const std::string& fallback) {
  while (!path.empty()) {
    const auto it = where.find(path);
    if (it != where.end()) return it->second;
    const std::size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos) break;
    path = path.substr(0, cut);
  }
  return fallback;
}

}  // namespace

OptimizeDefinition ParseOptimizeSection(const YAML::Node& node, const std::string& source, int line, int column,
                                        const StudyParameters& base) {
  Parser p;
  p.source = source;
  p.line = line;
  p.column = column;
  const std::string section_at = fmt::format("{}:{}:{}", source, line, column);
  OptimizeDefinition d;
  if (!node.IsMap())
    p.Fail(section_at, "optimize",
           "is a section: expected scenarios, design_variables, objective, constraints, optimizer beneath it");
  p.CheckKeys(node, "optimize", {"scenarios", "design_variables", "objective", "constraints", "optimizer"});

  // scenarios
  const YAML::Node scenarios = node["scenarios"];
  if (scenarios) {
    if (!scenarios.IsSequence()) p.Fail(scenarios, "optimize.scenarios", "expected a list of {name, set}");
    std::set<std::string> names;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      const std::string key = fmt::format("optimize.scenarios[{}]", i);
      const YAML::Node s = scenarios[i];
      p.CheckKeys(s, key, {"name", "set"});
      p.Note(fmt::format("scenarios[{}]", i), s);
      OptimizeScenarioDef scenario;
      if (!s["name"]) p.Fail(s, key, "needs a name");
      scenario.name = p.Text(s["name"], key + ".name");
      if (scenario.name.empty() || !names.insert(scenario.name).second)
        p.Fail(s["name"], key + ".name", fmt::format("'{}' is empty or used twice", scenario.name));
      if (const YAML::Node set = s["set"]) {
        if (!set.IsMap()) p.Fail(set, key + ".set", "expected a map of model keys and values");
        for (auto it = set.begin(); it != set.end(); ++it) {
          const std::string k = key + ".set." + it->first.Scalar();
          const KeySpec& spec = p.ModelKey(it->first, k);
          scenario.set.emplace_back(spec.key, p.ModelValue(spec, it->second, k));
        }
      }
      d.scenarios.push_back(std::move(scenario));
    }
  } else {
    d.scenarios.push_back({"base", {}});
  }

  // design variables
  const YAML::Node variables = node["design_variables"];
  if (!variables || !variables.IsSequence() || variables.size() == 0)
    p.Fail(variables ? p.At(variables) : section_at, "optimize.design_variables",
           "expected a list of {key, lower, upper, initial, scale}");
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const std::string key = fmt::format("optimize.design_variables[{}]", i);
    const std::string path = fmt::format("design_variables[{}]", i);
    const YAML::Node v = variables[i];
    p.CheckKeys(v, key, {"key", "lower", "upper", "initial", "scale"});
    p.Note(path, v);
    for (const char* field : {"key", "lower", "upper"})
      if (!v[field]) p.Fail(v, key, fmt::format("needs '{}'", field));
    OptimizeVariableDef variable;
    const KeySpec& spec = p.ModelKey(v["key"], key + ".key");
    p.Note(path + ".key", v["key"]);
    variable.key = spec.key;
    for (std::size_t j = 0; j < d.variables.size(); ++j)
      if (d.variables[j].key == spec.key)
        p.Fail(v["key"], key + ".key", fmt::format("'{}' is design_variables[{}] already", spec.key, j));
    variable.lower = p.ModelValue(spec, v["lower"], key + ".lower");
    p.Note(path + ".lower", v["lower"]);
    variable.upper = p.ModelValue(spec, v["upper"], key + ".upper");
    p.Note(path + ".upper", v["upper"]);
    if (!(variable.lower < variable.upper))
      p.Fail(v["upper"], key + ".upper",
             fmt::format("{} must be > lower {} ({}): the bounds are in the wrong order", FormatNumber(variable.upper),
                         FormatNumber(variable.lower), spec.key));
    if (v["scale"]) {
      const std::string scale = p.Text(v["scale"], key + ".scale");
      if (scale != "linear" && scale != "log")
        p.Fail(v["scale"], key + ".scale", fmt::format("must be linear or log, got '{}'", scale));
      variable.log_scale = scale == "log";
      p.Note(path + ".scaling", v["scale"]);
      if (variable.log_scale && !(variable.lower > 0))
        p.Fail(v["lower"], key + ".lower", "a log-scaled variable needs lower > 0");
    }
    if (v["initial"]) {
      variable.initial = p.ModelValue(spec, v["initial"], key + ".initial");
      p.Note(path + ".initial", v["initial"]);
    } else {
      const KeyValue value = spec.get(base);
      if (!value)
        p.Fail(v, key + ".initial", fmt::format("'{}' is derived in the model: give an initial value", spec.key));
      variable.initial = *value;
    }
    if (variable.initial < variable.lower || variable.initial > variable.upper)
      p.Fail(v["initial"] ? v["initial"] : v, key + ".initial",
             fmt::format("{} is outside the bounds [{}, {}] ({})", FormatNumber(variable.initial),
                         FormatNumber(variable.lower), FormatNumber(variable.upper), spec.key));
    d.variables.push_back(variable);
  }

  // objective
  const YAML::Node objective = node["objective"];
  if (!objective) p.Fail(section_at, "optimize.objective", "missing: {terms: [{metric, weight}], aggregate}");
  p.CheckKeys(objective, "optimize.objective", {"terms", "aggregate", "metric"});
  p.Note("objective", objective);
  if (objective["metric"]) {
    OptimizeTermDef term;
    term.metric = p.Text(objective["metric"], "optimize.objective.metric");
    p.Note("objective.terms[0].metric", objective["metric"]);
    d.terms.push_back(term);
  }
  if (const YAML::Node terms = objective["terms"]) {
    if (!terms.IsSequence()) p.Fail(terms, "optimize.objective.terms", "expected a list of {metric, weight}");
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const std::string key = fmt::format("optimize.objective.terms[{}]", i);
      const std::string path = fmt::format("objective.terms[{}]", d.terms.size());
      const YAML::Node t = terms[i];
      p.CheckKeys(t, key, {"metric", "weight", "reference"});
      p.Note(path, t);
      if (!t["metric"]) p.Fail(t, key, "needs 'metric'");
      OptimizeTermDef term;
      term.metric = p.Text(t["metric"], key + ".metric");
      p.Note(path + ".metric", t["metric"]);
      if (t["weight"]) term.weight = p.Quantity(t["weight"], key + ".weight", Dimension::kDimensionless);
      p.Note(path + ".weight", t["weight"]);
      if (t["reference"]) term.reference = p.Quantity(t["reference"], key + ".reference", std::nullopt);
      p.Note(path + ".reference", t["reference"]);
      d.terms.push_back(term);
    }
  }
  if (d.terms.empty()) p.Fail(p.At(objective), "optimize.objective", "needs at least one term");
  if (objective["aggregate"]) {
    const std::string aggregate = p.Text(objective["aggregate"], "optimize.objective.aggregate");
    if (aggregate != "max" && aggregate != "mean")
      p.Fail(objective["aggregate"], "optimize.objective.aggregate",
             fmt::format("must be max or mean, got '{}'", aggregate));
    d.aggregate = aggregate == "mean" ? optim::Aggregation::kMean : optim::Aggregation::kMax;
  }

  // constraints
  if (const YAML::Node constraints = node["constraints"]) {
    if (!constraints.IsSequence())
      p.Fail(constraints, "optimize.constraints", "expected a list of {metric, max | min, aggregate}");
    for (std::size_t i = 0; i < constraints.size(); ++i) {
      const std::string key = fmt::format("optimize.constraints[{}]", i);
      const std::string path = fmt::format("constraints[{}]", i);
      const YAML::Node c = constraints[i];
      p.CheckKeys(c, key, {"metric", "max", "min", "aggregate"});
      p.Note(path, c);
      if (!c["metric"]) p.Fail(c, key, "needs 'metric'");
      if (bool(c["max"]) == bool(c["min"])) p.Fail(c, key, "needs one of 'max' (<= limit) or 'min' (>= limit)");
      OptimizeConstraintDef constraint;
      constraint.metric = p.Text(c["metric"], key + ".metric");
      p.Note(path + ".metric", c["metric"]);
      constraint.at_most = bool(c["max"]);
      const YAML::Node limit = c["max"] ? c["max"] : c["min"];
      constraint.limit = p.Quantity(limit, key + (constraint.at_most ? ".max" : ".min"), std::nullopt);
      p.Note(path + ".limit", limit);
      if (c["aggregate"]) {
        const std::string aggregate = p.Text(c["aggregate"], key + ".aggregate");
        for (const optim::Aggregation a : {optim::Aggregation::kMax, optim::Aggregation::kMean, optim::Aggregation::kMin})
          if (aggregate == optim::AggregationName(a)) constraint.aggregate = a;
        if (!constraint.aggregate)
          p.Fail(c["aggregate"], key + ".aggregate", fmt::format("must be max, mean or min, got '{}'", aggregate));
      }
      d.constraints.push_back(constraint);
    }
  }

  // optimizer
  if (const YAML::Node o = node["optimizer"]) {
    p.CheckKeys(o, "optimize.optimizer",
                {"algorithm", "local_algorithm", "max_evaluations", "max_time", "xtol_rel", "ftol_rel",
                 "initial_step", "feasibility_tolerance"});
    p.Note("optimizer", o);
    for (const char* name : {"algorithm", "local_algorithm"}) {
      if (!o[name]) continue;
      const std::string key = std::string("optimize.optimizer.") + name;
      std::string text = p.Text(o[name], key);
      const auto algorithm = optim::AlgorithmFromName(text);
      if (!algorithm) {
        std::string list;
        for (const optim::Algorithm a : optim::AllAlgorithms())
          list += (list.empty() ? "" : ", ") + std::string(optim::AlgorithmName(a));
        p.Fail(o[name], key, fmt::format("unknown algorithm '{}'; one of {}", text, list));
      }
      (std::string(name) == "algorithm" ? d.algorithm : d.local_algorithm) = *algorithm;
    }
    if (o["max_evaluations"]) {
      const double n = p.Quantity(o["max_evaluations"], "optimize.optimizer.max_evaluations", Dimension::kDimensionless);
      if (!(n >= 1) || n != std::floor(n) || n > 1e7)
        p.Fail(o["max_evaluations"], "optimize.optimizer.max_evaluations", "must be a whole number >= 1");
      d.max_evaluations = static_cast<int>(n);
    }
    auto number = [&](const char* name, double* out, std::optional<Dimension> dimension) {
      if (!o[name]) return;
      const std::string key = std::string("optimize.optimizer.") + name;
      *out = p.Quantity(o[name], key, dimension);
      if (!(*out >= 0)) p.Fail(o[name], key, "must be >= 0");
    };
    number("max_time", &d.max_time_s, Dimension::kTime);
    number("xtol_rel", &d.xtol_rel, Dimension::kDimensionless);
    number("ftol_rel", &d.ftol_rel, Dimension::kDimensionless);
    number("initial_step", &d.initial_step, Dimension::kDimensionless);
    number("feasibility_tolerance", &d.feasibility_tolerance, Dimension::kDimensionless);
  }
  const std::string optimizer_at = Locate(p.where, "optimizer", section_at);
  std::string why;
  if (!OptimizerOptionsOf(d, 0).IsValid(&why)) p.Fail(optimizer_at, "optimize.optimizer", why);

  // the rest: the library's rules (metric names, ...), located
  const optim::DesignProblem problem = BuildDesignProblem(d, base);
  if (const auto issue = optim::FindProblem(problem))
    p.Fail(Locate(p.where, issue->key, section_at), "optimize." + issue->key, issue->message);
  return d;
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
    std::string set;
    for (const auto& [key, value] : s.set) set += (set.empty() ? "" : ", ") + key + ": " + FormatNumber(value);
    line(fmt::format("    - {{name: {}, set: {{{}}}}}", QuoteYaml(s.name), set), "");
  }
  line("  design_variables:", "[SI] any numeric model key, bounds, initial value (the baseline), linear | log");
  for (const OptimizeVariableDef& v : d.variables)
    line(fmt::format("    - {{key: {}, lower: {}, upper: {}, initial: {}, scale: {}}}", v.key, FormatNumber(v.lower),
                     FormatNumber(v.upper), FormatNumber(v.initial), v.log_scale ? "log" : "linear"),
         "");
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

}  // namespace tdb::cli
