#include "core/classifier/point_binner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/classifier/point_lanes.h"
#include "core/features/preprocess.h"
#include "core/features/voxel_moments.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// With SSE2 four points go through each step at once; every lane computes what the scalar code
// computes, so the results are the same.

namespace tessera {
namespace {

// v in [lo, hi], NaN going to lo (std::clamp lets NaN through); minss and maxss, no branch.
float Clamp(float v, float lo, float hi) { return std::min(hi, std::max(lo, v)); }

// z if the point is finite, else NaN (0 · ±inf and 0 · NaN are NaN), without a branch.
float ZIfFinite(const float* p) { return p[2] + (p[0] * 0.0f + p[1] * 0.0f + p[2] * 0.0f); }

#if defined(__SSE2__)
// float(double(z) · factor) in each lane, as ScaleToHeight stores z.
[[gnu::always_inline]] inline __m128 ScaleZ(__m128 z, __m128d f) {
  return _mm_movelh_ps(_mm_cvtpd_ps(_mm_mul_pd(_mm_cvtps_pd(z), f)),
                       _mm_cvtpd_ps(_mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(z, z)), f)));
}
#endif

}  // namespace

// A NaN from ZIfFinite leaves the maximum as it is, as ScaleToHeight's skipping the point does.
double ScaleFactor(const PointCloud& crop, const PreprocessOptions& options) {
  if (!options.scale) return 1.0;
  const float* xyz = crop.xyz.data();
  const size_t n = crop.size();
  size_t i = 0;
  float top = 0.0f;
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps();
  __m128 tops = zero;
  for (; i + 4 <= n; i += 4) {
    __m128 x, y, z;
    lanes::Transpose(xyz + 3 * i, x, y, z);
    const __m128 nan_if_not_finite =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, zero), _mm_mul_ps(y, zero)), _mm_mul_ps(z, zero));
    tops = _mm_max_ps(_mm_add_ps(z, nan_if_not_finite), tops);  // NaN first: gives tops
  }
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, tops);
  for (const float t : lanes) top = t > top ? t : top;
#endif
  for (; i < n; ++i) {
    const float z = ZIfFinite(xyz + 3 * i);
    top = z > top ? z : top;
  }
  if (!(top > 0.0f)) return 1.0;
  return options.scale_height / static_cast<double>(top);
}

#if defined(__SSE2__)
struct PointBinner::Lanes {
  VoxelLookup::Lanes lookup;
  __m128d z_factor;
  __m128 lo[3], hi[3];  // B
  __m128 grid_scale;    // 2^20
  // Where the results go: member vectors' data, so that the stores cannot alias the constants.
  uint32_t* sets;
  int32_t* grid[3];
};
#endif

PointBinner::PointBinner(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels)
    : lookup_(box, voxels),
      half_depth_(FloatAtMost(box.box_depth / 2.0)),
      half_width_(FloatAtMost(box.box_width / 2.0)),
      top_(FloatAtMost(box.box_height)) {
  const double extent = std::max({static_cast<double>(half_depth_),
                                  static_cast<double>(half_width_), static_cast<double>(top_)});
  if (!(extent < 1024.0)) {
    throw std::invalid_argument("PointBinner: the box reaches more than 1 km from the origin");
  }
  grid_limit_ = detail::GridCoordinate(extent);
}

void PointBinner::Bin(const ScaledCloudView& cloud, uint32_t count) {
  if (sets_.size() < size_t{count}) {
    sets_.resize(count);
    for (auto& axis : grid_) axis.resize(count);
  }
  count_ = count;
  kept_ = 0;
  uint32_t i = 0;
#if defined(__SSE2__)
  const Lanes lanes{lookup_.MakeLanes(),
                    _mm_set1_pd(cloud.z_factor),
                    {_mm_set1_ps(-half_depth_), _mm_set1_ps(-half_width_), _mm_setzero_ps()},
                    {_mm_set1_ps(half_depth_), _mm_set1_ps(half_width_), _mm_set1_ps(top_)},
                    _mm_set1_ps(0x1p20f),
                    sets_.data(),
                    {grid_[0].data(), grid_[1].data(), grid_[2].data()}};
  int64_t kept = 0;
  for (; i + 4 <= count; i += 4) kept += BinFour(i, cloud.xyz + 3 * size_t{i}, lanes);
  kept_ = kept;
#endif
  for (; i < count; ++i) BinOne(i, cloud);
}

void PointBinner::BinOne(uint32_t i, const ScaledCloudView& cloud) {
  const float* p = cloud.xyz + 3 * size_t{i};
  const float x = p[0], y = p[1], z = cloud.ScaledZ(p[2]);
  // CropToBox's test; NaN fails it too, as CropToBox drops non-finite points first.
  // Branch-free: the four tests as unsigned bits, so '&' does not short-circuit.
  const bool in = (static_cast<unsigned>(std::abs(x) <= half_depth_) &
                   static_cast<unsigned>(std::abs(y) <= half_width_) &
                   static_cast<unsigned>(z >= 0.0f) & static_cast<unsigned>(z <= top_)) != 0u;
  kept_ += in;
  const float v[3] = {Clamp(x, -half_depth_, half_depth_), Clamp(y, -half_width_, half_width_),
                      Clamp(z, 0.0f, top_)};
  sets_[i] = lookup_.SetOf(v[0], v[1], v[2]) & (0u - static_cast<uint32_t>(in));
  for (size_t a = 0; a < 3; ++a) {
    grid_[a][i] = static_cast<int32_t>(detail::GridCoordinate(static_cast<double>(v[a])));
  }
}

#if defined(__SSE2__)
// A point outside B is looked up at the nearest face and given list 0, rather than skipped.
[[gnu::always_inline]] inline int PointBinner::BinFour(uint32_t i, const float* p,
                                                       const Lanes& lanes) const {
  __m128 v[3];
  lanes::Transpose(p, v[0], v[1], v[2]);
  v[2] = ScaleZ(v[2], lanes.z_factor);
  __m128 in = _mm_castsi128_ps(_mm_set1_epi32(-1));
#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) {
    in = _mm_and_ps(in,
                    _mm_and_ps(_mm_cmpge_ps(v[a], lanes.lo[a]), _mm_cmple_ps(v[a], lanes.hi[a])));
    // maxps gives its second operand when the first is NaN: NaN goes to the lower bound.
    v[a] = _mm_min_ps(_mm_max_ps(v[a], lanes.lo[a]), lanes.hi[a]);
    // v · 2^20 is exact in float; cvtps2dq rounds it to nearest even, as llrint does.
    _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.grid[a] + i),
                     _mm_cvtps_epi32(_mm_mul_ps(v[a], lanes.grid_scale)));
  }
  lookup_.SetsOf(lanes.lookup, v[0], v[1], v[2], in, lanes.sets + i);
  return static_cast<int>(lanes::kBits[_mm_movemask_ps(in)]);
}
#endif

}  // namespace tessera
