#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tessera {

// AdaBoost over decision stumps with missing values (first paper, Sec. III-B; docs/design.md,
// Learner).
//
// A stump looks at one column x of the feature matrix: output `missing` when x is missing (NaN),
// `left` when x <= threshold, `right` otherwise. The strong classifier's score is
// Σ weight · output; label 1 when the score is > 0. Real AdaBoost: outputs are the half
// log-odds of each branch and weight is 1. Discrete AdaBoost: outputs are ±1 and weight is α.
struct Stump {
  uint32_t column = 0;     // column of the feature matrix (voxel * 30 + feature)
  double threshold = 0.0;  // raw feature units
  double left = 0.0;
  double right = 0.0;
  double missing = 0.0;
  double weight = 1.0;

  double Output(double x) const {
    if (x != x) return weight * missing;  // NaN
    return weight * (x <= threshold ? left : right);
  }
};

enum class BoostKind { kDiscrete, kReal };
const char* BoostKindName(BoostKind kind);  // "discrete", "real"

struct BoostModel {
  BoostKind kind = BoostKind::kReal;
  std::vector<Stump> stumps;  // in the order boosting chose them
};

// Score of a sample whose feature values are given per column by `value(column)`.
template <typename ValueOf>
double BoostScore(const BoostModel& model, ValueOf value) {
  double score = 0.0;
  for (const Stump& s : model.stumps) score += s.Output(value(s.column));
  return score;
}

// Read-only access to a samples × columns float32 matrix (NaN = missing), in memory or on disk.
class FeatureRows {
 public:
  virtual ~FeatureRows() = default;
  virtual size_t rows() const = 0;
  virtual size_t columns() const = 0;
  // out[i] = value of (row, columns[i]). Safe to call from several threads at once.
  virtual void Gather(size_t row, std::span<const uint32_t> columns,
                      std::span<float> out) const = 0;
};

// A matrix held in memory by the caller (row-major, `columns` floats per row).
class DenseFeatureRows final : public FeatureRows {
 public:
  DenseFeatureRows(const float* data, size_t rows, size_t columns)
      : data_(data), rows_(rows), columns_(columns) {}
  size_t rows() const override { return rows_; }
  size_t columns() const override { return columns_; }
  void Gather(size_t row, std::span<const uint32_t> columns, std::span<float> out) const override;

 private:
  const float* data_;
  size_t rows_;
  size_t columns_;
};

// What to train on: a subset of the rows (the training split) and of the columns (the feature set
// after the voxel filter), with a 0/1 label per chosen row.
struct TrainingSet {
  const FeatureRows* matrix = nullptr;
  std::vector<uint32_t> rows;
  std::vector<uint32_t> columns;
  std::vector<uint8_t> labels;  // one per row, 0 or 1

  void Check() const;  // throws std::invalid_argument
};

struct BoostOptions {
  BoostKind kind = BoostKind::kReal;
  int weak_count = 100;       // n_weak
  double weight_trim = 0.95;  // OpenCV's weight_trim_rate: rounds use the rows holding this share
                              // of the weight (1 = all rows)
  int bins = 255;             // own learner: quantisation bins per column (missing has its own)
  int threads = 0;            // 0 = one per core; the model is the same whatever the number
  void Check() const;         // throws std::invalid_argument
};

// Tessera's own learner (the default): every column quantised into at most `bins` bins whose
// edges come from the training rows only, one byte per value, per-column histograms of the
// weights per round. Stump thresholds are given back in raw feature units.
BoostModel TrainBoost(const TrainingSet& data, const BoostOptions& options);

// The paper's backend, cv::ml::Boost with depth-1 trees, as the reference; its trees are turned
// into the same stumps. The missing-value encoding it is given is documented in docs/learner.md.
BoostModel TrainOpenCvBoost(const TrainingSet& data, const BoostOptions& options);

}  // namespace tessera
