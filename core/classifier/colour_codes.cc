#include "core/classifier/colour_codes.h"

#include <algorithm>
#include <cstring>

#include "core/util/target_clones.h"

// Eight points per step in GCC's vector types, compiled three times (AVX-512, AVX2, SSE2) and
// picked at load time by the CPU: the two divisions per point are what a wider vector speeds
// up. The scalar definition divides integers; here the numerator and denominator (below 2^31)
// are divided in double and truncated, which gives the same quotient: a non-integer quotient
// p / q lies at least 1/q >= 1/510 below the next integer, far more than the division's rounding.

namespace tessera {
namespace {

constexpr int kLanes = 8;
using Ints = int32_t __attribute__((vector_size(kLanes * sizeof(int32_t))));
using Doubles = double __attribute__((vector_size(kLanes * sizeof(double))));

#define TESSERA_INLINE [[gnu::always_inline]] inline  // into each clone, compiled for its CPU

TESSERA_INLINE Ints Max(const Ints& a, const Ints& b) { return a > b ? a : b; }
TESSERA_INLINE Ints Min(const Ints& a, const Ints& b) { return a < b ? a : b; }

// floor(p / q) for 0 <= p < 2^31, 0 < q.
TESSERA_INLINE Ints Quotient(const Ints& p, const Ints& q) {
  return __builtin_convertvector(
      __builtin_convertvector(p, Doubles) / __builtin_convertvector(q, Doubles), Ints);
}

// Lanes past `count` repeat the last colour; their results are not stored.
TESSERA_INLINE Ints Load(const int32_t* v, size_t count) {
  Ints x;
  if (count >= kLanes) {
    std::memcpy(&x, v, sizeof x);  // one unaligned load
    return x;
  }
  for (int k = 0; k < kLanes; ++k) x[k] = v[std::min(static_cast<size_t>(k), count - 1)];
  return x;
}

TESSERA_INLINE void Block(const int32_t* rgb, size_t count, int32_t* hue, int32_t* saturation) {
  const Ints packed = Load(rgb, count);
  const Ints r = packed & 255, g = (packed >> 8) & 255, b = packed >> 16;
  const Ints one = Ints{} + 1;
  const Ints max = Max(Max(r, g), b), delta = max - Min(Min(r, g), b);
  const Ints red = max == r, green = ~red & (max == g);  // -1 or 0 per lane
  const Ints gb = g - b;
  const Ints numerator = red     ? (gb < 0 ? gb + 6 * delta : gb)
                         : green ? b - r + 2 * delta
                                 : r - g + 4 * delta;
  const Ints some_delta = delta > 0 ? delta : one;
  const Ints h = Quotient(2 * 60 * 4096 * numerator + some_delta, 2 * some_delta);
  const Ints some_max = max > 0 ? max : one;
  const Ints s = Quotient((delta << 21) + some_max, 2 * some_max);
  const Ints zero{};
  const Ints h_out = delta > 0 ? h : zero, s_out = max > 0 ? s : zero;
  if (count >= kLanes) {
    std::memcpy(hue, &h_out, sizeof h_out);
    std::memcpy(saturation, &s_out, sizeof s_out);
    return;
  }
  for (size_t k = 0; k < count; ++k) {
    hue[k] = h_out[k];
    saturation[k] = s_out[k];
  }
}

}  // namespace

TESSERA_TARGET_CLONES("avx512f", "avx2", "default")
void EncodeHueSaturation(const int32_t* rgb, size_t count, int32_t* hue, int32_t* saturation) {
  for (size_t i = 0; i < count; i += kLanes) Block(rgb + i, count - i, hue + i, saturation + i);
}

}  // namespace tessera
