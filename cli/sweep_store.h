// The folders of a sweep run (the README's "What a run writes"): the study layer's sweep (study/sweep.h) with
// its finished drops kept in DIR.
//
// DIR holds study.yaml (written by the caller), then per case cases/NNN/ with the case's study.yaml (a simulate
// study: `tdb run DIR/cases/NNN/study.yaml` repeats it), summary.json and timeseries.csv as a simulate run writes
// them, and case.json, the case record (fingerprint of the case's study.yaml, overrides, status, metrics, the
// whole orbit spectrum), written last: its presence says the case is complete, and a rerun reuses it when the
// case's study text is unchanged. The extra drops of the limit-speed search go to refinement/NNN/
// (refinement/LLL/NNN/ for line LLL of a 2-D grid) the same way. DIR/summary.json is built from the records
// alone, so a rerun that reuses finished cases writes the same summary.
#ifndef TDB_CLI_SWEEP_STORE_H_
#define TDB_CLI_SWEEP_STORE_H_

#include <filesystem>
#include <optional>
#include <string>

#include "cli/study_loader.h"
#include "study/sweep.h"

namespace tdb::cli {

// Finished drops as folders below the run's folder, named by the drop's id.
class FolderSweepStore : public study::SweepStore {
 public:
  explicit FolderSweepStore(std::filesystem::path folder) : folder_(std::move(folder)) {}

  std::optional<study::DropRecord> Find(const study::SweepDrop& drop) override;
  void Prepare(const study::SweepDrop& drop) override;
  void Save(const study::SweepDrop& drop, const SimulationResult& result, const study::DropRecord& record) override;

 private:
  std::filesystem::path folder_;
};

// DIR/summary.json of a sweep: the header, every case with its metrics, and the sweep's results (limit speed with
// its bracket and bisection path, waterfall, Figure 8 trends) at the top of "sweep" for one line, or in
// "sweep.lines" for a 2-D grid.
std::string SweepSummaryJson(const Study& study, const study::SweepResult& result);

struct SweepRun {
  study::SweepResult result;
  std::string summary_json;  // what DIR/summary.json holds
};

// Runs the sweep into `folder` (which the caller created and wrote study.yaml to), reusing every finished drop
// whose record matches its inputs, and writes DIR/summary.json last. Throws OutputError.
SweepRun RunSweepInFolder(const Study& study, const std::filesystem::path& folder, int threads,
                          study::SweepObserver* observer = nullptr);

}  // namespace tdb::cli

#endif  // TDB_CLI_SWEEP_STORE_H_
