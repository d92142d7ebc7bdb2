// Bad input: a study file, a --set, a recording, the command line. The message is complete and located,
// `FILE:LINE:COL: KEY: what is wrong` (or `--set KEY=VALUE: KEY: ...`); `tdb` prints it and exits with status 2.
#ifndef TDB_CLI_INPUT_ERROR_H_
#define TDB_CLI_INPUT_ERROR_H_

#include <stdexcept>

namespace tdb::cli {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tdb::cli

#endif  // TDB_CLI_INPUT_ERROR_H_
