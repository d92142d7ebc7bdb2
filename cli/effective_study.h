// Writing a study back as YAML: the effective study (what a run used) and the starting study of `tdb init`.
#ifndef TDB_CLI_EFFECTIVE_STUDY_H_
#define TDB_CLI_EFFECTIVE_STUDY_H_

#include <string>

#include "cli/study_loader.h"

namespace tdb::cli {

// Every key, in SI, with defaults filled in and derived defaults resolved (tdb::ResolveDerivedDefaults), each
// with a `# [unit] meaning` comment, then the section of the study's kind in SI: a sweep's grid with every value,
// the optimize section, the calibrate section with absolute file paths. Numbers are written so that they read
// back to the same double: reading this text gives the same study, and writing it again gives the same bytes.
// `tdb run` writes it as DIR/study.yaml and `tdb check` prints it.
std::string EffectiveStudyYaml(const Study& study);

// A commented starting study named `name` of any kind: every model key at its default (derived keys as
// `derived`), grouped by section, each with `# [unit] meaning (default ...)`, then for a sweep, optimization or
// calibration an example section of that kind (the paper's waterfall range, the default design optimization,
// a fit to recorded drops).
std::string StudyTemplateYaml(const std::string& name, StudyKind kind = StudyKind::kSimulate);

// A string as a YAML double-quoted scalar that reads back unchanged.
std::string QuoteYaml(const std::string& text);

}  // namespace tdb::cli

#endif  // TDB_CLI_EFFECTIVE_STUDY_H_
