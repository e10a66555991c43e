#include "core/synth/raycast.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>

#include "core/synth/raycast_shapes.h"
#include "core/synth/sensor.h"
#include "core/util/random.h"

namespace tessera::synth {
namespace {

// 101 x 101, f = 100, principal point on the centre pixel; the camera frame is the world frame,
// so the primitives below are placed in camera coordinates.
const Intrinsics kK{101, 101, 100.0, 100.0, 50.0, 50.0};
constexpr int kC = 50;

Primitive Ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii,
                    const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  Primitive p;
  p.shape = Shape::kEllipsoid;
  p.centre = centre;
  p.radii = radii;
  p.rotation = rotation;
  return p;
}

Primitive Sphere(const Eigen::Vector3d& centre, double r) {
  return Ellipsoid(centre, Eigen::Vector3d::Constant(r));
}

Primitive Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
              const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  Primitive p;
  p.shape = Shape::kBox;
  p.centre = centre;
  p.radii = half;
  p.rotation = rotation;
  return p;
}

Primitive Limb(Shape shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra,
               double rb) {
  Primitive p;
  p.shape = shape;
  p.p0 = a;
  p.p1 = b;
  p.r0 = ra;
  p.r1 = rb;
  return p;
}

float DepthAt(const IdealImage& im, int u, int v) { return im.depth.at<float>(v, u); }

cv::Vec3f NormalAt(const IdealImage& im, int u, int v) { return im.normal.at<cv::Vec3f>(v, u); }

// Half the extent, in pixels, of the hit pixels along the centre row (or column).
double HalfWidth(const IdealImage& im, bool along_row) {
  int lo = 1 << 30, hi = -1;
  for (int i = 0; i < (along_row ? im.depth.cols : im.depth.rows); ++i) {
    const float z = along_row ? DepthAt(im, i, kC) : DepthAt(im, kC, i);
    if (std::isnan(z)) continue;
    lo = std::min(lo, i);
    hi = std::max(hi, i);
  }
  return hi < 0 ? -1.0 : (hi - lo) / 2.0;
}

// Pixels whose centres are within `r` of the centre pixel: what a silhouette of half-width r
// covers, as a half-width measured like HalfWidth.
double PixelHalfWidth(double r) { return std::floor(r); }

void ExpectFacesCamera(const IdealImage& im, int u, int v, const Eigen::Vector3d& expected) {
  const cv::Vec3f n = NormalAt(im, u, v);
  EXPECT_NEAR(n[0], expected.x(), 1e-4);
  EXPECT_NEAR(n[1], expected.y(), 1e-4);
  EXPECT_NEAR(n[2], expected.z(), 1e-4);
}

TEST(RenderIdeal, SphereDepthSilhouetteAndNormal) {
  const IdealImage im = RenderIdeal(kK, CameraToWorld::Identity(), {Sphere({0, 0, 2}, 0.3)});
  EXPECT_NEAR(DepthAt(im, kC, kC), 1.7, 1e-5);
  const double r = 100.0 * 0.3 / std::sqrt(4.0 - 0.09);  // tangent rays: r / sqrt(D^2 - r^2)
  EXPECT_NEAR(HalfWidth(im, true), PixelHalfWidth(r), 1.0);
  EXPECT_EQ(HalfWidth(im, true), PixelHalfWidth(r));
  EXPECT_EQ(HalfWidth(im, false), PixelHalfWidth(r));
  ExpectFacesCamera(im, kC, kC, {0, 0, -1});
  EXPECT_EQ(im.primitive.at<int32_t>(kC, kC), 0);
  EXPECT_EQ(im.primitive.at<int32_t>(0, 0), -1);
  EXPECT_TRUE(std::isnan(DepthAt(im, 0, 0)));
}

TEST(RenderIdeal, RotatedEllipsoid) {
  // Local x (radius 0.2) along camera y, local y (0.4) along camera -x, local z (0.1) along z.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const IdealImage im =
      RenderIdeal(kK, CameraToWorld::Identity(), {Ellipsoid({0, 0, 2}, {0.2, 0.4, 0.1}, turn)});
  EXPECT_NEAR(DepthAt(im, kC, kC), 1.9, 1e-5);
  EXPECT_EQ(HalfWidth(im, true), PixelHalfWidth(100.0 * 0.4 / std::sqrt(4.0 - 0.01)));
  EXPECT_EQ(HalfWidth(im, false), PixelHalfWidth(100.0 * 0.2 / std::sqrt(4.0 - 0.01)));
  ExpectFacesCamera(im, kC, kC, {0, 0, -1});
  // Off centre the normal tilts outwards, still towards the camera.
  const cv::Vec3f n = NormalAt(im, kC + 10, kC);
  EXPECT_GT(n[0], 0.1f);
  EXPECT_LT(n[2], 0.0f);
}

TEST(RenderIdeal, AxisAlignedBox) {
  // x from -0.11 to 0.31 at z = 2.5: columns 50 + 40 x, 45.6 .. 62.4.
  const IdealImage im =
      RenderIdeal(kK, CameraToWorld::Identity(), {Box({0.1, 0, 3}, {0.21, 0.3, 0.5})});
  EXPECT_NEAR(DepthAt(im, kC, kC), 2.5, 1e-5);
  EXPECT_TRUE(std::isnan(DepthAt(im, 45, kC)));
  EXPECT_FALSE(std::isnan(DepthAt(im, 46, kC)));
  EXPECT_FALSE(std::isnan(DepthAt(im, 62, kC)));
  EXPECT_TRUE(std::isnan(DepthAt(im, 63, kC)));
  ExpectFacesCamera(im, kC, kC, {0, 0, -1});
}

TEST(RenderIdeal, BoxEdgeOnShowsTwoFaces) {
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const IdealImage im =
      RenderIdeal(kK, CameraToWorld::Identity(), {Box({0, 0, 3}, {0.2, 0.2, 0.2}, turn)});
  EXPECT_NEAR(DepthAt(im, kC, kC), 3.0 - 0.2 * std::sqrt(2.0), 1e-4);
  const double s = std::sqrt(0.5);
  ExpectFacesCamera(im, kC - 3, kC, {-s, 0, -s});
  ExpectFacesCamera(im, kC + 3, kC, {s, 0, -s});
}

TEST(RenderIdeal, CapsuleSideOn) {
  const IdealImage im =
      RenderIdeal(kK, CameraToWorld::Identity(),
                  {Limb(Shape::kRoundCone, {-0.3, 0, 2}, {0.3, 0, 2}, 0.11, 0.11)});
  EXPECT_NEAR(DepthAt(im, kC, kC), 2.0 - 0.11, 1e-5);
  EXPECT_EQ(HalfWidth(im, false), PixelHalfWidth(100.0 * 0.11 / std::sqrt(4.0 - 0.0121)));
  ExpectFacesCamera(im, kC, kC, {0, 0, -1});
  // The end caps: tangent from the camera to the sphere at x = +-0.3.
  const double reach = std::tan(std::atan(0.3 / 2.0) + std::asin(0.11 / std::sqrt(4.09)));
  EXPECT_EQ(HalfWidth(im, true), PixelHalfWidth(100.0 * reach));
}

TEST(RenderIdeal, RoundConeSideOnHitsTheTangentCone) {
  const IdealImage im =
      RenderIdeal(kK, CameraToWorld::Identity(),
                  {Limb(Shape::kRoundCone, {-0.3, 0, 2}, {0.3, 0, 2}, 0.15, 0.05)});
  // In the plane y = 0 the tangent line rho cos(a) + s sin(a) = r0, sin(a) = 0.1 / 0.6, at s = 0.3.
  const double sin_a = 0.1 / 0.6;
  const double rho = (0.15 - 0.3 * sin_a) / std::sqrt(1.0 - sin_a * sin_a);
  EXPECT_NEAR(DepthAt(im, kC, kC), 2.0 - rho, 1e-5);
  const cv::Vec3f n = NormalAt(im, kC, kC);
  EXPECT_NEAR(n[0], sin_a, 1e-4);  // tilted towards the thin end
  EXPECT_NEAR(n[2], -std::sqrt(1.0 - sin_a * sin_a), 1e-4);
  // The thick end's sphere at x = -0.3 bounds the left of the silhouette.
  const double left = std::tan(std::atan(0.3 / 2.0) + std::asin(0.15 / std::sqrt(4.09)));
  int lo = kC;
  while (lo > 0 && !std::isnan(DepthAt(im, lo - 1, kC))) --lo;
  EXPECT_NEAR(kC - lo, 100.0 * left, 1.0);
}

TEST(RenderIdeal, RoundConeEndOnShowsTheNearSphere) {
  const IdealImage im = RenderIdeal(kK, CameraToWorld::Identity(),
                                    {Limb(Shape::kRoundCone, {0, 0, 2}, {0, 0, 2.5}, 0.2, 0.1)});
  EXPECT_NEAR(DepthAt(im, kC, kC), 1.8, 1e-5);
  EXPECT_EQ(HalfWidth(im, true), PixelHalfWidth(100.0 * 0.2 / std::sqrt(4.0 - 0.04)));
}

TEST(RenderIdeal, ConeEndOnShowsItsCap) {
  const IdealImage im = RenderIdeal(kK, CameraToWorld::Identity(),
                                    {Limb(Shape::kCone, {0, 0, 2}, {0, 0, 2.6}, 0.205, 0.1)});
  EXPECT_NEAR(DepthAt(im, kC, kC), 2.0, 1e-5);
  EXPECT_EQ(HalfWidth(im, true), PixelHalfWidth(100.0 * 0.205 / 2.0));
  ExpectFacesCamera(im, kC, kC, {0, 0, -1});
}

TEST(RenderIdeal, ConeSideOn) {
  // Radius 0.1 at x = -0.3 growing to 0.2 at x = 0.3: 0.15 at the centre ray.
  const IdealImage im = RenderIdeal(kK, CameraToWorld::Identity(),
                                    {Limb(Shape::kCone, {-0.3, 0, 2}, {0.3, 0, 2}, 0.1, 0.2)});
  EXPECT_NEAR(DepthAt(im, kC, kC), 1.85, 1e-5);
  const double k = 0.1 / 0.6;
  const cv::Vec3f n = NormalAt(im, kC, kC);
  EXPECT_NEAR(n[0], -k / std::sqrt(1 + k * k), 1e-4);  // tilted towards the narrow end
  // The flat end at x = 0.3 (radius 0.2, at z 1.8 .. 2.2): its right edge at z = 1.8.
  int hi = kC;
  while (hi + 1 < kK.width && !std::isnan(DepthAt(im, hi + 1, kC))) ++hi;
  EXPECT_NEAR(hi - kC, 100.0 * 0.3 / 1.8, 1.0);
}

TEST(RenderIdeal, ClipPlaneShowsTheInnerSurface) {
  Primitive shell = Sphere({0, 0, 2}, 0.3);
  shell.clip = {0, 0, 1, -2};  // keeps z >= 2: the near half is cut away
  const IdealImage open = RenderIdeal(kK, CameraToWorld::Identity(), {shell});
  EXPECT_NEAR(DepthAt(open, kC, kC), 2.3, 1e-5);
  ExpectFacesCamera(open, kC, kC, {0, 0, -1});  // the inside, facing the camera
  // With a head inside, the head is what shows through the opening.
  const IdealImage head =
      RenderIdeal(kK, CameraToWorld::Identity(), {shell, Sphere({0, 0, 2}, 0.2)});
  EXPECT_NEAR(DepthAt(head, kC, kC), 1.8, 1e-5);
  EXPECT_EQ(head.primitive.at<int32_t>(kC, kC), 1);
  // Cut away entirely: nothing.
  shell.clip = {0, 0, 1, -3};
  const IdealImage none = RenderIdeal(kK, CameraToWorld::Identity(), {shell});
  EXPECT_TRUE(std::isnan(DepthAt(none, kC, kC)));
  // A clip plane keeping the near half changes nothing there.
  shell.clip = {0, 0, -1, 2};
  EXPECT_NEAR(DepthAt(RenderIdeal(kK, CameraToWorld::Identity(), {shell}), kC, kC), 1.7, 1e-5);
}

TEST(RenderIdeal, NearerPrimitiveWinsWhateverTheOrder) {
  Primitive near = Sphere({0, 0, 2}, 0.2);
  near.instance = 3;
  const Primitive far = Box({0, 0, 4}, {1, 1, 0.1});
  for (const PrimitiveList& list : {PrimitiveList{near, far}, PrimitiveList{far, near}}) {
    const IdealImage im = RenderIdeal(kK, CameraToWorld::Identity(), list);
    EXPECT_NEAR(DepthAt(im, kC, kC), 1.8, 1e-5);
    EXPECT_EQ(im.instance.at<uint16_t>(kC, kC), 3);
    EXPECT_EQ(list[static_cast<size_t>(im.primitive.at<int32_t>(kC, kC))].shape, Shape::kEllipsoid);
    EXPECT_NEAR(DepthAt(im, 30, 30), 3.9, 1e-5);
    EXPECT_EQ(im.instance.at<uint16_t>(30, 30), 0);
  }
}

Eigen::Matrix3d RandomRotation(Rng& rng) {
  const Eigen::Vector3d axis =
      Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  return Eigen::AngleAxisd(rng.Uniform(0, 2 * M_PI), axis).toRotationMatrix();
}

// A room seen by a mounted sensor, with random primitives of every shape, some clipped, some
// reaching behind the camera.
PrimitiveList RandomScene(Rng& rng) {
  PrimitiveList s{Box({3, 0, -0.05}, {4, 4, 0.05}), Box({6, 0, 1.5}, {0.05, 4, 1.5}),
                  Box({3, 3, 1.5}, {4, 0.05, 1.5})};
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d at(rng.Uniform(0.3, 5.0), rng.Uniform(-2, 2), rng.Uniform(0, 2));
    const Eigen::Vector3d to = at + 0.4 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    const double r0 = rng.Uniform(0.02, 0.3);
    const double r1 = rng.Uniform(0.02, 0.3);
    Primitive p;
    switch (i % 4) {
      case 0:
        p = Ellipsoid(at, {r0, r1, rng.Uniform(0.02, 0.3)}, RandomRotation(rng));
        break;
      case 1:
        p = Limb(Shape::kRoundCone, at, to, r0, r1);
        break;
      case 2:
        p = Limb(Shape::kCone, at, to, r0, r1);
        break;
      default:
        p = Box(at, {r0, r1, rng.Uniform(0.02, 0.3)}, RandomRotation(rng));
    }
    if (i % 5 == 0) {
      const Eigen::Vector3d n(rng.Normal(), rng.Normal(), rng.Normal());
      p.clip.head<3>() = n.normalized();
      p.clip.w() = -p.clip.head<3>().dot(at) + rng.Uniform(-0.1, 0.1);
    }
    p.instance = static_cast<uint16_t>(i % 3);
    s.push_back(p);
  }
  return s;
}

class CullingMatchesBruteForce : public ::testing::TestWithParam<uint64_t> {};

TEST_P(CullingMatchesBruteForce, ForARandomScene) {
  Rng rng(GetParam());
  const PrimitiveList scene = RandomScene(rng);
  const SensorSpec sensor = KinectV2();
  const CameraToWorld pose =
      MountPose({rng.Uniform(0.8, 1.8), rng.Uniform(-15, 15), rng.Uniform(-3, 3)});
  const IdealImage fast = RenderIdeal(sensor.intrinsics, pose, scene);
  const IdealImage slow = detail::RenderIdealBruteForce(sensor.intrinsics, pose, scene);
  int differ = 0;
  int compared = 0;
  int normals_differ = 0;
  for (int v = 0; v < fast.depth.rows; ++v) {
    for (int u = 0; u < fast.depth.cols; ++u) {
      const int32_t a = fast.primitive.at<int32_t>(v, u);
      if (a != slow.primitive.at<int32_t>(v, u)) {
        ++differ;
        continue;
      }
      if (a < 0) continue;
      ++compared;
      ASSERT_NEAR(DepthAt(fast, u, v), DepthAt(slow, u, v),
                  1e-4 * static_cast<double>(DepthAt(slow, u, v)))
          << u << "," << v;
      // Where two faces of a box meet the depth agrees but either normal is right.
      if (NormalAt(fast, u, v).dot(NormalAt(slow, u, v)) < 0.999f) ++normals_differ;
    }
  }
  // Only pixel centres within rounding of an edge may go either way.
  EXPECT_LE(differ, 20);
  EXPECT_LE(normals_differ, 20);
  EXPECT_GT(compared, fast.depth.rows * fast.depth.cols / 2);
}

INSTANTIATE_TEST_SUITE_P(Seeds, CullingMatchesBruteForce, ::testing::Values(11u, 12u, 13u, 14u));

// Upright in the camera frame (up = -y): legs, body, head.
PrimitiveList Person(const Eigen::Vector3d& at) {
  PrimitiveList p{Ellipsoid(at + Eigen::Vector3d(0, -0.7, 0), {0.1, 0.12, 0.1}),
                  Limb(Shape::kRoundCone, at, at + Eigen::Vector3d(0, -0.55, 0), 0.15, 0.12),
                  Limb(Shape::kCone, at + Eigen::Vector3d(0, 0.8, 0), at, 0.08, 0.16)};
  for (Primitive& q : p) q.instance = 1;
  return p;
}

int64_t Visible(const IdealImage& im, uint16_t instance) {
  return cv::countNonZero(im.instance == instance);
}

TEST(UnoccludedPixelCount, EqualsTheVisibleCountWhenNothingOccludes) {
  const PrimitiveList person = Person({0, 0, 2.5});
  const IdealImage im = RenderIdeal(kK, CameraToWorld::Identity(), person);
  ASSERT_GT(Visible(im, 1), 300);
  EXPECT_EQ(UnoccludedPixelCount(kK, CameraToWorld::Identity(), person, 1), Visible(im, 1));
  // An occluder and other people change the visible count, not the unoccluded one.
  PrimitiveList crowd = person;
  crowd.push_back(Box({0.2, 0, 2}, {0.1, 1, 0.1}));
  Primitive other = Sphere({-0.3, 0, 3}, 0.2);
  other.instance = 2;
  crowd.push_back(other);
  const IdealImage occluded = RenderIdeal(kK, CameraToWorld::Identity(), crowd);
  EXPECT_LT(Visible(occluded, 1), Visible(im, 1));
  EXPECT_EQ(UnoccludedPixelCount(kK, CameraToWorld::Identity(), crowd, 1), Visible(im, 1));
  EXPECT_EQ(UnoccludedPixelCount(kK, CameraToWorld::Identity(), crowd, 7), 0);
}

TEST(UnoccludedPixelCount, CountsWhatTheBorderCuts) {
  const int64_t whole = UnoccludedPixelCount(kK, CameraToWorld::Identity(), Person({0, 0, 2.5}), 1);
  const PrimitiveList cut = Person({1.25, 0, 2.5});  // half beyond the right border
  const IdealImage im = RenderIdeal(kK, CameraToWorld::Identity(), cut);
  const int64_t unoccluded = UnoccludedPixelCount(kK, CameraToWorld::Identity(), cut, 1);
  EXPECT_GT(unoccluded, Visible(im, 1) * 3 / 2);
  // The margin adds lround(0.5 * 101) = 51 pixels beyond each border: the same rays as an image
  // that wide.
  const Intrinsics wide{203, 203, 100.0, 100.0, 101.0, 101.0};
  EXPECT_EQ(unoccluded, Visible(RenderIdeal(wide, CameraToWorld::Identity(), cut), 1));
  EXPECT_GT(unoccluded, whole / 2);
  // Without a margin only the image counts.
  EXPECT_EQ(UnoccludedPixelCount(kK, CameraToWorld::Identity(), cut, 1, 0.0), Visible(im, 1));
}

TEST(MountPose, LevelCameraLooksAlongWorldX) {
  CameraToWorld expected;
  expected << 0, 0, 1, 0, -1, 0, 0, 0, 0, -1, 0, 1.4, 0, 0, 0, 1;
  EXPECT_TRUE(MountPose({1.4, 0.0, 0.0}).isApprox(expected, 1e-12));
}

TEST(MountPose, PitchLooksDownAndRollTiltsTheImage) {
  const CameraToWorld pose = MountPose({1.2, 20.0, 3.0});
  const Eigen::Vector3d forward = pose.topLeftCorner<3, 3>().col(2);
  EXPECT_NEAR(forward.z(), -std::sin(20.0 * M_PI / 180.0), 1e-12);
  EXPECT_GT(forward.x(), 0.9);
  // Image right (camera x) rises or falls by the roll against the horizon.
  const Eigen::Vector3d right = pose.topLeftCorner<3, 3>().col(0);
  EXPECT_NEAR(std::abs(right.z()), std::sin(3.0 * M_PI / 180.0) * std::cos(20.0 * M_PI / 180.0),
              1e-9);
  EXPECT_NEAR(pose(2, 3), 1.2, 1e-12);
  EXPECT_TRUE((pose.topLeftCorner<3, 3>().transpose() * pose.topLeftCorner<3, 3>())
                  .isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(SensorPresets, KinectIntrinsicsAndQuantisation) {
  const SensorSpec v2 = KinectV2();
  EXPECT_EQ(v2.name, "kinect_v2");
  EXPECT_EQ(v2.intrinsics.width, 512);
  EXPECT_EQ(v2.intrinsics.height, 424);
  EXPECT_DOUBLE_EQ(v2.intrinsics.cx, 255.5);
  EXPECT_FALSE(v2.disparity_quantisation);
  const SensorSpec v1 = KinectV1();
  EXPECT_EQ(v1.name, "kinect_v1");
  EXPECT_EQ(v1.intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(v1.intrinsics.fx, 525.0);
  EXPECT_TRUE(v1.disparity_quantisation);
  EXPECT_NEAR(v1.disparity_q, 3.17e-3, 0.01e-3);
}

}  // namespace
}  // namespace tessera::synth
