#include "core/boost/quantize.h"

#include <algorithm>

#include "core/util/worker_pool.h"

namespace tessera::boost_internal {
namespace {

// A block of columns is gathered row by row into a rows × block buffer: small enough to stay in
// a core's cache while it is read column by column (and to keep the training's extra memory a
// small fraction of the codes), large enough that one Gather call amortises its overheads.
constexpr size_t kBlockColumns = 64;

bool IsMissing(float x) { return x != x; }

// A float t with a <= t < b, so that "x <= t" splits a from b in float and in double alike.
float EdgeBetween(float a, float b) {
  const float mid = static_cast<float>((static_cast<double>(a) + static_cast<double>(b)) * 0.5);
  return mid < b ? mid : a;
}

// Sorted non-missing values of `values` into scratch.sorted.
void SortPresent(std::span<const float> values, ColumnScratch& scratch) {
  scratch.sorted.clear();
  for (float x : values) {
    if (!IsMissing(x)) scratch.sorted.push_back(x);
  }
  SortFloats(scratch.sorted, scratch.sort);
}

size_t CountDistinct(const std::vector<float>& sorted) {
  size_t distinct = sorted.empty() ? 0 : 1;
  for (size_t i = 1; i < sorted.size(); ++i) distinct += sorted[i] != sorted[i - 1];
  return distinct;
}

// One edge between every pair of adjacent distinct values.
std::vector<float> AllEdges(const std::vector<float>& sorted) {
  std::vector<float> edges;
  for (size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i] != sorted[i - 1]) edges.push_back(EdgeBetween(sorted[i - 1], sorted[i]));
  }
  return edges;
}

// Cuts near the ranks b·n/bins, each moved up to the next change of value (a run of equal values
// stays in one bin); cuts that land on the same change merge, so heavy ties give fewer bins.
std::vector<float> QuantileEdges(const std::vector<float>& sorted, int bins) {
  std::vector<float> edges;
  const size_t n = sorted.size();
  const size_t nbins = static_cast<size_t>(bins);
  size_t j = 1;
  for (size_t b = 1; b < nbins; ++b) {
    j = std::max(j, b * n / nbins);
    while (j < n && sorted[j] == sorted[j - 1]) ++j;
    if (j >= n) break;
    edges.push_back(EdgeBetween(sorted[j - 1], sorted[j]));
    ++j;
  }
  return edges;
}

std::vector<float> EdgesOfSorted(const std::vector<float>& sorted, int bins, size_t* distinct) {
  const size_t count = CountDistinct(sorted);
  if (distinct != nullptr) *distinct = count;
  if (count <= static_cast<size_t>(bins)) return AllEdges(sorted);
  return QuantileEdges(sorted, bins);
}

struct BlockScratch {
  std::vector<float> values;  // rows × block, row-major as Gather writes it
  std::vector<float> column;
  ColumnScratch present;       // the column's non-missing values, sorted
  std::vector<uint32_t> rows;  // their rows
};

// Codes from the sorted values: one walk, the bin moving up past each edge.
void QuantiseColumn(std::span<const float> column, int bins, BlockScratch& scratch, uint8_t* codes,
                    uint16_t& bin_count, uint8_t& has_missing) {
  std::vector<float>& sorted = scratch.present.sorted;
  sorted.clear();
  scratch.rows.clear();
  for (size_t r = 0; r < column.size(); ++r) {
    if (IsMissing(column[r])) {
      codes[r] = kMissingCode;
    } else {
      sorted.push_back(column[r]);
      scratch.rows.push_back(static_cast<uint32_t>(r));
    }
  }
  has_missing = sorted.size() < column.size();
  SortFloatsTagged(sorted, scratch.rows, scratch.present.sort);
  size_t distinct = 0;
  const std::vector<float> edges = EdgesOfSorted(sorted, bins, &distinct);
  bin_count = static_cast<uint16_t>(distinct == 0 ? 0 : edges.size() + 1);
  uint8_t bin = 0;
  for (size_t j = 0; j < sorted.size(); ++j) {
    while (bin < edges.size() && edges[bin] < sorted[j]) ++bin;
    codes[scratch.rows[j]] = bin;
  }
}

void QuantiseBlock(const TrainingSet& data, std::span<const uint32_t> order, int bins, size_t first,
                   BlockScratch& scratch, QuantisedMatrix& out) {
  const size_t n = order.size();
  const size_t width = std::min(kBlockColumns, data.columns.size() - first);
  const std::span<const uint32_t> columns(data.columns.data() + first, width);
  scratch.values.resize(n * width);
  for (size_t i = 0; i < n; ++i) {
    data.matrix->Gather(data.rows[order[i]], columns,
                        std::span<float>(scratch.values.data() + i * width, width));
  }
  scratch.column.resize(n);
  for (size_t c = 0; c < width; ++c) {
    for (size_t i = 0; i < n; ++i) scratch.column[i] = scratch.values[i * width + c];
    const size_t pos = first + c;
    QuantiseColumn(scratch.column, bins, scratch, out.codes.data() + pos * n, out.bin_count[pos],
                   out.has_missing[pos]);
  }
}

}  // namespace

std::vector<float> ColumnEdges(std::span<const float> values, int bins, ColumnScratch& scratch,
                               size_t* distinct) {
  SortPresent(values, scratch);
  return EdgesOfSorted(scratch.sorted, bins, distinct);
}

uint8_t BinOf(std::span<const float> edges, float x) {
  return static_cast<uint8_t>(std::lower_bound(edges.begin(), edges.end(), x) - edges.begin());
}

QuantisedMatrix Quantise(const TrainingSet& data, std::span<const uint32_t> order, int bins,
                         int threads) {
  QuantisedMatrix out;
  out.rows = order.size();
  out.columns = data.columns.size();
  out.codes.resize(out.rows * out.columns);
  out.bin_count.resize(out.columns);
  out.has_missing.resize(out.columns);
  const size_t blocks = (out.columns + kBlockColumns - 1) / kBlockColumns;
  const int workers = WorkerThreads(threads, blocks);
  std::vector<BlockScratch> scratch(static_cast<size_t>(workers));
  ParallelFor(blocks, {workers}, [&](size_t block, int worker, std::stop_token) {
    QuantiseBlock(data, order, bins, block * kBlockColumns, scratch[static_cast<size_t>(worker)],
                  out);
  });
  return out;
}

std::vector<std::vector<float>> EdgesOfColumns(const TrainingSet& data,
                                               std::span<const uint32_t> column_positions,
                                               int bins) {
  const size_t n = data.rows.size();
  std::vector<std::vector<float>> edges(column_positions.size());
  std::vector<uint32_t> columns;
  std::vector<float> values, column(n);
  ColumnScratch scratch;
  for (size_t first = 0; first < column_positions.size(); first += kBlockColumns) {
    const size_t width = std::min(kBlockColumns, column_positions.size() - first);
    columns.resize(width);
    for (size_t c = 0; c < width; ++c) columns[c] = data.columns[column_positions[first + c]];
    values.resize(n * width);
    for (size_t i = 0; i < n; ++i) {
      data.matrix->Gather(data.rows[i], columns,
                          std::span<float>(values.data() + i * width, width));
    }
    for (size_t c = 0; c < width; ++c) {
      for (size_t i = 0; i < n; ++i) column[i] = values[i * width + c];
      edges[first + c] = ColumnEdges(column, bins, scratch);
    }
  }
  return edges;
}

}  // namespace tessera::boost_internal
