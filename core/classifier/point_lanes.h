#pragma once

// Four points of an xyz array in SSE lanes, for the classifiers' binning loops (point_binner.cc,
// srl_scorer.cc). Not part of the public interface.

#if defined(__SSE2__)
#include <emmintrin.h>

#include <cstdint>

namespace tessera::lanes {

// The number of bits set in 0..15: the lanes a movemask says are set.
inline constexpr uint32_t kBits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

// Four points' coordinates from the 12 floats at p: x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3.
[[gnu::always_inline]] inline void Transpose(const float* p, __m128& x, __m128& y, __m128& z) {
  const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4), c = _mm_loadu_ps(p + 8);
  const __m128 x2y2x3y3 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 3, 2));
  const __m128 y0z0y1z1 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));
  x = _mm_shuffle_ps(a, x2y2x3y3, _MM_SHUFFLE(2, 0, 3, 0));
  y = _mm_shuffle_ps(y0z0y1z1, x2y2x3y3, _MM_SHUFFLE(3, 1, 2, 0));
  z = _mm_shuffle_ps(y0z0y1z1, c, _MM_SHUFFLE(3, 0, 3, 1));
}

}  // namespace tessera::lanes
#endif
