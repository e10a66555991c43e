#pragma once

#include <cstdint>
#include <filesystem>
#include <stop_token>
#include <vector>

#include "app/jobs/detector_data.h"
#include "core/detection/detector_model.h"
#include "core/util/progress.h"

namespace tessera {

// `tessera train-detector`: the person detector's SVM trained on the ground truth of a project's
// recordings (docs/detection.md), written as a detector model file.
struct TrainDetectorOptions {
  std::filesystem::path project;
  std::filesystem::path out;
  std::vector<int64_t> recordings;      // empty: every recording with ground-truth head tops
  detection::DetectorOptions detector;  // features.kind and .form choose the configuration
  detection::SvmTrainingOptions svm;
  double head_radius = 0.3;  // a candidate within this of a true head top is a person
  int frame_step = 1;
  int threads = 0;     // 0: one per core
  bool force = false;  // replace an existing model file
  void Check() const;  // throws std::invalid_argument
};

struct TrainDetectorResult {
  detection::DetectorModel model;
  std::vector<int64_t> recordings;
  int64_t frames = 0, candidates = 0, positives = 0, on_mannequins = 0;
  detection::SvmTrainingResult svm;
  double candidate_seconds = 0.0, training_seconds = 0.0;
};

// Validates the options, the project and the output path before any work (InputError).
TrainDetectorResult RunTrainDetector(const TrainDetectorOptions& options, ProgressSink& progress,
                                     const std::stop_token& stop = {});

// What a model's "training" object records of its training.
std::string DetectorTrainingJson(const TrainDetectorResult& result);

}  // namespace tessera
