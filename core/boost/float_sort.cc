#include "core/boost/float_sort.h"

#include <algorithm>
#include <array>
#include <bit>

namespace tessera::boost_internal {
namespace {

constexpr size_t kSmall = 64;  // below this std::sort wins
constexpr int kDigitBits = 11;
constexpr uint32_t kDigitMask = (1u << kDigitBits) - 1;

// Flips negatives entirely and positives' sign bit, so unsigned order is float order.
uint32_t Key(float x) {
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  return bits ^ ((bits >> 31) != 0 ? 0xFFFFFFFFu : 0x80000000u);
}

float FromKey(uint32_t key) {
  return std::bit_cast<float>(key ^ ((key >> 31) != 0 ? 0x80000000u : 0xFFFFFFFFu));
}

template <typename T>
void RadixPass(const std::vector<T>& in, std::vector<T>& out, int shift) {
  std::array<uint32_t, kDigitMask + 1> offset{};
  for (T k : in) ++offset[(k >> shift) & kDigitMask];
  uint32_t sum = 0;
  for (uint32_t& o : offset) {
    const uint32_t count = o;
    o = sum;
    sum += count;
  }
  for (T k : in) out[offset[(k >> shift) & kDigitMask]++] = k;
}

}  // namespace

void SortFloats(std::vector<float>& values, SortScratch& scratch) {
  if (values.size() < kSmall) {
    std::sort(values.begin(), values.end());
    return;
  }
  scratch.keys.resize(values.size());
  scratch.temp.resize(values.size());
  std::transform(values.begin(), values.end(), scratch.keys.begin(), Key);
  RadixPass(scratch.keys, scratch.temp, 0);
  RadixPass(scratch.temp, scratch.keys, kDigitBits);
  RadixPass(scratch.keys, scratch.temp, 2 * kDigitBits);
  std::transform(scratch.temp.begin(), scratch.temp.end(), values.begin(), FromKey);
}

void SortFloatsTagged(std::vector<float>& values, std::vector<uint32_t>& tags,
                      SortScratch& scratch) {
  // Key in the high half, tag in the low half: sorting the high half alone, stably, leaves
  // equal keys in tag order, as does a full sort of the pairs for short inputs.
  std::vector<uint64_t>& pairs = scratch.pairs;
  pairs.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    pairs[i] = (uint64_t{Key(values[i])} << 32) | tags[i];
  }
  if (values.size() < kSmall) {
    std::sort(pairs.begin(), pairs.end());
  } else {
    scratch.pair_temp.resize(pairs.size());
    RadixPass(pairs, scratch.pair_temp, 32);
    RadixPass(scratch.pair_temp, pairs, 32 + kDigitBits);
    RadixPass(pairs, scratch.pair_temp, 32 + 2 * kDigitBits);
    pairs.swap(scratch.pair_temp);
  }
  for (size_t i = 0; i < pairs.size(); ++i) {
    values[i] = FromKey(static_cast<uint32_t>(pairs[i] >> 32));
    tags[i] = static_cast<uint32_t>(pairs[i]);
  }
}

}  // namespace tessera::boost_internal
