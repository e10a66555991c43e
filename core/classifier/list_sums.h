#pragma once

// The exact sums of the points of each voxel list (VoxelLookup): every point is added once, into
// its list (core/features/grouped_sums.h), and a voxel's sums are then those of the lists
// holding it. Not part of the public interface.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/classifier/point_binner.h"
#include "core/features/grouped_sums.h"

namespace tessera {

class ListSummer {
 public:
  // Groups the kept points of the last Bin by list and sums each list's points (the colour
  // groups from `rgb`, one byte triple per point, which must not be null when asked for).
  // Throws std::invalid_argument when the cloud has so many points that a 64-bit sum could
  // overflow.
  void Sum(const PointBinner& binner, const uint8_t* rgb, uint32_t groups);

  // The lists holding a kept point, and each list's sums (indexed by list).
  std::span<const uint32_t> filled() const { return filled_; }
  const ListSums& sums(uint32_t list) const { return sums_[list]; }
  // The grid coordinates along `axis` of the points of `list` (in no particular order, but the
  // same on each axis).
  std::span<const int32_t> Coordinates(uint32_t list, size_t axis) const {
    const std::vector<int32_t>& v = axis == 0 ? x_ : axis == 1 ? y_ : z_;
    return {v.data() + start_[list], v.data() + start_[list + 1]};
  }

 private:
  void Group(const PointBinner& binner, const uint8_t* rgb, uint32_t groups);
  void Scatter(const uint32_t* sets, size_t count, size_t lists,
               const std::array<std::vector<int32_t>, 3>& grid, const uint8_t* rgb);
  static constexpr size_t kLanes = 4;

  std::vector<uint32_t> start_, counts_, filled_;
  std::vector<ListSums> sums_;
  // The points' grid coordinates and colours (packed R | G << 8 | B << 16) and H and S codes,
  // grouped by list.
  std::vector<int32_t> x_, y_, z_, rgb_, hue_, saturation_;
};

}  // namespace tessera
