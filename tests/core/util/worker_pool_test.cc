#include "core/util/worker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/util/error.h"

namespace tessera {
namespace {

using Body = std::function<void(size_t, int, std::stop_token)>;

std::string ErrorOf(size_t count, const ParallelOptions& options, const Body& body) {
  try {
    ParallelFor(count, options, body);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(WorkerThreads, OnePerCoreCappedByTheTasks) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(WorkerThreads(0, std::numeric_limits<size_t>::max()), cores);
  EXPECT_EQ(WorkerThreads(3, 2), 2);
  EXPECT_EQ(WorkerThreads(5, 0), 1);
  EXPECT_EQ(WorkerThreads(7, 100), 7);
}

TEST(ParallelFor, RunsEveryTaskOnceOnTheWorkersItNames) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> runs(1000);
    std::atomic<int> bad_worker{0};
    ParallelFor(runs.size(), {threads}, [&](size_t task, int worker, std::stop_token) {
      ++runs[task];
      if (worker < 0 || worker >= threads) ++bad_worker;
    });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << threads << " threads";
    EXPECT_EQ(bad_worker.load(), 0);
  }
}

TEST(ParallelFor, ZeroTasksRunNoBody) {
  bool ran = false;
  ParallelFor(0, {4}, [&](size_t, int, std::stop_token) { ran = true; });
  EXPECT_FALSE(ran);
}

// Task 500 may fail first, but task 10 was handed out before it: its error is the one reported.
TEST(ParallelFor, TheLowestFailedTaskIsReportedWhateverTheTiming) {
  for (int trial = 0; trial < 50; ++trial) {
    const std::string error = ErrorOf(1000, {4}, [&](size_t task, int, std::stop_token) {
      if (task == 10) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        throw std::runtime_error("task 10");
      }
      if (task == 500) throw std::runtime_error("task 500");
    });
    ASSERT_EQ(error, "task 10") << "trial " << trial;
  }
}

TEST(ParallelFor, AFailureStopsTheRunningTasksAndTheirCancelledDoesNotHideIt) {
  std::atomic<bool> waiter_stopped{false};
  const std::string error = ErrorOf(2, {2}, [&](size_t task, int, std::stop_token stop) {
    if (task == 0) {
      while (!stop.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      waiter_stopped = true;
      ThrowIfStopped(stop);
    }
    throw std::runtime_error("disk full");
  });
  EXPECT_EQ(error, "disk full");
  EXPECT_TRUE(waiter_stopped);
}

TEST(ParallelFor, TheCallersStopCancelsAndLeavesTasksUnstarted) {
  std::stop_source stop;
  std::atomic<int> started{0};
  EXPECT_THROW(ParallelFor(100, {2, stop.get_token()},
                           [&](size_t task, int, std::stop_token) {
                             ++started;
                             if (task == 3) stop.request_stop();
                           }),
               Cancelled);
  EXPECT_LT(started.load(), 100);
}

TEST(ParallelFor, PollRunsOnTheCallingThreadWhileTheWorkersWork) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> polls{0}, tasks_on_caller{0}, polls_elsewhere{0};
  const auto poll = [&] {
    ++polls;
    if (std::this_thread::get_id() != caller) ++polls_elsewhere;
  };
  ParallelFor(20, {2, {}, poll}, [&](size_t, int, std::stop_token) {
    if (std::this_thread::get_id() == caller) ++tasks_on_caller;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  });
  EXPECT_GE(polls.load(), 2);  // 20 tasks of 10 ms on 2 threads take about 100 ms
  EXPECT_EQ(polls_elsewhere.load(), 0);
  EXPECT_EQ(tasks_on_caller.load(), 0);
}

TEST(ParallelFor, AFailingPollStopsTheWorkers) {
  std::atomic<int> started{0};
  EXPECT_THROW(ParallelFor(1000, {2, {}, [] { throw std::runtime_error("sink"); }},
                           [&](size_t, int, std::stop_token) {
                             ++started;
                             std::this_thread::sleep_for(std::chrono::milliseconds(1));
                           }),
               std::runtime_error);
  EXPECT_LT(started.load(), 1000);
}

TEST(OrderedWork, HandsResultsOverInIndexOrder) {
  for (int threads : {1, 3}) {
    OrderedWork<size_t> work(
        200, threads,
        [](size_t i) {
          std::this_thread::sleep_for(std::chrono::microseconds((i * 37) % 100));
          return i * i;
        },
        {});
    for (size_t i = 0; i < 200; ++i) ASSERT_EQ(work.Take(i), i * i);
  }
}

TEST(OrderedWork, AWorkersErrorIsRethrownByTake) {
  OrderedWork<int> work(10, 2,
                        [](size_t i) {
                          if (i == 4) throw std::runtime_error("frame 4");
                          return static_cast<int>(i);
                        },
                        {});
  std::string error;
  try {
    for (size_t i = 0; i < 10; ++i) work.Take(i);
  } catch (const std::exception& e) {
    error = e.what();
  }
  EXPECT_EQ(error, "frame 4");
}

}  // namespace
}  // namespace tessera
