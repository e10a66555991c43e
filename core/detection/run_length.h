#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tessera::detection {

// A binary image as the project stores a silhouette (schemas/project_database.md, detections.
// silhouette): unsigned LEB128 varints, first the width and the height, then the lengths of the
// alternating runs of 0 and non-0 pixels in row-major order, starting with a run of 0 (possibly
// empty); pixels after the last run are 0.
std::vector<uint8_t> EncodeRunLength(const cv::Mat& mask);  // CV_8UC1
// The same encoding of a mask of `image` pixels that is 0 outside the box at `origin` whose
// pixels `box_mask` holds (CV_8UC1; the box may reach beyond the image, that part is ignored).
std::vector<uint8_t> EncodeRunLength(const cv::Mat& box_mask, const cv::Size& image,
                                     const cv::Point& origin);

// CV_8UC1 with 255 for set pixels. Throws std::invalid_argument for a truncated or inconsistent
// encoding (runs beyond the image, a size of 0 or above 65535).
cv::Mat DecodeRunLength(const std::vector<uint8_t>& encoded);

}  // namespace tessera::detection
