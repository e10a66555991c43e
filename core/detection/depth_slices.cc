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
  // Without branches, as the points in no bin are scattered: bin `bins` takes them and gets
  // label 0. A product, not a division per point (a bin edge may move by a rounding error).
  std::vector<uint32_t> bin_of(n);
  std::vector<int> counts(bins + 1, 0);
  const double per_bin = 1.0 / a;
  const auto none = static_cast<uint32_t>(bins);
  for (size_t i = 0; i < n; ++i) {
    const double x = grid.X(i);
    const bool in = grid.usable[i] != 0 && x >= 0.0 && x < options.max_range;  // NaN: out
    const auto bin = std::min(static_cast<uint32_t>((in ? x : 0.0) * per_bin), none);
    bin_of[i] = in ? bin : none;
    ++counts[bin_of[i]];
  }
  std::copy_n(counts.begin(), bins, slices.histogram.begin());
  const std::vector<int> minima = SignificantMinima(slices.histogram, options.valley_ratio);
  slices.count = std::min<int>(static_cast<int>(minima.size()) + 1, 255);
  // Slice of each bin, and for the bins holding a cut the slice of their far half; the bin of no
  // slice has label 0 either way.
  std::vector<uint8_t> near_label(bins + 1, 0), far_label(bins + 1, 0);
  std::vector<double> middle(bins + 1, 0.0);
  size_t next = 0;
  for (size_t b = 0; b < bins; ++b) {
    while (next < minima.size() && static_cast<size_t>(minima[next]) < b) ++next;
    const int before = static_cast<int>(std::min<size_t>(next, 253));
    const bool cut_here = next < minima.size() && static_cast<size_t>(minima[next]) == b;
    near_label[b] = static_cast<uint8_t>(before + 1);
    far_label[b] = static_cast<uint8_t>((cut_here ? std::min(before + 1, 254) : before) + 1);
    middle[b] = (static_cast<double>(b) + 0.5) * a;
  }
  for (int m : minima) slices.cuts.push_back((m + 0.5) * a);
  slices.label.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t b = bin_of[i];
    const int far_half = grid.X(i) >= middle[b] ? 1 : 0;
    slices.label[i] =
        static_cast<uint8_t>(near_label[b] + far_half * (far_label[b] - near_label[b]));
  }
  return slices;
}

}  // namespace tessera::detection
