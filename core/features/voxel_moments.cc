#include "core/features/voxel_moments.h"

#include <Eigen/Core>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/features/voxel_features.h"
#include "core/features/voxel_features_detail.h"

namespace tessera::detail {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

double Ratio(double numerator, double denominator) {
  return denominator > 0 ? numerator / denominator : kMissing;
}

// n Σ q_a q_b − Σ q_a Σ q_b, which is n² times the covariance: exact in 128 bits for the
// voxels and clouds the features take (|q| < 2^31, n < 2^31), and the same from any origin.
Int128 CentredCross(const VoxelMoments& m, size_t a, size_t b, size_t k) {
  return Int128{m.n} * m.cross[k] - Int128{m.sum[a]} * m.sum[b];
}

// The scatter matrix Σ (q − q̄)(q − q̄)ᵀ in square metres.
Eigen::Matrix3d Scatter(const VoxelMoments& m) {
  const double n = static_cast<double>(m.n);
  double s[6];
  size_t k = 0;
  for (size_t a = 0; a < 3; ++a) {
    for (size_t b = a; b < 3; ++b, ++k) {
      s[k] = static_cast<double>(CentredCross(m, a, b, k)) / n * (kGridUnit * kGridUnit);
    }
  }
  Eigen::Matrix3d scatter;
  scatter << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
  return scatter;
}

void GeometryFeatures(const VoxelMoments& m, FeatureMask mask, double* f) {
  if (mask & kScatterBits) {
    const Eigen::Matrix3d scatter = Scatter(m);
    if (mask & (FeatureBits(2, 3) | FeatureBit(8))) EigenFeatures(scatter, f[0], f);
    const double sum_sq = scatter(0, 0) + scatter(1, 1) + scatter(2, 2);
    f[5] = std::sqrt(sum_sq / (f[0] - 1));
  }
  if (mask & kExtentBits) {
    for (size_t a = 0; a < 3; ++a) f[9 + a] = static_cast<double>(m.hi[a] - m.lo[a]) * kGridUnit;
  }
}

// Means, and deviations with n − 1 from n Σ c² − (Σ c)², exact in 128 bits.
void ColourFeatures(const VoxelMoments& m, FeatureMask mask, double* f) {
  const double n = static_cast<double>(m.n);
  for (int ch = 0; ch < kChannels; ++ch) {
    const int mean = 12 + 6 * (ch / 3) + ch % 3;  // f13, f14, f15, f19 ...
    const double scale = kCodeScale[static_cast<size_t>(ch)];
    if (mask & FeatureBit(mean)) {
      f[mean] = kCodeOffset[static_cast<size_t>(ch)] +
                static_cast<double>(m.colour[static_cast<size_t>(ch)]) / (n * scale);
    }
    if (mask & FeatureBit(mean + 3)) {
      const Int128 sum = m.colour[static_cast<size_t>(ch)];
      const Int128 spread = Int128{m.n} * m.colour_sq[static_cast<size_t>(ch)] - sum * sum;
      f[mean + 3] = std::sqrt(static_cast<double>(spread) / (n * (n - 1))) / scale;
    }
  }
}

}  // namespace

int32_t HueCode(int r, int g, int b) {
  const int max = std::max({r, g, b});
  const int delta = max - std::min({r, g, b});
  if (delta == 0) return 0;  // greys have no hue; 0 as OpenCV gives them
  // H = 60 N / delta degrees with N in [0, 6 delta): the reference's three branches, the red
  // one wrapped by 360 degrees when negative.
  int numerator;
  if (max == r) {
    numerator = g - b < 0 ? g - b + 6 * delta : g - b;
  } else if (max == g) {
    numerator = b - r + 2 * delta;
  } else {
    numerator = r - g + 4 * delta;
  }
  return (2 * 60 * 4096 * numerator + delta) / (2 * delta);
}

int32_t SaturationCode(int r, int g, int b) {
  const int max = std::max({r, g, b});
  if (max == 0) return 0;
  const int delta = max - std::min({r, g, b});
  return ((delta << 21) + max) / (2 * max);
}

ColourCode EncodeColour(const uint8_t* rgb) {
  const int r = rgb[0], g = rgb[1], b = rgb[2];
  return {r,
          g,
          b,
          HueCode(r, g, b),
          SaturationCode(r, g, b),
          std::max({r, g, b}),
          LumaCode(r, g, b),
          BlueDifferenceCode(r, g, b),
          RedDifferenceCode(r, g, b)};
}

// The sums run in 64-bit integers held in registers, over chunks of points short enough that no
// sum can overflow, and each chunk's go to the 128-bit totals.
void VoxelMoments::AddPoints(std::span<const GridPoint> d, int64_t bound) {
  const auto chunk = static_cast<size_t>(std::numeric_limits<int64_t>::max() / (bound * bound + 1));
  for (size_t begin = 0; begin < d.size(); begin += chunk) {
    const size_t end = std::min(d.size(), begin + chunk);
    int64_t s0 = 0, s1 = 0, s2 = 0, c00 = 0, c01 = 0, c02 = 0, c11 = 0, c12 = 0, c22 = 0;
    GridPoint l = lo, h = hi;
    for (size_t k = begin; k < end; ++k) {
      const int64_t x = d[k][0], y = d[k][1], z = d[k][2];
      s0 += x;
      s1 += y;
      s2 += z;
      c00 += x * x;
      c01 += x * y;
      c02 += x * z;
      c11 += y * y;
      c12 += y * z;
      c22 += z * z;
      for (size_t a = 0; a < 3; ++a) {
        l[a] = std::min(l[a], d[k][a]);
        h[a] = std::max(h[a], d[k][a]);
      }
    }
    n += static_cast<int64_t>(end - begin);
    sum[0] += s0;
    sum[1] += s1;
    sum[2] += s2;
    const int64_t c[6] = {c00, c01, c02, c11, c12, c22};
    for (size_t k = 0; k < 6; ++k) cross[k] += c[k];
    lo = l;
    hi = h;
  }
}

std::array<double, 3> CentredMean(const VoxelMoments& m, const GridPoint& centre) {
  std::array<double, 3> mean;
  for (size_t a = 0; a < 3; ++a) {
    mean[a] = static_cast<double>(m.sum[a] - m.n * centre[a]) / static_cast<double>(m.n);
  }
  return mean;
}

void FeaturesFromMoments(const VoxelMoments& m, int64_t cloud_points, bool colour, FeatureMask mask,
                         double* f) {
  f[0] = static_cast<double>(m.n);
  f[1] = Ratio(f[0], static_cast<double>(cloud_points));
  GeometryFeatures(m, mask, f);
  if (colour) ColourFeatures(m, mask, f);
}

// The values of ranks first and first + 1 (or first again when it is the last) of the values
// in `work`, which it reorders: a radix selection, because nth_element's comparisons mispredict
// on every other value. Each step counts the values into 256 buckets of their range, keeps the
// buckets holding the two ranks and repeats on them. Neighbouring values mostly fall in one
// bucket, so four counts tables take the values in turn, lest each count wait for the one
// before.
std::array<int64_t, 2> RanksOf(std::vector<int64_t>& work, size_t first) {
  constexpr size_t kBuckets = 256, kTables = 4;
  size_t n = work.size();
  while (n > 64) {
    int64_t lo = work[0], hi = work[0];
    for (size_t k = 0; k < n; ++k) {  // no branch, unlike minmax_element
      lo = std::min(lo, work[k]);
      hi = std::max(hi, work[k]);
    }
    const auto range = static_cast<uint64_t>(hi - lo);
    if (range == 0) return {lo, lo};
    int shift = 0;
    while ((range >> shift) >= kBuckets) ++shift;
    const auto bucket = [&](int64_t v) {
      return static_cast<size_t>(static_cast<uint64_t>(v - lo) >> shift);
    };
    std::array<uint32_t, kTables * kBuckets> counts{};
    size_t i = 0;
    for (; i + kTables <= n; i += kTables) {
      for (size_t t = 0; t < kTables; ++t) ++counts[t * kBuckets + bucket(work[i + t])];
    }
    for (; i < n; ++i) ++counts[bucket(work[i])];
    const auto total = [&](size_t k) {
      size_t c = 0;
      for (size_t t = 0; t < kTables; ++t) c += counts[t * kBuckets + k];
      return c;
    };
    // Buckets b .. last hold ranks first and first + 1; `below` values lie below them.
    size_t below = 0, b = 0;
    while (below + total(b) <= first) below += total(b++);
    size_t last = b, upto = below + total(b);
    while (upto <= first + 1 && upto < n) upto += total(++last);
    size_t kept = 0;
    for (size_t k = 0; k < n; ++k) {  // in place and without a branch: kept <= k
      const int64_t v = work[k];
      const size_t c = bucket(v);
      work[kept] = v;
      kept += static_cast<size_t>(c >= b && c <= last);
    }
    first -= below;
    if (kept == n) break;  // the two ranks lie in the first and the last bucket
    n = kept;
  }
  std::sort(work.begin(), work.begin() + static_cast<std::ptrdiff_t>(n));
  return {work[first], work[std::min(first + 1, n - 1)]};
}

double MedianOf(std::vector<int64_t>& values) {
  const size_t mid = values.size() / 2;
  if (values.size() % 2 == 1) return static_cast<double>(RanksOf(values, mid)[0]);
  const std::array<int64_t, 2> middle = RanksOf(values, mid - 1);
  return 0.5 * (static_cast<double>(middle[0]) + static_cast<double>(middle[1]));
}

namespace {

constexpr double kGridUnitFourth = kGridUnit * kGridUnit * kGridUnit * kGridUnit;

// Each point's term is rounded to an integer (‖d − d̄‖² to grid units², ‖d − m‖ to grid units)
// before it is summed, so that the sums too are the same in any order. p is a point's
// coordinates relative to the voxel centre.
double SquaredDistance(const std::array<double, 3>& p, const std::array<double, 3>& from) {
  const double x = p[0] - from[0], y = p[1] - from[1], z = p[2] - from[2];
  return x * x + y * y + z * z;
}
Int128 FourthPowerTerm(const std::array<double, 3>& p, const std::array<double, 3>& mean) {
  const int64_t sq = RoundToInteger(SquaredDistance(p, mean));
  return Int128{sq} * sq;
}
int64_t DistanceTerm(const std::array<double, 3>& p, const std::array<double, 3>& median) {
  return RoundToInteger(std::sqrt(SquaredDistance(p, median)));
}

std::array<double, 3> At(const PointColumns& d, size_t k) {
  return {static_cast<double>(d.x[k]), static_cast<double>(d.y[k]), static_cast<double>(d.z[k])};
}

template <typename PointAt>
void PointFeaturesOf(size_t n, PointAt at, const std::array<double, 3>& mean,
                     const std::array<double, 3>& median, FeatureMask mask, double* f) {
  if (mask & FeatureBit(6)) {
    Int128 sum_fourth = 0;  // Σ ‖d − d̄‖⁴ in grid units⁴
    for (size_t k = 0; k < n; ++k) sum_fourth += FourthPowerTerm(at(k), mean);
    f[6] = Ratio(static_cast<double>(sum_fourth) * kGridUnitFourth, f[5]);  // as printed: no 1/n
  }
  if (mask & FeatureBit(7)) {
    int64_t sum = 0;
    for (size_t k = 0; k < n; ++k) sum += DistanceTerm(at(k), median);
    f[7] = static_cast<double>(sum) * kGridUnit / static_cast<double>(n);
  }
}

}  // namespace

void PointFeatures(std::span<const GridPoint> d, const std::array<double, 3>& mean,
                   const std::array<double, 3>& median, FeatureMask mask, double* f) {
  PointFeaturesOf(
      d.size(),
      [&](size_t k) {
        return std::array<double, 3>{static_cast<double>(d[k][0]), static_cast<double>(d[k][1]),
                                     static_cast<double>(d[k][2])};
      },
      mean, median, mask, f);
}

#if defined(__x86_64__)
namespace {

// f7 and f8 four points at a time where the CPU has AVX2 (picked at run time): each lane does
// PointFeaturesOf's operations in its order (no FMA: the target adds none, and this file is built
// with -ffp-contract=off), so the bits are the same; the points of the last incomplete four go
// to PointFeaturesOf's own terms.
#define TESSERA_AVX2 __attribute__((target("avx2")))

TESSERA_AVX2 __m256d SquaredDistances(__m256d x, __m256d y, __m256d z,
                                      const std::array<double, 3>& from) {
  const __m256d a = _mm256_sub_pd(x, _mm256_set1_pd(from[0]));
  const __m256d b = _mm256_sub_pd(y, _mm256_set1_pd(from[1]));
  const __m256d c = _mm256_sub_pd(z, _mm256_set1_pd(from[2]));
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a, a), _mm256_mul_pd(b, b)),
                       _mm256_mul_pd(c, c));
}

// Non-negative doubles below 2^52 rounded as RoundToInteger rounds them, as 64-bit integers:
// adding 2^52 leaves the integer in the low bits of the mantissa, rounded in the current mode.
TESSERA_AVX2 __m256i RoundNonNegative(__m256d v) {
  const __m256d two52 = _mm256_set1_pd(0x1p52);
  return _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(v, two52)), _mm256_castpd_si256(two52));
}

TESSERA_AVX2 __m256d Load(const int32_t* v) {
  return _mm256_cvtepi32_pd(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v)));
}

TESSERA_AVX2 void PointFeaturesInFours(const PointColumns& d, const std::array<double, 3>& mean,
                                       const std::array<double, 3>& median, FeatureMask mask,
                                       double* f) {
  const bool fourth = (mask & FeatureBit(6)) != 0, distance = (mask & FeatureBit(7)) != 0;
  const size_t fours = d.n / 4 * 4;
  Int128 sum_fourth = 0;  // Σ ‖d − d̄‖⁴ in grid units⁴
  __m256i distances = _mm256_setzero_si256();
  for (size_t k = 0; k < fours; k += 4) {
    const __m256d x = Load(d.x + k), y = Load(d.y + k), z = Load(d.z + k);
    if (fourth) {
      alignas(32) int64_t sq[4];
      _mm256_store_si256(reinterpret_cast<__m256i*>(sq),
                         RoundNonNegative(SquaredDistances(x, y, z, mean)));
      for (const int64_t s : sq) sum_fourth += Int128{s} * s;
    }
    if (distance) {
      distances = _mm256_add_epi64(
          distances, RoundNonNegative(_mm256_sqrt_pd(SquaredDistances(x, y, z, median))));
    }
  }
  const PointColumns rest{d.x + fours, d.y + fours, d.z + fours, d.n - fours, d.bound};
  if (fourth) {
    for (size_t k = 0; k < rest.n; ++k) sum_fourth += FourthPowerTerm(At(rest, k), mean);
    f[6] = Ratio(static_cast<double>(sum_fourth) * kGridUnitFourth, f[5]);  // as printed: no 1/n
  }
  if (distance) {
    alignas(32) int64_t lanes[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), distances);
    int64_t sum = lanes[0] + lanes[1] + lanes[2] + lanes[3];
    for (size_t k = 0; k < rest.n; ++k) sum += DistanceTerm(At(rest, k), median);
    f[7] = static_cast<double>(sum) * kGridUnit / static_cast<double>(d.n);
  }
}

// Asked once, after the CPU model is read (a global's initializer might run before it).
bool HasAvx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}

}  // namespace
#endif

void PointFeatures(const PointColumns& d, const std::array<double, 3>& mean,
                   const std::array<double, 3>& median, FeatureMask mask, double* f) {
#if defined(__x86_64__)
  // |d − from| < 2 bound per axis, so the squared distances stay below 12 bound² < 2^52.
  if (HasAvx2() && d.bound < (int64_t{1} << 24)) {
    PointFeaturesInFours(d, mean, median, mask, f);
    return;
  }
#endif
  PointFeaturesOf(
      d.n, [&](size_t k) { return At(d, k); }, mean, median, mask, f);
}

}  // namespace tessera::detail
