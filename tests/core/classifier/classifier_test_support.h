#pragma once

// Helpers the classifier tests share.

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/tessellation/tessellation.h"

namespace tessera {

inline const TessellationSet& DefaultSet() {
  static const TessellationSet set = GenerateTessellations();
  return set;
}

// Equal bit for bit; any two NaNs count as equal.
inline bool SameBits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

}  // namespace tessera
