// Issue: `tessera synth` must make >= 50 frames/s per core at 512x424 including three PNGs per
// frame, so ray casting + sensor model get ~8 ms and the PNGs a few ms. Run:
// build/release/bench/tessera_synth_bench
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/synth/population.h"
#include "core/synth/raycast.h"
#include "core/synth/sensor.h"
#include "core/synth/sensor_model.h"
#include "core/synth/synth_recording.h"
#include "io/image/png_file.h"
#include "io/synth/synth_config_json.h"

namespace fs = std::filesystem;
using namespace tessera;
using namespace tessera::synth;

namespace {

Material Matte(float r, float g, float b, float texture = 0.2f, float ir = 0.5f) {
  Material m;
  m.albedo = {r, g, b};
  m.texture = texture;
  m.ir_reflectance = ir;
  return m;
}

Primitive Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, const Material& m,
              double yaw = 0.0) {
  Primitive p;
  p.shape = Shape::kBox;
  p.centre = centre;
  p.radii = half;
  p.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.material = m;
  return p;
}

Primitive Ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, const Material& m,
                    uint16_t instance) {
  Primitive p;
  p.shape = Shape::kEllipsoid;
  p.centre = centre;
  p.radii = radii;
  p.material = m;
  p.instance = instance;
  return p;
}

Primitive Limb(Shape shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra,
               double rb, const Material& m, uint16_t instance) {
  Primitive p;
  p.shape = shape;
  p.p0 = a;
  p.p1 = b;
  p.r0 = ra;
  p.r1 = rb;
  p.material = m;
  p.instance = instance;
  return p;
}

// ~30 primitives of mixed shapes in the proportions of a standing adult, at world x/y `at`.
void AddPerson(PrimitiveList& out, const Eigen::Vector2d& at, uint16_t instance, bool skirt) {
  const Eigen::Vector3d o(at.x(), at.y(), 0.0);
  const Material skin = Matte(0.6f, 0.45f, 0.38f, 0.05f, 0.5f);
  const Material shirt = Matte(0.2f, 0.3f, 0.6f, 0.4f, 0.4f);
  Material trousers = Matte(0.05f, 0.05f, 0.06f, 0.3f, 0.04f);  // black jeans: dark in IR
  Material shoes = Matte(0.1f, 0.08f, 0.06f, 0.1f, 0.2f);
  shoes.specular = 0.6f;
  const Material hair = Matte(0.15f, 0.1f, 0.05f, 0.6f, 0.08f);
  auto P = [&](double x, double y, double z) {
    return Eigen::Vector3d(o + Eigen::Vector3d(x, y, z));
  };
  out.push_back(Ellipsoid(P(0, 0, 1.62), {0.095, 0.08, 0.115}, skin, instance));
  Primitive h = Ellipsoid(P(-0.01, 0, 1.66), {0.105, 0.09, 0.12}, hair, instance);
  h.clip = {-1.0, 0.0, 0.0, o.x() + 0.04};  // open at the face
  out.push_back(h);
  out.push_back(Limb(Shape::kRoundCone, P(0, 0, 1.45), P(0, 0, 1.53), 0.05, 0.045, skin, instance));
  out.push_back(Ellipsoid(P(0, 0, 1.28), {0.12, 0.19, 0.17}, shirt, instance));
  out.push_back(Ellipsoid(P(0, 0, 1.05), {0.11, 0.16, 0.15}, shirt, instance));
  out.push_back(Limb(Shape::kRoundCone, P(0, 0, 0.95), P(0, 0, 1.15), 0.15, 0.13, shirt, instance));
  for (const double side : {-1.0, 1.0}) {
    const double y = 0.2 * side;
    out.push_back(Ellipsoid(P(0, y * 0.9, 1.38), {0.06, 0.06, 0.06}, shirt, instance));
    out.push_back(Limb(Shape::kRoundCone, P(0, y, 1.38), P(0.02, y * 1.05, 1.1), 0.05, 0.042, shirt,
                       instance));
    out.push_back(Limb(Shape::kRoundCone, P(0.02, y * 1.05, 1.1), P(0.08, y * 1.0, 0.88), 0.04,
                       0.032, skin, instance));
    out.push_back(Ellipsoid(P(0.09, y, 0.8), {0.03, 0.02, 0.07}, skin, instance));
    out.push_back(
        Limb(Shape::kCone, P(0, y, 1.36), P(0.01, y * 1.02, 1.25), 0.058, 0.05, shirt, instance));
    const double hy = 0.09 * side;
    out.push_back(Limb(Shape::kRoundCone, P(0, hy, 0.92), P(0.02, hy, 0.5), 0.075, 0.055, trousers,
                       instance));
    out.push_back(
        Limb(Shape::kRoundCone, P(0.02, hy, 0.5), P(0, hy, 0.1), 0.05, 0.04, trousers, instance));
    out.push_back(Ellipsoid(P(0.02, hy, 0.5), {0.055, 0.055, 0.05}, trousers, instance));
    Primitive foot = Box(P(0.06, hy, 0.04), {0.12, 0.045, 0.04}, shoes);
    foot.instance = instance;
    out.push_back(foot);
    out.push_back(
        Limb(Shape::kCone, P(0, hy, 0.12), P(0, hy, 0.05), 0.045, 0.05, trousers, instance));
    out.push_back(Ellipsoid(P(0.0, y * 0.5, 1.45), {0.06, 0.08, 0.03}, shirt, instance));
  }
  if (skirt) {
    out.push_back(Limb(Shape::kCone, P(0, 0, 0.95), P(0, 0, 0.5), 0.17, 0.26, shirt, instance));
  }
  out.push_back(Ellipsoid(P(0.0, 0.0, 0.92), {0.12, 0.17, 0.09}, trousers, instance));
  out.push_back(Ellipsoid(P(0.08, 0.0, 1.3), {0.04, 0.14, 0.08}, shirt, instance));
}

PrimitiveList BenchScene() {
  PrimitiveList s;
  const Material floor = Matte(0.45f, 0.35f, 0.25f, 0.5f, 0.5f);
  const Material wall = Matte(0.8f, 0.78f, 0.72f, 0.1f, 0.7f);
  const Material wood = Matte(0.4f, 0.25f, 0.12f, 0.5f, 0.4f);
  s.push_back(Box({3.0, 0.0, -0.05}, {4.0, 4.0, 0.05}, floor));
  s.push_back(Box({6.05, 0.0, 1.5}, {0.05, 4.0, 1.5}, wall));
  s.push_back(Box({3.0, 3.55, 1.5}, {4.0, 0.05, 1.5}, wall));
  s.push_back(Box({3.0, -3.55, 1.5}, {4.0, 0.05, 1.5}, wall));
  s.push_back(Box({5.5, 2.0, 0.9}, {0.2, 0.6, 0.9}, wood));                       // shelf
  s.push_back(Box({4.0, -2.2, 0.375}, {0.5, 0.8, 0.025}, wood, 0.3));             // table top
  s.push_back(Box({4.0, -2.2, 0.18}, {0.45, 0.75, 0.18}, wood, 0.3));             // its body
  s.push_back(Box({2.5, 2.6, 0.22}, {0.22, 0.22, 0.22}, wood));                   // stool
  s.push_back(Box({5.0, -0.8, 0.4}, {0.3, 0.5, 0.4}, Matte(0.3f, 0.3f, 0.35f)));  // cabinet
  s.push_back(Box({3.5, 1.6, 0.9}, {0.1, 0.1, 0.9}, Matte(0.2f, 0.2f, 0.2f, 0.0f, 0.3f)));  // pole
  AddPerson(s, {2.2, 0.35}, 1, false);
  AddPerson(s, {3.3, -0.7}, 2, true);
  return s;
}

struct BenchFrame {
  SensorSpec sensor = KinectV2();
  CameraToWorld pose = MountPose({1.2, 8.0, 1.0});
  PrimitiveList scene = BenchScene();
  Lighting lighting;
};

void BM_RenderIdeal(benchmark::State& state) {
  const BenchFrame f;
  for (auto _ : state) {
    IdealImage ideal = RenderIdeal(f.sensor.intrinsics, f.pose, f.scene);
    benchmark::DoNotOptimize(ideal.depth.data);
  }
  state.counters["primitives"] = static_cast<double>(f.scene.size());
}
BENCHMARK(BM_RenderIdeal)->Unit(benchmark::kMillisecond);

void BM_SensorModel(benchmark::State& state) {
  BenchFrame f;
  f.scene[f.scene.size() - 5].material.specular = 0.7f;
  const IdealImage ideal = RenderIdeal(f.sensor.intrinsics, f.pose, f.scene);
  Rng rng(7);
  for (auto _ : state) {
    SensorFrame frame = ApplySensorModel(ideal, f.scene, f.sensor, f.lighting, rng);
    benchmark::DoNotOptimize(frame.depth.data);
  }
}
BENCHMARK(BM_SensorModel)->Unit(benchmark::kMillisecond);

void BM_UnoccludedPixelCount(benchmark::State& state) {
  const BenchFrame f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(UnoccludedPixelCount(f.sensor.intrinsics, f.pose, f.scene, 1));
  }
}
BENCHMARK(BM_UnoccludedPixelCount)->Unit(benchmark::kMillisecond);

// The three images a frame writes: colour, depth in mm, instance mask.
struct FrameImages {
  cv::Mat rgb, depth_mm, mask;
};

FrameImages MakeImages() {
  const BenchFrame f;
  const IdealImage ideal = RenderIdeal(f.sensor.intrinsics, f.pose, f.scene);
  Rng rng(3);
  const SensorFrame frame = ApplySensorModel(ideal, f.scene, f.sensor, f.lighting, rng);
  FrameImages images;
  images.rgb = frame.rgb;
  cv::Mat depth = frame.depth.clone();
  cv::patchNaNs(depth, 0.0);
  depth.convertTo(images.depth_mm, CV_16UC1, 1000.0);
  images.mask = ideal.instance.clone();
  return images;
}

const fs::path kDir = fs::temp_directory_path() / "tessera-synth-bench";

void BM_WritePngsImwrite(benchmark::State& state) {
  const FrameImages im = MakeImages();
  fs::create_directories(kDir);
  const std::vector<int> params{cv::IMWRITE_PNG_COMPRESSION, static_cast<int>(state.range(0))};
  for (auto _ : state) {
    cv::Mat bgr;
    cv::cvtColor(im.rgb, bgr, cv::COLOR_RGB2BGR);
    cv::imwrite((kDir / "rgb.png").string(), bgr, params);
    cv::imwrite((kDir / "depth.png").string(), im.depth_mm, params);
    cv::imwrite((kDir / "mask.png").string(), im.mask, params);
  }
  state.counters["bytes"] =
      static_cast<double>(fs::file_size(kDir / "rgb.png") + fs::file_size(kDir / "depth.png") +
                          fs::file_size(kDir / "mask.png"));
}
BENCHMARK(BM_WritePngsImwrite)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_WritePngs(benchmark::State& state) {
  const FrameImages im = MakeImages();
  fs::create_directories(kDir);
  const int level = static_cast<int>(state.range(0));
  for (auto _ : state) {
    WritePng(kDir / "rgb2.png", im.rgb, level);
    WritePng(kDir / "depth2.png", im.depth_mm, level);
    WritePng(kDir / "mask2.png", im.mask, level);
  }
  state.counters["bytes"] =
      static_cast<double>(fs::file_size(kDir / "rgb2.png") + fs::file_size(kDir / "depth2.png") +
                          fs::file_size(kDir / "mask2.png"));
}
BENCHMARK(BM_WritePngs)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace

// The generator's whole frame on sample_data/bench.json (two people, furniture, distractors):
// posing, ray casting, sensor model and ground truth, one thread. PNG writing is timed by
// bench/time_synth.sh on the real command, which is the figure of the 50 frames/s target.
void BM_SynthBenchFrame(benchmark::State& state) {
  // As the tessera binary does (app/cli/main.cc): frame-sized buffers stay in the heap.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  const auto config = tessera::ReadSynthConfig(TESSERA_SOURCE_DIR "/sample_data/bench.json");
  const auto population = tessera::synth::DrawPopulation(config.population, config.seed);
  const auto plans = tessera::synth::PlanRecordings(config, population, config.seed);
  const tessera::synth::RecordingScene scene(plans.at(0), population, config);
  int frame = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene.Render(frame % scene.Frames()));
    ++frame;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SynthBenchFrame)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
