#include "core/classifier/srl_reference.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/classifier/srl_reference_detail.h"

// Every definition here is the one docs/srl_models.md states, feature by feature; the quirks are
// kept on purpose, since the published thresholds were learned on them.

namespace tessera {
namespace {

using srl::Feature;

constexpr std::string_view kNames[kSrlFeatureCount] = {
    "Number of points",
    "Sphericity",
    "Flatness",
    "Linearity",
    "Standard deviation w.r.t. centroid",
    "Kurtosis w.r.t. centroid",
    "Average deviation from median",
    "Normalized residual planarity",
    "Number of points ratio relative to total point count in cloud",
    "Width of voxel content (extent in y direction)",
    "Depth of voxel content (extent in x direction)",
    "Height of voxel content (extent in z direction)",
    "Aspect ratio x/y",
    "YCbCr color mean (Y)",
    "YCbCr color mean (Cb)",
    "YCbCr color mean (Cr)",
    "YCbCr color standard deviation (Y)",
    "YCbCr color standard deviation (Cb)",
    "YCbCr color standard deviation (Cr)",
};

bool Has(uint32_t active, Feature f) { return (active >> static_cast<int>(f)) & 1u; }

bool Inside(const SrlVolume& v, float x, float y, float z) {
  // Written as the reference's rejection test, so that a NaN coordinate is inside every volume.
  return !(x < v.x0 || x > v.x1 || y < v.y0 || y > v.y1 || z < v.z0 || z > v.z1);
}

void Fail(const std::string& what) { throw std::invalid_argument(what); }

}  // namespace

std::span<const std::string_view> SrlFeatureNames() { return kNames; }

void CheckSrlModel(const SrlModel& m) {
  if (!(m.scale_z_to >= 0) || !std::isfinite(m.scale_z_to)) Fail("scale_z_to must be 0 or more");
  if (std::isnan(m.crop_z_min) || std::isnan(m.crop_z_max) || !(m.crop_z_min <= m.crop_z_max))
    Fail("crop_z_min must not be above crop_z_max");
  if (m.min_points < 4) Fail("min_points must be at least 4 (the features need 4 points)");
  if (m.volumes.empty()) Fail("the model has no volumes");
  if (m.trees.empty()) Fail("the model has no trees");
  for (size_t i = 0; i < m.volumes.size(); ++i) {
    const SrlVolume& v = m.volumes[i];
    const float c[6] = {v.x0, v.y0, v.z0, v.x1, v.y1, v.z1};
    for (const float f : c)
      if (!std::isfinite(f)) Fail("volume " + std::to_string(i) + " has a non-finite bound");
    if (!(v.x0 <= v.x1 && v.y0 <= v.y1 && v.z0 <= v.z1))
      Fail("volume " + std::to_string(i) + " has a lower bound above its upper bound");
    if (v.active >> kSrlFeatureCount)
      Fail("volume " + std::to_string(i) + " names a feature beyond id 18");
  }
  for (size_t i = 0; i < m.trees.size(); ++i) {
    const SrlTree& t = m.trees[i];
    const std::string name = "tree " + std::to_string(i);
    if (t.volume >= m.volumes.size()) Fail(name + " names volume " + std::to_string(t.volume));
    if (t.feature < 0 || t.feature >= kSrlFeatureCount)
      Fail(name + " names feature " + std::to_string(t.feature));
    if (!Has(m.volumes[t.volume].active, static_cast<Feature>(t.feature)))
      Fail(name + " splits on a feature its volume does not compute");
    if (!std::isfinite(t.threshold) || !std::isfinite(t.left) || !std::isfinite(t.right))
      Fail(name + " has a non-finite threshold or leaf value");
  }
}

PointCloud SrlPreprocess(const SrlModel& m, const PointCloud& cloud) {
  PointCloud out = cloud;
  const size_t n = out.size();
  auto finite = [&](size_t i) {
    return std::isfinite(out.xyz[3 * i]) && std::isfinite(out.xyz[3 * i + 1]) &&
           std::isfinite(out.xyz[3 * i + 2]);
  };
  const bool scaled = m.scale_z_to > 0;
  if (scaled) {
    const float top = srl::HighestFiniteZ(out.xyz.data(), n);
    if (top > -std::numeric_limits<float>::infinity()) {
      const float k = srl::ScaleFactor(m.scale_z_to, top);
      for (size_t i = 0; i < n; ++i)
        if (finite(i)) out.xyz[3 * i + 2] = k * out.xyz[3 * i + 2];
    }
  }
  if (std::isinf(m.crop_z_min) && std::isinf(m.crop_z_max)) return out;
  // Limits at or below 0 count from the (scaled) top of the cloud.
  const bool relative = m.crop_z_max <= 0;
  float lo = m.crop_z_min, hi = m.crop_z_max;
  if (relative) {
    const float top = srl::HighestFiniteZ(out.xyz.data(), n);
    lo += top;
    hi += top;
  }
  PointCloud kept;
  kept.xyz.reserve(out.xyz.size());
  if (out.HasColour()) kept.rgb.reserve(out.rgb.size());
  for (size_t i = 0; i < n; ++i) {
    const float z = out.xyz[3 * i + 2];
    if (!finite(i) || z < lo || z > hi) continue;
    const float shift = relative && !scaled ? lo : 0.0f;
    kept.xyz.insert(kept.xyz.end(), {out.xyz[3 * i], out.xyz[3 * i + 1], z - shift});
    if (out.HasColour())
      kept.rgb.insert(kept.rgb.end(), out.rgb.begin() + static_cast<std::ptrdiff_t>(3 * i),
                      out.rgb.begin() + static_cast<std::ptrdiff_t>(3 * i + 3));
  }
  kept.width = static_cast<int>(kept.size());
  kept.height = 1;
  return kept;
}

std::array<double, kSrlFeatureCount> SrlVolumeFeatures(const SrlModel& m, const PointCloud& cloud,
                                                       size_t v) {
  const SrlVolume& volume = m.volumes[v];
  const uint32_t a = volume.active;
  std::array<double, kSrlFeatureCount> f;
  f.fill(std::nan(""));
  std::vector<size_t> points;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (Inside(volume, cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]))
      points.push_back(i);
  }
  if (points.size() < static_cast<size_t>(m.min_points)) return f;
  const auto n = static_cast<double>(points.size());
  auto p = [&](size_t i) {
    return Eigen::Vector3d(static_cast<double>(cloud.xyz[3 * i]),
                           static_cast<double>(cloud.xyz[3 * i + 1]),
                           static_cast<double>(cloud.xyz[3 * i + 2]));
  };
  auto set = [&](Feature id, double value) {
    if (Has(a, id)) f[static_cast<size_t>(id)] = value;
  };
  set(Feature::kCount, n);
  set(Feature::kRatio, n / static_cast<double>(cloud.size()));

  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const size_t i : points) mean += p(i);
  mean /= n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double squares = 0.0, fourths = 0.0;
  for (const size_t i : points) {
    const Eigen::Vector3d d = p(i) - mean;
    scatter += d * d.transpose();
    const double dd = d.squaredNorm();
    // The quirk of docs/srl_models.md: the squares are summed only when the deviation itself is
    // one of the volume's features, so kurtosis alone divides by a zero deviation.
    if (Has(a, Feature::kDeviation)) squares += dd;
    fourths += dd * dd;
  }
  const double sigma = std::sqrt(1.0 / (n - 1.0) * squares);
  set(Feature::kDeviation, sigma);
  set(Feature::kKurtosis, fourths / sigma);

  const srl::Eigen3 e = srl::EigenOf(scatter);
  set(Feature::kSphericity, 3.0 * e.values[2] / e.sum);
  set(Feature::kFlatness, 2.0 * (e.values[1] - e.values[2]) / e.sum);
  set(Feature::kLinearity, (e.values[0] - e.values[1]) / e.sum);
  if (Has(a, Feature::kResidual)) {
    const double offset = -e.normal.dot(mean);
    double residual = 0.0;
    for (const size_t i : points) {
      const double r = e.normal.dot(p(i)) + offset;
      residual += r * r;
    }
    set(Feature::kResidual, residual / n);
  }
  if (Has(a, Feature::kMedianDeviation)) {
    Eigen::Vector3d median;
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<float> values;
      for (const size_t i : points) values.push_back(cloud.xyz[3 * i + static_cast<size_t>(axis)]);
      median[axis] = srl::UpperMedian(values);
    }
    double deviation = 0.0;
    for (const size_t i : points) deviation += (p(i) - median).norm();
    set(Feature::kMedianDeviation, deviation / n);
  }

  // Comparisons, not min and max: a NaN coordinate is skipped, as the reference skips it.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const size_t i : points) {
    const Eigen::Vector3d q = p(i);
    for (int k = 0; k < 3; ++k) {
      if (q[k] < lo[k]) lo[k] = q[k];
      if (q[k] > hi[k]) hi[k] = q[k];
    }
  }
  set(Feature::kWidth, hi.y() - lo.y());
  set(Feature::kDepth, hi.x() - lo.x());
  set(Feature::kHeight, hi.z() - lo.z());
  set(Feature::kAspect, (hi.x() - lo.x()) / (hi.y() - lo.y()));

  std::array<double, 3> sum = {0, 0, 0};
  for (const size_t i : points) {
    const srl::YCbCr c = srl::YCbCrOf(cloud, i);
    sum[0] += c.y;
    sum[1] += c.cb;
    sum[2] += c.cr;
  }
  std::array<double, 3> spread = {0, 0, 0};
  for (const size_t i : points) {
    const srl::YCbCr c = srl::YCbCrOf(cloud, i);
    const double d[3] = {c.y - sum[0], c.cb - sum[1], c.cr - sum[2]};
    for (size_t k = 0; k < 3; ++k) spread[k] += d[k] * d[k];
  }
  for (size_t k = 0; k < 3; ++k) {
    set(static_cast<Feature>(static_cast<int>(Feature::kSumY) + static_cast<int>(k)), sum[k]);
    set(static_cast<Feature>(static_cast<int>(Feature::kDevY) + static_cast<int>(k)),
        std::sqrt(1.0 / (n - 1.0) * spread[k]));
  }
  return f;
}

std::vector<double> SrlTreeValues(const SrlModel& m, const PointCloud& cloud) {
  const PointCloud pre = SrlPreprocess(m, cloud);
  std::vector<std::array<double, kSrlFeatureCount>> features(m.volumes.size());
  std::vector<bool> done(m.volumes.size(), false);
  std::vector<double> values;
  values.reserve(m.trees.size());
  for (const SrlTree& t : m.trees) {
    if (!done[t.volume]) {
      features[t.volume] = SrlVolumeFeatures(m, pre, t.volume);
      done[t.volume] = true;
    }
    values.push_back(features[t.volume][static_cast<size_t>(t.feature)]);
  }
  return values;
}

double SrlReferenceSum(const SrlModel& m, const PointCloud& cloud) {
  const std::vector<double> values = SrlTreeValues(m, cloud);
  double sum = 0.0;
  for (size_t i = 0; i < m.trees.size(); ++i) sum += srl::TreeOutput(m.trees[i], values[i]);
  return sum;
}

}  // namespace tessera

namespace tessera::srl {

Eigen3 EigenOf(const Eigen::Matrix3d& scatter) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  const Eigen::Vector3d ascending = solver.eigenvalues();
  Eigen3 e;
  e.values[0] = ascending[2];
  e.values[1] = ascending[1];
  e.values[2] = ascending[0];
  e.sum = ascending[0] + ascending[1] + ascending[2];
  e.normal = solver.eigenvectors().col(0);
  return e;
}

}  // namespace tessera::srl
