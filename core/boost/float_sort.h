#pragma once

#include <cstdint>
#include <vector>

namespace tessera::boost_internal {

// Buffers reused between sorts.
struct SortScratch {
  std::vector<uint32_t> keys, temp;
  std::vector<uint64_t> pairs, pair_temp;
};

// Sorts non-NaN floats ascending (-0 before +0, which compare equal anyway). An LSD radix sort
// on order-preserving keys: quantising sorts every training column, and std::sort was a fifth
// of a whole training on 4,000 rows.
void SortFloats(std::vector<float>& values, SortScratch& scratch);

// The same, carrying a tag per value along (equal values keep their tags in increasing order).
void SortFloatsTagged(std::vector<float>& values, std::vector<uint32_t>& tags,
                      SortScratch& scratch);

}  // namespace tessera::boost_internal
