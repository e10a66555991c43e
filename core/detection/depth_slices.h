#pragma once

#include <cstdint>
#include <vector>

#include "core/detection/depth_grid.h"
#include "core/detection/detector_options.h"

namespace tessera::detection {

// Sec. 3.1's depth slices: the usable points' histogram along x (bins of a = slice_thickness),
// its significant local minima, and the cloud re-sliced at them. Slices are numbered from the
// sensor outwards, so "slices in front" of slice s are those below s.
struct DepthSlices {
  std::vector<int64_t> histogram;  // points per bin, bin i = [i a, (i + 1) a)
  std::vector<double> cuts;        // x of the cuts (centres of the minimum bins), increasing
  // Per grid pixel: 1 + the slice of its point, 0 = not usable. Binary image I_s = (label == s +
  // 1).
  std::vector<uint8_t> label;
  int count = 0;  // number of slices (cuts + 1)
};

// The local minima of `histogram` that are significant: at most `valley_ratio` times the lower
// of the highest bins between it and the neighbouring minima. Plateaus count once (their middle
// bin). Returns bin indices, increasing.
std::vector<int> SignificantMinima(const std::vector<int64_t>& histogram, double valley_ratio);

DepthSlices SliceByDepth(const DepthGrid& grid, const CandidateOptions& options);

}  // namespace tessera::detection
