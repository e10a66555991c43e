#include "app/jobs/evaluate_hog.h"

#include <opencv2/core.hpp>

namespace tessera {

HogTable ComputeHogTable(const DatasetReader& dataset, const std::vector<uint32_t>& rows,
                         ProgressSink& progress, const std::stop_token& stop) {
  HogTable table;
  table.index.assign(dataset.size(), -1);
  table.features.create(static_cast<int>(rows.size()), 2 * HogDescriptorLength(), CV_32F);
  for (size_t k = 0; k < rows.size(); ++k) {
    ThrowIfStopped(stop);
    progress.Report("HOG descriptors", static_cast<int64_t>(k), static_cast<int64_t>(rows.size()));
    const DatasetSample sample = dataset.WithCrops(rows[k]);
    // A sample exported without crops has zeros everywhere (schemas/dataset_file.md).
    if (cv::countNonZero(sample.crop_mask) > 0) table.available = true;
    const std::vector<float> descriptor = HogFeatures(sample.crop_rgb, sample.crop_depth);
    cv::Mat(descriptor, false).reshape(1, 1).copyTo(table.features.row(static_cast<int>(k)));
    table.index[rows[k]] = static_cast<int>(k);
  }
  return table;
}

namespace {

cv::Mat RowsOf(const HogTable& table, const std::vector<uint32_t>& rows) {
  cv::Mat out(static_cast<int>(rows.size()), table.features.cols, CV_32F);
  for (size_t k = 0; k < rows.size(); ++k) {
    table.features.row(table.index.at(rows[k])).copyTo(out.row(static_cast<int>(k)));
  }
  return out;
}

}  // namespace

HogSvm TrainHogOnRows(const HogTable& table, const std::vector<EvalSample>& samples,
                      const std::vector<uint32_t>& rows, const std::vector<int8_t>& labels,
                      uint64_t seed) {
  std::vector<int> row_labels, groups;
  for (uint32_t r : rows) {
    row_labels.push_back(labels[r]);
    groups.push_back(samples[r].subject);
  }
  HogSvmOptions options;
  options.seed = seed;
  return HogSvm::Train(RowsOf(table, rows), row_labels, groups, options);
}

std::vector<double> ScoreHog(const HogTable& table, const HogSvm& svm,
                             const std::vector<uint32_t>& rows) {
  std::vector<double> scores;
  scores.reserve(rows.size());
  for (uint32_t r : rows) scores.push_back(svm.Score(table.features.row(table.index.at(r))));
  return scores;
}

}  // namespace tessera
