// Study files (YAML) -> validated typed structs.
//
// Validation runs in passes so that the first message a user sees is about the most basic problem: syntax,
// then keys, then types, then units, then ranges, then cross-field rules (tdb::FindProblem). Every message is
// one line, `FILE:LINE:COL: KEY: what is wrong` (or `--set KEY=VALUE: KEY: what is wrong`), thrown as
// InputError; the caller prints it and exits with status 2.
#ifndef TDB_CLI_STUDY_LOADER_H_
#define TDB_CLI_STUDY_LOADER_H_

#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli/optimize_study.h"
#include "cli/study_schema.h"

namespace tdb::cli {

struct CalibrateDefinition;  // cli/calibrate_run.h

enum class StudyKind { kSimulate, kSweep, kOptimize, kCalibrate };
const char* StudyKindName(StudyKind kind);  // "simulate", "sweep", "optimize", "calibrate"
std::optional<StudyKind> ParseStudyKind(std::string_view name);
// The issue a kind arrives with ("the sweep issue"), or "" when this version runs it.
const char* StudyKindArrivesWith(StudyKind kind);

// One model key a sweep varies, with its values in SI (a range is expanded to its values).
struct SweepParameter {
  std::string key;             // a numeric model key, e.g. "rotor.drop_speed"
  std::vector<double> values;  // [SI unit of the key] in grid order, no value twice
};

// The sweep section of a study of kind sweep; the model sections of the study are the base case.
struct SweepDefinition {
  // one or two keys; the grid is their product, the first varying slowest
  std::vector<SweepParameter> parameters;
  // [rad/s] > 0; bisection tolerance of the limit speed; 25 r/min resolves the paper's ~4000 r/min to < 1 %
  double limit_speed_tolerance = 25.0 * kRpm;
  // [rad/s] >= 0; waterfall lines kept, |whirl speed| <= this; the loader resolves the default: 1.5 x the
  // largest drop speed of the grid (the paper's Figure 7 shows whirl up to about the spin speed)
  double spectrum_max_frequency = 0.0;

  std::size_t CaseCount() const;  // the product of the parameters' value counts
};

// A validated study: what the rest of the program receives.
struct Study {
  std::string name;         // study.name; default: the file's stem
  StudyKind kind = StudyKind::kSimulate;
  std::string description;  // study.description
  StudyParameters parameters;  // for a sweep: the base case
  SweepDefinition sweep;       // kind sweep only (empty otherwise)
  OptimizeDefinition optimize;  // kind optimize only (cli/optimize_study.h)
  // kind calibrate only (cli/calibrate_run.h): the section in SI with the measured data loaded
  std::shared_ptr<const CalibrateDefinition> calibrate;
};

// Bad input (study file, --set, command line): the message is complete and located; exit status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a location reads as for the study built into the executable.
inline constexpr char kEmbeddedStudySource[] = "<embedded default study>";

// Reads and validates a study file; `overrides` are the `--set KEY=VALUE` texts, applied after the file.
Study LoadStudyFile(const std::string& path, const std::vector<std::string>& overrides = {});

// The same for study text already in memory. `source` names it in messages, `default_name` is study.name when
// the text sets none.
Study LoadStudyText(std::string_view text, const std::string& source, const std::string& default_name,
                    const std::vector<std::string>& overrides = {});

// The embedded default study (studies/paper_3000rpm.yaml at build time).
Study LoadEmbeddedDefaultStudy(const std::vector<std::string>& overrides = {});

// The closest known key to a misspelt one, or empty; by edit distance over the full dotted key and over the
// last component among the keys of the same section.
std::string SuggestKey(std::string_view unknown_key);

}  // namespace tdb::cli

#endif  // TDB_CLI_STUDY_LOADER_H_
