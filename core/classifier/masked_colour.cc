#include "core/classifier/masked_colour.h"

#include <algorithm>
#include <cmath>

#include "core/classifier/colour_conversion.h"

// f13-f30 of ComputeFeaturesOfPoints (ColourFeatures and ColourStats of voxel_features.cc),
// only the colour spaces asked for, with the same values.

namespace tessera {
namespace {

constexpr FeatureMask Bits(int first, int count) {
  FeatureMask m = 0;
  for (int i = first; i < first + count; ++i) m |= FeatureBit(i);
  return m;
}

bool Needs(FeatureMask mask, int first, int count) { return (mask & Bits(first, count)) != 0; }

// Means from integer sums: the reference's double sums of integers below 2^53 are exact too.
void RgbFeatures(const ScaledCloudView& cloud, std::span<const uint32_t> indices, FeatureMask mask,
                 double* f) {
  if (!Needs(mask, 12, 6)) return;
  uint64_t r = 0, g = 0, b = 0;
  for (const uint32_t i : indices) {
    const uint8_t* c = &cloud.rgb[3 * size_t{i}];
    r += c[0];
    g += c[1];
    b += c[2];
  }
  const double n = static_cast<double>(indices.size());
  const double mean[3] = {static_cast<double>(r) / n, static_cast<double>(g) / n,
                          static_cast<double>(b) / n};
  for (int k = 0; k < 3; ++k) f[12 + k] = mean[k];
  if (!Needs(mask, 15, 3)) return;
  double sr = 0, sg = 0, sb = 0;
  for (const uint32_t i : indices) {
    const uint8_t* c = &cloud.rgb[3 * size_t{i}];
    const double dr = c[0] - mean[0], dg = c[1] - mean[1], db = c[2] - mean[2];
    sr += dr * dr;
    sg += dg * dg;
    sb += db * db;
  }
  f[15] = std::sqrt(sr / (n - 1));
  f[16] = std::sqrt(sg / (n - 1));
  f[17] = std::sqrt(sb / (n - 1));
}

// HSV and Y'CbCr means and deviations from the points' converted values (ConvertColours),
// each channel summed in point order as ColourStats sums it.
void ConvertedColourFeatures(std::span<const uint32_t> indices, FeatureMask mask, int first,
                             const std::vector<std::array<double, 3>>& converted, double* f) {
  if (!Needs(mask, first, 6)) return;
  double s0 = 0, s1 = 0, s2 = 0;  // in registers: an array here lands on the stack
  for (const uint32_t i : indices) {
    const std::array<double, 3>& v = converted[i];
    s0 += v[0];
    s1 += v[1];
    s2 += v[2];
  }
  const double n = static_cast<double>(indices.size());
  const double mean[3] = {s0 / n, s1 / n, s2 / n};
  for (int ch = 0; ch < 3; ++ch) f[first + ch] = mean[ch];
  if (!Needs(mask, first + 3, 3)) return;
  double d0 = 0, d1 = 0, d2 = 0;  // the deviations of ColourStats: n − 1, around the means
  for (const uint32_t i : indices) {
    const std::array<double, 3>& v = converted[i];
    d0 += (v[0] - mean[0]) * (v[0] - mean[0]);
    d1 += (v[1] - mean[1]) * (v[1] - mean[1]);
    d2 += (v[2] - mean[2]) * (v[2] - mean[2]);
  }
  f[first + 3] = std::sqrt(d0 / (n - 1));
  f[first + 4] = std::sqrt(d1 / (n - 1));
  f[first + 5] = std::sqrt(d2 / (n - 1));
}

// Converts the runs of kRun points that hold a marked one: whole runs keep the vectors full.
using Converter = void (*)(const uint8_t*, size_t, std::array<double, 3>*);
void ConvertMarked(const ScaledCloudView& cloud, std::span<const uint8_t> marked, Converter convert,
                   std::vector<std::array<double, 3>>& out) {
  constexpr size_t kRun = 32;
  if (out.size() < marked.size()) out.resize(marked.size());
  for (size_t i = 0; i < marked.size(); i += kRun) {
    const size_t n = std::min(kRun, marked.size() - i);
    const std::span<const uint8_t> run = marked.subspan(i, n);
    if (std::ranges::find(run, uint8_t{1}) == run.end()) continue;
    convert(&cloud.rgb[3 * i], n, &out[i]);
  }
}

}  // namespace

bool NeedsConversion(FeatureMask mask) {
  return Needs(mask, kHsvFirst, 6) || Needs(mask, kYCbCrFirst, 6);
}

void MarkForConversion(std::span<const uint32_t> indices, ConvertedColours& colours) {
  for (const uint32_t i : indices) colours.marked[i] = 1;
}

void ConvertMarkedColours(const ScaledCloudView& cloud, FeatureMask mask,
                          ConvertedColours& colours) {
  if (Needs(mask, kHsvFirst, 6)) ConvertMarked(cloud, colours.marked, ConvertToHsv, colours.hsv);
  if (Needs(mask, kYCbCrFirst, 6))
    ConvertMarked(cloud, colours.marked, ConvertToYCbCr, colours.ycbcr);
}

void ComputeMaskedColourFeatures(const ScaledCloudView& cloud, std::span<const uint32_t> indices,
                                 FeatureMask mask, FeatureScratch& scratch, double* f) {
  RgbFeatures(cloud, indices, mask, f);
  ConvertedColourFeatures(indices, mask, kHsvFirst, scratch.converted.hsv, f);
  ConvertedColourFeatures(indices, mask, kYCbCrFirst, scratch.converted.ycbcr, f);
}

}  // namespace tessera
