#include "core/boost/stump_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "core/util/target_clones.h"
#include "core/util/worker_pool.h"

namespace tessera::boost_internal {
namespace {

// Columns per task: enough to amortise the hand-out, few enough to balance two to many threads.
constexpr size_t kChunkColumns = 32;

using Histogram = std::array<double, 256>;

// One column's histograms and their running sums; reused from column to column.
struct ColumnScan {
  Histogram pos, neg;
  Histogram left_pos, left_neg;  // weight of codes <= k
  Histogram score;
  size_t bins = 0, first = 0, last = 0;  // first and last non-empty bin

  void Clear(size_t column_bins) {
    bins = column_bins;
    std::fill_n(pos.begin(), bins, 0.0);
    std::fill_n(neg.begin(), bins, 0.0);
    pos[kMissingCode] = neg[kMissingCode] = 0.0;
  }

  // Running sums; false when no active row has a value in this column.
  bool Finish() {
    for (first = 0; first < bins && pos[first] + neg[first] == 0; ++first) {
    }
    if (first == bins) return false;
    for (last = bins - 1; pos[last] + neg[last] == 0; --last) {
    }
    double sum_pos = 0, sum_neg = 0;
    for (size_t b = 0; b < bins; ++b) {
      left_pos[b] = sum_pos += pos[b];
      left_neg[b] = sum_neg += neg[b];
    }
    return true;
  }
};

// Up to kGroup columns' histograms are built in one walk over the rows, each row's weight (and,
// from the active-row lists, its index) loaded once for all of them.
constexpr size_t kGroup = 4;
using GroupCodes = std::array<const uint8_t*, kGroup>;
using GroupScans = std::array<ColumnScan, kGroup>;

// Rows [0, n) of one class: from every row's weight (trimmed rows weigh 0) when `rows` is null,
// else the rows listed.
template <size_t K>
void AccumulateClass(const GroupCodes& codes, const uint32_t* rows, const double* w, size_t n,
                     Histogram ColumnScan::*side, GroupScans& h) {
  for (size_t i = 0; i < n; ++i) {
    const size_t row = rows != nullptr ? rows[i] : i;
    for (size_t k = 0; k < K; ++k) (h[k].*side)[codes[k][row]] += w[i];
  }
}

template <size_t K>
void AccumulateGroup(const GroupCodes& codes, const ActiveRows& active, GroupScans& h) {
  if (!active.all_weights.empty()) {
    const double* w = active.all_weights.data();
    AccumulateClass<K>(codes, nullptr, w, active.positives, &ColumnScan::pos, h);
    const GroupCodes negatives = [&] {
      GroupCodes c = codes;
      for (size_t k = 0; k < K; ++k) c[k] += active.positives;
      return c;
    }();
    AccumulateClass<K>(negatives, nullptr, w + active.positives,
                       active.all_weights.size() - active.positives, &ColumnScan::neg, h);
    return;
  }
  AccumulateClass<K>(codes, active.positive_rows.data(), active.positive_weights.data(),
                     active.positive_rows.size(), &ColumnScan::pos, h);
  AccumulateClass<K>(codes, active.negative_rows.data(), active.negative_weights.data(),
                     active.negative_rows.size(), &ColumnScan::neg, h);
}

void Accumulate(const GroupCodes& codes, size_t count, const ActiveRows& active, GroupScans& h) {
  static_assert(kGroup == 4);
  switch (count) {
    case 4:
      return AccumulateGroup<4>(codes, active, h);
    case 3:
      return AccumulateGroup<3>(codes, active, h);
    case 2:
      return AccumulateGroup<2>(codes, active, h);
    default:
      return AccumulateGroup<1>(codes, active, h);
  }
}

double RealScore(const BranchWeights& w) {
  return std::sqrt(w.left_pos * w.left_neg) + std::sqrt(w.right_pos * w.right_neg) +
         std::sqrt(w.missing_pos * w.missing_neg);
}

double DiscreteScore(const BranchWeights& w) {
  return std::min(w.left_pos, w.left_neg) + std::min(w.right_pos, w.right_neg) +
         std::min(w.missing_pos, w.missing_neg);
}

BranchWeights WeightsAt(const ColumnScan& h, size_t k) {
  BranchWeights w;
  w.left_pos = h.left_pos[k];
  w.left_neg = h.left_neg[k];
  // Running sums of non-negative terms never decrease, and the empty bins above `last` add
  // exact zeros: an empty right side is an exact 0 here.
  w.right_pos = h.left_pos[h.bins - 1] - w.left_pos;
  w.right_neg = h.left_neg[h.bins - 1] - w.left_neg;
  w.missing_pos = h.pos[kMissingCode];
  w.missing_neg = h.neg[kMissingCode];
  return w;
}

// The splits "codes <= k" that leave active weight in at least two branches: without missing
// rows first <= k < last, with them every k.
std::pair<size_t, size_t> SplitRange(const ColumnScan& h) {
  if (h.pos[kMissingCode] + h.neg[kMissingCode] > 0) {
    return {0, std::max<size_t>(h.bins - 1, 1)};
  }
  return {h.first, h.last};
}

// RealScore of every split k in [begin, end), as RealScore adds them (the missing branch's term
// is the same for every k). Its square roots are most of a round; wider vectors take more of
// them at once, each correctly rounded, so every CPU's clone gives the same scores.
TESSERA_TARGET_CLONES("avx512f", "avx2", "default")
void RealScores(ColumnScan& h, size_t begin, size_t end) {
  const double total_pos = h.left_pos[h.bins - 1], total_neg = h.left_neg[h.bins - 1];
  const double missing = std::sqrt(h.pos[kMissingCode] * h.neg[kMissingCode]);
  for (size_t k = begin; k < end; ++k) {
    const double lp = h.left_pos[k], ln = h.left_neg[k];
    h.score[k] = std::sqrt(lp * ln) + std::sqrt((total_pos - lp) * (total_neg - ln)) + missing;
  }
}

// Scores go to an array first, so that the loop has no branch and vectorises; `best` then keeps
// the first of equal scores.
template <double (*Score)(const BranchWeights&)>
void ScanColumn(ColumnScan& h, uint32_t column, SplitChoice& best) {
  const auto [begin, end] = SplitRange(h);
  if constexpr (Score == RealScore) {
    RealScores(h, begin, end);
  } else {
    for (size_t k = begin; k < end; ++k) h.score[k] = Score(WeightsAt(h, k));
  }
  for (size_t k = begin; k < end; ++k) {
    if (h.score[k] < best.score) {
      best = {true, h.score[k], column, static_cast<uint32_t>(k), WeightsAt(h, k)};
    }
  }
}

void Scan(BoostKind kind, ColumnScan& h, size_t column, SplitChoice& best) {
  if (!h.Finish()) return;
  if (kind == BoostKind::kReal) {
    ScanColumn<RealScore>(h, static_cast<uint32_t>(column), best);
  } else {
    ScanColumn<DiscreteScore>(h, static_cast<uint32_t>(column), best);
  }
}

bool Usable(const QuantisedMatrix& matrix, size_t c) {
  const size_t bins = matrix.bin_count[c];
  return bins >= 2 || (bins == 1 && matrix.has_missing[c]);  // else constant
}

SplitChoice BestInChunk(const QuantisedMatrix& matrix, const ActiveRows& active, BoostKind kind,
                        size_t chunk, GroupScans& scans) {
  SplitChoice best;
  const size_t end = std::min(matrix.columns, (chunk + 1) * kChunkColumns);
  size_t c = chunk * kChunkColumns;
  while (c < end) {
    std::array<size_t, kGroup> columns{};
    GroupCodes codes{};
    size_t count = 0;
    for (; c < end && count < kGroup; ++c) {
      if (!Usable(matrix, c)) continue;
      scans[count].Clear(matrix.bin_count[c]);
      codes[count] = matrix.column(c);
      columns[count++] = c;
    }
    if (count == 0) break;
    Accumulate(codes, count, active, scans);
    // In column order, so that of equal scores the lowest column's is kept.
    for (size_t k = 0; k < count; ++k) Scan(kind, scans[k], columns[k], best);
  }
  return best;
}

}  // namespace

SplitChoice BestSplit(const QuantisedMatrix& matrix, const ActiveRows& active, BoostKind kind,
                      int threads) {
  const size_t chunks = (matrix.columns + kChunkColumns - 1) / kChunkColumns;
  std::vector<SplitChoice> per_chunk(chunks);
  const int workers = WorkerThreads(threads, chunks);
  std::vector<GroupScans> scratch(static_cast<size_t>(workers));
  ParallelFor(chunks, {workers}, [&](size_t chunk, int worker, std::stop_token) {
    per_chunk[chunk] =
        BestInChunk(matrix, active, kind, chunk, scratch[static_cast<size_t>(worker)]);
  });
  SplitChoice best;
  for (const SplitChoice& choice : per_chunk) {
    if (choice.valid && choice.score < best.score) best = choice;
  }
  return best;
}

}  // namespace tessera::boost_internal
