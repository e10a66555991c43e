// Tessera's own learner: AdaBoost over stumps on a byte-quantised copy of the training columns.
// Conventions follow cv::ml::Boost (docs/learner.md): weights start equal and are renormalised to
// sum 1 after every round, weight trimming picks the next round's rows as OpenCV does, Discrete
// AdaBoost's error is measured on all rows.
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/boost/boost.h"
#include "core/boost/quantize.h"
#include "core/boost/stump_search.h"
#include "core/util/worker_pool.h"

namespace tessera {
namespace {

using boost_internal::ActiveRows;
using boost_internal::BranchWeights;
using boost_internal::kMissingCode;
using boost_internal::QuantisedMatrix;
using boost_internal::SplitChoice;

enum Branch { kLeft = 0, kRight = 1, kMissingBranch = 2 };

// A chosen stump before its threshold is turned back into raw units.
struct WeakStump {
  uint32_t column = 0;  // position in data.columns
  uint32_t bin = 0;
  std::array<double, 3> output{};  // per Branch
  double weight = 1.0;
};

// Positions in data.rows, positives first (each class in its original order), so that the
// histogram loops of each class walk increasing, contiguous row ids.
std::vector<uint32_t> ClassOrder(const TrainingSet& data, size_t& positives) {
  std::vector<uint32_t> order;
  order.reserve(data.rows.size());
  for (uint8_t wanted : {uint8_t{1}, uint8_t{0}}) {
    for (size_t i = 0; i < data.rows.size(); ++i) {
      if (data.labels[i] == wanted) order.push_back(static_cast<uint32_t>(i));
    }
    if (wanted == 1) positives = order.size();
  }
  return order;
}

// OpenCV's weight trimming (boost.cpp, updateWeightsAndTrim): with weights summing to 1, drop
// the lightest rows until their total reaches 1 - rate; rows as heavy as the first kept one
// are all kept.
double TrimThreshold(const std::vector<double>& weights, double rate) {
  if (rate >= 1.0) return 0.0;
  std::vector<double> sorted = weights;
  std::sort(sorted.begin(), sorted.end());
  double left = 1.0 - rate;
  size_t i = 0;
  for (; i < sorted.size() && left > 0; ++i) left -= sorted[i];
  return i < sorted.size() ? sorted[i] : DBL_MAX;
}

ActiveRows SelectActive(const std::vector<double>& weights, size_t positives, double threshold) {
  ActiveRows active;
  active.positives = positives;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] < threshold) continue;
    const bool positive = i < positives;
    (positive ? active.positive_rows : active.negative_rows).push_back(static_cast<uint32_t>(i));
    (positive ? active.positive_weights : active.negative_weights).push_back(weights[i]);
  }
  // Reading every code beats following row lists once half the rows or more are active.
  if (2 * (active.positive_rows.size() + active.negative_rows.size()) >= weights.size()) {
    active.all_weights = weights;
    for (double& w : active.all_weights) w = w < threshold ? 0.0 : w;
  }
  return active;
}

// Real AdaBoost's branch output, smoothed as Schapire and Singer (1999) suggest, with ε half the
// starting weight of one row: an almost empty branch says little.
double RealOutput(double pos, double neg, double eps) {
  return 0.5 * std::log((pos + eps) / (neg + eps));
}

// Discrete AdaBoost's branch output: the weighted majority; `tie` when there is none (an empty
// branch): the majority of all active rows.
double DiscreteOutput(double pos, double neg, double tie) {
  return pos > neg ? 1.0 : pos < neg ? -1.0 : tie;
}

std::array<double, 3> BranchOutputs(BoostKind kind, const BranchWeights& w, double eps) {
  std::array<double, 3> out{};
  if (kind == BoostKind::kReal) {
    out = {RealOutput(w.left_pos, w.left_neg, eps), RealOutput(w.right_pos, w.right_neg, eps),
           RealOutput(w.missing_pos, w.missing_neg, eps)};
  } else {
    const double pos = w.left_pos + w.right_pos + w.missing_pos;
    const double tie = pos >= w.left_neg + w.right_neg + w.missing_neg ? 1.0 : -1.0;
    out = {DiscreteOutput(w.left_pos, w.left_neg, tie),
           DiscreteOutput(w.right_pos, w.right_neg, tie),
           DiscreteOutput(w.missing_pos, w.missing_neg, tie)};
  }
  // A side without active rows is no evidence of its own: it answers as the other side, so that
  // e.g. a column with one value plus missing values gives a clean "present vs missing" stump.
  if (w.left_pos + w.left_neg == 0) out[kLeft] = out[kRight];
  if (w.right_pos + w.right_neg == 0) out[kRight] = out[kLeft];
  return out;
}

Branch BranchOf(uint8_t code, uint32_t bin) {
  if (code == kMissingCode) return kMissingBranch;
  return code <= bin ? kLeft : kRight;
}

// Discrete AdaBoost's α from the weighted error over all rows, clamped as OpenCV's log_ratio.
double DiscreteAlpha(const uint8_t* codes, const std::vector<double>& weights, size_t positives,
                     const WeakStump& s) {
  double err = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    const double y = i < positives ? 1.0 : -1.0;
    if (s.output[BranchOf(codes[i], s.bin)] != y) err += weights[i];
  }
  err = std::clamp(err, 1e-5, 1.0 - 1e-5);
  return 0.5 * std::log((1.0 - err) / err);
}

// w_i *= exp(-y_i · weight · output), then renormalised to sum 1.
void UpdateWeights(const uint8_t* codes, size_t positives, const WeakStump& s,
                   std::vector<double>& weights) {
  std::array<std::array<double, 2>, 3> factor{};  // [branch][positive]
  for (size_t b = 0; b < 3; ++b) {
    factor[b][1] = std::exp(-s.weight * s.output[b]);
    factor[b][0] = std::exp(s.weight * s.output[b]);
  }
  double sum = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    weights[i] *= factor[BranchOf(codes[i], s.bin)][i < positives ? 1 : 0];
    sum += weights[i];
  }
  if (!(sum > 0)) return;
  for (double& w : weights) w /= sum;
}

WeakStump BoostRound(const QuantisedMatrix& q, BoostKind kind, size_t positives, double eps,
                     const ActiveRows& active, int threads, std::vector<double>& weights) {
  const SplitChoice best = boost_internal::BestSplit(q, active, kind, threads);
  if (!best.valid) {
    throw std::invalid_argument("boost: no column separates the training rows (all constant)");
  }
  WeakStump s;
  s.column = best.column;
  s.bin = best.bin;
  s.output = BranchOutputs(kind, best.weights, eps);
  const uint8_t* codes = q.column(best.column);
  if (kind == BoostKind::kDiscrete) s.weight = DiscreteAlpha(codes, weights, positives, s);
  UpdateWeights(codes, positives, s, weights);
  return s;
}

// Turns bins back into raw thresholds: the edge above the stump's last left bin.
BoostModel ToModel(const TrainingSet& data, BoostKind kind, int bins,
                   const std::vector<WeakStump>& weak) {
  std::vector<uint32_t> used;
  for (const WeakStump& s : weak) used.push_back(s.column);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  const std::vector<std::vector<float>> edges = boost_internal::EdgesOfColumns(data, used, bins);
  BoostModel model;
  model.kind = kind;
  for (const WeakStump& s : weak) {
    const size_t u =
        static_cast<size_t>(std::lower_bound(used.begin(), used.end(), s.column) - used.begin());
    Stump out;
    out.column = data.columns[s.column];
    // A column with one value has no edge; its stump has left == right, so any threshold works.
    out.threshold = s.bin < edges[u].size() ? static_cast<double>(edges[u][s.bin]) : 0.0;
    out.left = s.output[kLeft];
    out.right = s.output[kRight];
    out.missing = s.output[kMissingBranch];
    out.weight = s.weight;
    model.stumps.push_back(out);
  }
  return model;
}

}  // namespace

BoostModel TrainBoost(const TrainingSet& data, const BoostOptions& options) {
  data.Check();
  options.Check();
  const int threads = WorkerThreads(options.threads, std::numeric_limits<size_t>::max());
  size_t positives = 0;
  const std::vector<uint32_t> order = ClassOrder(data, positives);
  const QuantisedMatrix q = boost_internal::Quantise(data, order, options.bins, threads);
  const size_t n = order.size();
  const double eps = 0.5 / static_cast<double>(n);
  std::vector<double> weights(n, 1.0 / static_cast<double>(n));
  std::vector<WeakStump> weak;
  double threshold = 0.0;  // the first round uses every row, as OpenCV does
  for (int round = 0; round < options.weak_count; ++round) {
    const ActiveRows active = SelectActive(weights, positives, threshold);
    weak.push_back(BoostRound(q, options.kind, positives, eps, active, threads, weights));
    threshold = TrimThreshold(weights, options.weight_trim);
  }
  return ToModel(data, options.kind, options.bins, weak);
}

}  // namespace tessera
