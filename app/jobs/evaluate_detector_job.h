#pragma once

#include <cstdint>
#include <filesystem>
#include <stop_token>
#include <string>
#include <vector>

#include "core/detection/detector_options.h"
#include "core/detection/rbf_svm.h"
#include "core/evaluation/detection_metrics.h"
#include "core/util/progress.h"

namespace tessera {

// `tessera evaluate-detector`: the second paper's evaluation (Sec. 5, Table 2) on a project's
// ground truth. Recordings are split 60/40 by recording, stratified by person (seeded); each
// configuration of the own detector is trained on the training side (C and gamma by
// cross-validation there) and it and PCL's peer are tested on the same test frames.
struct EvaluateDetectorOptions {
  std::filesystem::path project;
  std::vector<detection::FeatureKind> features = {detection::FeatureKind::kFrontal,
                                                  detection::FeatureKind::kWidth,
                                                  detection::FeatureKind::kBoth};
  std::vector<detection::CoefficientForm> forms = {detection::CoefficientForm::kComplex};
  bool own = true, pcl = true;  // --detector own,pcl
  double test_share = 0.4;
  uint64_t seed = 1;
  int frame_step = 1;
  int threads = 0;
  detection::DetectorOptions detector;
  detection::SvmTrainingOptions svm;
  evaluation::DetectionCriteria criteria;
  void Check() const;  // throws std::invalid_argument
};

struct EvaluatedDetector {
  // "own/frontal", "own/width/magnitude"; "pcl" with PCL's example threshold on the HOG
  // confidence, "pcl/tuned" with the threshold of the best F1 on the training side.
  std::string name;
  evaluation::DetectionTally tally;
  double seconds_per_frame = 0.0;  // one thread, decoding not included
  // The own detector's SVM (C, gamma and the cross-validation grid of its training).
  detection::SvmTrainingResult svm;
  double pcl_threshold = 0.0;  // the PCL variants' minimum HOG confidence
  // The SVM scores of the head candidates found on dolls (the paper's scale argument, Sec. 3.3).
  std::vector<double> doll_scores;
};

struct EvaluateDetectorResult {
  std::vector<int64_t> train_recordings, test_recordings;
  int64_t train_frames = 0, test_frames = 0;
  int64_t candidates = 0, positives = 0, on_mannequins = 0;
  std::vector<EvaluatedDetector> detectors;
  double seconds = 0.0;
};

EvaluateDetectorResult RunEvaluateDetector(const EvaluateDetectorOptions& options,
                                           ProgressSink& progress,
                                           const std::stop_token& stop = {});

}  // namespace tessera
