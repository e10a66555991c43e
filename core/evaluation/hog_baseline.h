#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tessera {

// The HOG baseline of the first paper (Sec. V): OpenCV HOG with a 64 × 128 window on the RGB
// and on the depth crop of a person, concatenated, and a linear SVM whose C is chosen on the
// training side (docs/evaluation.md).
inline constexpr int kHogWindowWidth = 64;
inline constexpr int kHogWindowHeight = 128;

// HOGDescriptor takes 8-bit images only. Depth (uint16 mm, 0 = none) is mapped relative to the
// crop's median valid depth: median − 1 m → 255 (near is bright), median + 1 m → 0, linear in
// between and clamped; pixels without depth are 0. Relative, so a person's shape reads alike at
// every distance; ±1 m holds a person seen from any side.
cv::Mat DepthCropTo8Bit(const cv::Mat& depth_mm);

// Length of one image's descriptor with OpenCV's default 64 × 128 HOG (3,780) and of the pair.
int HogDescriptorLength();
// RGB (CV_8UC3, R G B) and depth (CV_16UC1 mm) crops of kHogWindowHeight × kHogWindowWidth:
// the RGB descriptor then the depth descriptor (2 × 3,780 floats).
std::vector<float> HogFeatures(const cv::Mat& rgb, const cv::Mat& depth_mm);

struct HogSvmOptions {
  std::vector<double> c_values = {0.001, 0.01, 0.1, 1.0};
  int folds = 3;  // by subject, on the training side only
  uint64_t seed = 1;
};

class HogSvm {
 public:
  // `features`: one CV_32F row per sample; labels 0/1; groups = subject of each row (the C
  // search's folds never split a subject). Throws std::invalid_argument for a single class.
  static HogSvm Train(const cv::Mat& features, const std::vector<int>& labels,
                      const std::vector<int>& groups, const HogSvmOptions& options);
  // Signed decision value: > 0 means yes.
  double Score(const cv::Mat& row) const;
  double c() const { return c_; }

 private:
  struct Model;
  std::shared_ptr<const Model> model_;
  double c_ = 0.0;
};

}  // namespace tessera
