#include "core/types/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tessera {

const char* ToString(DetectionSource source) {
  switch (source) {
    case DetectionSource::kGroundTruth:
      return "ground_truth";
    case DetectionSource::kDetector:
      return "detector";
    case DetectionSource::kManual:
      return "manual";
  }
  return "unknown";
}

double SceneObject::FootprintDistance(const Eigen::Vector2d& point) const {
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  const Eigen::Vector2d d = point - position;
  // Into the object's own axes (rotated back by its yaw).
  const Eigen::Vector2d local(std::cos(yaw) * d.x() + std::sin(yaw) * d.y(),
                              -std::sin(yaw) * d.x() + std::cos(yaw) * d.y());
  const Eigen::Vector2d q = local.cwiseAbs() - half_extent;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace tessera
