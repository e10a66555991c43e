#include "core/features/voxel_features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/features/voxel_features_detail.h"

namespace tessera {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
using detail::ColourCode;
using detail::GridPoint;
using detail::VoxelPoints;
using detail::VoxelScratch;

// A ratio of non-negative quantities whose denominator is 0 (all points at one place) has no
// value; a learner must see that as missing, not as 0 or infinity.
double Ratio(double numerator, double denominator) {
  return denominator > 0 ? numerator / denominator : kMissing;
}

GridPoint GridOf(const float* p) {
  return {detail::GridCoordinate(static_cast<double>(p[0])),
          detail::GridCoordinate(static_cast<double>(p[1])),
          detail::GridCoordinate(static_cast<double>(p[2]))};
}

// "Centred on the voxel": the points relative to the voxel centre on the grid, whose sums the
// features are computed from.
void CentrePoints(const PointCloud& cloud, const VoxelPoints& in, const GridPoint& centre,
                  std::vector<GridPoint>& points) {
  points.clear();
  for (const uint32_t i : in.indices) {
    const GridPoint q = in.grid != nullptr ? in.grid[i] : GridOf(&cloud.xyz[3 * size_t{i}]);
    points.push_back({q[0] - centre[0], q[1] - centre[1], q[2] - centre[2]});
  }
}

std::array<double, 3> Medians(VoxelScratch& s) {
  std::array<double, 3> median;
  for (size_t a = 0; a < 3; ++a) {
    s.values.resize(s.points.size());
    for (size_t k = 0; k < s.points.size(); ++k) s.values[k] = s.points[k][a];
    median[a] = detail::MedianOf(s.values);
  }
  return median;
}

}  // namespace

const std::array<FeatureInfo, kFeatureCount>& FeatureTable() {
  static const std::array<FeatureInfo, kFeatureCount> table = {{
      {"points", "number of points n"},
      {"density", "n over the number of points of the whole cloud"},
      {"sphericity", "3 lambda3 / (lambda1 + lambda2 + lambda3)"},
      {"flatness", "2 (lambda2 - lambda3) / (lambda1 + lambda2 + lambda3)"},
      {"linearity", "(lambda1 - lambda2) / (lambda1 + lambda2 + lambda3)"},
      {"std_centroid", "sqrt(sum ||x - mean||^2 / (n - 1))"},
      {"kurtosis_centroid", "sum ||x - mean||^4 / f6"},
      {"mean_dev_median", "mean ||x - component-wise median||"},
      {"residual_planarity", "mean squared distance to the least-squares plane"},
      {"depth", "max x - min x"},
      {"width", "max y - min y"},
      {"height", "max z - min z"},
      {"rgb_mean_r", "mean red (0-255)"},
      {"rgb_mean_g", "mean green (0-255)"},
      {"rgb_mean_b", "mean blue (0-255)"},
      {"rgb_std_r", "standard deviation of red (n - 1)"},
      {"rgb_std_g", "standard deviation of green (n - 1)"},
      {"rgb_std_b", "standard deviation of blue (n - 1)"},
      {"hsv_mean_h", "mean hue (degrees, arithmetic)"},
      {"hsv_mean_s", "mean saturation (0-1)"},
      {"hsv_mean_v", "mean value (0-1)"},
      {"hsv_std_h", "standard deviation of hue (n - 1)"},
      {"hsv_std_s", "standard deviation of saturation (n - 1)"},
      {"hsv_std_v", "standard deviation of value (n - 1)"},
      {"ycbcr_mean_y", "mean luma Y' (BT.601 full range)"},
      {"ycbcr_mean_cb", "mean Cb (128 offset)"},
      {"ycbcr_mean_cr", "mean Cr (128 offset)"},
      {"ycbcr_std_y", "standard deviation of Y' (n - 1)"},
      {"ycbcr_std_cb", "standard deviation of Cb (n - 1)"},
      {"ycbcr_std_cr", "standard deviation of Cr (n - 1)"},
  }};
  return table;
}

std::array<double, 3> RgbToHsv(double r, double g, double b) {
  const double max = std::max({r, g, b});
  const double min = std::min({r, g, b});
  const double delta = max - min;
  double h = 0;  // greys have no hue; 0 as OpenCV gives them
  if (delta > 0) {
    if (max == r) {
      h = 60 * (g - b) / delta;
      if (h < 0) h += 360;
    } else if (max == g) {
      h = 60 * ((b - r) / delta + 2);
    } else {
      h = 60 * ((r - g) / delta + 4);
    }
  }
  return {h, max > 0 ? delta / max : 0.0, max / 255.0};
}

std::array<double, 3> RgbToYCbCr(double r, double g, double b) {
  const double y = 0.299 * r + 0.587 * g + 0.114 * b;
  // Cb = 128 + (B - Y') / (2 (1 - 0.114)), Cr = 128 + (R - Y') / (2 (1 - 0.299)).
  return {y, 128 + (b - y) / 1.772, 128 + (r - y) / 1.402};
}

int64_t CountFinitePoints(const PointCloud& cloud) {
  int64_t count = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) ++count;
  }
  return count;
}

std::vector<uint32_t> PointsInVoxel(const PointCloud& cloud, const VoxelBounds& voxel) {
  std::vector<uint32_t> indices;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    // NaN compares false, so a missing point is never inside.
    if (voxel.Contains(static_cast<double>(p[0]), static_cast<double>(p[1]),
                       static_cast<double>(p[2]))) {
      indices.push_back(static_cast<uint32_t>(i));
    }
  }
  return indices;
}

namespace detail {

void EigenFeatures(const Eigen::Matrix3d& scatter, double n, double* f) {
  // Ascending eigenvalues of the symmetric scatter matrix: lambda3 <= lambda2 <= lambda1. The
  // ratios f3-f5 are the same for the covariance (scatter / (n - 1)).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter, Eigen::EigenvaluesOnly);
  const double l3 = std::max(solver.eigenvalues()(0), 0.0);  // rounding can make it -1e-20
  const double l2 = solver.eigenvalues()(1);
  const double l1 = solver.eigenvalues()(2);
  const double sum = l1 + l2 + l3;
  f[2] = Ratio(3 * l3, sum);
  f[3] = Ratio(2 * (l2 - l3), sum);
  f[4] = Ratio(l1 - l2, sum);
  // The least-squares plane passes through the centroid with the normal of the smallest
  // eigenvalue, so its squared residuals sum to lambda3 exactly.
  f[8] = l3 / n;
}

void GridCoordinates(const PointCloud& cloud, std::vector<GridPoint>& grid) {
  grid.clear();
  for (size_t i = 0; i < cloud.size(); ++i) grid.push_back(GridOf(&cloud.xyz[3 * i]));
}

int64_t GridBound(const VoxelBounds& voxel) {
  const double half =
      0.5 * std::max({voxel.x1 - voxel.x0, voxel.y1 - voxel.y0, voxel.z1 - voxel.z0});
  if (!(2 * half <= kMaxVoxelSide)) {
    throw std::invalid_argument("voxel features: the voxel is more than 2 km across");
  }
  return GridCoordinate(half) + 2;  // + the rounding of the centre and of a point
}

GridPoint GridCentre(const VoxelBounds& voxel) {
  return {GridCoordinate(0.5 * (voxel.x0 + voxel.x1)), GridCoordinate(0.5 * (voxel.y0 + voxel.y1)),
          GridCoordinate(0.5 * (voxel.z0 + voxel.z1))};
}

void FeaturesOfPoints(const PointCloud& cloud, const VoxelPoints& in, int64_t cloud_points,
                      const VoxelBounds& voxel, VoxelScratch& scratch, FeatureVector& f) {
  f.fill(kMissing);
  if (in.indices.size() < size_t{kMinVoxelPoints}) return;
  const GridPoint centre = GridCentre(voxel);
  CentrePoints(cloud, in, centre, scratch.points);
  VoxelMoments m;
  m.AddPoints(scratch.points, GridBound(voxel));
  if (cloud.HasColour()) {
    scratch.codes.clear();
    for (const uint32_t i : in.indices) {
      scratch.codes.push_back(EncodeColour(&cloud.rgb[3 * size_t{i}]));
    }
    m.AddColours(scratch.codes.size(),
                 [&](size_t k) -> const ColourCode& { return scratch.codes[k]; });
  }
  FeaturesFromMoments(m, cloud_points, cloud.HasColour(), kAllFeatures, f.data());
  PointFeatures(scratch.points, CentredMean(m, GridPoint{}), Medians(scratch), kAllFeatures,
                f.data());
}

}  // namespace detail

FeatureVector ComputeFeaturesOfPoints(const PointCloud& cloud, std::span<const uint32_t> indices,
                                      int64_t cloud_points, const VoxelBounds& voxel) {
  // The real-time classifier calls this per model voxel: buffers are kept per thread.
  thread_local VoxelScratch scratch;
  FeatureVector f;
  detail::FeaturesOfPoints(cloud, {.indices = indices}, cloud_points, voxel, scratch, f);
  return f;
}

FeatureVector ComputeVoxelFeatures(const PointCloud& cloud, const VoxelBounds& voxel) {
  const std::vector<uint32_t> indices = PointsInVoxel(cloud, voxel);
  return ComputeFeaturesOfPoints(cloud, indices, CountFinitePoints(cloud), voxel);
}

}  // namespace tessera
