#include "app/jobs/check_frames.h"

#include <atomic>

#include "core/util/worker_pool.h"

namespace tessera {

void CheckFramesInParallel(const FrameSource& source, const std::vector<FrameEntry>& frames,
                           int threads, const std::string& stage, ProgressSink& progress,
                           const std::stop_token& stop) {
  const size_t n = frames.size();
  std::atomic<size_t> done{0};
  const auto report = [&] {
    progress.Report(stage, static_cast<int64_t>(done), static_cast<int64_t>(n));
  };
  // A broken frame stops the check; the one reported is the first in frame order.
  ParallelFor(n, {threads, stop, report}, [&](size_t i, int, std::stop_token) {
    CheckFrameFiles(source, frames[i]);
    ++done;
  });
}

}  // namespace tessera
