#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/detection/depth_grid.h"
#include "core/detection/detector_options.h"
#include "core/detection/head_candidates.h"
#include "core/detection/silhouette.h"

namespace tessera::detection {

struct DetectedHand {
  std::string side;  // "left" or "right" of a frontal person (the person's own sides)
  Eigen::Vector3d world = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // full-resolution depth-image pixel
  double confidence = 0.0;                          // M_hand at the hand (Eq. 13)
};

struct HandResult {
  bool frontal = false;
  double width_ratio = 0.0;         // shoulder width / head width (the frontal test)
  std::vector<DetectedHand> hands;  // up to two, strongest first
};

// Sec. 4: the distance cue D (horizontal distance to the vertical line through the silhouette's
// centroid, Eq. 8-12), the skin cue S from the face's HSV histogram (Sec. 4.2), the confidence
// map M_hand = alpha D + beta S / max(S) (Eq. 13), and its two maxima with the first one's
// neighbourhood suppressed. S(v, w) is the face histogram's count of the pixel's class when that
// class is one of the skin classes, else 0; max(S) is the fullest class. The face's own pixels
// are not hand candidates. Hands are sought for frontal persons only (HandOptions). rgb:
// CV_8UC3 R G B of the full-resolution image, or empty (then S = 0).
HandResult DetectHands(const DepthGrid& grid, const HeadCandidate& head,
                       const Silhouette& silhouette, const cv::Mat& rgb, const HandOptions& options,
                       double head_height);

// The HSV class of a colour (H in degrees [0, 360), S and V in [0, 1], docs/design.md's
// convention), or -1 when V is below min_value.
int HsvClass(uint8_t r, uint8_t g, uint8_t b, const HandOptions& options);

}  // namespace tessera::detection
