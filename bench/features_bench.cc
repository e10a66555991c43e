// The full feature row of one cloud (ComputeFeatureRow: 30 features of every voxel of the default
// 60 tessellations, 12,373 voxels) on one thread: what building the feature cache costs per
// sample. Target: well under 50 ms for a ~13,500-point cloud.
//
// Clouds: the real SRL test cloud (../shared/realdata/srl/test_cloud.pcd, or
// $TESSERA_SHARED/realdata/...) after the III-D preprocessing, when present; and always a
// synthetic person-like cloud of the same number of points (13,571 when the file is absent).
//
// Run: build/release/bench/tessera_features_bench

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>

#include "core/features/feature_matrix.h"
#include "io/pcd/pcd_file.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

constexpr size_t kSrlTestCloudPoints = 13571;

fs::path RealCloudPath() {
  const char* shared = std::getenv("TESSERA_SHARED");
  const fs::path root =
      shared != nullptr ? fs::path(shared) : fs::path(TESSERA_SOURCE_DIR) / "../shared";
  return root / "realdata/srl/test_cloud.pcd";
}

const TessellationSet& DefaultSet() {
  static const TessellationSet set = GenerateTessellations();
  return set;
}

// A standing person: an elliptic torso, two legs and a head, coloured by part, in the crop frame.
PointCloud SyntheticPerson(size_t points) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.005);
  PointCloud c;
  for (size_t i = 0; i < points; ++i) {
    const double a = 2 * std::numbers::pi * u(rng), z = 1.72 * u(rng);
    const double r = z > 1.5 ? 0.09 : z > 0.85 ? 0.17 : 0.07;
    const double leg = z > 0.85 ? 0.0 : (a < std::numbers::pi ? 0.1 : -0.1);
    c.xyz.push_back(static_cast<float>(0.6 * r * std::cos(a) + noise(rng)));
    c.xyz.push_back(static_cast<float>(leg + r * std::sin(a) + noise(rng)));
    c.xyz.push_back(static_cast<float>(z));
    const int shade = static_cast<int>(rng() % 30);
    const int part = z > 1.5 ? 200 : z > 0.85 ? 40 : 90;
    for (const int ch : {part + shade, 60 + shade, 255 - part - shade}) {
      c.rgb.push_back(static_cast<uint8_t>(ch));
    }
  }
  c.width = static_cast<int>(c.size());
  c.height = 1;
  return c;
}

void RunRow(benchmark::State& state, const PointCloud& raw) {
  const TessellationSet& set = DefaultSet();
  const PointCloud cloud = Preprocess(raw, {}, set.options);
  std::vector<float> row(FeatureColumnCount(set));
  for (auto _ : state) {
    ComputeFeatureRow(cloud, set, row);
    benchmark::DoNotOptimize(row.data());
    benchmark::ClobberMemory();
  }
  size_t with_features = 0;
  for (size_t v = 0; v < set.voxels.size(); ++v) {
    with_features += std::isnan(row[FeatureColumn(v, 0)]) ? 0u : 1u;
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["voxels"] = static_cast<double>(set.voxels.size());
  state.counters["voxels_with_features"] = static_cast<double>(with_features);
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_FeatureRowRealCloud(benchmark::State& state) {
  const fs::path path = RealCloudPath();
  if (!fs::exists(path)) {
    state.SkipWithError((path.string() + " is absent").c_str());
    return;
  }
  RunRow(state, ReadPcd(path));
}

void BM_FeatureRowSyntheticCloud(benchmark::State& state) {
  const fs::path path = RealCloudPath();
  const size_t points = fs::exists(path) ? ReadPcd(path).size() : kSrlTestCloudPoints;
  RunRow(state, SyntheticPerson(points));
}

BENCHMARK(BM_FeatureRowRealCloud)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FeatureRowSyntheticCloud)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tessera

BENCHMARK_MAIN();
