#pragma once

#include <cstddef>
#include <functional>

namespace tessera::boost_internal {

// options.threads as a count: 0 means one per core.
int ResolveThreads(int requested);

// Runs body(task, worker) for every task in [0, count) on up to `threads` threads (worker in
// [0, threads)), tasks handed out in increasing order. Each task runs on exactly one thread, so a
// caller that writes results per task gets the same results whatever the number of threads.
// The first exception thrown by a task stops the hand-out and is rethrown here.
void ParallelFor(size_t count, int threads, const std::function<void(size_t, int)>& body);

}  // namespace tessera::boost_internal
