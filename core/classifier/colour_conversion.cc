#include "core/classifier/colour_conversion.h"

#include <algorithm>

// Eight points per step in GCC's vector types, compiled three times (AVX-512, AVX2, SSE2) and
// picked at load time by the CPU: the conversions are a large part of classifying a coloured
// cloud, and their divisions are what a wider vector speeds up. Every lane does the scalar
// reference's IEEE operations in its order, so the values are the same on every CPU; the file is
// compiled without contraction into fused multiply-adds (CMakeLists.txt), which would round
// differently. On whole numbers 0-255 the max, min, their difference and the reference's
// 60 (g − b), b − r, r − g are exact in integers as in doubles.

namespace tessera {
namespace {

constexpr int kLanes = 8;
using Doubles = double __attribute__((vector_size(kLanes * sizeof(double))));
using Ints = int32_t __attribute__((vector_size(kLanes * sizeof(int32_t))));
using Wide = int64_t __attribute__((vector_size(kLanes * sizeof(int64_t))));  // masks for Doubles

#define TESSERA_INLINE [[gnu::always_inline]] inline  // into each clone, compiled for its CPU

struct Channels {
  Ints r, g, b;
};

// Lanes past `count` repeat the last colour; their results are not stored.
TESSERA_INLINE Channels Load(const uint8_t* rgb, size_t count) {
  Channels c{};
  for (int k = 0; k < kLanes; ++k) {
    const uint8_t* p = rgb + 3 * std::min(static_cast<size_t>(k), count - 1);
    c.r[k] = p[0];
    c.g[k] = p[1];
    c.b[k] = p[2];
  }
  return c;
}

TESSERA_INLINE void Store(const Doubles& a, const Doubles& b, const Doubles& c, size_t count,
                          std::array<double, 3>* out) {
  for (size_t k = 0; k < count && k < kLanes; ++k) out[k] = {a[k], b[k], c[k]};
}

TESSERA_INLINE Doubles AsDoubles(const Ints& v) { return __builtin_convertvector(v, Doubles); }
TESSERA_INLINE Wide ToWide(const Ints& mask) { return __builtin_convertvector(mask, Wide); }
TESSERA_INLINE Ints Max(const Ints& a, const Ints& b) { return a > b ? a : b; }
TESSERA_INLINE Ints Min(const Ints& a, const Ints& b) { return a < b ? a : b; }

// The reference: h = 60 (g − b) / delta (+ 360 when negative) when r is largest, else
// 60 ((b − r) / delta + 2) or 60 ((r − g) / delta + 4); 0 for greys; s = delta / max (0 for
// black); v = max / 255.
TESSERA_INLINE void HsvBlock(const Channels& c, size_t count, std::array<double, 3>* out) {
  const Ints one = Ints{} + 1;
  const Ints max = Max(Max(c.r, c.g), c.b), delta = max - Min(Min(c.r, c.g), c.b);
  const Ints red = max == c.r, green = ~red & (max == c.g);  // -1 or 0 per lane
  const Ints numerator = red ? 60 * (c.g - c.b) : green ? c.b - c.r : c.r - c.g;
  const Doubles q = AsDoubles(numerator) / AsDoubles(delta > 0 ? delta : one);
  const Doubles s = AsDoubles(delta) / AsDoubles(max > 0 ? max : one);
  // q is never −0, so adding 0 leaves it as it is.
  const Doubles red_hue = q + (q < 0 ? Doubles{} + 360.0 : Doubles{});
  const Doubles other_hue = 60 * (q + AsDoubles(green ? one + one : one * 4));
  const Doubles hue = ToWide(red) ? red_hue : other_hue;
  const Doubles h = ToWide(delta > 0) ? hue : Doubles{};
  Store(h, s, AsDoubles(max) / 255.0, count, out);
}

TESSERA_INLINE void YCbCrBlock(const Channels& c, size_t count, std::array<double, 3>* out) {
  const Doubles r = AsDoubles(c.r), g = AsDoubles(c.g), b = AsDoubles(c.b);
  const Doubles y = 0.299 * r + 0.587 * g + 0.114 * b;
  Store(y, 128 + (b - y) / 1.772, 128 + (r - y) / 1.402, count, out);
}

}  // namespace

#define TESSERA_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))

TESSERA_CLONES void ConvertToHsv(const uint8_t* rgb, size_t count, std::array<double, 3>* out) {
  for (size_t i = 0; i < count; i += kLanes)
    HsvBlock(Load(rgb + 3 * i, count - i), count - i, out + i);
}

TESSERA_CLONES void ConvertToYCbCr(const uint8_t* rgb, size_t count, std::array<double, 3>* out) {
  for (size_t i = 0; i < count; i += kLanes)
    YCbCrBlock(Load(rgb + 3 * i, count - i), count - i, out + i);
}

}  // namespace tessera
