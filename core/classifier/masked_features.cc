#include "core/classifier/masked_features.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/classifier/masked_colour.h"
#include "core/features/voxel_features_detail.h"

// Equality with ComputeFeaturesOfPoints rests on doing the same IEEE operations in the same
// order: coordinates centred on the voxel in double, sums in point order, the same Eigen
// expressions (their reductions have a fixed order) and the same solver. Only the grouping into
// passes differs, and only where it cannot change a value (a min/max, an exact integer sum).
// The colour features are in masked_colour.cc.

namespace tessera {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

constexpr FeatureMask kMomentBits = FeatureBit(5) | FeatureBit(6);
constexpr FeatureMask kEigenBits = FeatureBit(2) | FeatureBit(3) | FeatureBit(4) | FeatureBit(8);
constexpr FeatureMask kMedianBits = FeatureBit(7);
constexpr FeatureMask kExtentBits = FeatureBit(9) | FeatureBit(10) | FeatureBit(11);

double Ratio(double numerator, double denominator) {
  return denominator > 0 ? numerator / denominator : kMissing;
}

using Points = std::span<const Eigen::Vector3d>;

// CentredPoints of voxel_features.cc, into a reused buffer; gives back their mean as
// ShapeFeatures computes it (summed on the way, in the same order).
Eigen::Vector3d CentredPoints(const ScaledCloudView& cloud, std::span<const uint32_t> indices,
                              const VoxelBounds& voxel, std::span<Eigen::Vector3d> points) {
  const Eigen::Vector3d centre(0.5 * (voxel.x0 + voxel.x1), 0.5 * (voxel.y0 + voxel.y1),
                               0.5 * (voxel.z0 + voxel.z1));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < indices.size(); ++k) {
    const uint32_t i = indices[k];
    points[k] = Eigen::Vector3d(cloud.X(i), cloud.Y(i), cloud.Z(i)) - centre;
    mean += points[k];
  }
  mean /= static_cast<double>(indices.size());
  return mean;
}

double Median(std::span<double> values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5 * (*std::max_element(values.begin(), mid) + *mid);
}

// f3-f7 and f9 (ShapeFeatures of voxel_features.cc); the scatter matrix and its eigenvalues only
// when one of f3-f5, f9 is asked for.
void ShapeFeatures(Points points, const Eigen::Vector3d& mean, FeatureMask mask, double* f) {
  const double n = static_cast<double>(points.size());
  const bool eigen = (mask & kEigenBits) != 0;
  // The reference's scatter.noalias() += d dᵀ, entry by entry: the six distinct products (d_i d_j
  // is d_j d_i exactly) summed in the same order.
  double s00 = 0, s01 = 0, s02 = 0, s11 = 0, s12 = 0, s22 = 0;
  double sum_sq = 0, sum_fourth = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - mean;
    if (eigen) {
      s00 += d(0) * d(0);
      s01 += d(0) * d(1);
      s02 += d(0) * d(2);
      s11 += d(1) * d(1);
      s12 += d(1) * d(2);
      s22 += d(2) * d(2);
    }
    const double sq = d.squaredNorm();
    sum_sq += sq;
    sum_fourth += sq * sq;
  }
  f[5] = std::sqrt(sum_sq / (n - 1));
  f[6] = Ratio(sum_fourth, f[5]);
  if (!eigen) return;
  Eigen::Matrix3d scatter;
  scatter << s00, s01, s02, s01, s11, s12, s02, s12, s22;
  detail::EigenFeatures(scatter, n, f);
}

double MeanDeviationFromMedian(Points points, std::vector<double>& buffer) {
  const std::span<double> values = Buffer(buffer, points.size());
  Eigen::Vector3d median;
  for (int axis = 0; axis < 3; ++axis) {
    for (size_t i = 0; i < points.size(); ++i) values[i] = points[i](axis);
    median(axis) = Median(values);
  }
  double sum = 0;
  for (const auto& p : points) sum += (p - median).norm();
  return sum / static_cast<double>(points.size());
}

void ExtentFeatures(Points points, double* f) {
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (int axis = 0; axis < 3; ++axis) f[9 + axis] = hi(axis) - lo(axis);
}

}  // namespace

void ComputeMaskedFeatures(const ScaledCloudView& cloud, std::span<const uint32_t> indices,
                           int64_t cloud_points, const VoxelBounds& voxel, FeatureMask mask,
                           FeatureScratch& scratch, double* f) {
  f[0] = static_cast<double>(indices.size());
  f[1] = Ratio(f[0], static_cast<double>(cloud_points));
  if (mask & (kMomentBits | kEigenBits | kMedianBits | kExtentBits)) {
    const std::span<Eigen::Vector3d> points = Buffer(scratch.points, indices.size());
    const Eigen::Vector3d mean = CentredPoints(cloud, indices, voxel, points);
    if (mask & (kMomentBits | kEigenBits)) ShapeFeatures(points, mean, mask, f);
    if (mask & kMedianBits) f[7] = MeanDeviationFromMedian(points, scratch.values);
    if (mask & kExtentBits) ExtentFeatures(points, f);
  }
  if (cloud.rgb == nullptr) return;  // the colour features stay missing
  ComputeMaskedColourFeatures(cloud, indices, mask, scratch, f);
}

}  // namespace tessera
