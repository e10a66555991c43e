#pragma once

// Pieces of the SRL reference semantics shared by the direct evaluation and SrlScorer
// (docs/srl_models.md). Not part of the public interface.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/classifier/srl_reference.h"

namespace tessera::srl {

enum class Feature {
  kCount = 0,
  kSphericity,
  kFlatness,
  kLinearity,
  kDeviation,
  kKurtosis,
  kMedianDeviation,
  kResidual,
  kRatio,
  kWidth,   // y
  kDepth,   // x
  kHeight,  // z
  kAspect,  // x / y
  kSumY,    // the reference's colour "means" are sums
  kSumCb,
  kSumCr,
  kDevY,  // deviations from those sums
  kDevCb,
  kDevCr,
};

// The highest z of the points with three finite coordinates; -inf when there is none.
inline float HighestFiniteZ(const float* xyz, size_t n) {
  float top = -std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const float* p = xyz + 3 * i;
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > top) top = p[2];
  }
  return top;
}

// The z factor: worked out in double from the two floats, then rounded to float; each z is then
// multiplied in float.
inline float ScaleFactor(float scale_z_to, float top) {
  return static_cast<float>(static_cast<double>(scale_z_to) / static_cast<double>(top));
}

struct Eigen3 {
  double values[3];        // descending
  double sum;              // of the three
  Eigen::Vector3d normal;  // unit eigenvector of the smallest
};
Eigen3 EigenOf(const Eigen::Matrix3d& scatter);

// The element at n / 2 of the ascending order (the upper middle for an even count).
inline double UpperMedian(std::vector<float>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return static_cast<double>(*middle);
}

// Full-range BT.601 without the +128 offset, on the 0..255 channels: rows Y', Cb, Cr, columns
// R, G, B.
inline constexpr double kYCbCr[3][3] = {
    {0.299, 0.587, 0.114}, {-0.16874, -0.33126, 0.5}, {0.5, -0.41869, -0.08131}};
struct YCbCr {
  double y, cb, cr;
};
// Evaluated left to right, as the reference does.
inline YCbCr YCbCrOf(double r, double g, double b) {
  auto row = [&](const double* w) { return w[0] * r + w[1] * g + w[2] * b; };
  return {row(kYCbCr[0]), row(kYCbCr[1]), row(kYCbCr[2])};
}
// A cloud without colours has black points, as the reference's point type gives them.
inline YCbCr YCbCrOf(const PointCloud& cloud, size_t i) {
  if (!cloud.HasColour()) return {0, 0, 0};
  return YCbCrOf(cloud.rgb[3 * i], cloud.rgb[3 * i + 1], cloud.rgb[3 * i + 2]);
}

// A tree's leaf for a feature value: a non-finite value is missing.
inline double TreeOutput(const SrlTree& t, double value) {
  if (!std::isfinite(value)) return t.missing_goes_left ? t.left : t.right;
  return static_cast<float>(value) <= t.threshold ? t.left : t.right;
}

}  // namespace tessera::srl
