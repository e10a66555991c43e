#include "core/boost/stump_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "core/boost/parallel.h"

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

// Histograms of one column from the active-row lists. The classes are interleaved: two
// independent chains of additions instead of one when neighbouring rows share a bin.
void AccumulateSparse(const uint8_t* codes, const ActiveRows& active, ColumnScan& h) {
  const std::vector<uint32_t>& pr = active.positive_rows;
  const std::vector<uint32_t>& nr = active.negative_rows;
  const std::vector<double>& pw = active.positive_weights;
  const std::vector<double>& nw = active.negative_weights;
  const size_t both = std::min(pr.size(), nr.size());
  for (size_t i = 0; i < both; ++i) {
    h.pos[codes[pr[i]]] += pw[i];
    h.neg[codes[nr[i]]] += nw[i];
  }
  for (size_t i = both; i < pr.size(); ++i) h.pos[codes[pr[i]]] += pw[i];
  for (size_t i = both; i < nr.size(); ++i) h.neg[codes[nr[i]]] += nw[i];
}

// Histograms of one column from every row's weight, trimmed rows weighing 0.
void AccumulateDense(const uint8_t* codes, const ActiveRows& active, ColumnScan& h) {
  const double* w = active.all_weights.data();
  const size_t n = active.all_weights.size();
  for (size_t i = 0; i < active.positives; ++i) h.pos[codes[i]] += w[i];
  for (size_t i = active.positives; i < n; ++i) h.neg[codes[i]] += w[i];
}

// The same for two columns in one walk over the rows: each weight is loaded once for both.
void AccumulateDensePair(const uint8_t* a, const uint8_t* b, const ActiveRows& active,
                         ColumnScan& ha, ColumnScan& hb) {
  const double* w = active.all_weights.data();
  const size_t n = active.all_weights.size();
  for (size_t i = 0; i < active.positives; ++i) {
    ha.pos[a[i]] += w[i];
    hb.pos[b[i]] += w[i];
  }
  for (size_t i = active.positives; i < n; ++i) {
    ha.neg[a[i]] += w[i];
    hb.neg[b[i]] += w[i];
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

// Scores go to an array first, so that the loop has no branch and vectorises; `best` then keeps
// the first of equal scores.
template <double (*Score)(const BranchWeights&)>
void ScanColumn(ColumnScan& h, uint32_t column, SplitChoice& best) {
  const auto [begin, end] = SplitRange(h);
  for (size_t k = begin; k < end; ++k) h.score[k] = Score(WeightsAt(h, k));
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

struct Scratch {
  ColumnScan a, b;
};

SplitChoice BestInChunk(const QuantisedMatrix& matrix, const ActiveRows& active, BoostKind kind,
                        size_t chunk, Scratch& s) {
  SplitChoice best;
  const bool dense = !active.all_weights.empty();
  const size_t end = std::min(matrix.columns, (chunk + 1) * kChunkColumns);
  for (size_t c = chunk * kChunkColumns; c < end; ++c) {
    if (!Usable(matrix, c)) continue;
    s.a.Clear(matrix.bin_count[c]);
    if (dense && c + 1 < end && Usable(matrix, c + 1)) {
      s.b.Clear(matrix.bin_count[c + 1]);
      AccumulateDensePair(matrix.column(c), matrix.column(c + 1), active, s.a, s.b);
      Scan(kind, s.a, c, best);
      Scan(kind, s.b, ++c, best);
      continue;
    }
    if (dense) {
      AccumulateDense(matrix.column(c), active, s.a);
    } else {
      AccumulateSparse(matrix.column(c), active, s.a);
    }
    Scan(kind, s.a, c, best);
  }
  return best;
}

}  // namespace

SplitChoice BestSplit(const QuantisedMatrix& matrix, const ActiveRows& active, BoostKind kind,
                      int threads) {
  const size_t chunks = (matrix.columns + kChunkColumns - 1) / kChunkColumns;
  std::vector<SplitChoice> per_chunk(chunks);
  const int workers = static_cast<int>(std::min<size_t>(static_cast<size_t>(threads), chunks));
  std::vector<Scratch> scratch(static_cast<size_t>(std::max(workers, 1)));
  ParallelFor(chunks, workers, [&](size_t chunk, int worker) {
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
