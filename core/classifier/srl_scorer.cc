// SrlScorer: the reference's sum without a box test per point and volume. Each point is binned
// once into the list of volumes holding it (VoxelLookup, closed faces), each list keeps the
// moments of its points, and a volume adds up the moments of its lists. Only the average
// deviation from the median and the kurtosis need the volume's points themselves. The moments
// give the reference's values up to rounding in the last bits of a double, far below the float32
// the thresholds compare (docs/srl_models.md, Speed; tested against SrlReferenceSum).

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "core/classifier/srl_reference.h"
#include "core/classifier/srl_reference_detail.h"
#include "core/classifier/voxel_lookup.h"

namespace tessera {
namespace {

using srl::Feature;

constexpr uint32_t Bit(Feature f) { return 1u << static_cast<int>(f); }
constexpr uint32_t kShape = Bit(Feature::kSphericity) | Bit(Feature::kFlatness) |
                            Bit(Feature::kLinearity) | Bit(Feature::kResidual) |
                            Bit(Feature::kDeviation);
constexpr uint32_t kExtents =
    Bit(Feature::kWidth) | Bit(Feature::kDepth) | Bit(Feature::kHeight) | Bit(Feature::kAspect);
constexpr uint32_t kColour = Bit(Feature::kSumY) | Bit(Feature::kSumCb) | Bit(Feature::kSumCr) |
                             Bit(Feature::kDevY) | Bit(Feature::kDevCb) | Bit(Feature::kDevCr);
constexpr uint32_t kPointPasses = Bit(Feature::kKurtosis) | Bit(Feature::kMedianDeviation);
constexpr uint32_t kMeanNeeded = kShape | kPointPasses;

// The sums of one list's points.
struct Moments {
  double n = 0;
  double s[3] = {0, 0, 0};
  double ss[6] = {0, 0, 0, 0, 0, 0};  // xx xy xz yy yz zz
  float lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  double c[3] = {0, 0, 0}, cc[3] = {0, 0, 0};  // Y' Cb Cr and their squares
  static constexpr float kInf = std::numeric_limits<float>::infinity();

  // Adds what the features of `active` need of another list's sums.
  void Add(const Moments& o, uint32_t active) {
    n += o.n;
    if (active & kMeanNeeded) {
      for (int k = 0; k < 3; ++k) s[k] += o.s[k];
      for (int k = 0; k < 6; ++k) ss[k] += o.ss[k];
    }
    if (active & kExtents) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], o.lo[k]);
        hi[k] = std::max(hi[k], o.hi[k]);
      }
    }
    if (active & kColour) {
      for (int k = 0; k < 3; ++k) {
        c[k] += o.c[k];
        cc[k] += o.cc[k];
      }
    }
  }
};

// The bounding box of the volumes as a parent volume centred on x = y = 0, z from 0, for
// VoxelLookup; nullopt when the volumes do not fit one (a volume below z = 0, or sides beyond
// what the lookup's tables take).
std::optional<TessellationOptions> LookupBox(const SrlModel& m) {
  float hd = 0, hw = 0, top = 0;
  for (const SrlVolume& v : m.volumes) {
    if (v.z0 < 0) return std::nullopt;
    hd = std::max({hd, std::abs(v.x0), std::abs(v.x1)});
    hw = std::max({hw, std::abs(v.y0), std::abs(v.y1)});
    top = std::max(top, v.z1);
  }
  if (!(hd > 0 && hw > 0 && top > 0) || hd > 5 || hw > 5 || top > 5) return std::nullopt;
  TessellationOptions box;
  box.box_depth = 2.0 * static_cast<double>(hd);
  box.box_width = 2.0 * static_cast<double>(hw);
  box.box_height = static_cast<double>(top);
  return box;
}

}  // namespace

class SrlScorer::Impl {
 public:
  explicit Impl(SrlModel model) : m_(std::move(model)) {
    CheckSrlModel(m_);
    if (!std::isinf(m_.crop_z_min) || !std::isinf(m_.crop_z_max)) return;  // direct path
    const std::optional<TessellationOptions> box = LookupBox(m_);
    if (!box) return;
    half_depth_ = static_cast<float>(box->box_depth / 2.0);
    half_width_ = static_cast<float>(box->box_width / 2.0);
    top_ = static_cast<float>(box->box_height);
    std::vector<VoxelBounds> bounds;
    for (const SrlVolume& v : m_.volumes) {
      bounds.push_back({v.x0, v.y0, v.z0, v.x1, v.y1, v.z1, true, true, true});
      needs_ |= v.active;
    }
    lookup_ = VoxelLookup(*box, bounds);
    lists_of_volume_.resize(m_.volumes.size());
    for (uint32_t s = 1; s < lookup_.set_count(); ++s)
      for (const uint32_t v : lookup_.Voxels(s)) lists_of_volume_[v].push_back(s);
    fast_ = true;
  }

  double Sum(const PointCloud& cloud) {
    if (!fast_) return SrlReferenceSum(m_, cloud);
    const size_t n = cloud.size();
    const float top = srl::HighestFiniteZ(cloud.xyz.data(), n);
    // The reference's NaN points lie in every volume; such clouds take the direct way.
    for (size_t i = 0; i < 3 * n; ++i)
      if (!std::isfinite(cloud.xyz[i])) return SrlReferenceSum(m_, cloud);
    const float k = m_.scale_z_to > 0 && n > 0 ? srl::ScaleFactor(m_.scale_z_to, top) : 1.0f;
    Bin(cloud, k);
    if (needs_ & kPointPasses) GroupByList();
    double sum = 0.0;
    computed_.assign(m_.volumes.size(), false);
    values_.resize(m_.volumes.size());
    for (const SrlTree& t : m_.trees) {
      if (!computed_[t.volume]) {
        values_[t.volume] = VolumeFeatures(t.volume, cloud, k, static_cast<double>(n));
        computed_[t.volume] = true;
      }
      sum += srl::TreeOutput(t, values_[t.volume][static_cast<size_t>(t.feature)]);
    }
    return sum;
  }

  const SrlModel& model() const { return m_; }

 private:
  void Bin(const PointCloud& cloud, float k) {
    const size_t n = cloud.size();
    moments_.assign(lookup_.set_count(), Moments{});
    set_of_point_.resize(n);
    const bool colour = (needs_ & kColour) && cloud.HasColour();
    const float* xyz = cloud.xyz.data();
    for (size_t i = 0; i < n; ++i) {
      const float x = xyz[3 * i], y = xyz[3 * i + 1], z = k * xyz[3 * i + 2];
      uint32_t set = 0;
      if (std::abs(x) <= half_depth_ && std::abs(y) <= half_width_ && z >= 0.0f && z <= top_)
        set = lookup_.SetOf(x, y, z);
      set_of_point_[i] = set;
      if (set == 0) continue;
      Moments& m = moments_[set];
      const double p[3] = {x, y, z};
      m.n += 1.0;
      for (int a = 0; a < 3; ++a) {
        m.s[a] += p[a];
        m.lo[a] = std::min(m.lo[a], static_cast<float>(p[a]));
        m.hi[a] = std::max(m.hi[a], static_cast<float>(p[a]));
      }
      m.ss[0] += p[0] * p[0];
      m.ss[1] += p[0] * p[1];
      m.ss[2] += p[0] * p[2];
      m.ss[3] += p[1] * p[1];
      m.ss[4] += p[1] * p[2];
      m.ss[5] += p[2] * p[2];
      if (colour) {
        const srl::YCbCr c = srl::YCbCrOf(cloud, i);
        const double v[3] = {c.y, c.cb, c.cr};
        for (int a = 0; a < 3; ++a) {
          m.c[a] += v[a];
          m.cc[a] += v[a] * v[a];
        }
      }
    }
  }

  // The points in list order (a counting sort), for the features that need a volume's points.
  void GroupByList() {
    start_.assign(lookup_.set_count() + 1, 0);
    for (const uint32_t s : set_of_point_) ++start_[s + 1];
    for (size_t s = 1; s < start_.size(); ++s) start_[s] += start_[s - 1];
    order_.resize(set_of_point_.size());
    fill_ = start_;
    for (uint32_t i = 0; i < set_of_point_.size(); ++i) order_[fill_[set_of_point_[i]]++] = i;
  }

  std::array<double, kSrlFeatureCount> VolumeFeatures(uint32_t v, const PointCloud& cloud, float k,
                                                      double total) {
    std::array<double, kSrlFeatureCount> f;
    f.fill(std::nan(""));
    const uint32_t a = m_.volumes[v].active;
    Moments m;
    for (const uint32_t s : lists_of_volume_[v])
      if (moments_[s].n > 0) m.Add(moments_[s], a);
    if (m.n < m_.min_points) return f;
    auto set = [&](Feature id, double value) {
      if ((a >> static_cast<int>(id)) & 1u) f[static_cast<size_t>(id)] = value;
    };
    const double n = m.n;
    set(Feature::kCount, n);
    set(Feature::kRatio, n / total);
    const Eigen::Vector3d mean(m.s[0] / n, m.s[1] / n, m.s[2] / n);
    if (a & (kShape | Bit(Feature::kKurtosis))) {
      Eigen::Matrix3d c;
      c(0, 0) = m.ss[0] - m.s[0] * mean[0];
      c(0, 1) = c(1, 0) = m.ss[1] - m.s[0] * mean[1];
      c(0, 2) = c(2, 0) = m.ss[2] - m.s[0] * mean[2];
      c(1, 1) = m.ss[3] - m.s[1] * mean[1];
      c(1, 2) = c(2, 1) = m.ss[4] - m.s[1] * mean[2];
      c(2, 2) = m.ss[5] - m.s[2] * mean[2];
      // The quirk of docs/srl_models.md: without the deviation feature the squares are 0.
      const double squares = (a & Bit(Feature::kDeviation)) ? c.trace() : 0.0;
      const double sigma = std::sqrt(1.0 / (n - 1.0) * squares);
      set(Feature::kDeviation, sigma);
      if (a & Bit(Feature::kKurtosis)) set(Feature::kKurtosis, Fourths(v, cloud, k, mean) / sigma);
      const srl::Eigen3 e = srl::EigenOf(c);
      set(Feature::kSphericity, 3.0 * e.values[2] / e.sum);
      set(Feature::kFlatness, 2.0 * (e.values[1] - e.values[2]) / e.sum);
      set(Feature::kLinearity, (e.values[0] - e.values[1]) / e.sum);
      set(Feature::kResidual, e.normal.dot(c * e.normal) / n);
    }
    if (a & Bit(Feature::kMedianDeviation))
      set(Feature::kMedianDeviation, MedianDeviation(v, cloud, k) / n);
    if (a & kExtents) {
      const double depth = static_cast<double>(m.hi[0]) - static_cast<double>(m.lo[0]);
      const double width = static_cast<double>(m.hi[1]) - static_cast<double>(m.lo[1]);
      set(Feature::kDepth, depth);
      set(Feature::kWidth, width);
      set(Feature::kHeight, static_cast<double>(m.hi[2]) - static_cast<double>(m.lo[2]));
      set(Feature::kAspect, depth / width);
    }
    for (int c = 0; c < 3; ++c) {
      // Deviations from the sum S: sum (Y - S)^2 = sum Y^2 + (n - 2) S^2.
      const double s = m.c[c];
      set(static_cast<Feature>(static_cast<int>(Feature::kSumY) + c), s);
      set(static_cast<Feature>(static_cast<int>(Feature::kDevY) + c),
          std::sqrt(1.0 / (n - 1.0) * (m.cc[c] + (n - 2.0) * s * s)));
    }
    return f;
  }

  template <typename F>
  void ForPoints(uint32_t v, F&& f) const {
    for (const uint32_t s : lists_of_volume_[v])
      for (uint32_t j = start_[s]; j < start_[s + 1]; ++j) f(order_[j]);
  }

  Eigen::Vector3d Point(const PointCloud& cloud, uint32_t i, float k) const {
    return {cloud.xyz[3 * i], cloud.xyz[3 * i + 1], k * cloud.xyz[3 * i + 2]};
  }

  double Fourths(uint32_t v, const PointCloud& cloud, float k, const Eigen::Vector3d& mean) const {
    double fourths = 0.0;
    ForPoints(v, [&](uint32_t i) {
      const double dd = (Point(cloud, i, k) - mean).squaredNorm();
      fourths += dd * dd;
    });
    return fourths;
  }

  double MedianDeviation(uint32_t v, const PointCloud& cloud, float k) {
    points_.clear();
    ForPoints(v, [&](uint32_t i) {
      points_.insert(points_.end(),
                     {cloud.xyz[3 * i], cloud.xyz[3 * i + 1], k * cloud.xyz[3 * i + 2]});
    });
    const size_t n = points_.size() / 3;
    float median[3];
    for (size_t a = 0; a < 3; ++a) {
      axis_.resize(n);
      for (size_t i = 0; i < n; ++i) axis_[i] = points_[3 * i + a];
      median[a] = static_cast<float>(srl::UpperMedian(axis_));
    }
    double deviation = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double dx = static_cast<double>(points_[3 * i]) - static_cast<double>(median[0]);
      const double dy = static_cast<double>(points_[3 * i + 1]) - static_cast<double>(median[1]);
      const double dz = static_cast<double>(points_[3 * i + 2]) - static_cast<double>(median[2]);
      deviation += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    return deviation;
  }

  SrlModel m_;
  bool fast_ = false;
  uint32_t needs_ = 0;  // the features any volume computes
  float half_depth_ = 0, half_width_ = 0, top_ = 0;
  VoxelLookup lookup_;
  std::vector<std::vector<uint32_t>> lists_of_volume_;
  // Scratch, reused across clouds.
  std::vector<Moments> moments_;
  std::vector<uint32_t> set_of_point_, start_, fill_, order_;
  std::vector<float> axis_, points_;
  std::vector<bool> computed_;
  std::vector<std::array<double, kSrlFeatureCount>> values_;
};

SrlScorer::SrlScorer(SrlModel model) : impl_(std::make_unique<Impl>(std::move(model))) {}
SrlScorer::~SrlScorer() = default;
SrlScorer::SrlScorer(SrlScorer&&) noexcept = default;
SrlScorer& SrlScorer::operator=(SrlScorer&&) noexcept = default;

double SrlScorer::Sum(const PointCloud& cloud) { return impl_->Sum(cloud); }
const SrlModel& SrlScorer::model() const { return impl_->model(); }

}  // namespace tessera
