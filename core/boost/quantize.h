#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/boost/boost.h"
#include "core/boost/float_sort.h"

namespace tessera::boost_internal {

// Byte code of a missing value; bins use 0 .. bins-1 <= 254.
inline constexpr uint8_t kMissingCode = 255;

// Bin edges of one column from its training values (NaN = missing, any order): value x falls in
// bin "number of edges < x", so bin <= k is exactly x <= edges[k] for every training value. Each
// edge is a float between two adjacent distinct training values a < b (their midpoint, or a when
// no float lies strictly between them), so the comparison agrees in float and in double.
// At most bins - 1 edges, cut at quantiles; fewer distinct values than bins give one bin each.
// `distinct` (when not null) gets the number of distinct values.
struct ColumnScratch {  // reused between calls
  std::vector<float> sorted;
  SortScratch sort;
};
std::vector<float> ColumnEdges(std::span<const float> values, int bins, ColumnScratch& scratch,
                               size_t* distinct = nullptr);

// Bin of a non-missing value for `edges` from ColumnEdges.
uint8_t BinOf(std::span<const float> edges, float x);

// The training rows of the chosen columns, one byte per value, column-major.
struct QuantisedMatrix {
  size_t rows = 0;
  size_t columns = 0;
  std::vector<uint8_t> codes;        // codes[column * rows + row]
  std::vector<uint16_t> bin_count;   // per column: distinct training values, at most `bins`
  std::vector<uint8_t> has_missing;  // per column: 1 when some training value is missing

  const uint8_t* column(size_t c) const { return codes.data() + c * rows; }
};

// Quantises data.columns over the rows data.rows[order[i]] (row i of the result), streaming
// blocks of columns through FeatureRows::Gather so that the float matrix is never held whole.
QuantisedMatrix Quantise(const TrainingSet& data, std::span<const uint32_t> order, int bins,
                         int threads);

// ColumnEdges of the given positions in data.columns, gathered again from the matrix.
std::vector<std::vector<float>> EdgesOfColumns(const TrainingSet& data,
                                               std::span<const uint32_t> column_positions,
                                               int bins);

}  // namespace tessera::boost_internal
