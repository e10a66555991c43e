// The only translation unit of core/ that includes PCL (its RANSAC); PCL stays out of headers.

#include "core/geometry/floor_fit.h"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <sstream>

namespace tessera {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

// Planes tried after the largest one turned out implausible (a wall or a table top).
constexpr int kMaxPlanes = 5;

double Degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// PCL prints its own warnings on stderr; Tessera reports reasons itself.
void SilencePcl() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

// PCL seeds every sampler with the same constant; a subclass is the only way to pass our seed.
class SeededPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
 public:
  SeededPlaneModel(const PclCloud::ConstPtr& cloud, unsigned seed)
      : pcl::SampleConsensusModelPlane<pcl::PointXYZ>(cloud, false) {
    rng_alg_.seed(seed);
  }
};

PclCloud::Ptr SampleFinitePoints(const PointCloud& cloud, int stride) {
  const size_t step = static_cast<size_t>(std::max(stride, 1));
  const bool organized = cloud.IsOrganized();
  const size_t rows = organized ? static_cast<size_t>(cloud.height) : 1;
  const size_t cols = organized ? static_cast<size_t>(cloud.width) : cloud.size();
  auto points = std::make_shared<PclCloud>();
  for (size_t v = 0; v < rows; v += organized ? step : 1) {
    for (size_t u = 0; u < cols; u += step) {
      const float* p = &cloud.xyz[3 * (v * cols + u)];
      if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) {
        points->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
      }
    }
  }
  return points;
}

struct Plane {
  Eigen::Vector3d up;   // unit normal pointing to the sensor's side, camera frame
  double height = 0.0;  // distance of the sensor from the plane
  pcl::Indices inliers;
};

std::optional<Plane> LargestPlane(const PclCloud::ConstPtr& points,
                                  const FloorFitOptions& options) {
  if (points->size() < 3) return std::nullopt;
  const auto model = std::make_shared<SeededPlaneModel>(points, options.seed);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, options.distance_threshold_m);
  ransac.setMaxIterations(options.max_iterations);  // single-threaded by default: deterministic
  if (!ransac.computeModel()) return std::nullopt;
  Plane plane;
  Eigen::VectorXf coefficients, refined;
  ransac.getInliers(plane.inliers);
  ransac.getModelCoefficients(coefficients);
  // RANSAC's plane passes through three points; the extrinsics come from the least-squares plane
  // through all inliers, and the inliers are selected again with it.
  model->optimizeModelCoefficients(plane.inliers, coefficients, refined);
  model->selectWithinDistance(refined, options.distance_threshold_m, plane.inliers);
  Eigen::Vector3d normal = refined.head<3>().cast<double>();
  double offset = static_cast<double>(refined[3]) / normal.norm();
  normal.normalize();
  if (offset < 0.0) {  // n . p + d = 0 with d > 0: n points from the plane to the sensor at 0
    normal = -normal;
    offset = -offset;
  }
  plane.up = normal;
  plane.height = offset;
  return plane;
}

double TiltDeg(const Plane& plane) {
  return Degrees(std::acos(std::clamp(-plane.up.y(), -1.0, 1.0)));  // camera up is -y
}

// Empty when the plane can be the floor, else why not.
std::string WhyNotFloor(const Plane& plane, double fraction, const FloorFitOptions& options) {
  std::ostringstream why;
  why.precision(3);
  why << "the largest plane (" << 100.0 * fraction << "% of the points) ";
  if (fraction < options.min_inlier_fraction) {
    why << "is below the minimum of " << 100.0 * options.min_inlier_fraction << "%";
  } else if (TiltDeg(plane) > options.max_tilt_deg) {
    why << "is tilted " << TiltDeg(plane) << " degrees from the camera's up (at most "
        << options.max_tilt_deg << ")";
  } else if (plane.height < options.min_height_m || plane.height > options.max_height_m) {
    why << "puts the sensor " << plane.height << " m above it (plausible: " << options.min_height_m
        << " to " << options.max_height_m << " m)";
  } else {
    return {};
  }
  return why.str();
}

PclCloud::Ptr WithoutInliers(const PclCloud& points, const pcl::Indices& inliers) {
  std::vector<bool> drop(points.size(), false);
  for (const auto i : inliers) drop[static_cast<size_t>(i)] = true;
  auto rest = std::make_shared<PclCloud>();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!drop[i]) rest->push_back(points[i]);
  }
  return rest;
}

// World z = the floor's up, world x = the optical axis projected onto the floor (yaw 0), y = z x x;
// the sensor sits at (0, 0, height).
std::optional<CameraToWorld> BuildCameraToWorld(const Eigen::Vector3d& up, double height) {
  const Eigen::Vector3d optical_axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d forward = optical_axis - optical_axis.dot(up) * up;
  if (forward.norm() < 1e-6) return std::nullopt;  // looking straight down: no heading
  forward.normalize();
  CameraToWorld transform = CameraToWorld::Identity();
  transform.block<1, 3>(0, 0) = forward.transpose();
  transform.block<1, 3>(1, 0) = up.cross(forward).transpose();
  transform.block<1, 3>(2, 0) = up.transpose();
  transform(2, 3) = height;
  return transform;
}

FloorFit ToFloorFit(const Plane& plane, const CameraToWorld& transform, double fraction) {
  FloorFit fit;
  fit.camera_to_world = transform;
  fit.height_m = plane.height;
  // The optical axis dips below the horizon by asin(-up.z); roll turns up within the image plane
  // and is positive when the camera's right side is lower.
  fit.pitch_deg = Degrees(std::asin(std::clamp(-plane.up.z(), -1.0, 1.0)));
  fit.roll_deg = Degrees(std::atan2(-plane.up.x(), -plane.up.y()));
  fit.inlier_fraction = fraction;
  return fit;
}

}  // namespace

std::optional<FloorFit> FitFloor(const PointCloud& camera_cloud, const FloorFitOptions& options,
                                 std::string* why_not) {
  SilencePcl();
  auto refuse = [&](const std::string& why) -> std::optional<FloorFit> {
    if (why_not != nullptr) *why_not = "no plausible floor: " + why;
    return std::nullopt;
  };
  PclCloud::Ptr points = SampleFinitePoints(camera_cloud, options.sample_stride);
  const double total = static_cast<double>(points->size());
  if (points->size() < 3) return refuse("the cloud has too few finite points");
  std::string first_reason;
  for (int attempt = 0; attempt < kMaxPlanes; ++attempt) {
    const std::optional<Plane> plane = LargestPlane(points, options);
    if (!plane) break;
    const double fraction = static_cast<double>(plane->inliers.size()) / total;
    const std::string why = WhyNotFloor(*plane, fraction, options);
    if (why.empty()) {
      if (const auto transform = BuildCameraToWorld(plane->up, plane->height)) {
        return ToFloorFit(*plane, *transform, fraction);
      }
      return refuse("the camera looks straight down at the floor, so it has no heading");
    }
    if (first_reason.empty()) first_reason = why;
    if (fraction < options.min_inlier_fraction) break;  // smaller planes cannot do better
    points = WithoutInliers(*points, plane->inliers);
  }
  return refuse(first_reason.empty() ? "RANSAC found no plane" : first_reason);
}

}  // namespace tessera
