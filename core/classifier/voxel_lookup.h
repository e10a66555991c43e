#pragma once

// Which of a model's voxels hold a point, with no per-voxel test. Not part of the public
// interface.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/tessellation/tessellation.h"
#include "core/types/voxel_bounds.h"

namespace tessera {

// The voxels' faces cut each axis of B into slabs; the slabs of the three axes cut B into cells
// that every voxel either contains or misses, and each cell keeps the list of voxels containing
// it (lists shared between cells with the same voxels). Faces are turned into float thresholds
// that decide exactly as VoxelBounds::Contains decides on a float point converted to double, so
// the answer is Contains' answer, points on faces included.
//
// A point's slab on an axis comes from a table of fine bins: a bin no face comes near gives it
// directly; the few bins with a face in them compare the point with the faces.
class VoxelLookup {
 public:
  VoxelLookup() = default;
  VoxelLookup(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels);

  // The list of the voxels holding (x, y, z), a point inside the closed B as CropToBox decides
  // (in float). List 0 is empty. Neighbouring points mostly share a list.
  uint32_t SetOf(float x, float y, float z) const {
    const float v[3] = {x, y, z};
    uint32_t entry[3];
    for (size_t a = 0; a < 3; ++a) {
      const auto bin = static_cast<uint32_t>(static_cast<int32_t>((v[a] - lo_[a]) * inverse_[a]));
      entry[a] = table_[offset_[a] + bin];
    }
    return SetOfEntries(v, entry);
  }
#if defined(__SSE2__)
  // The constants of SetsOf in registers' form, made once per cloud: loaded from the object in
  // the loop, they would be loaded again after every store of the caller's (they are uint32).
  struct Lanes {
    __m128 lo[3], inverse[3];
    __m128i offset[3], nowhere[3];
  };
  Lanes MakeLanes() const {
    Lanes l;
    for (int a = 0; a < 3; ++a) {
      l.lo[a] = _mm_set1_ps(lo_[a]);
      l.inverse[a] = _mm_set1_ps(inverse_[a]);
      l.offset[a] = _mm_set1_epi32(static_cast<int>(offset_[a]));
      l.nowhere[a] = _mm_set1_epi32(static_cast<int>(nowhere_[a]));
    }
    return l;
  }

  // SetOf of four points given by their coordinates, x = (x0, x1, x2, x3) and so on, each
  // inside B; but a lane that `keep` has all zero gets list 0 whatever its point (so that the
  // caller need not test which points it keeps).
  [[gnu::always_inline]] void SetsOf(const Lanes& lanes, __m128 x, __m128 y, __m128 z, __m128 keep,
                                     uint32_t* sets) const {
    alignas(16) uint32_t index[3][4];
    const __m128 v[3] = {x, y, z};
    const __m128i mask = _mm_castps_si128(keep);
#pragma GCC unroll 3
    for (int a = 0; a < 3; ++a) {
      const __m128i bin =
          _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(v[a], lanes.lo[a]), lanes.inverse[a]));
      const __m128i in = _mm_add_epi32(bin, lanes.offset[a]);
      _mm_store_si128(
          reinterpret_cast<__m128i*>(index[a]),
          _mm_or_si128(_mm_and_si128(mask, in), _mm_andnot_si128(mask, lanes.nowhere[a])));
    }
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
      const uint32_t ex = table_[index[0][k]], ey = table_[index[1][k]], ez = table_[index[2][k]];
      if ((ex | ey | ez) & kNearFace) [[unlikely]] {
        alignas(16) float c[3][4];
        _mm_store_ps(c[0], x);
        _mm_store_ps(c[1], y);
        _mm_store_ps(c[2], z);
        sets[k] = SetOf(c[0][k], c[1][k], c[2][k]);
      } else {
        sets[k] = cell_sets_[ex + ey + ez];
      }
    }
  }
#endif
  // The number of lists, list 0 (the empty one) included.
  size_t set_count() const { return set_begin_.size() - 1; }
  // The voxels of list `set` (indices into the constructor's list), ascending.
  std::span<const uint32_t> Voxels(uint32_t set) const {
    return {set_voxels_.data() + set_begin_[set], set_voxels_.data() + set_begin_[set + 1]};
  }

 private:
  // An entry of the bin table: the point's slab times the axis' stride in the cell index, or,
  // for a bin with a face in it, kNearFace | the bin.
  static constexpr uint32_t kNearFace = 1u << 31;

  struct Axis {
    std::vector<float> faces;     // ascending, then +infinity
    std::vector<uint32_t> floor;  // per bin, a lower bound of the slab
    size_t steps = 0;             // the most faces near one bin
    size_t stride = 1;
    size_t slabs() const { return faces.size(); }  // faces plus the sentinel
    // The number of faces <= f, for a face f.
    size_t SlabOfFace(float f) const;
    size_t SlabNearFace(float v, uint32_t bin) const {
      size_t s = floor[bin];
      for (size_t k = 0; k < steps; ++k) s += static_cast<size_t>(v >= faces[s]);
      return s;
    }
  };

  void MakeAxis(size_t a, float lo, float hi, std::vector<float> faces);
  uint32_t SetOfEntries(const float* v, const uint32_t* entry) const {
    size_t cell = 0;
    for (size_t a = 0; a < 3; ++a) {
      cell += entry[a] & kNearFace
                  ? axes_[a].SlabNearFace(v[a], entry[a] & ~kNearFace) * axes_[a].stride
                  : entry[a];
    }
    return cell_sets_[cell];
  }

  Axis axes_[3];
  // The three axes' bin tables one after the other; the fourth lane is a dummy.
  alignas(16) float lo_[4] = {0, 0, 0, 0};
  alignas(16) float inverse_[4] = {0, 0, 0, 0};
  alignas(16) uint32_t offset_[4] = {0, 0, 0, 0};
  // Per axis, a table entry whose three add up to the cell past the last, whose list is 0.
  uint32_t nowhere_[3] = {0, 0, 0};
  std::vector<uint32_t> table_;
  std::vector<uint32_t> cell_sets_;   // per cell (x fastest), its voxel list
  std::vector<uint32_t> set_begin_;   // list i is set_voxels_[set_begin_[i], set_begin_[i+1])
  std::vector<uint32_t> set_voxels_;  // list 0 is empty
};

}  // namespace tessera
