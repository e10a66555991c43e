// The paper's backend, cv::ml::Boost (OpenCV 4.6), and the conversion of its depth-1 trees into
// Tessera's stumps. How OpenCV treats splits and missing values is read from its sources
// (modules/ml/src/boost.cpp, tree.cpp, data.cpp) and summarised in docs/learner.md.
#include "core/boost/opencv_boost.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tessera::boost_internal {
namespace {

int OpenCvBoostType(BoostKind kind) {
  return kind == BoostKind::kReal ? cv::ml::Boost::REAL : cv::ml::Boost::DISCRETE;
}

const cv::ml::DTrees::Node& Leaf(const std::vector<cv::ml::DTrees::Node>& nodes, int index) {
  if (index < 0 || static_cast<size_t>(index) >= nodes.size() ||
      nodes[static_cast<size_t>(index)].split >= 0) {
    throw std::logic_error("cv::ml::Boost gave a tree deeper than one split");
  }
  return nodes[static_cast<size_t>(index)];
}

// A root that OpenCV did not split (too few or too pure rows) adds its value to every sample.
Stump ConstantStump(double value, uint32_t column) {
  Stump s;
  s.column = column;
  s.left = s.right = s.missing = value;
  return s;
}

Stump StumpOfTree(const cv::ml::Boost& boost, int root, std::span<const uint32_t> columns) {
  const std::vector<cv::ml::DTrees::Node>& nodes = boost.getNodes();
  const cv::ml::DTrees::Node& node = nodes.at(static_cast<size_t>(root));
  if (node.split < 0) return ConstantStump(node.value, columns[0]);
  const cv::ml::DTrees::Split& split = boost.getSplits().at(static_cast<size_t>(node.split));
  // DTreesImpl::predictTrees sends an ordered value left when val <= c and never looks at
  // `inversed` for ordered splits; training never sets it. Refuse rather than guess.
  if (split.inversed || split.next >= 0) {
    throw std::logic_error("cv::ml::Boost gave an inversed or surrogate split");
  }
  if (split.varIdx < 0 || static_cast<size_t>(split.varIdx) >= columns.size()) {
    throw std::logic_error("cv::ml::Boost split on an unknown variable");
  }
  Stump s;
  s.column = columns[static_cast<size_t>(split.varIdx)];
  s.threshold = static_cast<double>(split.c);
  s.left = Leaf(nodes, node.left).value;
  s.right = Leaf(nodes, node.right).value;
  // Missing values reach OpenCV as kOpenCvMissing and follow the same comparison (defaultDir is
  // only used when TrainData has no substitute values, which 4.6 always has).
  s.missing = kOpenCvMissing <= split.c ? s.left : s.right;
  return s;  // weight 1: Discrete boosting scales the leaf values by its α itself
}

}  // namespace

void EncodeForOpenCv(std::span<float> values) {
  for (float& x : values) {
    if (std::isnan(x)) {
      x = kOpenCvMissing;
    } else if (x == FLT_MAX) {
      // OpenCV would read FLT_MAX as its own missing marker and replace it by 0; the next float
      // down falls on the same side of every threshold OpenCV can choose.
      x = std::nextafter(FLT_MAX, 0.0f);
    }
  }
}

cv::Mat OpenCvSamples(const TrainingSet& data) {
  const int rows = static_cast<int>(data.rows.size());
  const int cols = static_cast<int>(data.columns.size());
  cv::Mat samples(rows, cols, CV_32F);
  for (int i = 0; i < rows; ++i) {
    std::span<float> row(samples.ptr<float>(i), data.columns.size());
    data.matrix->Gather(data.rows[static_cast<size_t>(i)], data.columns, row);
    EncodeForOpenCv(row);
  }
  return samples;
}

cv::Ptr<cv::ml::Boost> TrainOpenCvModel(const TrainingSet& data, const BoostOptions& options) {
  data.Check();
  options.Check();
  cv::Mat responses(static_cast<int>(data.labels.size()), 1, CV_32S);
  for (size_t i = 0; i < data.labels.size(); ++i) {
    responses.at<int>(static_cast<int>(i)) = data.labels[i];
  }
  // Integer responses make the response categorical; every input stays ordered.
  const cv::Ptr<cv::ml::TrainData> train =
      cv::ml::TrainData::create(OpenCvSamples(data), cv::ml::ROW_SAMPLE, responses);
  cv::Ptr<cv::ml::Boost> boost = cv::ml::Boost::create();
  boost->setBoostType(OpenCvBoostType(options.kind));
  boost->setWeakCount(options.weak_count);
  boost->setWeightTrimRate(options.weight_trim);  // 1 disables trimming, as in OpenCV
  boost->setMaxDepth(1);
  boost->setUseSurrogates(false);
  boost->setCVFolds(0);
  if (!boost->train(train)) throw std::runtime_error("cv::ml::Boost::train failed");
  return boost;
}

BoostModel StumpsFromOpenCv(const cv::ml::Boost& boost, BoostKind kind,
                            std::span<const uint32_t> columns) {
  BoostModel model;
  model.kind = kind;
  for (int root : boost.getRoots()) model.stumps.push_back(StumpOfTree(boost, root, columns));
  return model;
}

}  // namespace tessera::boost_internal

namespace tessera {

BoostModel TrainOpenCvBoost(const TrainingSet& data, const BoostOptions& options) {
  const cv::Ptr<cv::ml::Boost> boost = boost_internal::TrainOpenCvModel(data, options);
  return boost_internal::StumpsFromOpenCv(*boost, options.kind, data.columns);
}

}  // namespace tessera
