#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/types/camera.h"
#include "core/types/ground_truth.h"

namespace tessera {

// The peer detector: PCL's pcl::people::GroundBasedPeopleDetectionApp (Munaro et al.; voxel grid,
// ground removal, Euclidean clusters, head-based sub-clustering, HOG + linear SVM on the RGB
// image), with the SVM file PCL ships (sample_data/pcl_people/). Its parameters are PCL's
// example's (ground_based_rgbd_people_detector), listed in docs/detection.md.
struct PclPeopleOptions {
  double min_height = 1.3;  // person cluster limits, metres
  double max_height = 2.3;
  double min_width = 0.1;
  double max_width = 8.0;
  double voxel_size = 0.06;
  double min_confidence = -1.5;  // HOG SVM confidence of a reported person
  double heads_minimum_distance = 0.3;
};

struct PclPersonDetection {
  Eigen::Vector3d head_top = Eigen::Vector3d::Zero();  // world: the cluster's top
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // world: the cluster's centre
  PixelBox box;                                        // the HOG window, depth-image pixels
  double confidence = 0.0;
};

// One instance per thread: PCL's detector keeps state between frames.
class PclPeopleDetector {
 public:
  // With PCL's own SVM (compiled in), or the one in `svm_file`: InputError naming the file when
  // it is missing or not PCL's format.
  explicit PclPeopleDetector(const PclPeopleOptions& options,
                             const std::filesystem::path& svm_file = {});
  ~PclPeopleDetector();
  PclPeopleDetector(PclPeopleDetector&&) noexcept;

  // depth CV_32FC1 metres (NaN = missing), rgb CV_8UC3 R G B (required: the classifier is HOG on
  // colour), the floor is the world's z = 0.
  std::vector<PclPersonDetection> Detect(const cv::Mat& depth, const cv::Mat& rgb,
                                         const Intrinsics& intrinsics,
                                         const CameraToWorld& camera_to_world);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera
