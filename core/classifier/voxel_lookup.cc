#include "core/classifier/voxel_lookup.h"

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace tessera {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Bins per axis: 0.15 mm in x and y, 0.44 mm in z for the default B, so that few bins have a
// face in them; the tables take 48 kB.
constexpr size_t kBins = 4096;
constexpr size_t kMaxCells = 1u << 24;  // far above what the default tessellations give

// The smallest float >= v, so that for every float x: x >= result exactly when double(x) >= v.
float FloatAtOrAbove(double v) {
  constexpr auto kMax = static_cast<double>(std::numeric_limits<float>::max());
  if (v > kMax) return kInfinity;
  if (v < -kMax) return -kInfinity;
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, kInfinity);
  return f;
}

// The smallest float > v: x < result exactly when double(x) <= v.
float FloatAbove(double v) {
  const float f = FloatAtOrAbove(v);
  return static_cast<double>(f) == v ? std::nextafter(f, kInfinity) : f;
}

// One axis of a voxel as a half-open float range [lo, hi) that holds exactly the floats
// Contains accepts, cut to the points' range [axis_lo, axis_hi].
struct Range {
  float lo, hi;
  bool empty() const { return !(lo < hi); }
};
Range FloatRange(double lo, double hi, bool closed, float axis_lo, float axis_hi) {
  Range r{FloatAtOrAbove(lo), closed ? FloatAbove(hi) : FloatAtOrAbove(hi)};
  r.lo = std::max(r.lo, axis_lo);
  r.hi = std::min(r.hi, std::nextafter(axis_hi, kInfinity));
  return r;
}

using Bits = std::vector<uint64_t>;

void SetBit(Bits& bits, size_t words, size_t row, size_t bit) {
  bits[row * words + bit / 64] |= uint64_t{1} << (bit % 64);
}

// A voxel's cells: slabs [lo, hi) on each axis.
struct SlabRange {
  size_t lo[3], hi[3];
};

struct CellTables {
  std::vector<uint32_t> cell_sets, set_begin, set_voxels;
};

// cover[a] has one row of `words` per slab of axis a: the voxels spanning that slab.
std::array<Bits, 3> Cover(const size_t slabs[3], const std::vector<SlabRange>& ranges,
                          const std::vector<bool>& holds, size_t words) {
  std::array<Bits, 3> cover;
  for (size_t a = 0; a < 3; ++a) cover[a].assign(slabs[a] * words, 0);
  for (size_t v = 0; v < ranges.size(); ++v) {
    if (!holds[v]) continue;
    for (size_t a = 0; a < 3; ++a) {
      for (size_t s = ranges[v].lo[a]; s < ranges[v].hi[a]; ++s) SetBit(cover[a], words, s, v);
    }
  }
  return cover;
}

// Gives each cell the list of the voxels spanning it on all three axes; equal lists are shared.
CellTables BuildCells(const size_t slabs[3], const std::vector<SlabRange>& ranges,
                      const std::vector<bool>& holds) {
  const size_t cells = slabs[0] * slabs[1] * slabs[2];
  if (cells > kMaxCells) {
    throw std::invalid_argument("the model's voxels cut the box into more than " +
                                std::to_string(kMaxCells) + " cells");
  }
  const size_t words = (ranges.size() + 63) / 64;
  const std::array<Bits, 3> cover = Cover(slabs, ranges, holds, words);
  CellTables t;
  t.cell_sets.assign(cells, 0);
  t.set_begin = {0, 0};  // list 0: no voxel
  std::unordered_map<std::string, uint32_t> ids;
  ids.emplace(std::string(words * 8, '\0'), 0);
  Bits yz(words), xyz(words);
  std::string key(words * 8, '\0');
  for (size_t z = 0; z < slabs[2]; ++z) {
    for (size_t y = 0; y < slabs[1]; ++y) {
      uint64_t any = 0;
      for (size_t w = 0; w < words; ++w) {
        yz[w] = cover[1][y * words + w] & cover[2][z * words + w];
        any |= yz[w];
      }
      if (any == 0) continue;  // the whole row stays list 0
      for (size_t x = 0; x < slabs[0]; ++x) {
        for (size_t w = 0; w < words; ++w) xyz[w] = yz[w] & cover[0][x * words + w];
        std::memcpy(key.data(), xyz.data(), words * 8);
        const auto [it, added] =
            ids.try_emplace(key, static_cast<uint32_t>(t.set_begin.size() - 1));
        if (added) {
          for (size_t v = 0; v < ranges.size(); ++v) {
            if (xyz[v / 64] >> (v % 64) & 1) t.set_voxels.push_back(static_cast<uint32_t>(v));
          }
          t.set_begin.push_back(static_cast<uint32_t>(t.set_voxels.size()));
        }
        t.cell_sets[(z * slabs[1] + y) * slabs[0] + x] = it->second;
      }
    }
  }
  return t;
}

}  // namespace

void VoxelLookup::MakeAxis(size_t a, float lo, float hi, std::vector<float> faces) {
  Axis& axis = axes_[a];
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  axis.faces = std::move(faces);
  axis.faces.push_back(kInfinity);
  const double range = static_cast<double>(hi) - static_cast<double>(lo);
  lo_[a] = lo;
  inverse_[a] = static_cast<float>(static_cast<double>(kBins) / range);
  const double width = 1.0 / static_cast<double>(inverse_[a]);
  // Bins to spare for the rounding of the bin index of a point on B's upper face, which is at
  // most kBins (1 + 3 · 2^-24).
  const auto bins = std::max(static_cast<size_t>(std::ceil(range / width)), size_t{kBins}) + 2;
  axis.floor.resize(bins);
  offset_[a] = static_cast<uint32_t>(table_.size());
  table_.resize(table_.size() + bins);
  // A point whose bin index rounds into bin b lies in b widened by a hair, far less than this
  // margin. Its slab is at least the number of faces below the widened start, and more only if
  // a face lies in the widened bin.
  const double margin = 1e-6 * range;
  auto faces_to = [&axis](double v) {
    return static_cast<size_t>(
        std::upper_bound(axis.faces.begin(), axis.faces.end() - 1, v,
                         [](double x, float f) { return x < static_cast<double>(f); }) -
        axis.faces.begin());
  };
  for (size_t b = 0; b < bins; ++b) {
    const double start = static_cast<double>(lo) + static_cast<double>(b) * width;
    axis.floor[b] = static_cast<uint32_t>(faces_to(start - margin));
    const size_t near = faces_to(start + width + margin) - axis.floor[b];
    axis.steps = std::max(axis.steps, near);
    table_[offset_[a] + b] = near == 0 ? axis.floor[b] : kNearFace | static_cast<uint32_t>(b);
  }
}

size_t VoxelLookup::Axis::SlabOfFace(float f) const {
  return static_cast<size_t>(std::upper_bound(faces.begin(), faces.end() - 1, f) - faces.begin());
}

VoxelLookup::VoxelLookup(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels) {
  if (voxels.size() >= std::numeric_limits<uint32_t>::max()) {
    throw std::invalid_argument("VoxelLookup: too many voxels");
  }
  // The float bounds CropToBox keeps points within.
  const float hd = static_cast<float>(box.box_depth / 2.0),
              hw = static_cast<float>(box.box_width / 2.0),
              top = static_cast<float>(box.box_height);
  const float axis_lo[3] = {-hd, -hw, 0.0f}, axis_hi[3] = {hd, hw, top};
  std::vector<std::array<Range, 3>> ranges(voxels.size());
  std::vector<float> faces[3];
  std::vector<bool> holds(voxels.size(), true);
  for (size_t v = 0; v < voxels.size(); ++v) {
    const VoxelBounds& b = voxels[v];
    ranges[v] = {FloatRange(b.x0, b.x1, b.closed_x1, axis_lo[0], axis_hi[0]),
                 FloatRange(b.y0, b.y1, b.closed_y1, axis_lo[1], axis_hi[1]),
                 FloatRange(b.z0, b.z1, b.closed_z1, axis_lo[2], axis_hi[2])};
    for (size_t a = 0; a < 3; ++a) holds[v] = holds[v] && !ranges[v][a].empty();
    if (!holds[v]) continue;  // outside B: never holds a point
    for (size_t a = 0; a < 3; ++a) {
      faces[a].push_back(ranges[v][a].lo);
      faces[a].push_back(ranges[v][a].hi);
    }
  }
  for (size_t a = 0; a < 3; ++a) MakeAxis(a, axis_lo[a], axis_hi[a], std::move(faces[a]));
  std::vector<SlabRange> slab_ranges(voxels.size());
  for (size_t v = 0; v < voxels.size(); ++v) {
    if (!holds[v]) continue;
    for (size_t a = 0; a < 3; ++a) {
      slab_ranges[v].lo[a] = axes_[a].SlabOfFace(ranges[v][a].lo);
      slab_ranges[v].hi[a] = axes_[a].SlabOfFace(ranges[v][a].hi);
    }
  }
  const size_t slabs[3] = {axes_[0].slabs(), axes_[1].slabs(), axes_[2].slabs()};
  CellTables t = BuildCells(slabs, slab_ranges, holds);  // refuses too many cells
  axes_[1].stride = slabs[0];
  axes_[2].stride = slabs[0] * slabs[1];
  for (size_t a = 1; a < 3; ++a) {
    for (size_t b = 0; b < axes_[a].floor.size(); ++b) {
      uint32_t& entry = table_[offset_[a] + b];
      if (!(entry & kNearFace)) entry = static_cast<uint32_t>(entry * axes_[a].stride);
    }
  }
  cell_sets_ = std::move(t.cell_sets);
  nowhere_[0] = static_cast<uint32_t>(table_.size());
  table_.push_back(static_cast<uint32_t>(cell_sets_.size()));
  nowhere_[1] = nowhere_[2] = static_cast<uint32_t>(table_.size());
  table_.push_back(0);
  cell_sets_.push_back(0);
  set_begin_ = std::move(t.set_begin);
  set_voxels_ = std::move(t.set_voxels);
}

}  // namespace tessera
