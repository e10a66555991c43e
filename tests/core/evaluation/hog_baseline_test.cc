#include "core/evaluation/hog_baseline.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/util/random.h"

namespace tessera {
namespace {

TEST(HogBaseline, DepthIsMappedAroundTheMedianNearBright) {
  cv::Mat depth(kHogWindowHeight, kHogWindowWidth, CV_16UC1, cv::Scalar(3000));
  depth.at<uint16_t>(0, 0) = 0;
  depth.at<uint16_t>(1, 0) = 2000;  // 1 m nearer than the median
  depth.at<uint16_t>(2, 0) = 4500;  // beyond +1 m: clamped
  const cv::Mat out = DepthCropTo8Bit(depth);
  EXPECT_EQ(out.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(out.at<uint8_t>(1, 0), 255);
  EXPECT_EQ(out.at<uint8_t>(2, 0), 0);
  EXPECT_EQ(out.at<uint8_t>(5, 5), 128);
}

TEST(HogBaseline, DescriptorIsTheRgbThenTheDepthHog) {
  EXPECT_EQ(HogDescriptorLength(), 3780);
  cv::Mat rgb(kHogWindowHeight, kHogWindowWidth, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::rectangle(rgb, {16, 20}, {48, 110}, cv::Scalar(200, 50, 50), cv::FILLED);
  cv::Mat depth(kHogWindowHeight, kHogWindowWidth, CV_16UC1, cv::Scalar(0));
  const std::vector<float> d = HogFeatures(rgb, depth);
  ASSERT_EQ(d.size(), 7560u);
  float rgb_energy = 0, depth_energy = 0;
  for (size_t i = 0; i < 3780; ++i) rgb_energy += d[i];
  for (size_t i = 3780; i < d.size(); ++i) depth_energy += d[i];
  EXPECT_GT(rgb_energy, 0.0f);
  EXPECT_EQ(depth_energy, 0.0f);  // no depth: a flat image has no gradient
  EXPECT_THROW(HogFeatures(rgb(cv::Rect(0, 0, 32, 64)).clone(), depth), std::invalid_argument);
}

// Vertical against horizontal bars: a linear SVM on HOG separates them.
TEST(HogBaseline, LinearSvmSeparatesOrientedBarsAndChoosesC) {
  Rng rng(3);
  cv::Mat features;
  std::vector<int> labels, groups;
  for (int i = 0; i < 60; ++i) {
    const int label = i % 2;
    cv::Mat rgb(kHogWindowHeight, kHogWindowWidth, CV_8UC3, cv::Scalar(0, 0, 0));
    for (int k = 0; k < 4; ++k) {
      const int at = 8 + rng.Index(40);
      if (label == 1) {
        cv::line(rgb, {at, 0}, {at, 127}, cv::Scalar(255, 255, 255), 3);
      } else {
        cv::line(rgb, {0, at * 2}, {63, at * 2}, cv::Scalar(255, 255, 255), 3);
      }
    }
    cv::Mat depth(kHogWindowHeight, kHogWindowWidth, CV_16UC1, cv::Scalar(2000));
    features.push_back(cv::Mat(HogFeatures(rgb, depth), true).reshape(1, 1));
    labels.push_back(label);
    groups.push_back(i / 3);
  }
  const HogSvm svm = HogSvm::Train(features(cv::Range(0, 40), cv::Range::all()),
                                   {labels.begin(), labels.begin() + 40},
                                   {groups.begin(), groups.begin() + 40}, {});
  int right = 0;
  for (int i = 40; i < 60; ++i) {
    right += (svm.Score(features.row(i)) > 0) == (labels[static_cast<size_t>(i)] == 1);
  }
  EXPECT_EQ(right, 20);
  EXPECT_GT(svm.c(), 0.0);
  EXPECT_THROW(HogSvm::Train(features.rowRange(0, 2), {1, 1}, {0, 1}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace tessera
