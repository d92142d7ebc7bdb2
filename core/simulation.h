// One drop of the rotor onto the upper TDB: Simulate(model, options) -> SimulationResult.
// Re-entrant: every call has its own SUNDIALS context, so drops can run in parallel threads.
#ifndef TDB_CORE_SIMULATION_H_
#define TDB_CORE_SIMULATION_H_

#include <atomic>
#include <string>

#include "core/metrics.h"
#include "core/parameters.h"
#include "core/time_series.h"

namespace tdb {

enum class SimulationStatus {
  kOk,
  kInvalidInput,       // FindProblem() found a problem; nothing was integrated
  kIntegratorFailure,  // CVODES gave up; series and metrics hold what was computed up to `end_time`
  kInterrupted,        // the caller asked it to stop; series and metrics hold what was computed up to `end_time`
};
// "ok", "invalid_input", "integrator_failure", "interrupted"
const char* SimulationStatusName(SimulationStatus status);

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;   // empty when ok; otherwise what went wrong, where (time) and why
  double end_time = 0;   // [s] last time integrated
  TimeSeries series;     // the output grid up to end_time
  DropMetrics metrics;   // computed from what was integrated
  bool ok() const { return status == SimulationStatus::kOk; }
  std::string BriefReport() const;  // a few lines for a terminal: status, headline metrics, solver statistics
};

// `stop` (may be null) is read between integrator steps: once it is true, the drop ends there with status
// kInterrupted and what was computed so far (the caller sets it, e.g. from a signal handler; the core sees no
// signals). A run that is never stopped gives the same result as one without `stop`.
SimulationResult Simulate(const ModelParameters& model, const SimulationOptions& options,
                          const std::atomic<bool>* stop = nullptr);

}  // namespace tdb

#endif  // TDB_CORE_SIMULATION_H_
