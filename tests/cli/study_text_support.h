// What the tests of study files share: loading a study text as `s.yaml`, and the message it is rejected with.
#ifndef TDB_TESTS_CLI_STUDY_TEXT_SUPPORT_H_
#define TDB_TESTS_CLI_STUDY_TEXT_SUPPORT_H_

#include <string>
#include <vector>

#include "cli/study_loader.h"

namespace tdb_test {

// The study of a text, read as the file `s.yaml` (named `s` when it sets no name).
inline tdb::cli::Study LoadStudy(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return tdb::cli::LoadStudyText(yaml, "s.yaml", "s", overrides);
}

// The message a study text is rejected with ("(accepted)" when it is not).
inline std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    LoadStudy(yaml, overrides);
  } catch (const tdb::cli::InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

}  // namespace tdb_test

#endif  // TDB_TESTS_CLI_STUDY_TEXT_SUPPORT_H_
