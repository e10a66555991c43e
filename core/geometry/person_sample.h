#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "core/types/camera.h"
#include "core/types/ground_truth.h"
#include "core/types/point_cloud.h"

namespace tessera {

// Cutting one person out of one frame for a dataset sample (docs/design.md, Person crop).

// What is known of where the person is in the frame.
struct PersonRegion {
  // A detector's silhouette M (CV_8UC1 frame-sized, non-zero = the person), or empty.
  cv::Mat silhouette;
  std::optional<int> mask_value;  // the person's value in the frame's instance mask
  std::optional<PixelBox> box;    // depth-image pixels
  std::optional<Eigen::Vector3d> centroid_world;
  std::optional<Eigen::Vector3d> head_top_world;
};

struct CutOutParams {
  // Points lower than this above the floor are floor, not feet (the depth noise of a floor at 3 m
  // is about 1 cm).
  double floor_margin_m = 0.02;
  // Without a mask: pixels of the box whose point is within this horizontal distance of the
  // detection's centroid and at most head_margin_m above its head top are the person's.
  double region_radius_m = 0.6;
  double head_margin_m = 0.1;
  // Then, as a tracker's segmentation: only points within this distance of the person's vertical
  // axis (median x/y) are kept; flying pixels of the silhouette reach far behind it.
  double keep_radius_m = 0.9;
  // A time-of-flight sensor's mixed pixels at the silhouette's edge lie between the person and
  // what is behind: a pixel is kept only when its depth lies within the sensor's noise (0.03 m +
  // 0.01 m per square metre of depth) of the median depth of the person's pixels in the 5 x 5
  // window around it, as real Kinect v2 pipelines filter them (docs/accuracy.md, Realism).
  bool drop_mixed_pixels = true;
};

struct PersonCutOut {
  PointCloud crop;  // crop frame, with colours when the frame has them
  cv::Mat pixels;   // CV_8UC1 frame-sized, 255 = a pixel whose point is in `crop`
  bool from_mask = false;
  PixelBox box;  // the detection's box, else the kept pixels' bounding box
  // World x/y of the person's vertical axis: the median of the points before the keep-radius cut.
  Eigen::Vector2d axis = Eigen::Vector2d::Zero();
};

// Cuts the person out of a frame: by the region's silhouette when it has one, else by the
// instance mask when the region has a mask value and the frame a mask, else by the region test
// around the detection (which needs a box and a centroid;
// without them the cut-out is empty). Floor and background are removed in both cases.
// depth CV_32FC1 metres (NaN missing), rgb CV_8UC3 R G B or empty, mask CV_16UC1 or empty.
PersonCutOut CutOutPerson(const cv::Mat& depth, const cv::Mat& rgb, const cv::Mat& mask,
                          const PersonRegion& region, const Intrinsics& intrinsics,
                          const CameraToWorld& camera_to_world, const CutOutParams& params = {});

// The 64 x 128 crops of the HOG baseline: a window of the box's height x 4/3 (the person about 96
// of the 128 rows, as in Dalal and Triggs' windows) and half that wide, centred on the box,
// resized; parts outside the image are zero.
struct HogCrops {
  cv::Mat rgb;    // CV_8UC3 R G B (zero when the frame has no colour)
  cv::Mat depth;  // CV_16UC1 millimetres, 0 = no depth
  cv::Mat mask;   // CV_8UC1, 255 = person
};
HogCrops MakeHogCrops(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& pixels,
                      const PixelBox& box, int width = 64, int height = 128);

// The image rectangle of the person's head: from the head top down 0.3 m and 0.3 m wide at the
// head's depth, projected; without a head top, the top fifth of the box. Clipped to the image;
// empty when neither is known or it falls outside.
cv::Rect HeadRectangle(const PersonRegion& region, const Intrinsics& intrinsics,
                       const CameraToWorld& camera_to_world);

// Blurs `rect` of an RGB image in place so a face in it cannot be recognised (a Gaussian with a
// sigma of a sixth of the rectangle's larger side).
void BlurRectangle(cv::Mat& rgb, const cv::Rect& rect);

}  // namespace tessera
