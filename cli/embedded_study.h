// The default study built into the executable: studies/paper_3000rpm.yaml as it was at build time, so that
// `tdb run` works without any file (INTERFACE.md).
#ifndef TDB_CLI_EMBEDDED_STUDY_H_
#define TDB_CLI_EMBEDDED_STUDY_H_

namespace tdb::cli {

const char* EmbeddedDefaultStudyText();
const char* EmbeddedDefaultStudyName();  // the file's stem, the study's name when it sets none

}  // namespace tdb::cli

#endif  // TDB_CLI_EMBEDDED_STUDY_H_
