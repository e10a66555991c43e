// Real-time classification speed (docs/design.md, Runtime: the paper reaches 125 Hz on one core;
// Tessera's target is 5,000 clouds/s for ~13,500-point clouds and 100 stumps, preprocessing
// included), on one thread.
//
// Clouds: 128 perturbed copies of the real SRL test cloud (../shared/realdata/srl/test_cloud.pcd,
// or $TESSERA_SHARED/realdata/...), or synthetic person-like clouds when it is absent.
// Models: random stumps over all 30 features on voxels of the default tessellation set that hold
// at least 4 points of the cloud (what the voxel filter leaves a learner), a third of them
// reusing an earlier stump's voxel, thresholds at the feature's value on the cloud. Set
// TESSERA_BENCH_MODEL=model.json to time a trained model as well.
//
// Run: build/release/bench/tessera_classify_bench

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include "core/classifier/classifier.h"
#include "core/classifier/srl_reference.h"
#include "core/features/preprocess.h"
#include "core/features/voxel_features.h"
#include "io/files/srl_yaml_model.h"
#include "io/pcd/pcd_file.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

fs::path RealCloudPath() {
  const char* shared = std::getenv("TESSERA_SHARED");
  const fs::path root =
      shared != nullptr ? fs::path(shared) : fs::path(TESSERA_SOURCE_DIR) / "../shared";
  return root / "realdata/srl/test_cloud.pcd";
}

// A standing person of 13,500 points: an elliptic torso and legs, a head, coloured by part.
PointCloud SyntheticPerson(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  PointCloud c;
  for (int i = 0; i < 13500; ++i) {
    const double a = 2 * std::numbers::pi * u(rng), z = 1.75 * u(rng);
    const double r = z > 1.55 ? 0.09 : z > 0.85 ? 0.17 : 0.07;
    const double leg = z > 0.85 ? 0.0 : (a < std::numbers::pi ? 0.1 : -0.1);
    c.xyz.push_back(static_cast<float>(0.6 * r * std::cos(a)));
    c.xyz.push_back(static_cast<float>(leg + r * std::sin(a)));
    c.xyz.push_back(static_cast<float>(z));
    const int shade = static_cast<int>(rng() % 30);
    const uint8_t part = z > 1.55 ? 200 : z > 0.85 ? 40 : 90;
    for (const int ch : {part + shade, 60 + shade, 255 - part - shade})
      c.rgb.push_back(static_cast<uint8_t>(ch));
  }
  c.width = static_cast<int>(c.size());
  c.height = 1;
  return c;
}

PointCloud BaseCloud() {
  const fs::path real = RealCloudPath();
  if (fs::exists(real)) return ReadPcd(real);
  std::cerr << real << " is absent: synthetic clouds\n";
  std::mt19937 rng(1);
  return SyntheticPerson(rng);
}

// A turned, stretched, noisy copy: another frame of the same person.
PointCloud Perturbed(const PointCloud& base, std::mt19937& rng) {
  std::normal_distribution<double> noise(0, 0.004);
  std::uniform_real_distribution<double> turn(-0.3, 0.3), stretch(0.92, 1.08);
  const double a = turn(rng), s = stretch(rng), ca = std::cos(a), sa = std::sin(a);
  PointCloud c;
  c.xyz.reserve(base.xyz.size());
  c.rgb.reserve(base.rgb.size());
  for (size_t i = 0; i < base.size(); ++i) {
    if (rng() % 50 == 0) continue;  // a few points fewer, differently each time
    const double x = base.xyz[3 * i], y = base.xyz[3 * i + 1], z = base.xyz[3 * i + 2];
    c.xyz.push_back(static_cast<float>(ca * x - sa * y + noise(rng)));
    c.xyz.push_back(static_cast<float>(sa * x + ca * y + noise(rng)));
    c.xyz.push_back(static_cast<float>(s * z + noise(rng)));
    for (size_t k = 0; k < 3 && base.HasColour(); ++k) {
      c.rgb.push_back(static_cast<uint8_t>(
          std::clamp(base.rgb[3 * i + k] + static_cast<int>(rng() % 21) - 10, 0, 255)));
    }
  }
  c.width = static_cast<int>(c.size());
  c.height = 1;
  return c;
}

const std::vector<PointCloud>& Clouds() {
  static const std::vector<PointCloud> clouds = [] {
    const PointCloud base = BaseCloud();
    std::mt19937 rng(2);
    std::vector<PointCloud> out;
    for (int i = 0; i < 128; ++i) out.push_back(Perturbed(base, rng));
    return out;
  }();
  return clouds;
}

AttributeModel RandomModel(size_t stumps, unsigned seed) {
  static const TessellationSet set = GenerateTessellations();
  const PointCloud cloud = CropToBox(ScaleToHeight(Clouds().front()), set.options);
  const int64_t n = CountFinitePoints(cloud);
  std::vector<size_t> dense;  // voxels with >= 4 points
  for (size_t v = 0; v < set.voxels.size(); ++v) {
    if (PointsInVoxel(cloud, set.voxels[v]).size() >= size_t{kMinVoxelPoints}) dense.push_back(v);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  BoostModel boost;
  for (size_t i = 0; i < stumps; ++i) {
    const size_t voxel = i > 0 && rng() % 3 == 0 ? boost.stumps[rng() % i].column / kFeatureCount
                                                 : dense[rng() % dense.size()];
    const int feature = static_cast<int>(rng() % kFeatureCount);
    const FeatureVector f = ComputeFeaturesOfPoints(cloud, PointsInVoxel(cloud, set.voxels[voxel]),
                                                    n, set.voxels[voxel]);
    const double value = f[static_cast<size_t>(feature)];
    boost.stumps.push_back({static_cast<uint32_t>(FeatureColumn(voxel, feature)),
                            std::isnan(value) ? 0.0 : value, u(rng), u(rng), 0.0, 1.0});
  }
  return MakeAttributeModel(boost, set, "random_label", "all", {});
}

size_t DistinctVoxels(const AttributeModel& m) {
  std::set<int> used;
  for (const ModelStump& s : m.stumps) used.insert(s.voxel);
  return used.size();
}

void RunClassify(benchmark::State& state, const AttributeModel& model) {
  const std::vector<PointCloud>& clouds = Clouds();
  Classifier classifier(model);
  size_t next = 0;
  double points = 0;
  for (auto _ : state) {
    const PointCloud& cloud = clouds[next];
    next = (next + 1) % clouds.size();
    benchmark::DoNotOptimize(classifier.Classify(cloud));
    points += static_cast<double>(cloud.size());
  }
  state.counters["clouds_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["stumps"] = static_cast<double>(model.stumps.size());
  state.counters["voxels"] = static_cast<double>(DistinctVoxels(model));
  state.counters["points"] = points / static_cast<double>(state.iterations());
}

void BM_Classify(benchmark::State& state) {
  RunClassify(state, RandomModel(static_cast<size_t>(state.range(0)), 3));
}
BENCHMARK(BM_Classify)->Arg(100)->Arg(500)->Unit(benchmark::kMicrosecond);

// Peer: the training side's computation for the same model (ScaleToHeight, CropToBox, all 30
// features of each used voxel by ComputeFeaturesOfPoints), what a naive classifier would do.
void BM_ReferencePipeline(benchmark::State& state) {
  const AttributeModel model = RandomModel(static_cast<size_t>(state.range(0)), 3);
  const std::vector<PointCloud>& clouds = Clouds();
  size_t next = 0;
  for (auto _ : state) {
    const PointCloud cloud = CropToBox(ScaleToHeight(clouds[next]), model.box);
    next = (next + 1) % clouds.size();
    const int64_t n = CountFinitePoints(cloud);
    double score = 0;
    for (const ModelVoxel& v : model.voxels) {
      score += ComputeFeaturesOfPoints(cloud, PointsInVoxel(cloud, v.bounds), n, v.bounds)[0];
    }
    benchmark::DoNotOptimize(score);
  }
  state.counters["clouds_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReferencePipeline)->Arg(100)->Unit(benchmark::kMicrosecond);

void RegisterModelFile() {
  const char* path = std::getenv("TESSERA_BENCH_MODEL");
  if (path == nullptr) return;
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) {
    std::cerr << "TESSERA_BENCH_MODEL: cannot read " << path << "\n";
    std::exit(2);
  }
  const AttributeModel model = ModelFromJson(text.str());
  benchmark::RegisterBenchmark("BM_ClassifyModelFile", [model](benchmark::State& state) {
    RunClassify(state, model);
  })->Unit(benchmark::kMicrosecond);
}

// The SRL authors' published models (docs/srl_models.md) on the real test cloud itself, by the
// classifier (SrlScorer) and, as the peer, by the direct definition (SrlReferenceSum).
void RegisterPublishedModels() {
  const fs::path models = RealCloudPath().parent_path() / "models";
  if (!fs::exists(RealCloudPath())) return;
  const auto cloud = std::make_shared<PointCloud>(ReadPcd(RealCloudPath()));
  for (const char* name : {"gender", "long-hair", "long-trousers"}) {
    const fs::path file = models / (std::string(name) + ".yaml");
    if (!fs::exists(file)) continue;
    const AttributeModel model = ReadSrlYamlModel(file);
    benchmark::RegisterBenchmark(("BM_ClassifyPublished/" + std::string(name)).c_str(),
                                 [model, cloud](benchmark::State& state) {
                                   Classifier classifier(model);
                                   for (auto _ : state)
                                     benchmark::DoNotOptimize(classifier.Classify(*cloud));
                                   state.counters["clouds_per_s"] =
                                       benchmark::Counter(static_cast<double>(state.iterations()),
                                                          benchmark::Counter::kIsRate);
                                 })
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(
        ("BM_PublishedDirect/" + std::string(name)).c_str(),
        [model, cloud](benchmark::State& state) {
          for (auto _ : state) benchmark::DoNotOptimize(SrlReferenceSum(*model.reference, *cloud));
          state.counters["clouds_per_s"] = benchmark::Counter(
              static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
        })
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace
}  // namespace tessera

int main(int argc, char** argv) {
  try {
    tessera::RegisterPublishedModels();
    tessera::RegisterModelFile();
  } catch (const std::exception& e) {
    std::cerr << "TESSERA_BENCH_MODEL: " << e.what() << "\n";
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
