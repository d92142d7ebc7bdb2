// A minimal parallel loop over independent tasks (scenarios, finite-difference perturbations).
#ifndef TDB_OPTIM_PARALLEL_H_
#define TDB_OPTIM_PARALLEL_H_

#include <cstddef>
#include <functional>

namespace tdb::optim {

// Threads for `max_threads`: itself when > 0, otherwise std::thread::hardware_concurrency() (at least 1).
int ResolveThreadCount(int max_threads);

// Runs task(0) ... task(count - 1) on up to ResolveThreadCount(max_threads) threads (the caller's thread is one
// of them) and returns when all are done. Tasks are handed out in index order. The first exception a task
// throws is rethrown here after every thread has joined; the tasks not yet started are then skipped.
void ParallelFor(std::size_t count, int max_threads, const std::function<void(std::size_t)>& task);

}  // namespace tdb::optim

#endif  // TDB_OPTIM_PARALLEL_H_
