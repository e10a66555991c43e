#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stop_token>
#include <thread>
#include <vector>

#include "core/util/progress.h"

// The one place Tessera starts worker threads (docs/design.md, Determinism): jobs split their work
// into numbered tasks whose results do not depend on which thread runs them, so their output is
// the same for any thread count.
namespace tessera {

// `requested` threads (0: one per core), at most one per task and at least one.
int WorkerThreads(int requested, size_t tasks);

struct ParallelOptions {
  // Written {threads, stop, poll}, without the names: GCC warns of designated initializers that
  // leave members out.
  ParallelOptions(int threads_, std::stop_token stop_ = {}, std::function<void()> poll_ = {})
      : threads(threads_), stop(std::move(stop_)), poll(std::move(poll_)) {}
  int threads;  // 0: one per core
  // Stops handing out tasks; the running ones see it through the token they are given.
  std::stop_token stop;
  // Called on the calling thread about every 50 ms while the workers run (progress reports, which
  // need not be thread-safe); without it the calling thread runs tasks itself.
  std::function<void()> poll;
};

// Runs body(task, worker, stop) for every task in [0, count), handed out in increasing order to
// workers numbered [0, threads). A failed task stops the hand-out and requests `stop` of the
// running ones; the error rethrown is that of the lowest failed task, not counting tasks that
// gave up with Cancelled because of it, so it does not depend on timing. Tasks after it may not
// have run.
void ParallelFor(size_t count, const ParallelOptions& options,
                 const std::function<void(size_t task, int worker, std::stop_token stop)>& body);

// Runs `work(i)` for i = 0 .. count-1 on worker threads and hands the results over in index
// order, with a bounded number in flight, so that a job decoding frames on all cores still writes
// them in frame order. A worker's exception is rethrown by Take.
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

// Items submitted one at a time go through work(item, worker) on `threads` worker threads (worker
// in [0, threads), for per-thread scratch) and then, in the
// order they were submitted, through `consume` on one more thread, with at most `window` in the
// pipeline: a writer compresses chunks on every core and still stores them in file order. The
// first exception from work or consume is rethrown by Submit, Check and Drain; the items after it
// are dropped unconsumed.
template <typename Item>
class OrderedPipeline {
 public:
  OrderedPipeline(int threads, size_t window, std::function<void(Item&, int)> work,
                  std::function<void(Item&)> consume)
      : window_(std::max<size_t>(window, 1)), work_(std::move(work)), consume_(std::move(consume)) {
    for (int i = 0; i < threads; ++i) threads_.emplace_back([this, i] { WorkLoop(i); });
    threads_.emplace_back([this] { ConsumeLoop(); });
  }
  ~OrderedPipeline() { Stop(); }
  OrderedPipeline(const OrderedPipeline&) = delete;
  OrderedPipeline& operator=(const OrderedPipeline&) = delete;

  // Queues an item, waiting while the pipeline is full.
  void Submit(Item item) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return order_.size() < window_ || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    order_.push_back(std::make_unique<Slot>(std::move(item)));
    pending_.push_back(order_.back().get());
    changed_.notify_all();
  }

  // Waits until every submitted item is consumed.
  void Drain() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return order_.empty() && !consuming_; });
    if (failure_) std::rethrow_exception(failure_);
  }

  // Rethrows a failure now, without waiting.
  void Check() {
    const std::lock_guard lock(mutex_);
    if (failure_) std::rethrow_exception(failure_);
  }

  // Joins the threads; items not consumed yet are dropped.
  void Stop() {
    {
      const std::lock_guard lock(mutex_);
      if (stopped_) return;
      stopped_ = true;
    }
    changed_.notify_all();
    threads_.clear();  // joins
    pending_.clear();
    order_.clear();
  }

 private:
  struct Slot {
    explicit Slot(Item i) : item(std::move(i)) {}
    Item item;
    bool worked = false;
  };

  void Fail() {
    const std::lock_guard lock(mutex_);
    if (!failure_) failure_ = std::current_exception();
  }

  void WorkLoop(int worker) {
    for (;;) {
      Slot* slot = nullptr;
      bool skip = false;  // nothing after a failure is consumed, so nor worked on
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return stopped_ || !pending_.empty(); });
        if (stopped_) return;
        slot = pending_.front();
        pending_.pop_front();
        skip = failure_ != nullptr;
      }
      if (!skip) {
        try {
          work_(slot->item, worker);
        } catch (...) {
          Fail();
        }
      }
      const std::lock_guard lock(mutex_);
      slot->worked = true;
      changed_.notify_all();
    }
  }

  void ConsumeLoop() {
    for (;;) {
      std::unique_ptr<Slot> slot;
      bool skip = false;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock,
                      [&] { return stopped_ || (!order_.empty() && order_.front()->worked); });
        if (stopped_) return;
        slot = std::move(order_.front());
        order_.pop_front();
        skip = failure_ != nullptr;
        consuming_ = true;
      }
      if (!skip) {
        try {
          consume_(slot->item);
        } catch (...) {
          Fail();
        }
      }
      slot.reset();
      const std::lock_guard lock(mutex_);
      consuming_ = false;
      changed_.notify_all();
    }
  }

  const size_t window_;
  const std::function<void(Item&, int)> work_;
  const std::function<void(Item&)> consume_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::unique_ptr<Slot>> order_;  // submitted and not consumed, oldest first
  std::deque<Slot*> pending_;                // not picked up by a worker yet
  bool consuming_ = false;
  bool stopped_ = false;
  std::exception_ptr failure_;
  std::vector<std::jthread> threads_;
};

}  // namespace tessera
