#include "core/geometry/backprojection.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace tessera {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

bool IsDepth(float z) { return std::isfinite(z) && z > 0.0f; }

bool IsFinitePoint(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

void CheckOrganized(const PointCloud& cloud, const char* who) {
  if (cloud.width <= 0 || cloud.height <= 0 ||
      static_cast<size_t>(cloud.width) * static_cast<size_t>(cloud.height) != cloud.size()) {
    throw std::invalid_argument(std::string(who) + ": the cloud is not organized");
  }
}

// Least squares of a = (pixel - c) / f, i.e. a = pixel / f - c / f, over (pixel, a) pairs.
struct LineFit {
  double n = 0, sp = 0, spp = 0, sa = 0, spa = 0;

  void Add(double pixel, double a) {
    n += 1;
    sp += pixel;
    spp += pixel * pixel;
    sa += a;
    spa += pixel * a;
  }
  // Returns {f, c}, or f <= 0 when the points do not determine a line.
  std::pair<double, double> Solve() const {
    const double denominator = n * spp - sp * sp;
    if (!(denominator > 0.0)) return {0.0, 0.0};
    const double slope = (n * spa - sp * sa) / denominator;
    const double intercept = (sa - slope * sp) / n;
    if (!(slope > 0.0)) return {0.0, 0.0};
    return {1.0 / slope, -intercept / slope};
  }
};

// Calls f(u, v, x / z, y / z) for every finite point of an organized cloud.
template <typename F>
void ForEachPoint(const PointCloud& cloud, F&& f) {
  const float* p = cloud.xyz.data();
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u, p += 3) {
      if (!IsFinitePoint(p) || !IsDepth(p[2])) continue;
      const double z = static_cast<double>(p[2]);
      f(u, v, static_cast<double>(p[0]) / z, static_cast<double>(p[1]) / z);
    }
  }
}

}  // namespace

PointCloud BackProject(const cv::Mat& depth, const cv::Mat& rgb, const Intrinsics& intrinsics) {
  if (depth.type() != CV_32FC1) throw std::invalid_argument("BackProject: depth is not CV_32FC1");
  if (!rgb.empty() && (rgb.type() != CV_8UC3 || rgb.size() != depth.size())) {
    throw std::invalid_argument("BackProject: rgb is not CV_8UC3 of the depth's size");
  }
  if (!(intrinsics.fx > 0.0 && intrinsics.fy > 0.0)) {
    throw std::invalid_argument("BackProject: invalid intrinsics");
  }
  PointCloud cloud;
  cloud.width = depth.cols;
  cloud.height = depth.rows;
  cloud.xyz.resize(3 * static_cast<size_t>(depth.total()));
  float* out = cloud.xyz.data();
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    const double y_per_z = (v - intrinsics.cy) / intrinsics.fy;
    for (int u = 0; u < depth.cols; ++u, out += 3) {
      const float z = row[u];
      if (!IsDepth(z)) {
        out[0] = out[1] = out[2] = kNan;
        continue;
      }
      out[0] = static_cast<float>((u - intrinsics.cx) * static_cast<double>(z) / intrinsics.fx);
      out[1] = static_cast<float>(y_per_z * static_cast<double>(z));
      out[2] = z;
    }
  }
  if (!rgb.empty()) {
    cloud.rgb.resize(3 * static_cast<size_t>(rgb.total()));
    const size_t row_bytes = 3 * static_cast<size_t>(rgb.cols);
    for (int v = 0; v < rgb.rows; ++v) {
      std::memcpy(cloud.rgb.data() + static_cast<size_t>(v) * row_bytes, rgb.ptr<uint8_t>(v),
                  row_bytes);
    }
  }
  return cloud;
}

PointCloud Transform(const PointCloud& cloud, const Eigen::Matrix4d& transform) {
  PointCloud out = cloud;
  const Eigen::Matrix3d rotation = transform.topLeftCorner<3, 3>();
  const Eigen::Vector3d translation = transform.topRightCorner<3, 1>();
  for (size_t i = 0; i < out.size(); ++i) {
    float* p = &out.xyz[3 * i];
    if (!IsFinitePoint(p)) continue;
    const Eigen::Vector3d q =
        rotation * Eigen::Vector3d(static_cast<double>(p[0]), static_cast<double>(p[1]),
                                   static_cast<double>(p[2])) +
        translation;
    for (int k = 0; k < 3; ++k) p[k] = static_cast<float>(q[k]);
  }
  return out;
}

cv::Mat DepthOfOrganizedCloud(const PointCloud& cloud) {
  CheckOrganized(cloud, "DepthOfOrganizedCloud");
  cv::Mat depth(cloud.height, cloud.width, CV_32FC1);
  const float* p = cloud.xyz.data();
  for (int v = 0; v < cloud.height; ++v) {
    float* row = depth.ptr<float>(v);
    for (int u = 0; u < cloud.width; ++u, p += 3) {
      row[u] = IsFinitePoint(p) && IsDepth(p[2]) ? p[2] : kNan;
    }
  }
  return depth;
}

cv::Mat RgbOfOrganizedCloud(const PointCloud& cloud) {
  CheckOrganized(cloud, "RgbOfOrganizedCloud");
  if (!cloud.HasColour()) return {};
  cv::Mat rgb(cloud.height, cloud.width, CV_8UC3);
  std::memcpy(rgb.data, cloud.rgb.data(), cloud.rgb.size());
  return rgb;
}

std::optional<Intrinsics> EstimateIntrinsics(const PointCloud& cloud, double max_rms_px) {
  CheckOrganized(cloud, "EstimateIntrinsics");
  LineFit fit_u, fit_v;
  ForEachPoint(cloud, [&](int u, int v, double a, double b) {
    fit_u.Add(u, a);
    fit_v.Add(v, b);
  });
  if (fit_u.n < 10) return std::nullopt;
  const auto [fx, cx] = fit_u.Solve();
  const auto [fy, cy] = fit_v.Solve();
  if (!(fx > 0.0 && fy > 0.0)) return std::nullopt;
  // The residual in pixels tells a back-projected depth image from any other organized cloud.
  double squared = 0.0;
  ForEachPoint(cloud, [&](int u, int v, double a, double b) {
    const double du = u - (a * fx + cx);
    const double dv = v - (b * fy + cy);
    squared += du * du + dv * dv;
  });
  if (std::sqrt(squared / fit_u.n) > max_rms_px) return std::nullopt;
  return Intrinsics{cloud.width, cloud.height, fx, fy, cx, cy};
}

}  // namespace tessera
