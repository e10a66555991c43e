#include "core/classifier/masked_colour.h"

#include <algorithm>
#include <bit>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// f13-f30 of ComputeFeaturesOfPoints (ColourFeatures and ColourStats of voxel_features.cc),
// only the colour spaces asked for, with the same values.

namespace tessera {
namespace {

using Triples = std::span<const std::array<double, 3>>;

constexpr FeatureMask Bits(int first, int count) {
  FeatureMask m = 0;
  for (int i = first; i < first + count; ++i) m |= FeatureBit(i);
  return m;
}

// The deviations of ColourStats in voxel_features.cc (n − 1, around the means), the three
// channels in one pass, each channel's sum still in point order.
void ColourDeviations(Triples values, const double* mean, double* f) {
  double s0 = 0, s1 = 0, s2 = 0;
  for (const auto& v : values) {
    s0 += (v[0] - mean[0]) * (v[0] - mean[0]);
    s1 += (v[1] - mean[1]) * (v[1] - mean[1]);
    s2 += (v[2] - mean[2]) * (v[2] - mean[2]);
  }
  const double n = static_cast<double>(values.size());
  f[0] = std::sqrt(s0 / (n - 1));
  f[1] = std::sqrt(s1 / (n - 1));
  f[2] = std::sqrt(s2 / (n - 1));
}

// a / b and c / d, rounded as two divisions are (IEEE division is exact per lane).
inline void Divide(double a, double b, double c, double d, double& ab, double& cd) {
#if defined(__SSE2__)
  const __m128d q = _mm_div_pd(_mm_set_pd(c, a), _mm_set_pd(d, b));
  ab = _mm_cvtsd_f64(q);
  cd = _mm_cvtsd_f64(_mm_unpackhi_pd(q, q));
#else
  ab = a / b;
  cd = c / d;
#endif
}
inline void Divide(int a, int b, int c, int d, double& ab, double& cd) {
  Divide(static_cast<double>(a), static_cast<double>(b), static_cast<double>(c),
         static_cast<double>(d), ab, cd);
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

// c ? a : b without a branch (a compiler makes one of the ternary on doubles).
inline double Select(bool c, double a, double b) {
  const uint64_t m = 0 - static_cast<uint64_t>(c);
  return std::bit_cast<double>((std::bit_cast<uint64_t>(a) & m) |
                               (std::bit_cast<uint64_t>(b) & ~m));
}

// RgbToHsv and RgbToYCbCr of voxel_features.cc, operation for operation (so bit for bit, which
// the MaskedFeatures test checks), but inline, without branches (which channel is largest is a
// coin toss on real colours: the reference's branches cost more than its arithmetic), and with
// the two divisions of a point in one instruction. On whole numbers 0-255 the max, min, their
// difference and the reference's 60 (g − b), b − r, r − g are exact in int as in double.
struct Hsv {
  std::array<double, 3> operator()(const uint8_t* c) const {
    const int r = c[0], g = c[1], b = c[2];
    const int max = std::max(std::max(r, g), b), min = std::min(std::min(r, g), b);
    const int delta = max - min;
    const bool red = max == r, green = !red && max == g;
    // red ? 60 (g − b) : green ? b − r : r − g, with masks (a compiler branches on the ternary).
    const int is_red = -static_cast<int>(red), is_green = -static_cast<int>(green);
    const int numerator =
        (is_red & (60 * (g - b))) | (is_green & (b - r)) | (~(is_red | is_green) & (r - g));
    double q, s;  // numerator / delta, delta / max (0 / 1 = 0 for black, as the reference gives)
    Divide(numerator, delta > 0 ? delta : 1, delta, max > 0 ? max : 1, q, s);
    // q is never −0, so q + 0 is q, and + 360 · (q < 0) is the reference's "if (h < 0) h += 360".
    const double red_hue = q + 360.0 * static_cast<double>(q < 0);
    const double other_hue = 60 * (q + static_cast<double>(4 - 2 * green));
    const double h = Select(delta > 0, Select(red, red_hue, other_hue), 0.0);  // greys: 0
    return {h, s, kValue[static_cast<size_t>(max)]};
  }

  // max / 255.0 for each max (divided at compile time, rounded as at run time).
  static constexpr std::array<double, 256> kValue = [] {
    std::array<double, 256> v{};
    for (size_t m = 0; m < v.size(); ++m) v[m] = static_cast<double>(m) / 255.0;
    return v;
  }();
};

struct YCbCr {
  std::array<double, 3> operator()(const uint8_t* c) const {
    const double r = c[0], g = c[1], b = c[2];
    const double y = 0.299 * r + 0.587 * g + 0.114 * b;
    double cb, cr;
    Divide(b - y, 1.772, r - y, 1.402, cb, cr);
    return {y, 128 + cb, 128 + cr};
  }
};

// HSV and Y'CbCr: converted once, summed on the way, kept for the deviations.
template <typename Convert>
void ConvertedColourFeatures(const ScaledCloudView& cloud, std::span<const uint32_t> indices,
                             FeatureMask mask, int first, Convert convert,
                             std::vector<std::array<double, 3>>& buffer, double* f) {
  if (!Needs(mask, first, 6)) return;
  const std::span<std::array<double, 3>> values = Buffer(buffer, indices.size());
  double s0 = 0, s1 = 0, s2 = 0;  // in registers: an array here lands on the stack
  for (size_t k = 0; k < indices.size(); ++k) {
    const std::array<double, 3> v = convert(&cloud.rgb[3 * size_t{indices[k]}]);
    values[k] = v;
    s0 += v[0];
    s1 += v[1];
    s2 += v[2];
  }
  const double n = static_cast<double>(indices.size());
  const double mean[3] = {s0 / n, s1 / n, s2 / n};
  for (int ch = 0; ch < 3; ++ch) f[first + ch] = mean[ch];
  if (Needs(mask, first + 3, 3)) ColourDeviations(values, mean, f + first + 3);
}

}  // namespace

void ComputeMaskedColourFeatures(const ScaledCloudView& cloud, std::span<const uint32_t> indices,
                                 FeatureMask mask, FeatureScratch& scratch, double* f) {
  RgbFeatures(cloud, indices, mask, f);
  ConvertedColourFeatures(cloud, indices, mask, 18, Hsv{}, scratch.colours, f);
  ConvertedColourFeatures(cloud, indices, mask, 24, YCbCr{}, scratch.colours, f);
}

}  // namespace tessera
