// `kind: optimize`: the optimize section of a study (scenarios, design variables, objective, constraints,
// optimizer settings) as validated typed values in SI, its YAML form for the effective study and `tdb init`, and
// the DesignProblem (optim/design_problem.h) it defines over the study's model sections.
#ifndef TDB_CLI_OPTIMIZE_STUDY_H_
#define TDB_CLI_OPTIMIZE_STUDY_H_

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace YAML {
class Node;
}

namespace tdb::cli {

struct StudyParameters;

struct OptimizeScenarioDef {
  std::string name;
  std::vector<std::pair<std::string, double>> set;  // (model key, SI value) in file order
};

struct OptimizeVariableDef {
  std::string key;       // a numeric model key
  double lower = 0;      // [SI]
  double upper = 0;      // [SI]
  double initial = 0;    // [SI]; the base model's value when the file gives none
  bool log_scale = false;
};

struct OptimizeTermDef {
  std::string metric;
  double weight = 1;
  std::optional<double> reference;  // [metric's unit]
};

struct OptimizeConstraintDef {
  std::string metric;
  bool at_most = true;           // max: (<=) or min: (>=)
  double limit = 0;              // [metric's unit]
  std::string aggregate;         // "" (worst case), "max", "mean", "min"
};

struct OptimizeDefinition {
  std::vector<OptimizeScenarioDef> scenarios;
  std::vector<OptimizeVariableDef> variables;
  std::vector<OptimizeTermDef> terms;
  std::string aggregate = "max";  // of the objective over the scenarios: "max" or "mean"
  std::vector<OptimizeConstraintDef> constraints;
  // optimizer settings (optim::OptimizerOptions)
  std::string algorithm = "LN_COBYLA";
  std::string local_algorithm = "LN_SBPLX";
  int max_evaluations = 60;
  double max_time_s = 0;  // [s] 0: unlimited
  double xtol_rel = 1e-3;
  double ftol_rel = 1e-4;
  double initial_step = 0;
  double feasibility_tolerance = 1e-6;
};

// Parses and validates the optimize section (`node`, at `line`:`column` of `source`) against the study's
// model: located InputError (`FILE:LINE:COL: KEY: what is wrong`) on the first problem.
OptimizeDefinition ParseOptimizeSection(const YAML::Node& node, const std::string& source, int line, int column,
                                        const StudyParameters& base);

// The optimize section as YAML, every value in SI (for the effective study), or the commented example of
// `tdb init --kind optimize` (`example`).
std::string OptimizeSectionYaml(const OptimizeDefinition& definition, bool example);

// The default example section (the default design optimization).
OptimizeDefinition ExampleOptimizeDefinition();

}  // namespace tdb::cli

#endif  // TDB_CLI_OPTIMIZE_STUDY_H_
