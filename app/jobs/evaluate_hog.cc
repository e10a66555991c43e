#include "app/jobs/evaluate_hog.h"

#include <opencv2/core.hpp>

#include "core/util/error.h"
#include "io/features/hog_table_file.h"
#include "io/files/shard_files.h"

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

HogTable CachedHogTable(TrainingData& data, const std::vector<uint32_t>& rows,
                        ProgressSink& progress, const std::stop_token& stop) {
  if (rows.empty()) return ComputeHogTable(data.dataset(), rows, progress, stop);
  const int columns = 2 * HogDescriptorLength();
  const std::string row_bytes(reinterpret_cast<const char*>(rows.data()),
                              rows.size() * sizeof(uint32_t));
  // Bump the version when HogFeatures changes a value: older files are then computed again.
  const std::string key = "tessera HOG descriptors, version 1\ndataset " + data.dataset_hash() +
                          "\ncolumns " + std::to_string(columns) + "\nrows " +
                          std::to_string(rows.size()) + " " + RunNameOf(row_bytes) + "\n";
  const std::filesystem::path path = HogTableFilePath(data.options().cache_dir, key);
  if (std::optional<HogTableFile> file =
          ReadHogTableFile(path, key, static_cast<int>(rows.size()), columns)) {
    HogTable table;
    table.available = file->available;
    table.features = file->features;
    table.index.assign(data.dataset().size(), -1);
    for (size_t k = 0; k < rows.size(); ++k) table.index[rows[k]] = static_cast<int>(k);
    return table;
  }
  HogTable table = ComputeHogTable(data.dataset(), rows, progress, stop);
  try {
    WriteHogTableFile(path, key, {table.features, table.available});
  } catch (const InputError&) {
    // A cache that cannot be written only costs the next run the time to compute it again.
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
