#include "core/features/grouped_sums.h"

#include <algorithm>

#include "core/util/target_clones.h"

// The sums run in doubles, which the compiler may add in any order and several lanes at once
// (this file is built with -fassociative-math, CMakeLists.txt): every term is an integer of at
// most `largest` and a run holds at most 2^53 / largest of them, so every partial sum, however
// grouped, is an integer below 2^53 and exact. Each run's sums then go to 64-bit integers.

namespace tessera {

namespace {

// The kernels are inlined into SumLists, which is compiled once per CPU kind (AVX-512, AVX2,
// SSE2) and picked at load time: one call for all lists rather than one per list and kernel.
#define TESSERA_KERNEL [[gnu::always_inline]] inline

// Kernels over one run of a list's points; out receives the run's sums. With kExtents the
// minima and maxima come from the same pass.
template <bool kExtents>
TESSERA_KERNEL void SumGeometryRun(const int32_t* x, const int32_t* y, const int32_t* z, size_t n,
                                   double* out, ListSums& extents) {
  double sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  int32_t lx = extents.lo[0], ly = extents.lo[1], lz = extents.lo[2];
  int32_t hx = extents.hi[0], hy = extents.hi[1], hz = extents.hi[2];
  for (size_t k = 0; k < n; ++k) {
    const double a = x[k], b = y[k], c = z[k];
    sx += a;
    sy += b;
    sz += c;
    xx += a * a;
    xy += a * b;
    xz += a * c;
    yy += b * b;
    yz += b * c;
    zz += c * c;
    if constexpr (kExtents) {
      lx = std::min(lx, x[k]);
      ly = std::min(ly, y[k]);
      lz = std::min(lz, z[k]);
      hx = std::max(hx, x[k]);
      hy = std::max(hy, y[k]);
      hz = std::max(hz, z[k]);
    }
  }
  const double sums[9] = {sx, sy, sz, xx, xy, xz, yy, yz, zz};
  std::copy(sums, sums + 9, out);
  extents.lo = {lx, ly, lz};
  extents.hi = {hx, hy, hz};
}

TESSERA_KERNEL void ExtentRun(const int32_t* v, size_t n, int32_t* lo, int32_t* hi) {
  int32_t a = *lo, b = *hi;
  for (size_t k = 0; k < n; ++k) {
    a = std::min(a, v[k]);
    b = std::max(b, v[k]);
  }
  *lo = a;
  *hi = b;
}

// A point's colour packed as R | G << 8 | B << 16.
[[gnu::always_inline]] inline int32_t Red(int32_t c) { return c & 255; }
[[gnu::always_inline]] inline int32_t Green(int32_t c) { return (c >> 8) & 255; }
[[gnu::always_inline]] inline int32_t Blue(int32_t c) { return c >> 16; }

// The sums and squares of three channels, values(k) giving point k's.
template <typename Values>
TESSERA_KERNEL void SumChannelsRun(size_t n, Values values, double* out) {
  double s0 = 0, s1 = 0, s2 = 0, q0 = 0, q1 = 0, q2 = 0;
  for (size_t k = 0; k < n; ++k) {
    const auto [a, b, c] = values(k);
    s0 += a;
    s1 += b;
    s2 += c;
    q0 += a * a;
    q1 += b * b;
    q2 += c * c;
  }
  const double sums[6] = {s0, s1, s2, q0, q1, q2};
  std::copy(sums, sums + 6, out);
}

struct Three {
  double a, b, c;
};

TESSERA_KERNEL void SumRgbRun(const int32_t* rgb, size_t n, double* out) {
  SumChannelsRun(
      n,
      [&](size_t k) {
        return Three{1.0 * Red(rgb[k]), 1.0 * Green(rgb[k]), 1.0 * Blue(rgb[k])};
      },
      out);
}

// The Y'CbCr codes (detail::LumaCode ...) worked out from R, G, B on the way.
TESSERA_KERNEL void SumYCbCrRun(const int32_t* rgb, size_t n, double* out) {
  SumChannelsRun(
      n,
      [&](size_t k) {
        const double r = Red(rgb[k]), g = Green(rgb[k]), b = Blue(rgb[k]);
        const double y = 299.0 * r + 587.0 * g + 114.0 * b;
        return Three{y, 1000.0 * b - y, 1000.0 * r - y};
      },
      out);
}

// H and S from their codes, V as max(R, G, B).
TESSERA_KERNEL void SumHsvRun(const int32_t* h, const int32_t* s, const int32_t* rgb, size_t n,
                              double* out) {
  SumChannelsRun(
      n,
      [&](size_t k) {
        return Three{1.0 * h[k], 1.0 * s[k],
                     1.0 * std::max(std::max(Red(rgb[k]), Green(rgb[k])), Blue(rgb[k]))};
      },
      out);
}

int64_t AsInteger(double exact) { return static_cast<int64_t>(exact); }

void AddChannels(const double* sums, int first, ListSums& out) {
  for (int k = 0; k < 3; ++k) {
    out.colour[static_cast<size_t>(first + k)] += AsInteger(sums[k]);
    out.colour_sq[static_cast<size_t>(first + k)] += AsInteger(sums[3 + k]);
  }
}

TESSERA_KERNEL void SumRun(const GroupedPoints& p, uint32_t groups, size_t begin, size_t end,
                           ListSums& out) {
  const size_t n = end - begin;
  const bool extents = (groups & kExtentSums) != 0;
  if (groups & kGeometrySums) {
    double s[9];
    if (extents) {
      SumGeometryRun<true>(p.x + begin, p.y + begin, p.z + begin, n, s, out);
    } else {
      SumGeometryRun<false>(p.x + begin, p.y + begin, p.z + begin, n, s, out);
    }
    for (size_t a = 0; a < 3; ++a) out.sum[a] += AsInteger(s[a]);
    for (size_t k = 0; k < 6; ++k) out.cross[k] += AsInteger(s[3 + k]);
  } else if (extents) {
    const int32_t* axes[3] = {p.x + begin, p.y + begin, p.z + begin};
    for (size_t a = 0; a < 3; ++a) ExtentRun(axes[a], n, &out.lo[a], &out.hi[a]);
  }
  double s[6];
  if (groups & kRgbSums) {
    SumRgbRun(p.rgb + begin, n, s);
    AddChannels(s, detail::kRed, out);
  }
  if (groups & kHsvSums) {
    SumHsvRun(p.hue + begin, p.saturation + begin, p.rgb + begin, n, s);
    AddChannels(s, detail::kHue, out);
  }
  if (groups & kYCbCrSums) {
    SumYCbCrRun(p.rgb + begin, n, s);
    AddChannels(s, detail::kLuma, out);
  }
}

}  // namespace

// Each list's points in runs of at most `chunk` (see the top of this file).
TESSERA_TARGET_CLONES("avx512f", "avx2", "default")
void SumLists(const GroupedPoints& p, uint32_t groups, const uint32_t* start,
              std::span<const uint32_t> lists, size_t chunk, ListSums* sums) {
  for (const uint32_t list : lists) {
    ListSums& out = sums[list];
    out = ListSums{};
    out.n = start[list + 1] - start[list];
    out.lo.fill(std::numeric_limits<int32_t>::max());
    out.hi.fill(std::numeric_limits<int32_t>::min());
    for (size_t b = start[list]; b < start[list + 1]; b += chunk) {
      SumRun(p, groups, b, std::min<size_t>(start[list + 1], b + chunk), out);
    }
  }
}

size_t ExactChunk(int64_t largest_coordinate) {
  const int64_t largest = std::max(largest_coordinate, detail::kLargestColourCode);
  return static_cast<size_t>((int64_t{1} << 53) / (largest * largest));
}

uint32_t SumGroupsOf(FeatureMask mask) {
  uint32_t groups = 0;
  if (mask & detail::kScatterBits) groups |= kGeometrySums;
  if (mask & detail::kExtentBits) groups |= kExtentSums;
  if (mask & detail::kRgbBits) groups |= kRgbSums;
  if (mask & detail::kHsvBits) groups |= kHsvSums;
  if (mask & detail::kYCbCrBits) groups |= kYCbCrSums;
  return groups;
}

void AddListSums(const ListSums& list, uint32_t groups, detail::VoxelMoments& m) {
  m.n += list.n;
  if (groups & kGeometrySums) {
    for (size_t a = 0; a < 3; ++a) m.sum[a] += list.sum[a];
    for (size_t k = 0; k < 6; ++k) m.cross[k] += list.cross[k];
  }
  if (groups & kExtentSums) {
    for (size_t a = 0; a < 3; ++a) {
      m.lo[a] = std::min(m.lo[a], int64_t{list.lo[a]});
      m.hi[a] = std::max(m.hi[a], int64_t{list.hi[a]});
    }
  }
  const auto channels = [&](uint32_t group, size_t first) {
    if (!(groups & group)) return;
    for (size_t c = first; c < first + 3; ++c) {
      m.colour[c] += list.colour[c];
      m.colour_sq[c] += list.colour_sq[c];
    }
  };
  channels(kRgbSums, detail::kRed);
  channels(kHsvSums, detail::kHue);
  channels(kYCbCrSums, detail::kLuma);
}

}  // namespace tessera
