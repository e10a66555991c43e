// SrlScorer: the reference's sum without a box test per point and volume. Each point is binned
// once into the list of volumes holding it (VoxelLookup, closed faces), the points are sorted by
// list into contiguous runs, each list's moments are summed over its run, and a volume adds up
// the moments of its lists. Only the average deviation from the median and the kurtosis need the
// volume's points themselves, which are its lists' runs. The moments give the reference's values
// up to rounding in the last bits of a double, far below the float32 the thresholds compare
// (docs/srl_models.md, Speed; tested against SrlReferenceSum).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>

#include "core/classifier/point_lanes.h"
#include "core/classifier/srl_reference.h"
#include "core/classifier/srl_reference_detail.h"
#include "core/classifier/voxel_lookup.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tessera {
namespace {

using srl::Feature;

constexpr uint32_t Bit(Feature f) { return 1u << static_cast<int>(f); }
constexpr uint32_t kShape = Bit(Feature::kSphericity) | Bit(Feature::kFlatness) |
                            Bit(Feature::kLinearity) | Bit(Feature::kResidual) |
                            Bit(Feature::kDeviation);
constexpr uint32_t kExtents =
    Bit(Feature::kWidth) | Bit(Feature::kDepth) | Bit(Feature::kHeight) | Bit(Feature::kAspect);
constexpr uint32_t kColourDevs = Bit(Feature::kDevY) | Bit(Feature::kDevCb) | Bit(Feature::kDevCr);
constexpr uint32_t kColour =
    Bit(Feature::kSumY) | Bit(Feature::kSumCb) | Bit(Feature::kSumCr) | kColourDevs;
constexpr uint32_t kPointPasses = Bit(Feature::kKurtosis) | Bit(Feature::kMedianDeviation);
constexpr uint32_t kMeanNeeded = kShape | kPointPasses;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Runs start at multiples of this, and are padded with zeros up to the next one, so that the
// vector loops over a run need no tail where zeros add nothing (sums and products).
constexpr uint32_t kPad = 8;
// Lanes of the histogram and of the scatter: consecutive points mostly share a list, and one
// counter per list would make each point wait for the previous point's increment.
constexpr uint32_t kWays = 4;

// The sums of one list's points, or of a volume's lists.
struct Moments {
  double s[3] = {0, 0, 0};
  double ss[6] = {0, 0, 0, 0, 0, 0};  // xx xy xz yy yz zz
  float lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  // The channels' sums and the sums of their products, exact: r g b rr gg bb rg rb gb.
  int64_t rgb[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  uint32_t n = 0;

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
    if (active & kColourDevs) {
      for (int k = 0; k < 9; ++k) rgb[k] += o.rgb[k];
    } else if (active & kColour) {
      for (int k = 0; k < 3; ++k) rgb[k] += o.rgb[k];
    }
  }
};

#if defined(__SSE2__)
double Total(__m128d v) {
  alignas(16) double d[2];
  _mm_store_pd(d, v);
  return d[0] + d[1];
}
#endif

// Whether all 3n coordinates are finite, and the highest z.
bool AllFinite(const float* xyz, size_t n, float& top) {
  top = -kInf;
  size_t i = 0;
  bool finite = true;
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps();
  __m128 ok = _mm_castsi128_ps(_mm_set1_epi32(-1)), tops = _mm_set1_ps(-kInf);
  for (; i + 4 <= n; i += 4) {
    __m128 x, y, z;
    lanes::Transpose(xyz + 3 * i, x, y, z);
    // v * 0 is 0 for a finite v, NaN for infinity and NaN.
    ok = _mm_and_ps(ok, _mm_cmpeq_ps(_mm_mul_ps(x, zero), zero));
    ok = _mm_and_ps(ok, _mm_cmpeq_ps(_mm_mul_ps(y, zero), zero));
    ok = _mm_and_ps(ok, _mm_cmpeq_ps(_mm_mul_ps(z, zero), zero));
    tops = _mm_max_ps(tops, z);
  }
  finite = _mm_movemask_ps(ok) == 0xf;
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, tops);
  for (const float t : lanes) top = std::max(top, t);
#endif
  for (; i < n; ++i) {
    const float* p = xyz + 3 * i;
    finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    top = std::max(top, p[2]);
  }
  return finite;
}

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
      bounds.push_back({static_cast<double>(v.x0), static_cast<double>(v.y0),
                        static_cast<double>(v.z0), static_cast<double>(v.x1),
                        static_cast<double>(v.y1), static_cast<double>(v.z1), true, true, true});
    }
    lookup_ = VoxelLookup(*box, bounds);
    // Only the volumes some tree uses are computed, in the order they first appear.
    std::vector<bool> used(m_.volumes.size(), false);
    for (const SrlTree& t : m_.trees) {
      if (!used[t.volume]) used_volumes_.push_back(t.volume);
      used[t.volume] = true;
    }
    const size_t lists = lookup_.set_count();
    list_needs_.assign(lists, 0);
    volumes_begin_.assign(lists + 1, 0);
    for (uint32_t s = 1; s < lists; ++s) {
      for (const uint32_t v : lookup_.Voxels(s)) {
        if (!used[v]) continue;
        volumes_of_list_.push_back(v);
        list_needs_[s] |= m_.volumes[v].active;
        needs_ |= m_.volumes[v].active;
      }
      volumes_begin_[s + 1] = static_cast<uint32_t>(volumes_of_list_.size());
    }
    values_.resize(m_.volumes.size());
    moments_.resize(lists);
    volume_moments_.resize(m_.volumes.size());
    lists_of_volume_.resize(m_.volumes.size());
    fast_ = true;
  }

  double Sum(const PointCloud& cloud) {
    if (!fast_) return SrlReferenceSum(m_, cloud);
    const size_t n = cloud.size();
    float top = -kInf;
    // The reference's NaN points lie in every volume; such clouds take the direct way.
    if (!AllFinite(cloud.xyz.data(), n, top)) return SrlReferenceSum(m_, cloud);
    const float k = m_.scale_z_to > 0 && n > 0 ? srl::ScaleFactor(m_.scale_z_to, top) : 1.0f;
    const bool colour = (needs_ & kColour) && cloud.HasColour();
    Bin(cloud, k);
    Group(cloud, k, colour);
    for (const uint32_t s : nonempty_) ListMoments(s, colour);
    AddUpVolumes();
    for (const uint32_t v : used_volumes_) values_[v] = VolumeFeatures(v, static_cast<double>(n));
    double sum = 0.0;
    for (const SrlTree& t : m_.trees)
      sum += srl::TreeOutput(t, values_[t.volume][static_cast<size_t>(t.feature)]);
    return sum;
  }

  const SrlModel& model() const { return m_; }

 private:
  // Each point's list (0: in no volume), the number of points of each list per way, and the
  // lists that have points.
  void Bin(const PointCloud& cloud, float k) {
    const size_t n = cloud.size();
    set_of_point_.resize(n);
    ways_.assign(kWays * lookup_.set_count(), 0);
    const float* xyz = cloud.xyz.data();
    uint32_t* sets = set_of_point_.data();
    uint32_t* ways = ways_.data();
    size_t i = 0;
#if defined(__SSE2__)
    const VoxelLookup::Lanes lanes = lookup_.MakeLanes();
    const __m128 magnitude = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const __m128 hd = _mm_set1_ps(half_depth_), hw = _mm_set1_ps(half_width_),
                 top = _mm_set1_ps(top_), zero = _mm_setzero_ps(), factor = _mm_set1_ps(k);
    for (; i + 4 <= n; i += 4) {
      __m128 x, y, z;
      lanes::Transpose(xyz + 3 * i, x, y, z);
      z = _mm_mul_ps(z, factor);
      const __m128 keep = _mm_and_ps(_mm_and_ps(_mm_cmple_ps(_mm_and_ps(x, magnitude), hd),
                                                _mm_cmple_ps(_mm_and_ps(y, magnitude), hw)),
                                     _mm_and_ps(_mm_cmpge_ps(z, zero), _mm_cmple_ps(z, top)));
      lookup_.SetsOf(lanes, x, y, z, keep, sets + i);
#pragma GCC unroll 4
      for (uint32_t w = 0; w < kWays; ++w) ++ways[kWays * sets[i + w] + w];
    }
#endif
    for (; i < n; ++i) {
      const float x = xyz[3 * i], y = xyz[3 * i + 1], z = k * xyz[3 * i + 2];
      uint32_t set = 0;
      if (std::abs(x) <= half_depth_ && std::abs(y) <= half_width_ && z >= 0.0f && z <= top_)
        set = lookup_.SetOf(x, y, z);
      sets[i] = set;
      ++ways[kWays * set + i % kWays];
    }
    nonempty_.clear();
    for (uint32_t s = 1; s < lookup_.set_count(); ++s) {
      const uint32_t* w = ways + kWays * s;
      if ((w[0] | w[1] | w[2] | w[3]) != 0) nonempty_.push_back(s);
    }
  }

  // The points of the lists in structure-of-arrays runs, list after list (a counting sort);
  // the points in no volume are left out.
  void Group(const PointCloud& cloud, float k, bool colour) {
    const size_t lists = lookup_.set_count();
    start_.resize(lists);
    count_.resize(lists);
    padded_.resize(lists);
    fill_.resize(kWays * lists);
    uint32_t at = 0;
    for (const uint32_t s : nonempty_) {
      start_[s] = at;
      for (uint32_t w = 0; w < kWays; ++w) {
        fill_[kWays * s + w] = at;
        at += ways_[kWays * s + w];
      }
      count_[s] = at - start_[s];
      at = (at + kPad - 1) / kPad * kPad;
      padded_[s] = at - start_[s];
    }
    for (auto* axis : {&x_, &y_, &z_}) axis->resize(at);
    if (colour)
      for (auto* channel : {&r_, &g_, &b_}) channel->resize(at);
    float *x = x_.data(), *y = y_.data(), *z = z_.data();
    int16_t *r = r_.data(), *g = g_.data(), *b = b_.data();
    for (const uint32_t s : nonempty_) {
      for (uint32_t j = start_[s] + count_[s]; j < start_[s] + padded_[s]; ++j) {
        x[j] = y[j] = z[j] = 0.0f;
        if (colour) r[j] = g[j] = b[j] = 0;
      }
    }
    const float* xyz = cloud.xyz.data();
    const uint8_t* rgb = cloud.rgb.data();
    uint32_t* fill = fill_.data();
    const uint32_t* sets = set_of_point_.data();
    const size_t n = cloud.size();
    for (size_t i = 0; i < n; ++i) {
      const uint32_t s = sets[i];
      if (s == 0) continue;
      const uint32_t j = fill[kWays * s + i % kWays]++;
      x[j] = xyz[3 * i];
      y[j] = xyz[3 * i + 1];
      z[j] = k * xyz[3 * i + 2];
      if (colour) {
        r[j] = rgb[3 * i];
        g[j] = rgb[3 * i + 1];
        b[j] = rgb[3 * i + 2];
      }
    }
  }

  // The sums of list s over its run, only those some volume holding it needs.
  void ListMoments(uint32_t s, bool colour) {
    Moments& m = moments_[s];
    m = Moments{};
    const uint32_t need = list_needs_[s], begin = start_[s], n = count_[s], padded = padded_[s];
    m.n = n;
    const float *x = x_.data() + begin, *y = y_.data() + begin, *z = z_.data() + begin;
    if (need & kMeanNeeded) Sums(x, y, z, padded, m);
    // The median's selection skips the runs that lie outside its window.
    if (need & (kExtents | Bit(Feature::kMedianDeviation))) Extents(x, y, z, n, m);
    if (colour && (need & kColour))
      Channels(r_.data() + begin, g_.data() + begin, b_.data() + begin, padded,
               (need & kColourDevs) != 0, m);
  }

  // The zeros of the padding add nothing.
  static void Sums(const float* x, const float* y, const float* z, uint32_t padded, Moments& m) {
    uint32_t i = 0;
#if defined(__SSE2__)
    __m128d sx = _mm_setzero_pd(), sy = sx, sz = sx, xx = sx, xy = sx, xz = sx, yy = sx, yz = sx,
            zz = sx;
    auto add = [&](__m128d px, __m128d py, __m128d pz) {
      sx = _mm_add_pd(sx, px);
      sy = _mm_add_pd(sy, py);
      sz = _mm_add_pd(sz, pz);
      xx = _mm_add_pd(xx, _mm_mul_pd(px, px));
      xy = _mm_add_pd(xy, _mm_mul_pd(px, py));
      xz = _mm_add_pd(xz, _mm_mul_pd(px, pz));
      yy = _mm_add_pd(yy, _mm_mul_pd(py, py));
      yz = _mm_add_pd(yz, _mm_mul_pd(py, pz));
      zz = _mm_add_pd(zz, _mm_mul_pd(pz, pz));
    };
    for (; i + 4 <= padded; i += 4) {
      const __m128 vx = _mm_loadu_ps(x + i), vy = _mm_loadu_ps(y + i), vz = _mm_loadu_ps(z + i);
      add(_mm_cvtps_pd(vx), _mm_cvtps_pd(vy), _mm_cvtps_pd(vz));
      add(_mm_cvtps_pd(_mm_movehl_ps(vx, vx)), _mm_cvtps_pd(_mm_movehl_ps(vy, vy)),
          _mm_cvtps_pd(_mm_movehl_ps(vz, vz)));
    }
    m.s[0] = Total(sx);
    m.s[1] = Total(sy);
    m.s[2] = Total(sz);
    m.ss[0] = Total(xx);
    m.ss[1] = Total(xy);
    m.ss[2] = Total(xz);
    m.ss[3] = Total(yy);
    m.ss[4] = Total(yz);
    m.ss[5] = Total(zz);
#endif
    for (; i < padded; ++i) {
      const double p[3] = {static_cast<double>(x[i]), static_cast<double>(y[i]),
                           static_cast<double>(z[i])};
      for (int a = 0; a < 3; ++a) m.s[a] += p[a];
      m.ss[0] += p[0] * p[0];
      m.ss[1] += p[0] * p[1];
      m.ss[2] += p[0] * p[2];
      m.ss[3] += p[1] * p[1];
      m.ss[4] += p[1] * p[2];
      m.ss[5] += p[2] * p[2];
    }
  }

  static void Extents(const float* x, const float* y, const float* z, uint32_t n, Moments& m) {
    uint32_t i = 0;
#if defined(__SSE2__)
    __m128 lx = _mm_set1_ps(kInf), ly = lx, lz = lx, hx = _mm_set1_ps(-kInf), hy = hx, hz = hx;
    for (; i + 4 <= n; i += 4) {
      const __m128 vx = _mm_loadu_ps(x + i), vy = _mm_loadu_ps(y + i), vz = _mm_loadu_ps(z + i);
      lx = _mm_min_ps(lx, vx);
      ly = _mm_min_ps(ly, vy);
      lz = _mm_min_ps(lz, vz);
      hx = _mm_max_ps(hx, vx);
      hy = _mm_max_ps(hy, vy);
      hz = _mm_max_ps(hz, vz);
    }
    alignas(16) float l[3][4], h[3][4];
    _mm_store_ps(l[0], lx);
    _mm_store_ps(l[1], ly);
    _mm_store_ps(l[2], lz);
    _mm_store_ps(h[0], hx);
    _mm_store_ps(h[1], hy);
    _mm_store_ps(h[2], hz);
    for (int a = 0; a < 3; ++a) {
      m.lo[a] = std::min({l[a][0], l[a][1], l[a][2], l[a][3]});
      m.hi[a] = std::max({h[a][0], h[a][1], h[a][2], h[a][3]});
    }
#endif
    for (; i < n; ++i) {
      const float p[3] = {x[i], y[i], z[i]};
      for (int a = 0; a < 3; ++a) {
        m.lo[a] = std::min(m.lo[a], p[a]);
        m.hi[a] = std::max(m.hi[a], p[a]);
      }
    }
  }

  // Integer sums of the channels and of their products (for the deviations): exact, so each
  // volume's Y', Cb, Cr sums and squares are formed from exact sums (docs/PERFORMANCE.md, The
  // SRL authors' published models).
  static void Channels(const int16_t* r, const int16_t* g, const int16_t* b, uint32_t padded,
                       bool products, Moments& m) {
    uint32_t i = 0;
#if defined(__SSE2__)
    const __m128i ones = _mm_set1_epi16(1);
    while (i + 8 <= padded) {
      // A 32-bit lane gains at most 2 * 255^2 a step: flushed long before it could overflow.
      const uint32_t end = i + std::min<uint32_t>((padded - i) / 8 * 8, 1u << 16);
      __m128i acc[9];
      for (__m128i& a : acc) a = _mm_setzero_si128();
      for (; i < end; i += 8) {
        const auto at = [i](const int16_t* c) {
          return _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + i));
        };
        const __m128i vr = at(r), vg = at(g), vb = at(b);
        acc[0] = _mm_add_epi32(acc[0], _mm_madd_epi16(vr, ones));
        acc[1] = _mm_add_epi32(acc[1], _mm_madd_epi16(vg, ones));
        acc[2] = _mm_add_epi32(acc[2], _mm_madd_epi16(vb, ones));
        if (products) {
          acc[3] = _mm_add_epi32(acc[3], _mm_madd_epi16(vr, vr));
          acc[4] = _mm_add_epi32(acc[4], _mm_madd_epi16(vg, vg));
          acc[5] = _mm_add_epi32(acc[5], _mm_madd_epi16(vb, vb));
          acc[6] = _mm_add_epi32(acc[6], _mm_madd_epi16(vr, vg));
          acc[7] = _mm_add_epi32(acc[7], _mm_madd_epi16(vr, vb));
          acc[8] = _mm_add_epi32(acc[8], _mm_madd_epi16(vg, vb));
        }
      }
      for (int c = 0; c < 9; ++c) {
        alignas(16) int32_t lanes[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes), acc[c]);
        for (const int32_t v : lanes) m.rgb[c] += v;
      }
    }
#endif
    for (; i < padded; ++i) {
      const int64_t p[3] = {r[i], g[i], b[i]};
      for (int c = 0; c < 3; ++c) m.rgb[c] += p[c];
      if (!products) continue;
      m.rgb[3] += p[0] * p[0];
      m.rgb[4] += p[1] * p[1];
      m.rgb[5] += p[2] * p[2];
      m.rgb[6] += p[0] * p[1];
      m.rgb[7] += p[0] * p[2];
      m.rgb[8] += p[1] * p[2];
    }
  }

  // Each used volume's sums from its lists that have points; and, for the features that visit
  // the points, those lists.
  void AddUpVolumes() {
    for (const uint32_t v : used_volumes_) {
      volume_moments_[v] = Moments{};
      lists_of_volume_[v].clear();
    }
    for (const uint32_t s : nonempty_) {
      for (uint32_t j = volumes_begin_[s]; j < volumes_begin_[s + 1]; ++j) {
        const uint32_t v = volumes_of_list_[j];
        const uint32_t active = m_.volumes[v].active;
        volume_moments_[v].Add(moments_[s], active);
        if (active & kPointPasses) lists_of_volume_[v].push_back(s);
      }
    }
  }

  std::array<double, kSrlFeatureCount> VolumeFeatures(uint32_t v, double total) {
    std::array<double, kSrlFeatureCount> f;
    f.fill(std::nan(""));
    const uint32_t a = m_.volumes[v].active;
    const Moments& m = volume_moments_[v];
    if (m.n < static_cast<uint32_t>(m_.min_points)) return f;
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
      if (a & Bit(Feature::kKurtosis)) set(Feature::kKurtosis, Fourths(v, mean) / sigma);
      if (a & (kShape & ~Bit(Feature::kDeviation))) {
        const srl::Eigen3 e = srl::EigenOf(c);
        set(Feature::kSphericity, 3.0 * e.values[2] / e.sum);
        set(Feature::kFlatness, 2.0 * (e.values[1] - e.values[2]) / e.sum);
        set(Feature::kLinearity, (e.values[0] - e.values[1]) / e.sum);
        set(Feature::kResidual, e.normal.dot(c * e.normal) / n);
      }
    }
    if (a & Bit(Feature::kMedianDeviation))
      set(Feature::kMedianDeviation, MedianDeviation(v, m.n) / n);
    if (a & kExtents) {
      const double depth = static_cast<double>(m.hi[0]) - static_cast<double>(m.lo[0]);
      const double width = static_cast<double>(m.hi[1]) - static_cast<double>(m.lo[1]);
      set(Feature::kDepth, depth);
      set(Feature::kWidth, width);
      set(Feature::kHeight, static_cast<double>(m.hi[2]) - static_cast<double>(m.lo[2]));
      set(Feature::kAspect, depth / width);
    }
    if (a & kColour) {
      double sums[9];
      for (int k = 0; k < 9; ++k) sums[k] = static_cast<double>(m.rgb[k]);
      for (int c = 0; c < 3; ++c) {
        const double* w = srl::kYCbCr[c];
        const double s = w[0] * sums[0] + w[1] * sums[1] + w[2] * sums[2];
        set(static_cast<Feature>(static_cast<int>(Feature::kSumY) + c), s);
        if (!(a & kColourDevs)) continue;
        // The sum of the squares: sum (w . rgb)^2 over the points, from the products' sums;
        // kept from going below 0 by rounding, where the channel is about 0 at every point.
        const double squares = std::max(
            0.0, w[0] * w[0] * sums[3] + w[1] * w[1] * sums[4] + w[2] * w[2] * sums[5] +
                     2.0 * (w[0] * w[1] * sums[6] + w[0] * w[2] * sums[7] + w[1] * w[2] * sums[8]));
        // Deviations from the sum S: sum (Y - S)^2 = sum Y^2 + (n - 2) S^2.
        set(static_cast<Feature>(static_cast<int>(Feature::kDevY) + c),
            std::sqrt(1.0 / (n - 1.0) * (squares + (n - 2.0) * s * s)));
      }
    }
    return f;
  }

  double Fourths(uint32_t v, const Eigen::Vector3d& mean) const {
    double fourths = 0.0;
    for (const uint32_t s : lists_of_volume_[v]) {
      for (uint32_t j = start_[s]; j < start_[s] + count_[s]; ++j) {
        const double dx = static_cast<double>(x_[j]) - mean[0],
                     dy = static_cast<double>(y_[j]) - mean[1],
                     dz = static_cast<double>(z_[j]) - mean[2];
        const double dd = dx * dx + dy * dy + dz * dz;
        fourths += dd * dd;
      }
    }
    return fourths;
  }

  // The element at n / 2 of axis a over the volume's n points (its lists' runs). The order
  // statistic is one value whichever way it is found: here from a window [lo, hi] that a
  // sample of the points places around it, so that only the points inside the window are
  // selected among, and only the runs that reach into it are read.
  float UpperMedian(uint32_t v, int a, uint32_t n) {
    const std::vector<uint32_t>& lists = lists_of_volume_[v];
    const float* axis = (a == 0 ? x_ : a == 1 ? y_ : z_).data();
    const uint32_t k = n / 2;
    selection_.resize(n);
    float* kept = selection_.data();
    constexpr uint32_t kSample = 64, kMargin = 10;
    if (n >= 8 * kSample) {
      float sample[kSample];
      for (uint32_t j = 0, l = 0, before = 0; j < kSample; ++j) {
        const auto at = static_cast<uint32_t>((uint64_t{2 * j + 1} * n) / (2 * kSample));
        while (before + count_[lists[l]] <= at) before += count_[lists[l++]];
        sample[j] = axis[start_[lists[l]] + (at - before)];
      }
      std::sort(sample, sample + kSample);
      const uint32_t rank = static_cast<uint32_t>(uint64_t{k} * kSample / n);
      const float lo = rank >= kMargin ? sample[rank - kMargin] : -kInf;
      const float hi = rank + kMargin < kSample ? sample[rank + kMargin] : kInf;
      uint32_t below = 0, inside = 0;
      for (const uint32_t s : lists) {
        const Moments& ls = moments_[s];
        if (ls.hi[a] < lo) {
          below += count_[s];
          continue;
        }
        if (ls.lo[a] > hi) continue;
        const float* p = axis + start_[s];
        const uint32_t count = count_[s];
        uint32_t j = 0;
#if defined(__SSE2__)
        const __m128 low = _mm_set1_ps(lo), high = _mm_set1_ps(hi);
        for (; j + 4 <= count; j += 4) {
          const __m128 values = _mm_loadu_ps(p + j);
          const int less = _mm_movemask_ps(_mm_cmplt_ps(values, low));
          const int in =
              _mm_movemask_ps(_mm_and_ps(_mm_cmpge_ps(values, low), _mm_cmple_ps(values, high)));
          below += lanes::kBits[less];
#pragma GCC unroll 4
          for (int q = 0; q < 4; ++q) {
            kept[inside] = p[j + static_cast<uint32_t>(q)];
            inside += static_cast<uint32_t>(in >> q) & 1u;
          }
        }
#endif
        for (; j < count; ++j) {
          const float value = p[j];
          kept[inside] = value;
          inside += static_cast<uint32_t>((value >= lo) & (value <= hi));
          below += static_cast<uint32_t>(value < lo);
        }
      }
      if (below <= k && k < below + inside) {
        std::nth_element(kept, kept + (k - below), kept + inside);
        return kept[k - below];
      }
    }
    uint32_t at = 0;
    for (const uint32_t s : lists) {
      std::memcpy(kept + at, axis + start_[s], count_[s] * sizeof(float));
      at += count_[s];
    }
    std::nth_element(kept, kept + k, kept + n);
    return kept[k];
  }

  double MedianDeviation(uint32_t v, uint32_t n) {
    const double mx = static_cast<double>(UpperMedian(v, 0, n)),
                 my = static_cast<double>(UpperMedian(v, 1, n)),
                 mz = static_cast<double>(UpperMedian(v, 2, n));
    double deviation = 0.0;
#if defined(__SSE2__)
    const __m128d cx = _mm_set1_pd(mx), cy = _mm_set1_pd(my), cz = _mm_set1_pd(mz);
    __m128d sum = _mm_setzero_pd();
#endif
    for (const uint32_t s : lists_of_volume_[v]) {
      const uint32_t begin = start_[s], end = begin + count_[s];
      uint32_t j = begin;
#if defined(__SSE2__)
      for (; j + 2 <= end; j += 2) {
        const auto at = [j](const std::vector<float>& axis, __m128d centre) {
          const __m128 p =
              _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&axis[j])));
          return _mm_sub_pd(_mm_cvtps_pd(p), centre);
        };
        const __m128d dx = at(x_, cx), dy = at(y_, cy), dz = at(z_, cz);
        sum = _mm_add_pd(sum,
                         _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)),
                                                _mm_mul_pd(dz, dz))));
      }
#endif
      for (; j < end; ++j) {
        const double dx = static_cast<double>(x_[j]) - mx, dy = static_cast<double>(y_[j]) - my,
                     dz = static_cast<double>(z_[j]) - mz;
        deviation += std::sqrt(dx * dx + dy * dy + dz * dz);
      }
    }
#if defined(__SSE2__)
    deviation += Total(sum);
#endif
    return deviation;
  }

  SrlModel m_;
  bool fast_ = false;
  uint32_t needs_ = 0;  // the features the used volumes compute
  float half_depth_ = 0, half_width_ = 0, top_ = 0;
  VoxelLookup lookup_;
  std::vector<uint32_t> used_volumes_;  // the volumes some tree uses
  // Per list, the used volumes holding it (volumes_of_list_[volumes_begin_[s], ...[s + 1])) and
  // the features they compute.
  std::vector<uint32_t> volumes_begin_, volumes_of_list_, list_needs_;
  // Scratch, reused across clouds.
  std::vector<uint32_t> set_of_point_, ways_, nonempty_, fill_, start_, count_, padded_;
  std::vector<float> x_, y_, z_, selection_;
  std::vector<int16_t> r_, g_, b_;
  std::vector<Moments> moments_, volume_moments_;
  std::vector<std::vector<uint32_t>> lists_of_volume_;  // with points, for the point passes
  std::vector<std::array<double, kSrlFeatureCount>> values_;
};

SrlScorer::SrlScorer(SrlModel model) : impl_(std::make_unique<Impl>(std::move(model))) {}
SrlScorer::~SrlScorer() = default;
SrlScorer::SrlScorer(SrlScorer&&) noexcept = default;
SrlScorer& SrlScorer::operator=(SrlScorer&&) noexcept = default;

double SrlScorer::Sum(const PointCloud& cloud) { return impl_->Sum(cloud); }
const SrlModel& SrlScorer::model() const { return impl_->model(); }

}  // namespace tessera
