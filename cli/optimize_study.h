// `kind: optimize`: the optimize section of a study (scenarios, design variables, objective, constraints,
// optimizer settings; study/study.h holds it as typed values in SI) in its YAML form: read with located errors,
// and written back for the effective study and `tdb init`.
#ifndef TDB_CLI_OPTIMIZE_STUDY_H_
#define TDB_CLI_OPTIMIZE_STUDY_H_

#include <string>
#include <vector>

#include "cli/yaml_reader.h"
#include "study/study.h"

namespace tdb::cli {

using namespace ::tdb::study;

// The keys of the optimize section.
const std::vector<std::string>& OptimizeSectionKeys();

// Reads and validates the optimize section (`section`, with --set overrides applied) against the study's
// model: located InputError (`FILE:LINE:COL: KEY: what is wrong`) on the first problem.
OptimizeDefinition ParseOptimizeSection(const YamlNode& section, const StudyParameters& base);

// The optimize section as YAML, every value in SI (for the effective study), or the commented example of
// `tdb init --kind optimize` (`example`).
std::string OptimizeSectionYaml(const OptimizeDefinition& definition, bool example);

// The default example section (the default design optimization).
OptimizeDefinition ExampleOptimizeDefinition();

}  // namespace tdb::cli

#endif  // TDB_CLI_OPTIMIZE_STUDY_H_
