#pragma once

// Shared by the detector jobs (train-detector, detect, evaluate-detector): which recordings can be
// used, decoding a frame for the detector, the ground truth it is judged by, and the labelled
// candidates it is trained on.

#include <cstdint>
#include <stop_token>
#include <vector>

#include "core/detection/person_detector.h"
#include "core/detection/rbf_svm.h"
#include "core/evaluation/detection_metrics.h"
#include "core/util/progress.h"
#include "io/db/project_database.h"

namespace tessera {

// The recordings named (all of the project's when `ids` is empty, leaving out SRL crops, which
// have no frames to detect in). A named recording that is missing, holds crops or has no
// extrinsics is an InputError. With `need_truth`, recordings without ground-truth head tops are
// refused when named and skipped otherwise.
std::vector<RecordingRow> DetectorRecordings(const ProjectDatabase& db,
                                             const std::vector<int64_t>& ids, bool need_truth);

// The frame as the detector takes it (the mask is not decoded: the detector does not use it).
detection::DetectorFrame DecodeForDetector(const RecordingRow& recording, const FrameRow& frame);

// Candidates of many frames with their labels for training: a candidate is a person (1) when
// its head top lies within `head_radius` of a ground-truth head top, else not (0); candidates
// on a mannequin are left out (docs/detection.md: a person-shaped negative teaches the SVM
// nothing but to miss people).
struct LabelledCandidates {
  std::vector<detection::CandidateProfiles> profiles;
  std::vector<int> labels;
  std::vector<int64_t> groups;  // recording id, for the grouped cross-validation
  int64_t frames = 0;
  int64_t on_mannequins = 0;
  int64_t positives() const;
};

struct FrameSelection {
  const RecordingRow* recording = nullptr;
  FrameRow frame;
};

// The recordings' frames, every `step`-th of each.
std::vector<FrameSelection> SelectFrames(const ProjectDatabase& db,
                                         const std::vector<RecordingRow>& recordings, int step);

// The ground truth (persons with a head top, and the scene's objects) of each frame, read once
// per recording.
std::vector<evaluation::FrameTruth> TruthOfFrames(const ProjectDatabase& db,
                                                  const std::vector<FrameSelection>& frames);

// `truth` holds the frames' ground truth, in their order (TruthOfFrames).
LabelledCandidates CollectCandidates(const std::vector<FrameSelection>& frames,
                                     const std::vector<evaluation::FrameTruth>& truth,
                                     const detection::DetectorOptions& options, double head_radius,
                                     int threads, ProgressSink& progress,
                                     const std::stop_token& stop);

// The SVM of one feature configuration on the candidates.
detection::SvmTrainingResult TrainDetectorSvm(const LabelledCandidates& data,
                                              const detection::FeatureOptions& features,
                                              const detection::SvmTrainingOptions& svm,
                                              const std::stop_token& stop);

}  // namespace tessera
