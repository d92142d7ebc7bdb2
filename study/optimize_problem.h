// `kind: optimize`: the design problem a study defines (optim/design_problem.h) and the optimizer settings it
// asks for. Every design variable and scenario reaches the model through the key registry.
#ifndef TDB_STUDY_OPTIMIZE_PROBLEM_H_
#define TDB_STUDY_OPTIMIZE_PROBLEM_H_

#include "optim/design_problem.h"
#include "optim/optimizer.h"
#include "optim/pareto.h"
#include "study/study.h"

namespace tdb::study {

// The problem of an optimize section over the study's model (base model and simulation options).
optim::DesignProblem BuildDesignProblem(const OptimizeDefinition& definition, const StudyParameters& base);

// The uncertainty of `optimize.uncertain` (optim/uncertainty.h), not yet checked (optim::FindProblem). The problem
// above is expanded over its sample set when it has parameters (optim::RobustProblem; std::invalid_argument
// when it is not valid: read it through the CLI, which refuses it located).
optim::Uncertainty UncertaintyOf(const OptimizeUncertaintyDef& definition);

// The second objective of the section's Pareto front.
optim::ParetoSpec ParetoSpecOf(const ParetoDefinition& definition);

// The optimizer settings of the section; `max_threads` <= 0: every core.
optim::OptimizerOptions OptimizerOptionsOf(const OptimizeDefinition& definition, int max_threads);

// The section with the optimizer settings at their defaults: what a resumed optimization must share with the run
// it resumes (a larger budget or another algorithm may continue from the same evaluations).
OptimizeDefinition WithoutOptimizerSettings(const OptimizeDefinition& definition);

}  // namespace tdb::study

#endif  // TDB_STUDY_OPTIMIZE_PROBLEM_H_
