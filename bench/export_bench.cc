// Issue 4's speed target: `tessera export` runs at >= 80% of the rate of decoding the same frames
// with the same decode function (LoadFrame) alone, on as many threads. Both are timed here in one
// run, on the frames of sample_data/bench.json (two home recordings, two people each).
// Run: build/release/bench/tessera_export_bench
#include <benchmark/benchmark.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "app/jobs/export_job.h"
#include "app/jobs/votes_job.h"
#include "bench/bench_project.h"
#include "io/dataset/dataset_file.h"

namespace fs = std::filesystem;
using namespace tessera;

namespace {

const fs::path kRoot = fs::temp_directory_path() / "tessera-export-bench";

// The bench set, generated, imported and voted on once per machine (kept between runs).
fs::path BenchProject() {
  return bench::GeneratedProject(kRoot, "bench.json", std::nullopt, [](const fs::path& project) {
    NullProgress progress;
    ImportVotes({project, kRoot / "synth/votes.csv", false}, progress);
  });
}

ExportOptions Options(int threads) {
  ExportOptions options;
  options.project = BenchProject();
  options.out = kRoot / "bench.h5";
  options.force = true;
  options.threads = threads;
  return options;
}

// LoadFrame alone over the frames the export reads, spread over `threads` as the export does.
void BM_DecodeFrames(benchmark::State& state) {
  const ExportOptions options = Options(static_cast<int>(state.range(0)));
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  const ExportPlan plan = PlanExport(db, options);
  for (auto _ : state) {
    std::atomic<size_t> next{0};
    std::vector<std::thread> workers;
    for (int t = 0; t < options.threads; ++t) {
      workers.emplace_back([&] {
        for (size_t i; (i = next++) < plan.frames.size();) {
          const ExportFrame& f = plan.frames[i];
          Frame frame = LoadFrame(f.recording->Source(), f.frame.entry);
          benchmark::DoNotOptimize(frame.depth.data);
        }
      });
    }
    for (std::thread& w : workers) w.join();
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(plan.frames.size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

// The whole export: decode, cut out, crop, compress, write, rename.
void BM_Export(benchmark::State& state) {
  const ExportOptions options = Options(static_cast<int>(state.range(0)));
  int64_t frames = 0, samples = 0;
  for (auto _ : state) {
    NullProgress progress;
    const ExportResult result = RunExport(options, progress);
    frames += result.frames;
    samples += result.samples;
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

}  // namespace

// Interleaved, so a drift of the machine's speed during the run affects both alike.
BENCHMARK(BM_DecodeFrames)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK(BM_Export)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK(BM_DecodeFrames)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK(BM_Export)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK_MAIN();
