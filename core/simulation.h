// One drop of the rotor onto the upper TDB: Simulate(model, options) -> SimulationResult.
// Re-entrant: every call has its own SUNDIALS context, so drops can run in parallel threads.
#ifndef TDB_CORE_SIMULATION_H_
#define TDB_CORE_SIMULATION_H_

#include <string>

#include "core/metrics.h"
#include "core/parameters.h"
#include "core/time_series.h"

namespace tdb {

enum class SimulationStatus {
  kOk,
  kInvalidInput,       // FindProblem() found a problem; nothing was integrated
  kIntegratorFailure,  // CVODES gave up; series and metrics hold what was computed up to `end_time`
};
const char* SimulationStatusName(SimulationStatus status);  // "ok", "invalid_input", "integrator_failure"

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;   // empty when ok; otherwise what went wrong, where (time) and why
  double end_time = 0;   // [s] last time integrated
  TimeSeries series;     // the output grid up to end_time
  DropMetrics metrics;   // computed from what was integrated
  bool ok() const { return status == SimulationStatus::kOk; }
  std::string BriefReport() const;  // a few lines for a terminal: status, headline metrics, solver statistics
};

SimulationResult Simulate(const ModelParameters& model, const SimulationOptions& options);

}  // namespace tdb

#endif  // TDB_CORE_SIMULATION_H_
