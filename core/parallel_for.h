// The one parallel loop of tdb: independent drops of a sweep, the scenarios and finite-difference perturbations of
// an optimization, the drops and Jacobian columns of a calibration. Each task owns its SUNDIALS context, so tasks
// share nothing but what they read.
#ifndef TDB_CORE_PARALLEL_FOR_H_
#define TDB_CORE_PARALLEL_FOR_H_

#include <cstddef>
#include <functional>

namespace tdb {

// Threads for `max_threads`: itself when > 0, otherwise std::thread::hardware_concurrency() (at least 1).
int ResolveThreadCount(int max_threads);

// Runs task(0) ... task(count - 1) on up to ResolveThreadCount(max_threads) threads (the caller's thread is one
// of them) and returns when all are done. Tasks are handed out in index order, each index once.
// Exceptions: the first one a task throws stops the handing out (the tasks not yet started are skipped) and is
// rethrown here once every thread has joined. When the system refuses a thread, the threads started and the
// caller's do the work.
void ParallelFor(std::size_t count, int max_threads, const std::function<void(std::size_t)>& task);

}  // namespace tdb

#endif  // TDB_CORE_PARALLEL_FOR_H_
