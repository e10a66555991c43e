// features: the 30 voxel features of one voxel of a PCD cloud, as given (no scaling or crop).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/cli/commands.h"
#include "core/features/voxel_features.h"
#include "core/util/error.h"
#include "io/pcd/pcd_file.h"

namespace tessera::cli {
namespace {

// "x0,y0,z0,x1,y1,z1" in metres, each upper bound above its lower one. The voxel is half-open on
// every axis, as an inner voxel of a tessellation is.
VoxelBounds ParseVoxel(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(v.back())) throw std::invalid_argument(item);
    } catch (const std::logic_error&) {
      throw InputError("--voxel", "'" + item + "' is not a finite number");
    }
  }
  if (v.size() != 6 || text.empty() || text.back() == ',') {
    throw InputError("--voxel", "'" + text + "' is not six numbers x0,y0,z0,x1,y1,z1");
  }
  const VoxelBounds voxel{v[0], v[1], v[2], v[3], v[4], v[5]};
  if (voxel.x1 <= voxel.x0 || voxel.y1 <= voxel.y0 || voxel.z1 <= voxel.z0) {
    throw InputError("--voxel", "'" + text + "' has an upper bound not above its lower one");
  }
  if (std::max({voxel.x1 - voxel.x0, voxel.y1 - voxel.y0, voxel.z1 - voxel.z0}) > kMaxVoxelSide) {
    throw InputError("--voxel", "'" + text + "' is more than " +
                                    std::to_string(static_cast<int>(kMaxVoxelSide)) +
                                    " m across (docs/features.md, Exact sums)");
  }
  return voxel;
}

nlohmann::json FeaturesJson(const std::string& cloud, const VoxelBounds& voxel, size_t inside,
                            int64_t points, const FeatureVector& features) {
  nlohmann::json values = nlohmann::json::array(), names = nlohmann::json::array();
  for (int i = 0; i < kFeatureCount; ++i) {
    const double value = features[static_cast<size_t>(i)];
    values.push_back(std::isnan(value) ? nlohmann::json(nullptr) : nlohmann::json(value));
    names.push_back(FeatureTable()[static_cast<size_t>(i)].name);
  }
  return {{"cloud", cloud},
          {"voxel", {voxel.x0, voxel.y0, voxel.z0, voxel.x1, voxel.y1, voxel.z1}},
          {"points_in_voxel", inside},
          {"points", points},
          {"names", names},
          {"features", values}};
}

void PrintFeatures(size_t inside, int64_t points, const FeatureVector& features) {
  std::printf("%zu of %lld points in the voxel\n", inside, static_cast<long long>(points));
  for (int i = 0; i < kFeatureCount; ++i) {
    const double value = features[static_cast<size_t>(i)];
    const char* name = FeatureTable()[static_cast<size_t>(i)].name;
    if (std::isnan(value)) {
      std::printf("f%-3d %-20s missing\n", i + 1, name);
    } else {
      std::printf("f%-3d %-20s %.10g\n", i + 1, name, value);
    }
  }
}

}  // namespace

void RegisterFeatures(CLI::App& app, Context& context) {
  auto* cmd =
      app.add_subcommand("features", "the 30 features of Tables I and II in one voxel of a cloud");
  struct Args {
    std::string cloud, voxel;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("CLOUD", args->cloud, "a PCD file, used as given (no scaling, no crop)")
      ->required();
  cmd->add_option("--voxel", args->voxel, "x0,y0,z0,x1,y1,z1 in metres, half-open [x0, x1)")
      ->required();
  cmd->add_flag("--json", args->json, "print a JSON object");
  cmd->callback([&context, args] {
    const VoxelBounds voxel = ParseVoxel(args->voxel);  // checked before the file is read
    const PointCloud cloud = ReadPcd(args->cloud);
    // N of f2: the finite points of the file (an organized cloud keeps its holes as NaN).
    const int64_t points = CountFinitePoints(cloud);
    const std::vector<uint32_t> inside = PointsInVoxel(cloud, voxel);
    const FeatureVector features = ComputeFeaturesOfPoints(cloud, inside, points, voxel);
    if (args->json || context.json) {
      PrintJson(FeaturesJson(args->cloud, voxel, inside.size(), points, features));
    } else {
      PrintFeatures(inside.size(), points, features);
    }
  });
}

}  // namespace tessera::cli
