#pragma once

// Exact sums over a voxel's points, from which every feature but f7 and f8 follows, and the
// per-point passes of f7 and f8 (docs/features.md, Exact sums). Coordinates are taken on a grid
// of 2^-20 m and colours as integer codes, so that every sum is a sum of integers: the same
// whatever the order or grouping in which the points are added. That lets the real-time
// classifier add each point once into the sums of its voxel list and each voxel add up its
// lists' sums, and still give the training side's values bit for bit. Internal to core
// (core/features and core/classifier).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tessera {

// Bit f set: feature f (0-based, f1 is 0) is wanted.
using FeatureMask = uint32_t;
constexpr FeatureMask FeatureBit(int feature) { return FeatureMask{1} << feature; }
constexpr FeatureMask kAllFeatures = (FeatureMask{1} << 30) - 1;
constexpr FeatureMask FeatureBits(int first, int count) {
  FeatureMask m = 0;
  for (int i = first; i < first + count; ++i) m |= FeatureBit(i);
  return m;
}

namespace detail {

__extension__ typedef __int128 Int128;  // GCC's; ISO C++ has no 128-bit integer

// A coordinate on the grid: v · 2^20 rounded to the nearest integer (ties to even), exact for
// |v| < 2^43 m. A float's own rounding to nearest even gives the same integer (v · 2^20 is exact
// in float), which is what the classifier's vector code uses.
constexpr double kGridUnit = 0x1p-20;  // metres
// v rounded to the nearest integer, ties to even (the default rounding mode), inline.
inline int64_t RoundToInteger(double v) {
#if defined(__SSE2__)
  return _mm_cvtsd_si64(_mm_set_sd(v));
#else
  return std::llrint(v);
#endif
}
inline int64_t GridCoordinate(double v) { return RoundToInteger(v * 0x1p20); }
using GridPoint = std::array<int64_t, 3>;

// A point's colour as nine integers, value = offset + code / scale:
//   R, G, B as they are; H in 1/4096 degree and S in 2^-20, each the exact quotient rounded
//   half up; V as max(R, G, B) (V = max / 255); Y' = (299 R + 587 G + 114 B) / 1000;
//   Cb = 128 + (1000 B − 1000 Y') / 1772; Cr = 128 + (1000 R − 1000 Y') / 1402.
enum ColourChannel : int {
  kRed,
  kGreen,
  kBlue,
  kHue,
  kSaturation,
  kValue,
  kLuma,
  kBlueDifference,
  kRedDifference,
  kChannels
};
using ColourCode = std::array<int32_t, kChannels>;
inline constexpr std::array<double, kChannels> kCodeScale = {1,   1,    1,    4096, 0x1p20,
                                                             255, 1000, 1772, 1402};
inline constexpr std::array<double, kChannels> kCodeOffset = {0, 0, 0, 0, 0, 0, 0, 128, 128};
ColourCode EncodeColour(const uint8_t* rgb);
constexpr int64_t kLargestColourCode = int64_t{360} * 4096;  // H's bound; the others' are lower
// The H and S codes alone (EncodeColour's), for the classifier's vector code to be checked by.
int32_t HueCode(int r, int g, int b);
int32_t SaturationCode(int r, int g, int b);
// Y' and the two differences, 1000 times their value without the offset: exact integers.
inline int32_t LumaCode(int r, int g, int b) { return 299 * r + 587 * g + 114 * b; }
inline int32_t BlueDifferenceCode(int r, int g, int b) { return 1000 * b - LumaCode(r, g, b); }
inline int32_t RedDifferenceCode(int r, int g, int b) { return 1000 * r - LumaCode(r, g, b); }

// The sums of a voxel's points, each in any order. Coordinates may be taken from any origin on
// the grid: every feature computed from them is the same (FeaturesFromMoments uses only
// differences); only the mean for f7 needs the voxel centre (CentredMean).
struct VoxelMoments {
  int64_t n = 0;
  GridPoint sum{};                // Σ q
  std::array<Int128, 6> cross{};  // Σ q_a q_b: xx, xy, xz, yy, yz, zz
  GridPoint lo{std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::max(),
               std::numeric_limits<int64_t>::max()};
  GridPoint hi{std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::min(),
               std::numeric_limits<int64_t>::min()};
  std::array<int64_t, kChannels> colour{};    // Σ code
  std::array<Int128, kChannels> colour_sq{};  // Σ code²

  // Adds the points `d`, each coordinate at most `bound` from the origin (bound < 2^30), in 64-bit
  // sums held in registers over chunks short enough that none can overflow.
  void AddPoints(std::span<const GridPoint> d, int64_t bound);
  // Adds the colour codes code_of(0 ... count - 1), in the same way: three channels at a time,
  // each in a named local, which GCC keeps in a register (an array of three it added to in
  // memory; docs/PERFORMANCE.md, Feature rows).
  template <typename CodeOf>
  void AddColours(size_t count, CodeOf code_of) {
    constexpr size_t kChunk =
        std::numeric_limits<int64_t>::max() / (kLargestColourCode * kLargestColourCode);
    for (size_t first = 0; first < kChannels; first += 3) {
      for (size_t begin = 0; begin < count; begin += kChunk) {
        const size_t end = std::min(count, begin + kChunk);
        int64_t s0 = 0, s1 = 0, s2 = 0, q0 = 0, q1 = 0, q2 = 0;
        for (size_t k = begin; k < end; ++k) {
          const ColourCode& c = code_of(k);
          const int64_t a = c[first], b = c[first + 1], d = c[first + 2];
          s0 += a;
          s1 += b;
          s2 += d;
          q0 += a * a;
          q1 += b * b;
          q2 += d * d;
        }
        colour[first] += s0;
        colour[first + 1] += s1;
        colour[first + 2] += s2;
        colour_sq[first] += q0;
        colour_sq[first + 1] += q1;
        colour_sq[first + 2] += q2;
      }
    }
  }
};

// The mean of the points relative to `centre` (grid units), for f7.
std::array<double, 3> CentredMean(const VoxelMoments& m, const GridPoint& centre);

// The features of `mask` that follow from the sums (f1-f6, f9-f30), into f[0..29] (f6 also when
// f7 is asked for, which needs it); the others are left as they are. At least kMinVoxelPoints
// points; `cloud_points` is the N of f2; without colour the colour features are left as they are.
void FeaturesFromMoments(const VoxelMoments& m, int64_t cloud_points, bool colour, FeatureMask mask,
                         double* f);

// A median of f8, of one axis' values (at least one; reordered), the mean of the middle two for
// an even count: an exact half of an integer.
double MedianOf(std::vector<int64_t>& values);

// f7 (which needs f6 in f[5]) and f8 of `mask`, from the points `d` relative to the voxel
// centre (within 2^30 grid units of it), in any order, their mean relative to it and their
// medians.
void PointFeatures(std::span<const GridPoint> d, const std::array<double, 3>& mean,
                   const std::array<double, 3>& median, FeatureMask mask, double* f);
// The same of n points given as three columns of coordinates relative to the voxel centre, each
// at most `bound` from it.
struct PointColumns {
  const int32_t *x, *y, *z;
  size_t n;
  int64_t bound;
};
void PointFeatures(const PointColumns& d, const std::array<double, 3>& mean,
                   const std::array<double, 3>& median, FeatureMask mask, double* f);

constexpr FeatureMask kPointFeatureBits = FeatureBit(6) | FeatureBit(7);  // f7, f8
constexpr FeatureMask kScatterBits = FeatureBits(2, 5) | FeatureBit(8);   // f3-f7, f9
constexpr FeatureMask kExtentBits = FeatureBits(9, 3);                    // f10-f12
constexpr FeatureMask kRgbBits = FeatureBits(12, 6);
constexpr FeatureMask kHsvBits = FeatureBits(18, 6);
constexpr FeatureMask kYCbCrBits = FeatureBits(24, 6);

}  // namespace detail
}  // namespace tessera
