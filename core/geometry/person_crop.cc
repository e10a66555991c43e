#include "core/geometry/person_crop.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tessera {
namespace {

float Median(std::vector<float> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  if (values.size() % 2 == 1) return *middle;
  return 0.5f * (*middle + *std::max_element(values.begin(), middle));
}

}  // namespace

PointCloud PersonPointsWorld(const cv::Mat& depth, const cv::Mat& rgb, const cv::Mat& mask,
                             uint16_t instance, const Intrinsics& intrinsics,
                             const CameraToWorld& camera_to_world) {
  PointCloud cloud;
  const Eigen::Matrix3d r = camera_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = camera_to_world.topRightCorner<3, 1>();
  for (int v = 0; v < depth.rows; ++v) {
    const float* z_row = depth.ptr<float>(v);
    const uint16_t* m_row = mask.ptr<uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const float z = z_row[u];
      if (m_row[u] != instance || !(z > 0.0f)) continue;
      const double zd = static_cast<double>(z);
      const Eigen::Vector3d camera((u - intrinsics.cx) * zd / intrinsics.fx,
                                   (v - intrinsics.cy) * zd / intrinsics.fy, zd);
      const Eigen::Vector3d world = r * camera + t;
      cloud.xyz.insert(cloud.xyz.end(),
                       {static_cast<float>(world.x()), static_cast<float>(world.y()),
                        static_cast<float>(world.z())});
      if (!rgb.empty()) {
        const cv::Vec3b& c = rgb.at<cv::Vec3b>(v, u);
        cloud.rgb.insert(cloud.rgb.end(), {c[0], c[1], c[2]});
      }
    }
  }
  cloud.width = static_cast<int>(cloud.size());
  cloud.height = 1;
  return cloud;
}

Eigen::Vector2d MedianXY(const PointCloud& world) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (world.size() == 0) return {nan, nan};
  std::vector<float> x(world.size()), y(world.size());
  for (size_t i = 0; i < world.size(); ++i) {
    x[i] = world.xyz[3 * i];
    y[i] = world.xyz[3 * i + 1];
  }
  return {Median(std::move(x)), Median(std::move(y))};
}

PointCloud ToCropFrame(const PointCloud& world) {
  PointCloud crop = world;
  const Eigen::Vector2d centre = MedianXY(world);
  if (!std::isfinite(centre.x())) return crop;
  // Rotating by minus the bearing puts the sensor on the -x side whatever the bearing.
  const double bearing = std::atan2(centre.y(), centre.x());
  const double c = std::cos(-bearing);
  const double s = std::sin(-bearing);
  for (size_t i = 0; i < crop.size(); ++i) {
    const double x = static_cast<double>(crop.xyz[3 * i]) - centre.x();
    const double y = static_cast<double>(crop.xyz[3 * i + 1]) - centre.y();
    crop.xyz[3 * i] = static_cast<float>(c * x - s * y);
    crop.xyz[3 * i + 1] = static_cast<float>(s * x + c * y);
  }
  return crop;
}

PointCloud WithinRadius(const PointCloud& crop, double radius) {
  PointCloud kept;
  const float r2 = static_cast<float>(radius * radius);
  for (size_t i = 0; i < crop.size(); ++i) {
    const float x = crop.xyz[3 * i];
    const float y = crop.xyz[3 * i + 1];
    if (x * x + y * y > r2) continue;
    kept.xyz.insert(kept.xyz.end(), crop.xyz.begin() + static_cast<std::ptrdiff_t>(3 * i),
                    crop.xyz.begin() + static_cast<std::ptrdiff_t>(3 * i + 3));
    if (crop.HasColour()) {
      kept.rgb.insert(kept.rgb.end(), crop.rgb.begin() + static_cast<std::ptrdiff_t>(3 * i),
                      crop.rgb.begin() + static_cast<std::ptrdiff_t>(3 * i + 3));
    }
  }
  kept.width = static_cast<int>(kept.size());
  kept.height = 1;
  return kept;
}

}  // namespace tessera
