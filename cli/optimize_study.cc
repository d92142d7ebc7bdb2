#include "cli/optimize_study.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <set>

#include <fmt/format.h>

#include "cli/input_error.h"
#include "optim/design_problem.h"
#include "optim/optimizer.h"
#include "study/model_keys.h"
#include "study/optimize_problem.h"
#include "study/units.h"

namespace tdb::cli {

using namespace ::tdb::study;  // the key registry and the units, throughout this file
namespace {

// what a design variable, and a scenario's set, may be
const ModelKeyUse kDesignKey{/*integers=*/false, /*simulation=*/false, "the optimizer varies real numbers"};
const ModelKeyUse kScenarioKey{/*integers=*/false, /*simulation=*/false, "a scenario sets real numbers"};

// The location of a library key path ("design_variables[1].upper"): the path, or its nearest recorded parent.
Location Locate(const std::map<std::string, Location>& where, std::string path, const Location& fallback) {
  while (!path.empty()) {
    const auto it = where.find(path);
    if (it != where.end()) return it->second;
    const std::size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos) break;
    path = path.substr(0, cut);
  }
  return fallback;
}

// A metric that is a category (whirl_state), a 0/1 indicator (is_<state>, thermal_runaway) or a count of the
// solver's: steps, not a slope, so an optimizer cannot descend it. It may be a constraint, not an objective term.
bool IsContinuousMetric(const std::string& name) {
  if (name == "whirl_state" || name == "thermal_runaway" || name.rfind("is_", 0) == 0) return false;
  if (name == "solver.steps" || name == "solver.rhs_evaluations" || name == "solver.events") return false;
  // the integration's own choice, not a property of the design
  if (name == "max_speedup") return false;
  return true;
}

// An objective term's metric: a known metric that is not continuous is refused with the ones that may be terms
// (an unknown one is left to the library's check, which suggests a name).
void CheckObjectiveMetric(const YamlNode& metric) {
  const std::string name = Text(metric);
  const std::vector<std::string> names = optim::DesignMetricNames();
  if (std::find(names.begin(), names.end(), name) == names.end() || IsContinuousMetric(name)) return;
  std::vector<std::string> allowed;
  for (const std::string& candidate : names)
    if (IsContinuousMetric(candidate)) allowed.push_back(candidate);
  const char* what = name == "whirl_state"                 ? "a category (the index of a whirl state)"
                     : name.rfind("solver.", 0) == 0       ? "a count of the solver's"
                     : name == "max_speedup"               ? "a setting the integration chose"
                                                           : "a 0/1 indicator";
  metric.Fail(fmt::format("'{}' is {}, not a continuous quantity to minimize: it may be a constraint (e.g. {{metric: "
                          "{}, max: 0}}), not an objective term; the objective takes: {}",
                          name, what, name, Join(allowed)));
}

std::vector<std::string> AggregationNames(std::initializer_list<optim::Aggregation> aggregations) {
  std::vector<std::string> names;
  for (const optim::Aggregation a : aggregations) names.push_back(optim::AggregationName(a));
  return names;
}

// ---- optimize.uncertain (robust design, optim/uncertainty.h)

const ModelKeyUse kUncertainKey{/*integers=*/false, /*simulation=*/false, "a sample set varies real numbers"};

std::vector<std::string> SampleAggregationNames() {
  std::vector<std::string> names;
  for (const optim::SampleAggregation a :
       {optim::SampleAggregation::kWorst, optim::SampleAggregation::kMean, optim::SampleAggregation::kQuantile})
    names.push_back(optim::SampleAggregationName(a));
  return names;
}

optim::SampleAggregation SampleAggregationOf(const YamlNode& node) {
  return *optim::SampleAggregationFromName(OneOf(node, SampleAggregationNames()));
}

// One uncertain key: {key, lower, upper} uniform, or {key, mean, std} normal with an optional lower/upper
// truncation. A key the design varies or a scenario sets is refused: its sampled value would overwrite theirs.
OptimizeUncertainDef ParseUncertainParameter(const YamlNode& p, const std::string& path, const OptimizeDefinition& d,
                                             std::map<std::string, Location>* where) {
  CheckKeys(p, {"key", "lower", "upper", "mean", "std"}, {"key"});
  (*where)[path] = p.where;
  const YamlNode& key = p.Get("key");
  const KeySpec& spec = NumericModelKey(key, kUncertainKey);
  (*where)[path + ".key"] = key.where;
  OptimizeUncertainDef u;
  u.key = spec.key;
  for (std::size_t j = 0; j < d.variables.size(); ++j)
    if (d.variables[j].key == spec.key)
      key.Fail(fmt::format("'{}' is design_variables[{}]: a key is designed or uncertain, not both (the samples "
                           "would overwrite the design)",
                           spec.key, j));
  for (const OptimizeScenarioDef& s : d.scenarios)
    for (const auto& [set_key, value] : s.set)
      if (set_key == spec.key)
        key.Fail(fmt::format("scenario '{}' sets '{}' to {}: the samples would overwrite it; leave it to the "
                             "uncertainty or to the scenario",
                             s.name, spec.key, WithSiUnit(spec, value)));
  const YamlNode* lower = p.Find("lower");
  const YamlNode* upper = p.Find("upper");
  const YamlNode* mean = p.Find("mean");
  const YamlNode* std_dev = p.Find("std");
  u.normal = mean || std_dev;
  if (u.normal && !(mean && std_dev))
    p.Fail("a normal spread needs both 'mean' and 'std' (a uniform range: 'lower' and 'upper' alone)");
  if (!u.normal && !(lower && upper))
    p.Fail("needs 'lower' and 'upper' (uniform between them), or 'mean' and 'std' (normal, optionally truncated to "
           "lower/upper)");
  if (lower) u.lower = ModelValue(spec, *lower), (*where)[path + ".lower"] = lower->where;
  if (upper) u.upper = ModelValue(spec, *upper), (*where)[path + ".upper"] = upper->where;
  if (lower && upper && !(u.lower < u.upper))
    upper->Fail(fmt::format("must be above lower ({}), got {}", WithSiUnit(spec, u.lower), WithSiUnit(spec, u.upper)));
  if (u.normal) {
    u.mean = ModelValue(spec, *mean);
    (*where)[path + ".mean"] = mean->where;
    // a spread is a difference of two values: in K, not degC
    u.std_dev = Difference(*std_dev, spec.dimension);
    (*where)[path + ".std"] = std_dev->where;
    if (!(u.std_dev > 0)) std_dev->Fail(fmt::format("must be > 0, got {}", WithSiUnit(spec, u.std_dev)));
  }
  return u;
}

// `optimize.uncertain`: the keys, the sample set (samples, sampling, seed) and the statistics over it (aggregate:
// one for both, or {objective, constraints}; quantile). Every sampled value is checked against its key's range,
// so that a normal spread that reaches past it is refused here, with the sample, not at a drop.
OptimizeUncertaintyDef ParseUncertainSection(const YamlNode& u, const OptimizeDefinition& d,
                                             std::map<std::string, Location>* where) {
  CheckKeys(u, {"parameters", "samples", "sampling", "seed", "aggregate", "quantile"}, {"parameters"});
  (*where)["uncertain"] = u.where;
  // the front's solves and the nominal comparison are two runs of their own each: not combined (yet)
  if (d.pareto)
    Fail(u.key_where, u.key, "a Pareto front over a sample set is not supported: give optimize.pareto or optimize.uncertain");
  OptimizeUncertaintyDef def;
  const YamlNode& parameters = u.Get("parameters");
  if (!parameters.IsSequence() || parameters.size() == 0)
    parameters.Fail(fmt::format("expected a list of {{key, lower, upper}} (uniform) or {{key, mean, std}} (normal); "
                                "got {}",
                                Describe(parameters)));
  (*where)["uncertain.parameters"] = parameters.where;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const std::string path = fmt::format("uncertain.parameters[{}]", i);
    OptimizeUncertainDef p = ParseUncertainParameter(parameters[i], path, d, where);
    for (std::size_t j = 0; j < def.parameters.size(); ++j)
      if (def.parameters[j].key == p.key)
        parameters[i].Get("key").Fail(fmt::format("'{}' is uncertain.parameters[{}] already", p.key, j));
    def.parameters.push_back(std::move(p));
  }
  if (const YamlNode* n = u.Find("samples")) def.samples = static_cast<int>(Integer(*n, 1, 1000));
  if (const YamlNode* n = u.Find("sampling")) {
    def.sampling = *optim::SamplingFromName(OneOf(*n, {optim::SamplingName(optim::Sampling::kLatinHypercube),
                                                       optim::SamplingName(optim::Sampling::kSobol)}));
    (*where)["uncertain.sampling"] = n->where;
  }
  if (const YamlNode* n = u.Find("seed")) def.seed = static_cast<std::uint64_t>(Integer(*n, 0));
  if (const YamlNode* a = u.Find("aggregate")) {
    if (a->IsMap()) {
      CheckKeys(*a, {"objective", "constraints"});
      if (const YamlNode* o = a->Find("objective")) def.objective.aggregation = SampleAggregationOf(*o);
      if (const YamlNode* c = a->Find("constraints")) def.constraints.aggregation = SampleAggregationOf(*c);
    } else {
      def.objective.aggregation = def.constraints.aggregation = SampleAggregationOf(*a);
    }
  }
  if (const YamlNode* q = u.Find("quantile")) {
    const bool used = def.objective.aggregation == optim::SampleAggregation::kQuantile ||
                      def.constraints.aggregation == optim::SampleAggregation::kQuantile;
    if (!used) q->Fail("is read only with aggregate: quantile (for the objective or the constraints)");
    def.objective.quantile = def.constraints.quantile =
        Quantity(*q, Dimension::kDimensionless, Range{0.0, false, 1.0, false, {}});
    (*where)["uncertain.quantile"] = q->where;
  }
  const optim::Uncertainty uncertainty = UncertaintyOf(def);
  if (const auto issue = optim::FindProblem(uncertainty))
    Fail(Locate(*where, issue->key, u.where), "optimize." + issue->key, issue->message);
  const std::vector<std::vector<double>> values = optim::SampleValues(uncertainty);
  for (std::size_t j = 0; j < def.parameters.size(); ++j) {
    const KeySpec& spec = *FindKey(def.parameters[j].key);
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!spec.range.Contains(values[k][j]))
        Fail(Locate(*where, fmt::format("uncertain.parameters[{}]", j), u.where),
             fmt::format("optimize.uncertain.parameters[{}]", j),
             fmt::format("sample {} of {} draws {} = {}, which the key does not allow ({}); truncate the spread "
                         "with lower:/upper: inside that range",
                         k + 1, values.size(), spec.key, WithSiUnit(spec, values[k][j]),
                         spec.range.Describe(spec.SiUnit())));
  }
  return def;
}

// `pareto: {metric, aggregate, points}`: the second objective of a front (optim/pareto.h)
ParetoDefinition ParseParetoSection(const YamlNode& pareto, std::map<std::string, Location>* where) {
  CheckKeys(pareto, {"metric", "aggregate", "points"}, {"metric"});
  (*where)["pareto"] = pareto.where;
  ParetoDefinition p;
  const YamlNode& metric = pareto.Get("metric");
  p.metric = Text(metric);
  CheckObjectiveMetric(metric);  // a continuous quantity, as an objective term's
  (*where)["pareto.metric"] = metric.where;
  if (const YamlNode* aggregate = pareto.Find("aggregate"))
    p.aggregate = OneOf(*aggregate, AggregationNames({optim::Aggregation::kMax, optim::Aggregation::kMean})) == "mean"
                      ? optim::Aggregation::kMean
                      : optim::Aggregation::kMax;
  if (const YamlNode* points = pareto.Find("points")) {
    p.points = static_cast<int>(Integer(*points, 3, 50));
    (*where)["pareto.points"] = points->where;
  }
  return p;
}

}  // namespace

const std::vector<std::string>& OptimizeSectionKeys() {
  static const std::vector<std::string> keys = {"scenarios", "design_variables", "objective", "constraints",
                                                "pareto", "optimizer", "uncertain"};
  return keys;
}

OptimizeDefinition ParseOptimizeSection(const YamlNode& section, const StudyParameters& base) {
  // where each part is written, by the library's key path below "optimize." (its problems name those)
  std::map<std::string, Location> where;
  auto note = [&](const std::string& path, const YamlNode* node) {
    if (node) where[path] = node->where;
  };
  const Location& section_at = section.key_where;
  OptimizeDefinition d;
  CheckSection(section, OptimizeSectionKeys(), {"design_variables", "objective"});

  // scenarios
  if (const YamlNode* scenarios = section.Find("scenarios")) {
    if (!scenarios->IsSequence())
      scenarios->Fail(fmt::format("expected a list of {{name, set}}; got {}", Describe(*scenarios)));
    std::set<std::string> names;
    for (std::size_t i = 0; i < scenarios->size(); ++i) {
      const YamlNode& s = (*scenarios)[i];
      CheckKeys(s, {"name", "set"}, {"name"});
      note(fmt::format("scenarios[{}]", i), &s);
      OptimizeScenarioDef scenario;
      const YamlNode& name = s.Get("name");
      scenario.name = Text(name);
      if (scenario.name.empty() || !names.insert(scenario.name).second)
        name.Fail(fmt::format("'{}' is empty or used twice", scenario.name));
      if (const YamlNode* set = s.Find("set")) {
        if (!set->IsMap()) set->Fail(fmt::format("expected a map of model keys and values; got {}", Describe(*set)));
        for (const YamlNode& entry : ModelKeyEntries(*set)) {
          const KeySpec& spec = NumericModelKey(KeyOf(entry), kScenarioKey);
          scenario.set.emplace_back(spec.key, ModelValue(spec, entry));
        }
      }
      d.scenarios.push_back(std::move(scenario));
    }
  } else {
    d.scenarios.push_back({"base", {}});
  }

  // design variables
  const YamlNode& variables = section.Get("design_variables");
  if (!variables.IsSequence() || variables.size() == 0)
    variables.Fail(
        fmt::format("expected a list of {{key, lower, upper, initial, scale}}; got {}", Describe(variables)));
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const std::string path = fmt::format("design_variables[{}]", i);
    const YamlNode& v = variables[i];
    CheckKeys(v, {"key", "lower", "upper", "initial", "scale"}, {"key", "lower", "upper"});
    note(path, &v);
    OptimizeVariableDef variable;
    const YamlNode& key = v.Get("key");
    const KeySpec& spec = NumericModelKey(key, kDesignKey);
    note(path + ".key", &key);
    variable.key = spec.key;
    for (std::size_t j = 0; j < d.variables.size(); ++j)
      if (d.variables[j].key == spec.key) key.Fail(fmt::format("'{}' is design_variables[{}] already", spec.key, j));
    const YamlNode& lower = v.Get("lower");
    const YamlNode& upper = v.Get("upper");
    variable.lower = ModelValue(spec, lower);
    note(path + ".lower", &lower);
    variable.upper = ModelValue(spec, upper);
    note(path + ".upper", &upper);
    if (!(variable.lower < variable.upper))
      upper.Fail(fmt::format("must be above lower ({}), got {}: the bounds are in the wrong order",
                             WithSiUnit(spec, variable.lower), WithSiUnit(spec, variable.upper)));
    if (const YamlNode* scale = v.Find("scale")) {
      variable.log_scale = OneOf(*scale, {"linear", "log"}) == "log";
      note(path + ".scaling", scale);
      if (variable.log_scale && !(variable.lower > 0)) lower.Fail("a log-scaled variable needs lower > 0");
    }
    const YamlNode* initial = v.Find("initial");
    if (initial) {
      variable.initial = ModelValue(spec, *initial);
      note(path + ".initial", initial);
    } else {
      const KeyValue value = spec.get(base);
      if (!value)
        Fail(v.where, v.key + ".initial", fmt::format("'{}' is derived in the model: give an initial value", spec.key));
      variable.initial = *value;
    }
    if (variable.initial < variable.lower || variable.initial > variable.upper)
      Fail(initial ? initial->where : v.where, v.key + ".initial",
           fmt::format("must be within [lower, upper] = [{}, {}], got {}", WithSiUnit(spec, variable.lower),
                       WithSiUnit(spec, variable.upper), WithSiUnit(spec, variable.initial)));
    d.variables.push_back(variable);
  }

  // objective
  const YamlNode& objective = section.Get("objective");
  CheckKeys(objective, {"terms", "aggregate", "metric"});
  note("objective", &objective);
  if (const YamlNode* metric = objective.Find("metric")) {
    OptimizeTermDef term;
    term.metric = Text(*metric);
    CheckObjectiveMetric(*metric);
    note("objective.terms[0].metric", metric);
    d.terms.push_back(term);
  }
  if (const YamlNode* terms = objective.Find("terms")) {
    if (!terms->IsSequence()) terms->Fail(fmt::format("expected a list of {{metric, weight}}; got {}", Describe(*terms)));
    for (const YamlNode& t : terms->children) {
      const std::string path = fmt::format("objective.terms[{}]", d.terms.size());
      CheckKeys(t, {"metric", "weight", "reference"}, {"metric"});
      note(path, &t);
      OptimizeTermDef term;
      term.metric = Text(t.Get("metric"));
      CheckObjectiveMetric(t.Get("metric"));
      note(path + ".metric", &t.Get("metric"));
      if (const YamlNode* weight = t.Find("weight")) {
        term.weight = Quantity(*weight, Dimension::kDimensionless);
        note(path + ".weight", weight);
      }
      if (const YamlNode* reference = t.Find("reference")) {
        term.reference = Quantity(*reference, std::nullopt);
        note(path + ".reference", reference);
      }
      d.terms.push_back(term);
    }
  }
  if (d.terms.empty()) objective.Fail("needs at least one term");
  if (const YamlNode* aggregate = objective.Find("aggregate"))
    d.aggregate = OneOf(*aggregate, AggregationNames({optim::Aggregation::kMax, optim::Aggregation::kMean})) == "mean"
                      ? optim::Aggregation::kMean
                      : optim::Aggregation::kMax;

  // constraints
  if (const YamlNode* constraints = section.Find("constraints")) {
    if (!constraints->IsSequence())
      constraints->Fail(
          fmt::format("expected a list of {{metric, max | min, aggregate}}; got {}", Describe(*constraints)));
    for (std::size_t i = 0; i < constraints->size(); ++i) {
      const std::string path = fmt::format("constraints[{}]", i);
      const YamlNode& c = (*constraints)[i];
      CheckKeys(c, {"metric", "max", "min", "aggregate"}, {"metric"});
      note(path, &c);
      const YamlNode* max = c.Find("max");
      const YamlNode* min = c.Find("min");
      if (bool(max) == bool(min)) c.Fail("needs one of 'max' (<= limit) or 'min' (>= limit)");
      OptimizeConstraintDef constraint;
      constraint.metric = Text(c.Get("metric"));
      note(path + ".metric", &c.Get("metric"));
      constraint.at_most = bool(max);
      const YamlNode& limit = max ? *max : *min;
      constraint.limit = Quantity(limit, std::nullopt);
      note(path + ".limit", &limit);
      if (const YamlNode* aggregate = c.Find("aggregate")) {
        const std::string name = OneOf(
            *aggregate,
            AggregationNames({optim::Aggregation::kMax, optim::Aggregation::kMean, optim::Aggregation::kMin}));
        for (const optim::Aggregation a : {optim::Aggregation::kMax, optim::Aggregation::kMean, optim::Aggregation::kMin})
          if (name == optim::AggregationName(a)) constraint.aggregate = a;
      }
      d.constraints.push_back(constraint);
    }
  }

  // a Pareto front: the objective against a second metric
  if (const YamlNode* pareto = section.Find("pareto")) d.pareto = ParseParetoSection(*pareto, &where);

  // optimizer
  if (const YamlNode* o = section.Find("optimizer")) {
    CheckKeys(*o, {"algorithm", "local_algorithm", "max_evaluations", "max_time", "xtol_rel", "ftol_rel",
                   "initial_step", "feasibility_tolerance"});
    note("optimizer", o);
    for (const char* name : {"algorithm", "local_algorithm"}) {
      const YamlNode* node = o->Find(name);
      if (!node) continue;
      const auto algorithm = optim::AlgorithmFromName(Text(*node));  // any case
      if (!algorithm) {
        std::vector<std::string> names;
        for (const optim::Algorithm a : optim::AllAlgorithms()) names.push_back(optim::AlgorithmName(a));
        node->Fail(NotOneOfMessage(node->text, names));
      }
      (std::string(name) == "algorithm" ? d.algorithm : d.local_algorithm) = *algorithm;
    }
    if (const YamlNode* n = o->Find("max_evaluations")) d.max_evaluations = static_cast<int>(Integer(*n, 1, 10000000));
    auto number = [&](const char* name, double* out, Dimension dimension) {
      if (const YamlNode* node = o->Find(name)) *out = Quantity(*node, dimension, NonNegative());
    };
    number("max_time", &d.max_time_s, Dimension::kTime);
    number("xtol_rel", &d.xtol_rel, Dimension::kDimensionless);
    number("ftol_rel", &d.ftol_rel, Dimension::kDimensionless);
    number("initial_step", &d.initial_step, Dimension::kDimensionless);
    number("feasibility_tolerance", &d.feasibility_tolerance, Dimension::kDimensionless);
  }
  // robust design
  if (const YamlNode* uncertain = section.Find("uncertain")) d.uncertain = ParseUncertainSection(*uncertain, d, &where);

  std::string why;
  if (!OptimizerOptionsOf(d, 0).IsValid(&why))
    Fail(Locate(where, "optimizer", section_at), "optimize.optimizer", why);

  // the rest: the library's rules (metric names, ...), located
  const optim::DesignProblem problem = BuildDesignProblem(d, base);
  if (const auto issue = optim::FindProblem(problem))
    Fail(Locate(where, issue->key, section_at), "optimize." + issue->key, issue->message);
  if (d.pareto)
    if (const auto issue = optim::FindProblem(problem, ParetoSpecOf(*d.pareto)))
      Fail(Locate(where, issue->key, section_at), "optimize." + issue->key, issue->message);
  d.where[""] = section_at.Prefix();
  for (const auto& [path, location] : where) d.where[path] = location.Prefix();
  return d;
}

}  // namespace tdb::cli
