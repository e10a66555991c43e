// Issue 4: the export must run at >= 80% of the rate of decoding frames alone, so writing the
// dataset file (shuffle + deflate of the clouds and crops) must be cheap and off the calling
// thread. Writes 2000 samples of 10,000 points each plus crops with 0, 1 and 2 compression
// threads. Run: build/release/bench/tessera_dataset_bench
// The benchmark's time is the wall time of the whole write (Append x 2000 + Finish); "caller_cpu_s"
// is the CPU time the calling thread spends in them (what the export's decoding thread loses when
// the workers have cores of their own), "append_wall_s" the wall time of the Append loop alone.
#include <benchmark/benchmark.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include "io/dataset/dataset_file.h"

namespace fs = std::filesystem;
using namespace tessera;

namespace {

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

constexpr size_t kSamples = 2000;
constexpr size_t kPoints = 10000;
constexpr size_t kDistinct = 16;  // samples generated up front and cycled

// A person-like cloud in the crop frame (a noisy cylinder 1.7 m high on a 4 mm depth grid) with
// clothing-like colours, and crops with smooth shading and noise: compressible about as much as
// real sensor data, not like zeros or white noise.
DatasetSample MakeSample(size_t index, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, 0.004f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  DatasetSample s;
  s.person = "person_" + std::to_string(index % 8);
  s.recording_id = 1;
  s.recording = "bench";
  s.frame = static_cast<int64_t>(index);
  s.detection_id = static_cast<int64_t>(index);
  s.distance = 3.0;
  s.box = PixelBox{100, 50, 180, 300};
  s.cloud.xyz.reserve(3 * kPoints);
  s.cloud.rgb.reserve(3 * kPoints);
  for (size_t i = 0; i < kPoints; ++i) {
    const float a = 3.14159f * unit(rng);
    const float z = 1.7f * unit(rng);
    const float r = 0.18f + 0.03f * std::sin(5.0f * z);
    const auto quantise = [](float v) { return std::round(v / 0.004f) * 0.004f; };
    s.cloud.xyz.push_back(quantise(-r * std::sin(a) + noise(rng)));
    s.cloud.xyz.push_back(quantise(r * std::cos(a) + noise(rng)));
    s.cloud.xyz.push_back(quantise(z));
    const bool top = z > 0.9f;
    const int shade = static_cast<int>(30.0f * unit(rng));
    s.cloud.rgb.push_back(static_cast<uint8_t>((top ? 180 : 40) + shade));
    s.cloud.rgb.push_back(static_cast<uint8_t>((top ? 40 : 50) + shade));
    s.cloud.rgb.push_back(static_cast<uint8_t>((top ? 50 : 120) + shade));
  }
  s.cloud.width = static_cast<int>(kPoints);
  s.cloud.height = 1;
  s.crop_rgb = cv::Mat(kCropHeight, kCropWidth, CV_8UC3);
  s.crop_depth = cv::Mat(kCropHeight, kCropWidth, CV_16UC1);
  s.crop_mask = cv::Mat(kCropHeight, kCropWidth, CV_8UC1);
  for (int y = 0; y < kCropHeight; ++y) {
    for (int x = 0; x < kCropWidth; ++x) {
      const bool inside = std::abs(x - kCropWidth / 2) < 20;
      const int n = static_cast<int>(8.0f * unit(rng));
      s.crop_rgb.at<cv::Vec3b>(y, x) =
          inside ? cv::Vec3b(static_cast<uint8_t>(150 + n), static_cast<uint8_t>(40 + n),
                             static_cast<uint8_t>(y / 2 + n))
                 : cv::Vec3b(static_cast<uint8_t>(90 + n), static_cast<uint8_t>(90 + n),
                             static_cast<uint8_t>(80 + n));
      s.crop_depth.at<uint16_t>(y, x) = inside ? static_cast<uint16_t>(3000 + 4 * n) : 0;
      s.crop_mask.at<uint8_t>(y, x) = inside ? 255 : 0;
    }
  }
  return s;
}

void BM_WriteDataset(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  std::mt19937 rng(7);
  std::vector<DatasetSample> samples;
  for (size_t i = 0; i < kDistinct; ++i) samples.push_back(MakeSample(i, rng));
  std::vector<DatasetPerson> persons;
  for (int i = 0; i < 8; ++i) {
    DatasetPerson p;
    p.code = "person_" + std::to_string(i);
    p.subject = "s" + std::to_string(i);
    p.dataset = "bench";
    p.labels = {1};
    p.votes = {{{2, 0, 1}}};
    p.basis = {0};
    p.truth = {-1};
    persons.push_back(p);
  }
  DatasetHeader header;
  header.attributes = {"gender"};
  const fs::path dir = fs::temp_directory_path() / "tessera_dataset_bench";
  fs::create_directories(dir);
  const fs::path path = dir / ("bench_" + std::to_string(threads) + ".h5");
  double append_wall = 0.0, caller_cpu = 0.0;
  for (auto _ : state) {
    DatasetWriterOptions options;
    options.compression_threads = threads;
    const double cpu_start = ThreadCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    DatasetWriter writer(path, header, persons, options);
    for (size_t i = 0; i < kSamples; ++i) writer.Append(samples[i % kDistinct]);
    append_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    writer.Finish({AttributeAgreement{}});
    caller_cpu += ThreadCpuSeconds() - cpu_start;
  }
  const double raw_bytes = static_cast<double>(kSamples) *
                           static_cast<double>(kPoints * 15 + kCropHeight * kCropWidth * 6);
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(kSamples) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["raw_MB_per_s"] = benchmark::Counter(
      raw_bytes / 1e6 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  state.counters["raw_MB"] = raw_bytes / 1e6;
  const double iterations = static_cast<double>(state.iterations());
  state.counters["append_wall_s"] = append_wall / iterations;
  state.counters["caller_cpu_s"] = caller_cpu / iterations;
  fs::remove(path);
}

}  // namespace

BENCHMARK(BM_WriteDataset)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

BENCHMARK_MAIN();
