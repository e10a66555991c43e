#include "core/classifier/list_sums.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/classifier/colour_codes.h"

namespace tessera {

void ListSummer::Sum(const PointBinner& binner, const uint8_t* rgb, uint32_t groups) {
  const int64_t largest = std::max(binner.grid_limit(), detail::kLargestColourCode);
  const int64_t largest_square = largest * largest;
  const size_t chunk = ExactChunk(binner.grid_limit());
  const int64_t most_points = std::numeric_limits<int64_t>::max() / largest_square;
  if (static_cast<int64_t>(binner.sets().size()) > most_points) {
    throw std::invalid_argument("Classify: more than " + std::to_string(most_points) +
                                " points in one cloud");
  }
  Group(binner, rgb, groups);
  if (groups & kHsvSums) {
    const size_t n = x_.size();
    EncodeHueSaturation(rgb_.data(), n, hue_.data(), saturation_.data());
  }
  SumLists({x_.data(), y_.data(), z_.data(), rgb_.data(), hue_.data(), saturation_.data()}, groups,
           start_.data(), filled_, chunk, sums_.data());
}

// A counting sort by list. Neighbouring points mostly share a list, so counting them in one
// table would make each count wait for the one before; points go through in fours, each of the
// four with its own counts and places (kLanes), and a list's points are its four lanes' one
// after the other. The order within a list does not matter: its sums are exact. The dropped
// points go to list 0's place like any other, which saves a branch per point; no sum reads them.
void ListSummer::Group(const PointBinner& binner, const uint8_t* rgb, uint32_t groups) {
  const std::span<const uint32_t> sets = binner.sets();
  const size_t lists = binner.lookup().set_count();
  counts_.assign(kLanes * lists, 0);
  uint32_t* __restrict counts = counts_.data();
  size_t i = 0;
  for (; i + kLanes <= sets.size(); i += kLanes) {
    for (size_t k = 0; k < kLanes; ++k) ++counts[k * lists + sets[i + k]];
  }
  for (; i < sets.size(); ++i) ++counts[sets[i]];
  start_.resize(lists + 1);
  filled_.clear();
  uint32_t at = 0;
  for (size_t s = 0; s < lists; ++s) {
    start_[s] = at;
    for (size_t k = 0; k < kLanes; ++k) {
      const uint32_t n = counts[k * lists + s];
      counts[k * lists + s] = at;  // now the lane's next place
      at += n;
    }
    if (at > start_[s] && s > 0) filled_.push_back(static_cast<uint32_t>(s));
  }
  start_[lists] = at;
  sums_.resize(lists);
  for (auto* v : {&x_, &y_, &z_}) v->resize(at);
  const bool colour = (groups & (kRgbSums | kHsvSums | kYCbCrSums)) != 0;
  for (auto* v : {&rgb_, &hue_, &saturation_}) v->resize(colour ? at : 0);
  Scatter(sets.data(), sets.size(), lists, binner.grid(), colour ? rgb : nullptr);
}

// Restrict: the int32 stores could otherwise alias the uint32 lists and places, which would
// then be read again after each.
void ListSummer::Scatter(const uint32_t* __restrict sets, size_t count, size_t lists,
                         const std::array<std::vector<int32_t>, 3>& grid,
                         const uint8_t* __restrict rgb) {
  const int32_t *__restrict gx = grid[0].data(), *__restrict gy = grid[1].data(),
                            *__restrict gz = grid[2].data();
  int32_t* __restrict x = x_.data(), * __restrict y = y_.data(), * __restrict z = z_.data();
  int32_t* __restrict packed = rgb_.data();
  uint32_t* __restrict next = counts_.data();
  const auto put = [&](size_t i, size_t lane) {
    const uint32_t p = next[lane * lists + sets[i]]++;
    x[p] = gx[i];
    y[p] = gy[i];
    z[p] = gz[i];
    if (rgb != nullptr) {
      packed[p] = rgb[3 * i] | rgb[3 * i + 1] << 8 | rgb[3 * i + 2] << 16;
    }
  };
  size_t i = 0;
  for (; i + kLanes <= count; i += kLanes) {
    for (size_t k = 0; k < kLanes; ++k) put(i + k, k);
  }
  for (; i < count; ++i) put(i, 0);
}

}  // namespace tessera
