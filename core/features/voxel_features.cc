#include "core/features/voxel_features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/features/voxel_features_detail.h"

namespace tessera {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
using detail::Colour;
using detail::VoxelPoints;
using detail::VoxelScratch;

// A ratio of non-negative quantities whose denominator is 0 (all points at one place) has no
// value; a learner must see that as missing, not as 0 or infinity.
double Ratio(double numerator, double denominator) {
  return denominator > 0 ? numerator / denominator : kMissing;
}

// The usual median: the mean of the two middle values for an even count (the spencer code takes
// the upper one).
double Median(std::vector<double>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5 * (*std::max_element(values.begin(), mid) + *mid);
}

Eigen::Vector3d CentreOf(const VoxelBounds& voxel) {
  return {0.5 * (voxel.x0 + voxel.x1), 0.5 * (voxel.y0 + voxel.y1), 0.5 * (voxel.z0 + voxel.z1)};
}

// "Centred on the voxel": coordinates are taken relative to the voxel centre, in double, before
// any sum. Every feature is translation invariant, so this changes no value; it keeps sums of
// squares and fourth powers small, so nothing cancels when a voxel lies far from the origin.
void CentrePoints(const PointCloud& cloud, std::span<const uint32_t> indices,
                  const Eigen::Vector3d& centre, std::vector<Eigen::Vector3d>& points) {
  points.clear();
  for (const uint32_t i : indices) {
    const float* p = &cloud.xyz[3 * size_t{i}];
    points.emplace_back(Eigen::Vector3d(static_cast<double>(p[0]), static_cast<double>(p[1]),
                                        static_cast<double>(p[2])) -
                        centre);
  }
}

// f3-f9 from the centroid, the scatter matrix and its eigenvalues.
void ShapeFeatures(const std::vector<Eigen::Vector3d>& points, FeatureVector& f) {
  const double n = static_cast<double>(points.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double sum_sq = 0, sum_fourth = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - mean;
    scatter.noalias() += d * d.transpose();
    const double sq = d.squaredNorm();
    sum_sq += sq;
    sum_fourth += sq * sq;
  }
  detail::EigenFeatures(scatter, n, f.data());
  f[5] = std::sqrt(sum_sq / (n - 1));
  f[6] = Ratio(sum_fourth, f[5]);  // as printed: sum of ||x - mean||^4 over f6, no 1/n
}

// The median of the centred coordinates from the voxel's coordinates in ascending order: centring
// keeps the order, so these are the values Median selects.
double SortedMedian(std::span<const float> sorted, double centre) {
  const size_t mid = sorted.size() / 2;
  const double upper = static_cast<double>(sorted[mid]) - centre;
  if (sorted.size() % 2 == 1) return upper;
  return 0.5 * ((static_cast<double>(sorted[mid - 1]) - centre) + upper);
}

// f8: mean Euclidean distance to the vector of component-wise medians.
double MeanDeviationFromMedian(const VoxelPoints& in, const Eigen::Vector3d& centre,
                               VoxelScratch& s) {
  const std::vector<Eigen::Vector3d>& points = s.points;
  Eigen::Vector3d median;
  for (int axis = 0; axis < 3; ++axis) {
    const std::span<const float> sorted = in.sorted[static_cast<size_t>(axis)];
    if (sorted.size() == points.size()) {
      median(axis) = SortedMedian(sorted, centre(axis));
      continue;
    }
    s.values.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) s.values[i] = points[i](axis);
    median(axis) = Median(s.values);
  }
  double sum = 0;
  for (const auto& p : points) sum += (p - median).norm();
  return sum / static_cast<double>(points.size());
}

// f10-f12: extents along x (depth), y (width), z (height).
void ExtentFeatures(const std::vector<Eigen::Vector3d>& points, FeatureVector& f) {
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (int axis = 0; axis < 3; ++axis) f[static_cast<size_t>(9 + axis)] = hi(axis) - lo(axis);
}

// Component-wise arithmetic means of the nine colour values into f13, f14, f15, f19, ...,
// standard deviations (n - 1, two passes) into f16, f17, f18, f22, .... Each channel's sums run
// over the points in order, as one channel at a time would.
template <typename ColourOf>
void ColourStats(size_t count, ColourOf colour_of, FeatureVector& f) {
  using Channels = Eigen::Array<double, 9, 1>;  // lanes add independently: order is kept
  const auto channels = [&](size_t k) { return Eigen::Map<const Channels>(colour_of(k).data()); };
  const double n = static_cast<double>(count);
  Channels sum = Channels::Zero(), sum_sq = Channels::Zero();
  for (size_t k = 0; k < count; ++k) sum += channels(k);
  const Channels mean = sum / n;
  for (size_t k = 0; k < count; ++k) sum_sq += (channels(k) - mean) * (channels(k) - mean);
  for (int c = 0; c < 9; ++c) {
    const auto first = static_cast<size_t>(12 + 6 * (c / 3) + c % 3);  // f13, f19, f25 ...
    f[first] = mean(c);
    f[first + 3] = std::sqrt(sum_sq(c) / (n - 1));
  }
}

void ColourFeatures(const PointCloud& cloud, const VoxelPoints& in, VoxelScratch& s,
                    FeatureVector& f) {
  if (in.colours != nullptr) {
    ColourStats(
        in.indices.size(), [&](size_t k) -> const Colour& { return in.colours[in.indices[k]]; }, f);
    return;
  }
  s.colours.clear();
  for (const uint32_t i : in.indices)
    s.colours.push_back(detail::ConvertColour(&cloud.rgb[3 * size_t{i}]));
  ColourStats(
      s.colours.size(), [&](size_t k) -> const Colour& { return s.colours[k]; }, f);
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

Colour ConvertColour(const uint8_t* rgb) {
  const double r = rgb[0], g = rgb[1], b = rgb[2];
  const std::array<double, 3> hsv = RgbToHsv(r, g, b);
  const std::array<double, 3> ycc = RgbToYCbCr(r, g, b);
  return {r, g, b, hsv[0], hsv[1], hsv[2], ycc[0], ycc[1], ycc[2]};
}

void ConvertColours(const PointCloud& cloud, std::vector<Colour>& colours) {
  colours.clear();
  if (!cloud.HasColour()) return;
  for (size_t i = 0; i < cloud.size(); ++i) colours.push_back(ConvertColour(&cloud.rgb[3 * i]));
}

void FeaturesOfPoints(const PointCloud& cloud, const VoxelPoints& in, int64_t cloud_points,
                      const VoxelBounds& voxel, VoxelScratch& scratch, FeatureVector& f) {
  f.fill(kMissing);
  if (in.indices.size() < size_t{kMinVoxelPoints}) return;
  const Eigen::Vector3d centre = CentreOf(voxel);
  CentrePoints(cloud, in.indices, centre, scratch.points);
  f[0] = static_cast<double>(in.indices.size());
  f[1] = Ratio(f[0], static_cast<double>(cloud_points));
  ShapeFeatures(scratch.points, f);
  f[7] = MeanDeviationFromMedian(in, centre, scratch);
  ExtentFeatures(scratch.points, f);
  if (cloud.HasColour()) ColourFeatures(cloud, in, scratch, f);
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
