#include "core/boost/boost.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tessera {
namespace {

// Far beyond any realistic feature set, and small enough that round counts fit an int comfortably.
constexpr int kMaxWeakCount = 100'000;
constexpr int kMaxThreads = 1024;

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

void CheckColumns(const TrainingSet& set) {
  Require(!set.columns.empty(), "training set: no columns");
  const size_t available = set.matrix->columns();
  for (uint32_t c : set.columns) {
    Require(c < available, "training set: column " + std::to_string(c) +
                               " out of range (matrix has " + std::to_string(available) +
                               " columns)");
  }
  std::vector<uint32_t> sorted = set.columns;
  std::sort(sorted.begin(), sorted.end());
  Require(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end(),
          "training set: a column is listed twice");
}

void CheckRows(const TrainingSet& set) {
  Require(!set.rows.empty(), "training set: no rows");
  Require(set.labels.size() == set.rows.size(),
          "training set: " + std::to_string(set.labels.size()) + " labels for " +
              std::to_string(set.rows.size()) + " rows");
  const size_t available = set.matrix->rows();
  for (uint32_t r : set.rows) {
    Require(r < available, "training set: row " + std::to_string(r) + " out of range (matrix has " +
                               std::to_string(available) + " rows)");
  }
  size_t positives = 0;
  for (uint8_t label : set.labels) {
    Require(label <= 1, "training set: labels must be 0 or 1, got " + std::to_string(label));
    positives += label;
  }
  // Boosting a single class learns nothing; OpenCV refuses it too.
  Require(positives > 0 && positives < set.labels.size(),
          "training set: both classes are needed (got " + std::to_string(positives) +
              " positive of " + std::to_string(set.labels.size()) + ")");
}

}  // namespace

const char* BoostKindName(BoostKind kind) {
  switch (kind) {
    case BoostKind::kDiscrete:
      return "discrete";
    case BoostKind::kReal:
      return "real";
  }
  return "unknown";
}

void DenseFeatureRows::Gather(size_t row, std::span<const uint32_t> columns,
                              std::span<float> out) const {
  if (row >= rows_ || out.size() != columns.size()) {
    throw std::out_of_range("DenseFeatureRows::Gather: bad row or output size");
  }
  const float* src = data_ + row * columns_;
  for (size_t i = 0; i < columns.size(); ++i) out[i] = src[columns[i]];
}

void TrainingSet::Check() const {
  Require(matrix != nullptr, "training set: no feature matrix");
  CheckRows(*this);
  CheckColumns(*this);
}

void BoostOptions::Check() const {
  Require(kind == BoostKind::kReal || kind == BoostKind::kDiscrete, "boost: unknown kind");
  Require(weak_count >= 1 && weak_count <= kMaxWeakCount,
          "boost: weak_count must be in [1, " + std::to_string(kMaxWeakCount) + "], got " +
              std::to_string(weak_count));
  // Written so that NaN fails too.
  Require(weight_trim > 0.0 && weight_trim <= 1.0,
          "boost: weight_trim must be in (0, 1], got " + std::to_string(weight_trim));
  Require(bins >= 2 && bins <= 255, "boost: bins must be in [2, 255], got " + std::to_string(bins));
  Require(threads >= 0 && threads <= kMaxThreads, "boost: threads must be in [0, " +
                                                      std::to_string(kMaxThreads) + "], got " +
                                                      std::to_string(threads));
}

}  // namespace tessera
