// `kind: optimize`: the optimize section of a study (scenarios, design variables, objective, constraints,
// optimizer settings; study/study.h holds it as typed values in SI) read from its YAML form with located errors
// (cli/effective_study.h writes it back).
#ifndef TDB_CLI_OPTIMIZE_STUDY_H_
#define TDB_CLI_OPTIMIZE_STUDY_H_

#include <string>
#include <vector>

#include "cli/yaml_reader.h"
#include "study/study.h"

namespace tdb::cli {

// The keys of the optimize section.
const std::vector<std::string>& OptimizeSectionKeys();

// Reads and validates the optimize section (`section`, with --set overrides applied) against the study's
// model: located InputError (`FILE:LINE:COL: KEY: what is wrong`) on the first problem.
study::OptimizeDefinition ParseOptimizeSection(const YamlNode& section, const study::StudyParameters& base);

}  // namespace tdb::cli

#endif  // TDB_CLI_OPTIMIZE_STUDY_H_
