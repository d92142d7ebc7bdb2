#include "study/optimize_problem.h"

#include <algorithm>
#include <stdexcept>

namespace tdb::study {
namespace {

void SetKey(ModelParameters& model, const KeySpec& spec, double value) {
  StudyParameters parameters{model, SimulationOptions{}};
  spec.set(parameters, value);
  model = parameters.model;
}

// Robust design: the problem expanded over the sample set of `optimize.uncertain` (as it is without one).
optim::DesignProblem WithUncertainty(optim::DesignProblem problem, const OptimizeUncertaintyDef& d) {
  if (d.parameters.empty()) return problem;
  const optim::Uncertainty uncertainty = UncertaintyOf(d);
  if (const auto issue = optim::FindProblem(uncertainty))  // the reader has refused it, located, before
    throw std::invalid_argument("optimize." + issue->key + ": " + issue->message);
  return optim::RobustProblem(problem, uncertainty);
}

}  // namespace

optim::Uncertainty UncertaintyOf(const OptimizeUncertaintyDef& d) {
  optim::Uncertainty uncertainty;
  for (const OptimizeUncertainDef& p : d.parameters) {
    optim::UncertainParameter parameter;
    parameter.name = p.key;
    // an unknown key leaves `set` empty, which optim::FindProblem reports at the parameter
    if (const KeySpec* spec = FindKey(p.key))
      parameter.set = [spec](ModelParameters& model, double value) { SetKey(model, *spec, value); };
    parameter.distribution = p.normal ? optim::Distribution::kNormal : optim::Distribution::kUniform;
    parameter.lower = p.lower;
    parameter.upper = p.upper;
    parameter.mean = p.mean;
    parameter.std_dev = p.std_dev;
    uncertainty.parameters.push_back(std::move(parameter));
  }
  uncertainty.sampling = d.sampling;
  uncertainty.samples = static_cast<std::size_t>(std::max(d.samples, 0));
  uncertainty.seed = d.seed;
  uncertainty.objective = d.objective;
  uncertainty.constraints = d.constraints;
  return uncertainty;
}

optim::DesignProblem BuildDesignProblem(const OptimizeDefinition& d, const StudyParameters& base) {
  optim::DesignProblem problem;
  problem.base_model = base.model;
  problem.simulation = base.options;
  for (const OptimizeVariableDef& v : d.variables) {
    optim::DesignVariable variable;
    variable.name = v.key;
    // an unknown key leaves `set` empty, which optim::FindProblem reports at the variable
    if (const KeySpec* spec = FindKey(v.key))
      variable.set = [spec](ModelParameters& model, double value) { SetKey(model, *spec, value); };
    variable.lower = v.lower;
    variable.upper = v.upper;
    variable.initial = v.initial;
    variable.scaling = v.log_scale ? optim::Scaling::kLog : optim::Scaling::kLinear;
    problem.variables.push_back(std::move(variable));
  }
  for (const OptimizeScenarioDef& s : d.scenarios) {
    optim::Scenario scenario;
    scenario.name = s.name;
    const Overrides set = s.set;
    scenario.apply = [set](ModelParameters& model) {
      for (const auto& [key, value] : set)
        if (const KeySpec* spec = FindKey(key)) SetKey(model, *spec, value);
    };
    problem.scenarios.push_back(std::move(scenario));
  }
  for (const OptimizeTermDef& t : d.terms) problem.objective.terms.push_back({t.metric, t.weight, t.reference});
  problem.objective.aggregation = d.aggregate;
  for (const OptimizeConstraintDef& c : d.constraints) {
    optim::MetricConstraint constraint;
    constraint.metric = c.metric;
    constraint.sense = c.at_most ? optim::ConstraintSense::kAtMost : optim::ConstraintSense::kAtLeast;
    constraint.limit = c.limit;
    if (c.aggregate) constraint.aggregation = *c.aggregate;
    problem.constraints.push_back(constraint);
  }
  return WithUncertainty(std::move(problem), d.uncertain);
}

optim::OptimizerOptions OptimizerOptionsOf(const OptimizeDefinition& d, int max_threads) {
  optim::OptimizerOptions options;
  options.algorithm = d.algorithm;
  options.local_algorithm = d.local_algorithm;
  options.max_evaluations = d.max_evaluations;
  options.max_time_s = d.max_time_s;
  options.xtol_rel = d.xtol_rel;
  options.ftol_rel = d.ftol_rel;
  options.initial_step = d.initial_step;
  options.feasibility_tolerance = d.feasibility_tolerance;
  options.max_threads = max_threads;
  return options;
}

OptimizeDefinition WithoutOptimizerSettings(const OptimizeDefinition& definition) {
  OptimizeDefinition hashed = definition;
  const OptimizeDefinition defaults;
  hashed.algorithm = defaults.algorithm;
  hashed.local_algorithm = defaults.local_algorithm;
  hashed.max_evaluations = defaults.max_evaluations;
  hashed.max_time_s = defaults.max_time_s;
  hashed.xtol_rel = defaults.xtol_rel;
  hashed.ftol_rel = defaults.ftol_rel;
  hashed.initial_step = defaults.initial_step;
  return hashed;
}

optim::ParetoSpec ParetoSpecOf(const ParetoDefinition& definition) {
  optim::ParetoSpec spec;
  spec.metric = definition.metric;
  spec.aggregation = definition.aggregate;
  spec.points = definition.points;
  return spec;
}

}  // namespace tdb::study
