// CutOutPerson on a hand-made frame: a person in front of a wall, with a run of mixed pixels
// along one edge of the silhouette and feet whose depth noise reaches below the floor.
#include "core/geometry/person_sample.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace tessera {
namespace {

constexpr int kW = 64, kH = 48;
constexpr int kU0 = 20, kU1 = 44, kV0 = 5, kV1 = 48;  // the person's pixels [u0, u1) x [v0, v1)

Intrinsics Camera() { return {kW, kH, 50.0, 50.0, 32.0, 24.0}; }

// The camera 0.9 m above the floor, looking along world x (camera x right, y down, z forward).
CameraToWorld CameraPose() {
  CameraToWorld m = CameraToWorld::Identity();
  m.topLeftCorner<3, 3>() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  m(2, 3) = 0.9;
  return m;
}

struct Frame {
  cv::Mat depth = cv::Mat(kH, kW, CV_32FC1, cv::Scalar(3.0));  // the wall
  cv::Mat mask = cv::Mat::zeros(kH, kW, CV_16UC1);
};

// The person at 2 m; the column right of it is the person's in the mask but measured between
// the person and the wall, as a time-of-flight sensor mixes them.
Frame PersonWithMixedEdge() {
  Frame f;
  f.depth(cv::Rect(kU0, kV0, kU1 - kU0, kV1 - kV0)).setTo(2.0);
  f.mask(cv::Rect(kU0, kV0, kU1 - kU0 + 1, kV1 - kV0)).setTo(1);
  for (int v = kV0; v < kV1; ++v)
    f.depth.at<float>(v, kU1) = 2.55f + 0.002f * static_cast<float>(v);
  return f;
}

size_t Kept(const Frame& f, const CutOutParams& params) {
  PersonRegion region;
  region.mask_value = 1;
  return CutOutPerson(f.depth, cv::Mat(), f.mask, region, Camera(), CameraPose(), params)
      .crop.size();
}

TEST(CutOutPerson, DropsTheMixedPixelsAlongTheEdgeAndKeepsTheBody) {
  const Frame f = PersonWithMixedEdge();
  CutOutParams keep_all;
  keep_all.drop_mixed_pixels = false;
  keep_all.floor_margin_m = -1.0;
  keep_all.keep_radius_m = 5.0;  // the mixed column lies up to 0.91 m from the person's axis
  CutOutParams drop = keep_all;
  drop.drop_mixed_pixels = true;
  const size_t body = static_cast<size_t>((kU1 - kU0) * (kV1 - kV0));
  EXPECT_EQ(Kept(f, keep_all), body + static_cast<size_t>(kV1 - kV0));
  // The mixed column vouches for itself in a neighbour count, not against the window's median.
  EXPECT_EQ(Kept(f, drop), body);
}

TEST(CutOutPerson, TheFloorMarginDropsWhatLiesBelowIt) {
  const Frame f = PersonWithMixedEdge();
  CutOutParams params;
  params.floor_margin_m = -1.0;
  const size_t all = Kept(f, params);
  // Row v is at height 0.9 - (v - 24) * 2 / 50 m: row 47 lies below the floor (-0.02 m).
  params.floor_margin_m = 0.0;
  EXPECT_EQ(Kept(f, params), all - static_cast<size_t>(kU1 - kU0));
  params.floor_margin_m = 0.03;  // row 46 (0.02 m) too
  EXPECT_EQ(Kept(f, params), all - static_cast<size_t>(2 * (kU1 - kU0)));
}

}  // namespace
}  // namespace tessera
