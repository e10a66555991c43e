#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "core/boost/boost.h"
#include "core/boost/quantize.h"

namespace tessera::boost_internal {

// The rows one round builds its histograms from (after weight trimming), split by class:
// row ids of the QuantisedMatrix and their weights, in increasing row order.
struct ActiveRows {
  std::vector<uint32_t> positive_rows, negative_rows;
  std::vector<double> positive_weights, negative_weights;
  // When most rows are active, also every row's weight with 0 for the trimmed ones (matrix rows
  // [0, positives) are the positives): histograms then read the codes in order without the
  // indirection. Adding zeros changes no sum, so both ways give the same histograms.
  std::vector<double> all_weights;
  size_t positives = 0;
};

// Active weight of each class in each branch of a stump.
struct BranchWeights {
  double left_pos = 0, left_neg = 0;
  double right_pos = 0, right_neg = 0;
  double missing_pos = 0, missing_neg = 0;
};

struct SplitChoice {
  bool valid = false;
  double score = std::numeric_limits<double>::infinity();  // smaller is better
  uint32_t column = 0;                                     // column of the QuantisedMatrix
  uint32_t bin = 0;                                        // left branch: codes <= bin
  BranchWeights weights;
};

// The best stump over every column: Real AdaBoost minimises Σ sqrt(W+ W−) over the three
// branches (Z / 2), Discrete the weighted error of the branch majorities. A split needs active
// weight in at least two branches. Ties go to the lowest column, then the lowest bin; each
// column's histogram is built by one thread, so the choice is the same for any thread count.
SplitChoice BestSplit(const QuantisedMatrix& matrix, const ActiveRows& active, BoostKind kind,
                      int threads);

}  // namespace tessera::boost_internal
