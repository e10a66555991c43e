#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <stop_token>
#include <vector>

#include "app/jobs/training.h"
#include "core/evaluation/hog_baseline.h"
#include "core/evaluation/protocol.h"
#include "core/util/progress.h"
#include "io/dataset/dataset_file.h"

namespace tessera {

// HOG descriptors of the dataset rows an evaluation uses, computed once for all rounds.
struct HogTable {
  bool available = false;  // false when the file has no image crops (SRL crop recordings)
  std::vector<int> index;  // dataset row -> row of `features`, -1 when not computed
  cv::Mat features;        // CV_32F, one row per computed sample
};

HogTable ComputeHogTable(const DatasetReader& dataset, const std::vector<uint32_t>& rows,
                         ProgressSink& progress, const std::stop_token& stop);
// The same table, read from the feature cache folder when a run before kept it there, else
// computed and kept (docs/feature_cache.md, HOG descriptors): the shards of an evaluation and
// the evaluations after the first compute no HOG descriptor.
HogTable CachedHogTable(TrainingData& data, const std::vector<uint32_t>& rows,
                        ProgressSink& progress, const std::stop_token& stop);

// C chosen by folds of whole subjects on the training rows only.
HogSvm TrainHogOnRows(const HogTable& table, const std::vector<EvalSample>& samples,
                      const std::vector<uint32_t>& rows, const std::vector<int8_t>& labels,
                      uint64_t seed);
std::vector<double> ScoreHog(const HogTable& table, const HogSvm& svm,
                             const std::vector<uint32_t>& rows);

}  // namespace tessera
