#pragma once

// The exact sums of points grouped into runs, one run per group (a voxel list of the real-time
// classifier, a voxel of a feature row): the moments every feature but f7 and f8 follows from,
// in 64 bits, added several lanes at once (grouped_sums.cc). Internal to core.

#include <array>
#include <cstdint>
#include <span>

#include "core/features/voxel_moments.h"

namespace tessera {

// What a group's features need summed.
enum SumGroup : uint32_t {
  kGeometrySums = 1,  // Σ q and Σ q_a q_b
  kExtentSums = 2,    // min and max q
  kRgbSums = 4,
  kHsvSums = 8,
  kYCbCrSums = 16,
};
uint32_t SumGroupsOf(FeatureMask mask);  // colour groups included; drop them without colour
constexpr uint32_t kAllSums = kGeometrySums | kExtentSums | kRgbSums | kHsvSums | kYCbCrSums;

// The sums of one group, as detail::VoxelMoments holds them but in 64 bits.
struct ListSums {
  int64_t n = 0;
  std::array<int64_t, 3> sum{};
  std::array<int64_t, 6> cross{};
  std::array<int32_t, 3> lo{}, hi{};
  std::array<int64_t, detail::kChannels> colour{}, colour_sq{};
};

// Adds the sums of `groups` of `list` into `m`.
void AddListSums(const ListSums& list, uint32_t groups, detail::VoxelMoments& m);

// The points' grid coordinates and colours (packed R | G << 8 | B << 16) and H and S codes
// (detail::HueCode, SaturationCode), each group's a run [start[g], start[g + 1]); the colour
// columns may be null when no colour group is summed.
struct GroupedPoints {
  const int32_t *x, *y, *z, *rgb, *hue, *saturation;
};

// Into sums[g] for each g of `lists`, the sums of `groups` of its run, taken in pieces of at most
// `chunk` points: chunk · largest² must stay below 2^53, where largest bounds every coordinate
// and colour code (detail::kLargestColourCode).
void SumLists(const GroupedPoints& p, uint32_t groups, const uint32_t* start,
              std::span<const uint32_t> lists, size_t chunk, ListSums* sums);

// The largest chunk for coordinates of at most `largest_coordinate` grid units.
size_t ExactChunk(int64_t largest_coordinate);

}  // namespace tessera
