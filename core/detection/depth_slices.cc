#include "core/detection/depth_slices.h"

#include <algorithm>
#include <cmath>

namespace tessera::detection {
namespace {

// Bins that are no higher than either neighbour and lower than at least one; of a plateau of
// equal bins only the middle one.
std::vector<int> LocalMinima(const std::vector<int64_t>& h) {
  std::vector<int> minima;
  const int n = static_cast<int>(h.size());
  int i = 1;
  while (i < n - 1) {
    int j = i;
    while (j + 1 < n - 1 && h[static_cast<size_t>(j + 1)] == h[static_cast<size_t>(i)]) ++j;
    const int64_t left = h[static_cast<size_t>(i - 1)];
    const int64_t right = h[static_cast<size_t>(j + 1)];
    const int64_t value = h[static_cast<size_t>(i)];
    if (value <= left && value <= right && (value < left || value < right))
      minima.push_back((i + j) / 2);
    i = j + 1;
  }
  return minima;
}

int64_t PeakBetween(const std::vector<int64_t>& h, int from, int to) {
  int64_t peak = 0;
  for (int i = std::max(from, 0); i <= std::min(to, static_cast<int>(h.size()) - 1); ++i)
    peak = std::max(peak, h[static_cast<size_t>(i)]);
  return peak;
}

}  // namespace

std::vector<int> SignificantMinima(const std::vector<int64_t>& histogram, double valley_ratio) {
  std::vector<int> minima = LocalMinima(histogram);
  // Drop the least significant minimum until all remaining ones pass: dropping one merges its
  // two neighbouring objects, which changes the peaks its neighbours are judged against.
  while (!minima.empty()) {
    size_t worst = minima.size();
    double worst_ratio = valley_ratio;
    for (size_t k = 0; k < minima.size(); ++k) {
      const int from = k == 0 ? 0 : minima[k - 1];
      const int to =
          k + 1 == minima.size() ? static_cast<int>(histogram.size()) - 1 : minima[k + 1];
      const int64_t lower_peak =
          std::min(PeakBetween(histogram, from, minima[k]), PeakBetween(histogram, minima[k], to));
      const double value = static_cast<double>(histogram[static_cast<size_t>(minima[k])]);
      const double ratio = lower_peak > 0 ? value / static_cast<double>(lower_peak) : 1.0;
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst = k;
      }
    }
    if (worst == minima.size()) break;
    minima.erase(minima.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  return minima;
}

DepthSlices SliceByDepth(const DepthGrid& grid, const CandidateOptions& options) {
  DepthSlices slices;
  const double a = options.slice_thickness;
  const size_t bins = static_cast<size_t>(std::ceil(options.max_range / a));
  slices.histogram.assign(bins, 0);
  const size_t n = grid.usable.size();
  std::vector<int32_t> bin_of(n, -1);
  for (size_t i = 0; i < n; ++i) {
    if (!grid.usable[i]) continue;
    const double x = grid.X(i);
    if (!(x >= 0.0) || x >= options.max_range) continue;
    const auto bin = static_cast<size_t>(x / a);
    if (bin >= bins) continue;
    bin_of[i] = static_cast<int32_t>(bin);
    ++slices.histogram[bin];
  }
  const std::vector<int> minima = SignificantMinima(slices.histogram, options.valley_ratio);
  slices.count = std::min<int>(static_cast<int>(minima.size()) + 1, 255);
  // Slice of each bin, and for the bins holding a cut the slice of their far half.
  std::vector<uint8_t> near_label(bins), far_label(bins);
  size_t next = 0;
  for (size_t b = 0; b < bins; ++b) {
    while (next < minima.size() && static_cast<size_t>(minima[next]) < b) ++next;
    const int before = static_cast<int>(std::min<size_t>(next, 253));
    const bool cut_here = next < minima.size() && static_cast<size_t>(minima[next]) == b;
    near_label[b] = static_cast<uint8_t>(before + 1);
    far_label[b] = static_cast<uint8_t>((cut_here ? std::min(before + 1, 254) : before) + 1);
  }
  for (int m : minima) slices.cuts.push_back((m + 0.5) * a);
  slices.label.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const int32_t b = bin_of[i];
    if (b < 0) continue;
    const auto bb = static_cast<size_t>(b);
    const bool far_half = grid.X(i) >= (b + 0.5) * a;
    slices.label[i] = far_half ? far_label[bb] : near_label[bb];
  }
  return slices;
}

}  // namespace tessera::detection
