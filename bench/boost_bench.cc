// Learner speed and memory (docs/design.md, Learner): Tessera's own TrainBoost with 1 and 2 threads
// against cv::ml::Boost, Real AdaBoost, depth-1 trees, weight trim 0.95, 100 weak classifiers,
// on the same matrix: 4,000 training rows × 4,000 columns plus 2,000 held-out rows, synthetic;
// or, with TESSERA_BENCH_DATASET=FILE.h5, taken from that dataset's real feature matrix (all 30
// features with scaling; every sample, or every TESSERA_BENCH_FRAME_STEP-th frame of sequences
// 2-4 as the protocol keeps them; cached in TESSERA_BENCH_CACHE, default build/demo/cache): the
// attribute TESSERA_BENCH_ATTRIBUTE (default long_sleeves), subjects split in halves, both sides
// balanced and cut to at most 4,000 training and 2,000 test rows (evenly over the balanced
// rows), 4,000 columns spread evenly over those the voxel filter keeps on the training side,
// copied into memory.
// Run: build/release/bench/tessera_boost_bench
// Counters: test_accuracy on the held-out rows; peak_rss_MB the process's peak RSS during the
// benchmark (getrusage, after resetting the peak via /proc/self/clear_refs when the kernel allows
// it, else the peak since start: peak_reset = 0), base_rss_MB the RSS before training (mostly the
// matrix), and train_extra_MB their difference: what training adds. OpenCV runs once (minutes).
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/jobs/training.h"
#include "core/boost/boost.h"

using namespace tessera;

namespace {

constexpr size_t kTrainRows = 4000;
constexpr size_t kTestRows = 2000;
constexpr size_t kColumns = 4000;

struct BenchData {
  size_t train_rows = kTrainRows;
  size_t test_rows = kTestRows;
  std::vector<float> values;  // row-major, (train + test) × columns
  std::vector<uint8_t> labels;
  DenseFeatureRows matrix{nullptr, 0, 0};
  TrainingSet train;
};

// 40 informative columns (label shifts of decreasing strength), some of them with heavy ties,
// 10% of the values missing at random, 5% of the labels flipped.
void FillSynthetic(BenchData& d) {
  const size_t rows = kTrainRows + kTestRows;
  std::mt19937 rng(2024);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  d.labels.resize(rows);
  for (uint8_t& y : d.labels) y = static_cast<uint8_t>(rng() & 1u);
  d.values.resize(rows * kColumns);
  for (size_t r = 0; r < rows; ++r) {
    const float sign = d.labels[r] ? 0.5f : -0.5f;
    for (size_t c = 0; c < kColumns; ++c) {
      float x = normal(rng);
      if (c < 40) x += sign * 0.6f / std::sqrt(1.0f + 0.1f * static_cast<float>(c));
      if (c % 7 == 0) x = std::round(x * 4.0f);
      d.values[r * kColumns + c] = uniform(rng) < 0.1 ? NAN : x;
    }
  }
  for (uint8_t& y : d.labels) {
    if (uniform(rng) < 0.05) y = static_cast<uint8_t>(1 - y);
  }
}

std::string Env(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return value && *value ? value : fallback;
}

// At most n of `rows`, spread evenly over them: the balanced rows are in sample order, so the cut
// keeps both classes near even and every subject.
std::vector<uint32_t> EvenlyAtMost(const std::vector<uint32_t>& rows, size_t n) {
  if (rows.size() <= n) return rows;
  std::vector<uint32_t> kept;
  for (size_t k = 0; k < n; ++k) kept.push_back(rows[k * rows.size() / n]);
  return kept;
}

void FillReal(BenchData& d, const std::string& dataset) {
  TrainingData::Options options;
  options.cache_dir = Env("TESSERA_BENCH_CACHE", "build/demo/cache");
  options.frame_step = std::stoi(Env("TESSERA_BENCH_FRAME_STEP", "1"));
  TrainingData data(dataset, options);
  NullProgress progress;
  const FeatureCache& matrix = data.Matrix(true, progress, {});
  const std::vector<int8_t>& labels = data.Labels(Env("TESSERA_BENCH_ATTRIBUTE", "long_sleeves"));
  const auto& samples = data.eval_samples();
  const std::vector<bool> train_subject =
      SplitSubjects(SubjectLabels(samples, labels, data.subject_count()), 1);
  std::vector<uint32_t> sides[2];
  for (uint32_t row : KeepLabelled(data.rows(), labels).rows) {
    sides[train_subject[static_cast<size_t>(samples[row].subject)] ? 0 : 1].push_back(row);
  }
  const std::vector<uint32_t> train =
      EvenlyAtMost(BalanceByUndersampling(sides[0], labels, 2), kTrainRows);
  const std::vector<uint32_t> test =
      EvenlyAtMost(BalanceByUndersampling(sides[1], labels, 3), kTestRows);
  const std::vector<uint32_t> kept =
      TrainingColumns(matrix, data.set(), FeatureSetNamed("all"), train, 0.3);
  std::vector<uint32_t> columns;
  for (size_t k = 0; k < kColumns && kept.size() >= kColumns; ++k) {
    columns.push_back(kept[k * kept.size() / kColumns]);
  }
  if (columns.empty()) throw std::runtime_error("the voxel filter kept fewer than 4,000 columns");
  d.train_rows = train.size();
  d.test_rows = test.size();
  d.values.resize((train.size() + test.size()) * kColumns);
  size_t r = 0;
  for (const auto* rows : {&train, &test}) {
    for (uint32_t row : *rows) {
      matrix.Gather(row, columns, std::span<float>(d.values.data() + r++ * kColumns, kColumns));
      d.labels.push_back(static_cast<uint8_t>(labels[row]));
    }
  }
}

const BenchData& Data() {
  static const BenchData* data = [] {
    auto* d = new BenchData;
    const std::string dataset = Env("TESSERA_BENCH_DATASET", "");
    if (dataset.empty()) {
      FillSynthetic(*d);
    } else {
      FillReal(*d, dataset);
    }
    d->matrix = DenseFeatureRows(d->values.data(), d->train_rows + d->test_rows, kColumns);
    d->train.matrix = &d->matrix;
    for (uint32_t r = 0; r < d->train_rows; ++r) {
      d->train.rows.push_back(r);
      d->train.labels.push_back(d->labels[r]);
    }
    for (uint32_t c = 0; c < kColumns; ++c) d->train.columns.push_back(c);
    return d;
  }();
  return *data;
}

double TestAccuracy(const BoostModel& model, const BenchData& d) {
  size_t correct = 0;
  for (size_t r = d.train_rows; r < d.train_rows + d.test_rows; ++r) {
    const float* row = d.values.data() + r * kColumns;
    const double score = BoostScore(model, [&](uint32_t c) { return static_cast<double>(row[c]); });
    correct += (score > 0) == (d.labels[r] == 1);
  }
  return static_cast<double>(correct) / static_cast<double>(d.test_rows);
}

double CurrentRssMb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

// Resets the kernel's peak-RSS mark to the current RSS (Linux >= 4.0); false when not allowed.
bool ResetPeakRss() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  return static_cast<bool>(clear.flush());
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

BoostOptions Options(int threads) {
  BoostOptions o;
  o.kind = BoostKind::kReal;
  o.weak_count = 100;
  o.weight_trim = 0.95;
  o.threads = threads;
  return o;
}

template <typename Train>
void Run(benchmark::State& state, Train train) {
  const BenchData& d = Data();
  malloc_trim(0);  // heap freed by earlier runs would otherwise count as the base
  const double base = CurrentRssMb();
  const bool reset = ResetPeakRss();
  BoostModel model;
  for (auto _ : state) {
    model = train(d.train);
    benchmark::DoNotOptimize(model.stumps.data());
  }
  state.counters["test_accuracy"] = TestAccuracy(model, d);
  state.counters["peak_rss_MB"] = PeakRssMb();
  state.counters["base_rss_MB"] = base;
  state.counters["train_extra_MB"] = PeakRssMb() - base;
  state.counters["peak_reset"] = reset ? 1 : 0;
  state.counters["train_rows"] = static_cast<double>(d.train_rows);
  state.counters["matrix_MB"] = static_cast<double>(d.train_rows * kColumns * sizeof(float)) / 1e6;
}

void BM_Own(benchmark::State& state) {
  const BoostOptions o = Options(static_cast<int>(state.range(0)));
  Run(state, [&](const TrainingSet& t) { return TrainBoost(t, o); });
}

void BM_OpenCv(benchmark::State& state) {
  const BoostOptions o = Options(1);
  Run(state, [&](const TrainingSet& t) { return TrainOpenCvBoost(t, o); });
}

}  // namespace

BENCHMARK(BM_Own)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OpenCv)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
