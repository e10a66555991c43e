#pragma once

// Private to sensor_model.cc: the cheap, deterministic random fields of the sensor model. Per-pixel
// Box-Muller would cost more than the whole rest of the model, so normal variates come from a
// table indexed by hash bits.

#include <array>
#include <cstdint>

#include "core/util/random.h"

namespace tessera::synth::detail {

inline constexpr int kNormalTableBits = 12;
inline constexpr uint32_t kNormalTableMask = (1u << kNormalTableBits) - 1;

// 4096 standard normal variates with mean exactly 0 and variance exactly 1.
const std::array<float, 1u << kNormalTableBits>& NormalTable();

inline float TableNormal(uint64_t bits) {
  return NormalTable()[static_cast<size_t>(bits & kNormalTableMask)];
}

// Uniform [0, 1) from 16 hash bits.
inline float Uniform16(uint64_t bits) {
  return static_cast<float>(bits & 0xFFFFu) * (1.0f / 65536.0f);
}

inline uint64_t PixelHash(uint64_t seed, int u, int v) {
  return Mix64(seed ^
               (static_cast<uint64_t>(static_cast<uint32_t>(v)) << 32 | static_cast<uint32_t>(u)));
}

inline constexpr int kLattice = 64;
inline constexpr int kLatticeMask = kLattice - 1;
using Lattice = std::array<float, kLattice * kLattice>;
// Uniform values in [-1, 1] at the points of a periodic 64 x 64 lattice (16 KiB: stays in L1).
const Lattice& LatticeValues();

inline float LatticeAt(const Lattice& l, int x, int y) {
  return l[static_cast<size_t>((y & kLatticeMask) * kLattice + (x & kLatticeMask))];
}

// Bilinear value noise on the lattice `l` (LatticeValues()), in [-1, 1]; `x`, `y` in lattice
// cells, within ~16000 cells of the origin. Two dimensions, not three: textures are projected on
// a plane per primitive, which halves the cost of the most expensive step of the colour model.
inline float ValueNoise(const Lattice& l, float x, float y) {
  // Offset by whole periods so that truncation equals floor.
  constexpr float kOffset = 16384.0f;
  x += kOffset;
  y += kOffset;
  const int ix = static_cast<int>(x);
  const int iy = static_cast<int>(y);
  const float fx = x - static_cast<float>(ix);
  const float fy = y - static_cast<float>(iy);
  const float top = LatticeAt(l, ix, iy) + (LatticeAt(l, ix + 1, iy) - LatticeAt(l, ix, iy)) * fx;
  const float bottom =
      LatticeAt(l, ix, iy + 1) + (LatticeAt(l, ix + 1, iy + 1) - LatticeAt(l, ix, iy + 1)) * fx;
  return top + (bottom - top) * fy;
}

}  // namespace tessera::synth::detail
