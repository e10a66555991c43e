#include "core/classifier/point_binner.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/features/preprocess.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// Neighbouring points of a scan mostly fall in the same voxels, so Bin lays the points out in
// runs sharing one voxel list (one look-up and no branch per point, but at the change of run),
// and then appends each run to each voxel of its list. A point outside B is looked up at the
// nearest face and not kept, rather than skipped. With SSE2 four points go through each step at
// once; every lane computes what the scalar code computes, so the results are the same.

namespace tessera {
namespace {

// v in [lo, hi], NaN going to lo (std::clamp lets NaN through); minss and maxss, no branch.
float Clamp(float v, float lo, float hi) { return std::min(hi, std::max(lo, v)); }

// The number of bits set in 0..15.
constexpr int kBits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

// z if the point is finite, else NaN (0 · ±inf and 0 · NaN are NaN), without a branch.
float ZIfFinite(const float* p) { return p[2] + (p[0] * 0.0f + p[1] * 0.0f + p[2] * 0.0f); }

#if defined(__SSE2__)
// Four points' coordinates from the 12 floats at p: x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3.
[[gnu::always_inline]] inline void Transpose(const float* p, __m128& x, __m128& y, __m128& z) {
  const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4), c = _mm_loadu_ps(p + 8);
  const __m128 x2y2x3y3 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 3, 2));
  const __m128 y0z0y1z1 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));
  x = _mm_shuffle_ps(a, x2y2x3y3, _MM_SHUFFLE(2, 0, 3, 0));
  y = _mm_shuffle_ps(y0z0y1z1, x2y2x3y3, _MM_SHUFFLE(3, 1, 2, 0));
  z = _mm_shuffle_ps(y0z0y1z1, c, _MM_SHUFFLE(3, 0, 3, 1));
}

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
    Transpose(xyz + 3 * i, x, y, z);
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
};
#endif

struct PointBinner::Runs {
  uint32_t* points;  // run_points_
  Run* closed;       // runs_
  size_t count = 0;  // runs closed so far
  int64_t kept = 0;
  uint32_t open = 0, begin = 0, end = 0;  // the open run: list, points[begin, end)

  // `list` is 0 for a point the crop drops: it only closes the open run.
  [[gnu::always_inline]] void Add(uint32_t i, uint32_t list) {
    if (list != open) {
      if (open != 0) closed[count++] = {open, begin, end};
      open = list;
      begin = end;
    }
    points[end] = i;
    end += static_cast<uint32_t>(list != 0);
  }
};

PointBinner::PointBinner(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels)
    : lookup_(box, voxels),
      half_depth_(FloatAtMost(box.box_depth / 2.0)),
      half_width_(FloatAtMost(box.box_width / 2.0)),
      top_(FloatAtMost(box.box_height)),
      voxels_(voxels.size()) {}

void PointBinner::Bin(const ScaledCloudView& cloud, uint32_t count) {
  if (run_points_.size() < size_t{count} + kBlock) run_points_.resize(size_t{count} + kBlock);
  if (runs_.size() < size_t{count} + 1) runs_.resize(size_t{count} + 1);  // a run per point at most
  Runs runs{run_points_.data(), runs_.data()};
  uint32_t i = 0;
#if defined(__SSE2__)
  const Lanes lanes{lookup_.MakeLanes(),
                    _mm_set1_pd(cloud.z_factor),
                    {_mm_set1_ps(-half_depth_), _mm_set1_ps(-half_width_), _mm_setzero_ps()},
                    {_mm_set1_ps(half_depth_), _mm_set1_ps(half_width_), _mm_set1_ps(top_)}};
  for (; i + 4 <= count; i += 4) BinFour(runs, i, cloud.xyz + 3 * size_t{i}, lanes);
#endif
  for (; i < count; ++i) BinOne(runs, i, cloud);
  if (runs.open != 0) runs.closed[runs.count++] = {runs.open, runs.begin, runs.end};
  kept_ = runs.kept;
  Distribute({runs_.data(), runs.count});
}

[[gnu::always_inline]] inline void PointBinner::BinOne(Runs& runs, uint32_t i,
                                                       const ScaledCloudView& cloud) const {
  const float* p = cloud.xyz + 3 * size_t{i};
  const float x = p[0], y = p[1], z = cloud.ScaledZ(p[2]);
  // CropToBox's test; NaN fails it too, as CropToBox drops non-finite points first.
  const bool in =
      (std::abs(x) <= half_depth_) & (std::abs(y) <= half_width_) & (z >= 0.0f) & (z <= top_);
  runs.kept += in;
  const uint32_t list = lookup_.SetOf(Clamp(x, -half_depth_, half_depth_),
                                      Clamp(y, -half_width_, half_width_), Clamp(z, 0.0f, top_));
  runs.Add(i, list & (0u - static_cast<uint32_t>(in)));
}

#if defined(__SSE2__)
[[gnu::always_inline]] inline void PointBinner::BinFour(Runs& runs, uint32_t i, const float* p,
                                                        const Lanes& lanes) const {
  __m128 v[3];
  Transpose(p, v[0], v[1], v[2]);
  v[2] = ScaleZ(v[2], lanes.z_factor);
  __m128 in = _mm_castsi128_ps(_mm_set1_epi32(-1));
#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) {
    in = _mm_and_ps(in,
                    _mm_and_ps(_mm_cmpge_ps(v[a], lanes.lo[a]), _mm_cmple_ps(v[a], lanes.hi[a])));
    // maxps gives its second operand when the first is NaN: NaN goes to the lower bound.
    v[a] = _mm_min_ps(_mm_max_ps(v[a], lanes.lo[a]), lanes.hi[a]);
  }
  runs.kept += kBits[_mm_movemask_ps(in)];
  uint32_t sets[4];
  lookup_.SetsOf(lanes.lookup, v[0], v[1], v[2], in, sets);
#pragma GCC unroll 4
  for (uint32_t k = 0; k < 4; ++k) runs.Add(i + k, sets[k]);
}
#endif

// Copies in blocks of kBlock points, some past a run's end into the buffers' slack (to be
// overwritten by the next run or ignored).
void PointBinner::Distribute(std::span<const Run> runs) {
  for (auto& v : voxels_) v.size = 0;
  for (const Run& run : runs) {
    const uint32_t length = run.end - run.begin;
    for (const uint32_t v : lookup_.Voxels(run.set)) {
      VoxelPoints& to = voxels_[v];
      if (to.buffer.size() < to.size + length + kBlock) [[unlikely]] {
        to.buffer.resize(2 * (to.size + length + kBlock));  // grows until the largest cloud fits
      }
      uint32_t* out = to.buffer.data() + to.size;
      for (uint32_t k = run.begin; k < run.end; k += kBlock, out += kBlock) {
        std::memcpy(out, &run_points_[k], kBlock * sizeof(uint32_t));  // fixed size: inlined
      }
      to.size += length;
    }
  }
}

}  // namespace tessera
