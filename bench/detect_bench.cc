// Issue 13's speed targets. (1) On Kinect v1 640x480 home frames with 3-5 persons, one core,
// features and SVM included: the own detector at most a third of the time PCL's ground-based
// detector takes on the same frames, and its hands at most 2 ms per person more. (2) `tessera
// detect` over recordings at least 80% of the rate of decoding the same frames with the decode
// it uses, alone, on as many threads (as the export's benchmark measures it).
// Run: build/release/bench/tessera_detect_bench   (TESSERA_BENCH_DETECTOR=model.json to time a
// model of your own; otherwise one is trained here on other recordings of the same config)
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "app/jobs/detect_job.h"
#include "app/jobs/detector_data.h"
#include "app/jobs/train_detector_job.h"
#include "bench/bench_project.h"
#include "io/files/detector_model_file.h"
#include "io/pcl/pcl_people_detector.h"

namespace fs = std::filesystem;
using namespace tessera;

namespace {

const fs::path kRoot = fs::temp_directory_path() / "tessera-detect-bench";

// The bench set: sample_data/detect.json with seed 3 (20 recordings of 30 frames), generated,
// imported and a detector trained on it, once per machine.
fs::path BenchProject() {
  return bench::GeneratedProject(kRoot, "detect.json", 3, [](const fs::path& project) {
    NullProgress progress;
    TrainDetectorOptions train;
    train.project = project;
    train.out = kRoot / "detector.json";
    RunTrainDetector(train, progress);
  });
}

fs::path ModelFile() {
  if (const char* model = std::getenv("TESSERA_BENCH_DETECTOR")) return model;
  BenchProject();
  return kRoot / "detector.json";
}

// Frames with 3-5 persons in view (at least 30% of each seen), decoded once.
const std::vector<detection::DetectorFrame>& BenchFrames() {
  static const std::vector<detection::DetectorFrame> frames = [] {
    const auto db = ProjectDatabase::Open(BenchProject(), ProjectDatabase::Access::kRead);
    const std::vector<RecordingRow> recordings = DetectorRecordings(db, {}, true);
    const std::vector<FrameSelection> all = SelectFrames(db, recordings, 1);
    const std::vector<evaluation::FrameTruth> truth = TruthOfFrames(db, all);
    std::vector<detection::DetectorFrame> out;
    for (size_t i = 0; i < all.size(); ++i) {
      int seen = 0;
      for (const auto& p : truth[i].persons) seen += p.visible_fraction >= 0.3;
      if (seen >= 3 && seen <= 5 && all[i].frame.entry.index % 3 == 0)
        out.push_back(DecodeForDetector(*all[i].recording, all[i].frame));
    }
    return out;
  }();
  return frames;
}

void Own(benchmark::State& state, bool hands) {
  detection::DetectorModel model = ReadDetectorModelFile(ModelFile());
  model.options.find_hands = hands;
  const auto& frames = BenchFrames();
  int64_t n = 0, persons = 0;
  for (auto _ : state) {
    const auto& f = frames[static_cast<size_t>(n++) % frames.size()];
    const auto found = detection::DetectPersons(f, model.svm, model.options);
    persons += static_cast<int64_t>(found.size());
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["frames"] = static_cast<double>(frames.size());
  state.counters["persons/frame"] = static_cast<double>(persons) / static_cast<double>(n);
}

void BM_OwnDetector(benchmark::State& state) { Own(state, true); }
void BM_OwnDetectorWithoutHands(benchmark::State& state) { Own(state, false); }

void BM_PclDetector(benchmark::State& state) {
  PclPeopleDetector pcl({});
  const auto& frames = BenchFrames();
  int64_t n = 0, persons = 0;
  for (auto _ : state) {
    const auto& f = frames[static_cast<size_t>(n++) % frames.size()];
    const auto found = pcl.Detect(f.depth, f.rgb, f.intrinsics, f.camera_to_world);
    persons += static_cast<int64_t>(found.size());
  }
  state.counters["persons/frame"] = static_cast<double>(persons) / static_cast<double>(n);
}

// The decode `tessera detect` uses (DecodeForDetector: RGB and depth, no mask) over every frame
// of the project, on `threads` threads.
void BM_DecodeFrames(benchmark::State& state) {
  const auto db = ProjectDatabase::Open(BenchProject(), ProjectDatabase::Access::kRead);
  const std::vector<RecordingRow> recordings = DetectorRecordings(db, {}, false);
  const std::vector<FrameSelection> frames = SelectFrames(db, recordings, 1);
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::atomic<size_t> next{0};
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) {
      workers.emplace_back([&] {
        for (size_t i; (i = next++) < frames.size();) {
          const detection::DetectorFrame f =
              DecodeForDetector(*frames[i].recording, frames[i].frame);
          benchmark::DoNotOptimize(f.depth.data);
        }
      });
    }
    for (std::thread& w : workers) w.join();
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(frames.size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

// `tessera detect` over the project: decode, detect, silhouettes, tracks, one transaction per
// recording (each iteration replaces the previous one's detections).
void BM_Detect(benchmark::State& state) {
  DetectOptions options;
  options.project = BenchProject();
  options.model = ModelFile();
  options.threads = static_cast<int>(state.range(0));
  options.force = true;
  int64_t frames = 0;
  for (auto _ : state) {
    NullProgress progress;
    frames += RunDetect(options, progress).frames;
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_OwnDetector)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_OwnDetectorWithoutHands)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_PclDetector)->Unit(benchmark::kMillisecond)->MinTime(2);
// Interleaved, so a drift of the machine's speed during the run affects both alike.
BENCHMARK(BM_DecodeFrames)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK(BM_Detect)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK(BM_DecodeFrames)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK(BM_Detect)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);

// The allocator as `tessera` sets it (app/cli/main.cc): frame-sized buffers stay mapped.
int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
