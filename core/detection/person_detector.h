#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/detection/depth_grid.h"
#include "core/detection/depth_slices.h"
#include "core/detection/detector_options.h"
#include "core/detection/fourier_features.h"
#include "core/detection/hand_detection.h"
#include "core/detection/head_candidates.h"
#include "core/detection/rbf_svm.h"
#include "core/detection/silhouette.h"
#include "core/types/camera.h"
#include "core/types/ground_truth.h"

namespace tessera::detection {

// A frame as the detector takes it: the depth image (CV_32FC1 camera z in metres, NaN = missing)
// with the intrinsics and extrinsics that make it the organized world-frame cloud, and the
// registered colour (CV_8UC3 R G B, or empty).
struct DetectorFrame {
  cv::Mat depth;
  cv::Mat rgb;
  Intrinsics intrinsics;
  CameraToWorld camera_to_world = CameraToWorld::Identity();
};

// A head candidate with its feature functions.
struct Candidate {
  HeadCandidate head;
  CandidateProfiles profiles;
};

// Sec. 3.1 and 3.2 on one frame: the grid, its slices and the candidates that passed the head
// model, each with its Frontal and Width functions (candidates without enough rows are dropped).
struct FrameCandidates {
  DepthGrid grid;
  DepthSlices slices;
  std::vector<Candidate> candidates;
  CandidateCounts counts;
};
FrameCandidates ExtractCandidates(const DetectorFrame& frame, const DetectorOptions& options);

// One person found in a frame (world frame).
struct PersonDetection {
  HeadCandidate head;
  double score = 0.0;  // the SVM's decision value
  Silhouette silhouette;
  HandResult hands;
  Eigen::Vector3d head_top() const { return head.head_top; }
  const Eigen::Vector3d& centroid() const { return silhouette.centroid; }
  const PixelBox& box() const { return silhouette.box; }
};

// Sec. 3.3 and 4: scores the candidates with the SVM, keeps those above the threshold, merges
// duplicates (one person found in several slices, or a raised hand taken for a second head:
// of candidates whose head tops lie within merge_radius horizontally the highest score stays),
// grows each one's silhouette and looks for its hands. Detections are ordered by score.
std::vector<PersonDetection> ClassifyCandidates(const FrameCandidates& frame, const cv::Mat& rgb,
                                                const RbfSvm& svm, const DetectorOptions& options);

// ExtractCandidates + ClassifyCandidates.
std::vector<PersonDetection> DetectPersons(const DetectorFrame& frame, const RbfSvm& svm,
                                           const DetectorOptions& options);

}  // namespace tessera::detection
