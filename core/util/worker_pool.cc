#include "core/util/worker_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <utility>

#include "core/util/error.h"

namespace tessera {
namespace {

// The failure to report: the lowest failed task's, where a task that gave up with Cancelled
// (because another had failed, or the caller stopped) counts only if no task really failed.
class Failures {
 public:
  explicit Failures(std::stop_source& stop) : stop_(stop) {}
  void Offer(size_t task, std::exception_ptr error) {
    bool cancelled = false;
    try {
      std::rethrow_exception(error);
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (...) {
    }
    {
      std::lock_guard lock(mutex_);
      if (!error_ || std::pair(cancelled, task) < std::pair(cancelled_, task_)) {
        task_ = task;
        error_ = std::move(error);
        cancelled_ = cancelled;
      }
    }
    stop_.request_stop();
  }
  void Rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::stop_source& stop_;
  std::mutex mutex_;
  size_t task_ = 0;
  std::exception_ptr error_;
  bool cancelled_ = false;  // error_ is a Cancelled
};

// Runs work(w) for w in [0, workers) on threads of their own while the calling thread polls: at
// least once, and once more when every worker is done, so that the last report is complete and a
// stop asked for in it still cancels.
void RunPolling(int workers, const std::function<void(int)>& work,
                const std::function<void()>& poll, std::stop_source& stop) {
  std::mutex mutex;
  std::condition_variable finished_cv;
  int running = workers;
  std::vector<std::jthread> pool;
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&, w] {
      work(w);
      const std::lock_guard lock(mutex);
      if (--running == 0) finished_cv.notify_all();
    });
  }
  try {
    std::unique_lock lock(mutex);
    for (;;) {
      const bool finished = running == 0;
      lock.unlock();
      poll();
      lock.lock();
      if (finished) break;
      finished_cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return running == 0; });
    }
  } catch (...) {
    stop.request_stop();
    throw;  // once the workers are joined
  }
}

}  // namespace

int WorkerThreads(int requested, size_t tasks) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t wanted = requested > 0 ? static_cast<size_t>(requested) : cores;
  return static_cast<int>(std::clamp<size_t>(tasks, 1, wanted));
}

void ParallelFor(size_t count, const ParallelOptions& options,
                 const std::function<void(size_t task, int worker, std::stop_token stop)>& body) {
  const int workers = WorkerThreads(options.threads, count);
  std::stop_source stop;
  std::stop_callback forward(options.stop, [&stop] { stop.request_stop(); });
  Failures failures(stop);
  std::atomic<size_t> next{0};
  const auto work = [&](int worker) {
    for (size_t task = next++; task < count && !stop.stop_requested(); task = next++) {
      try {
        body(task, worker, stop.get_token());
      } catch (...) {
        failures.Offer(task, std::current_exception());
      }
    }
  };
  if (options.poll) {
    RunPolling(workers, work, options.poll, stop);
  } else {
    std::vector<std::jthread> helpers;
    for (int w = 1; w < workers; ++w) helpers.emplace_back(work, w);
    work(0);
  }  // joins
  failures.Rethrow();
  ThrowIfStopped(options.stop);
}

}  // namespace tessera
