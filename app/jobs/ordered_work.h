#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <stop_token>
#include <thread>
#include <vector>

#include "core/util/progress.h"

namespace tessera {

// Runs `work(i)` for i = 0 .. count-1 on worker threads and hands the results over in index
// order, with a bounded number in flight, so that a job decoding frames on all cores still writes
// them in frame order (the same output for any thread count). A worker's exception is rethrown
// by Take.
template <typename Result>
class OrderedWork {
 public:
  // At most `window` results wait to be taken (0: twice the threads and two more, for results
  // as large as a frame).
  OrderedWork(size_t count, int threads, std::function<Result(size_t)> work, std::stop_token stop,
              size_t window = 0)
      : count_(count),
        work_(std::move(work)),
        window_(window > 0 ? window : 2 * static_cast<size_t>(threads) + 2) {
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this, stop] { Work(stop); });
  }
  ~OrderedWork() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    for (std::thread& w : workers_) w.join();
  }
  OrderedWork(const OrderedWork&) = delete;
  OrderedWork& operator=(const OrderedWork&) = delete;

  // The result of `index`, waiting for it. Indexes are taken in increasing order.
  Result Take(size_t index) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return failure_ || done_.count(index) > 0; });
    if (failure_) std::rethrow_exception(failure_);
    Result result = std::move(done_.at(index));
    done_.erase(index);
    taken_ = index + 1;
    changed_.notify_all();
    return result;
  }

 private:
  void Work(std::stop_token stop) {
    while (true) {
      size_t index = 0;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return closing_ || failure_ || next_ < taken_ + window_; });
        if (closing_ || failure_ || next_ >= count_) return;
        index = next_++;
      }
      try {
        ThrowIfStopped(stop);
        Result result = work_(index);
        std::lock_guard lock(mutex_);
        done_.emplace(index, std::move(result));
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
      }
      changed_.notify_all();
    }
  }

  const size_t count_;
  const std::function<Result(size_t)> work_;
  const size_t window_;
  std::mutex mutex_;
  std::condition_variable changed_;
  size_t next_ = 0, taken_ = 0;
  bool closing_ = false;
  std::exception_ptr failure_;
  std::map<size_t, Result> done_;
  std::vector<std::thread> workers_;
};

// `requested` threads (0: one per core), at most one per item and at least one.
inline int WorkerThreads(int requested, size_t items) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int wanted = requested > 0 ? requested : cores;
  return std::max(1, std::min(wanted, static_cast<int>(std::max<size_t>(1, items))));
}

}  // namespace tessera
