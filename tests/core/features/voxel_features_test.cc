// The 30 voxel features against values worked out by hand on tiny clouds (docs/features.md).
#include "core/features/voxel_features.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/features/voxel_moments.h"

namespace tessera {
namespace {

struct Point {
  double x, y, z;
  uint8_t r = 0, g = 0, b = 0;
};

PointCloud MakeCloud(const std::vector<Point>& points, bool colour = true) {
  PointCloud cloud;
  for (const Point& p : points) {
    cloud.xyz.insert(cloud.xyz.end(),
                     {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
    if (colour) cloud.rgb.insert(cloud.rgb.end(), {p.r, p.g, p.b});
  }
  cloud.width = static_cast<int>(points.size());
  cloud.height = 1;
  return cloud;
}

// The corner tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) scaled by s and moved by o (values
// exact in float), coloured red, green, blue, white. By hand: centroid (1,1,1) s/4; scatter
// s^2 (I - J/4) with eigenvalues s^2 (1, 1, 1/4); sum ||d||^2 = 2.25 s^2; sum ||d||^4 =
// 1.453125 s^4; component-wise median o.
std::vector<Point> Tetrahedron(double s, double o) {
  return {{o, o, o, 255, 0, 0},
          {o + s, o, o, 0, 255, 0},
          {o, o + s, o, 0, 0, 255},
          {o, o, o + s, 255, 255, 255}};
}

const VoxelBounds kUnitVoxel{0, 0, 0, 1, 1, 1};

TEST(VoxelFeatures, TableNamesEveryFeatureOnce) {
  ASSERT_EQ(FeatureTable().size(), 30u);
  EXPECT_STREQ(FeatureTable()[0].name, "points");
  EXPECT_STREQ(FeatureTable()[8].name, "residual_planarity");
  EXPECT_STREQ(FeatureTable()[29].name, "ycbcr_std_cr");
}

TEST(VoxelFeatures, TetrahedronGeometryByHand) {
  const double s = 0.25;
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(Tetrahedron(s, 0.5)), kUnitVoxel);
  const double f6 = std::sqrt(2.25 / 3) * s;
  EXPECT_EQ(f[0], 4);
  EXPECT_DOUBLE_EQ(f[1], 1.0);
  EXPECT_NEAR(f[2], 1.0 / 3, 1e-14);                         // 3 (1/4) / (9/4)
  EXPECT_NEAR(f[3], 2.0 / 3, 1e-14);                         // 2 (1 - 1/4) / (9/4)
  EXPECT_NEAR(f[4], 0.0, 1e-14);                             // lambda1 == lambda2
  EXPECT_NEAR(f[5], f6, 1e-15);                              // sqrt(2.25 s^2 / 3)
  EXPECT_NEAR(f[6], 1.453125 * std::pow(s, 4) / f6, 1e-15);  // as printed, no 1/n
  EXPECT_NEAR(f[7], 0.75 * s, 1e-15);                        // median is the corner
  EXPECT_NEAR(f[8], 0.25 * s * s / 4, 1e-15);                // lambda3 / n
  EXPECT_DOUBLE_EQ(f[9], s);
  EXPECT_DOUBLE_EQ(f[10], s);
  EXPECT_DOUBLE_EQ(f[11], s);
}

TEST(VoxelFeatures, FarFromTheOriginTheValuesStayTheSame) {
  const FeatureVector near = ComputeVoxelFeatures(MakeCloud(Tetrahedron(0.25, 0.5)), kUnitVoxel);
  const FeatureVector far =
      ComputeVoxelFeatures(MakeCloud(Tetrahedron(0.25, 64.5)), VoxelBounds{64, 64, 64, 65, 65, 65});
  for (size_t i = 0; i < near.size(); ++i) {
    EXPECT_NEAR(far[i], near[i], 1e-12 * std::max(1.0, std::abs(near[i]))) << "f" << i + 1;
  }
}

TEST(VoxelFeatures, PlaneHasNoResidualAndNoSphericity) {
  std::vector<Point> points;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) points.push_back({0.25 + 0.125 * i, 0.25 + 0.125 * j, 0.5});
  }
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(points), kUnitVoxel);
  EXPECT_NEAR(f[2], 0.0, 1e-14);  // sphericity
  EXPECT_NEAR(f[3], 1.0, 1e-14);  // flatness: lambda1 == lambda2, lambda3 == 0
  EXPECT_NEAR(f[4], 0.0, 1e-14);  // linearity
  EXPECT_NEAR(f[8], 0.0, 1e-16);  // residual planarity
  EXPECT_EQ(f[11], 0.0);          // height
  EXPECT_DOUBLE_EQ(f[9], 0.25);
}

TEST(VoxelFeatures, TiltedPlaneHasNoResidual) {
  std::vector<Point> points;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double x = 0.25 + 0.125 * i, y = 0.25 + 0.125 * j;
      points.push_back({x, y, 0.25 + 0.5 * x - 0.25 * y});  // exact in float
    }
  }
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(points), kUnitVoxel);
  EXPECT_NEAR(f[8], 0.0, 1e-15);
  EXPECT_NEAR(f[2], 0.0, 1e-13);
}

TEST(VoxelFeatures, LineIsLinear) {
  std::vector<Point> points;
  for (int i = 0; i < 5; ++i) points.push_back({0.5, 0.5, 0.125 * (i + 1)});
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(points), kUnitVoxel);
  EXPECT_NEAR(f[4], 1.0, 1e-14);
  EXPECT_NEAR(f[2], 0.0, 1e-14);
  EXPECT_NEAR(f[3], 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(f[11], 0.5);
  // z = 1..5 eighths: median 3/8, mean |dz| = (2 + 1 + 0 + 1 + 2) / 8 / 5.
  EXPECT_NEAR(f[7], 0.15, 1e-15);
}

TEST(VoxelFeatures, OctahedronIsSpherical) {
  const double r = 0.25, c = 0.5;
  const std::vector<Point> points = {{c + r, c, c}, {c - r, c, c}, {c, c + r, c},
                                     {c, c - r, c}, {c, c, c + r}, {c, c, c - r}};
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(points), kUnitVoxel);
  EXPECT_NEAR(f[2], 1.0, 1e-14);
  EXPECT_NEAR(f[3], 0.0, 1e-14);
  EXPECT_NEAR(f[4], 0.0, 1e-14);
  EXPECT_NEAR(f[5], std::sqrt(6 * r * r / 5), 1e-15);
  EXPECT_NEAR(f[7], r, 1e-15);  // even count: medians (0 + 0) / 2 = centre
}

TEST(VoxelFeatures, EvenCountMedianIsTheMeanOfTheMiddleTwo) {
  // x median (u + 2u) / 2, y median (0 + u) / 2 with u = 1/8; the upper middle values would give
  // (sqrt(5) + 3) / 32 instead.
  const double u = 0.125;
  const std::vector<Point> points = {{0, 0, 0}, {u, u, 0}, {2 * u, 0, 0}, {3 * u, u, 0}};
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(points), kUnitVoxel);
  // Each distance is rounded to the 2^-20 m grid before it is summed.
  EXPECT_NEAR(f[7], u * (2 * std::sqrt(2.5) + 2 * std::sqrt(0.5)) / 4, detail::kGridUnit / 2);
}

TEST(VoxelFeatures, RgbMeansAndDeviations) {
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(Tetrahedron(0.25, 0.5)), kUnitVoxel);
  const double sd = 127.5 * std::sqrt(4.0 / 3);  // values 255, 0, 0, 255 in every channel
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ(f[12 + c], 127.5);
    EXPECT_NEAR(f[15 + c], sd, 1e-12);
  }
}

TEST(VoxelFeatures, HsvMeansAndDeviations) {
  // red (0, 1, 1), green (120, 1, 1), blue (240, 1, 1), white (0, 0, 1).
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(Tetrahedron(0.25, 0.5)), kUnitVoxel);
  EXPECT_DOUBLE_EQ(f[18], 90.0);
  EXPECT_DOUBLE_EQ(f[19], 0.75);
  EXPECT_DOUBLE_EQ(f[20], 1.0);
  EXPECT_NEAR(f[21], std::sqrt(39600.0 / 3), 1e-12);  // deviations -90, 30, 150, -90
  EXPECT_NEAR(f[22], 0.5, 1e-15);                     // 0.25, 0.25, 0.25, -0.75
  EXPECT_EQ(f[23], 0.0);
}

TEST(VoxelFeatures, YCbCrMeansAndDeviations) {
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(Tetrahedron(0.25, 0.5)), kUnitVoxel);
  // Y' of red, green, blue, white: 76.245, 149.685, 29.07, 255; B - Y' and R - Y' sum to 0.
  EXPECT_NEAR(f[24], 127.5, 1e-12);
  EXPECT_NEAR(f[25], 128.0, 1e-12);
  EXPECT_NEAR(f[26], 128.0, 1e-12);
  const double y[] = {76.245, 149.685, 29.07, 255};
  double sq = 0;
  for (double v : y) sq += (v - 127.5) * (v - 127.5);
  EXPECT_NEAR(f[27], std::sqrt(sq / 3), 1e-12);
  // Cb of red, green, blue, white: 128 - 76.245 / 1.772, 128 - 149.685 / 1.772, 255.5, 128.
  const double cb[] = {128 - 76.245 / 1.772, 128 - 149.685 / 1.772, 255.5, 128};
  sq = 0;
  for (double v : cb) sq += (v - 128) * (v - 128);
  EXPECT_NEAR(f[28], std::sqrt(sq / 3), 1e-12);
}

TEST(VoxelFeatures, ColourConversionsOfKnownColours) {
  const auto near3 = [](std::array<double, 3> got, std::array<double, 3> want) {
    for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
  };
  near3(RgbToHsv(255, 0, 0), {0, 1, 1});
  near3(RgbToHsv(0, 255, 0), {120, 1, 1});
  near3(RgbToHsv(0, 0, 255), {240, 1, 1});
  near3(RgbToHsv(255, 0, 255), {300, 1, 1});
  near3(RgbToHsv(0, 0, 0), {0, 0, 0});
  near3(RgbToHsv(51, 51, 51), {0, 0, 0.2});
  near3(RgbToHsv(255, 0, 1), {360 - 60.0 / 255, 1, 1});  // just under 360
  near3(RgbToHsv(255, 128, 0), {60.0 * 128 / 255, 1, 1});
  near3(RgbToYCbCr(255, 0, 0), {76.245, 128 - 76.245 / 1.772, 255.5});
  near3(RgbToYCbCr(0, 0, 255), {29.07, 255.5, 128 - 29.07 / 1.402});
  near3(RgbToYCbCr(255, 255, 255), {255, 128, 128});
  near3(RgbToYCbCr(0, 0, 0), {0, 128, 128});
}

TEST(VoxelFeatures, FacesAreHalfOpenUnlessClosed) {
  const PointCloud cloud = MakeCloud(
      {{0, 0.5, 0.5}, {1, 0.5, 0.5}, {0.5, 0, 0.5}, {0.5, 1, 0.5}, {0.5, 0.5, 0}, {0.5, 0.5, 1}});
  EXPECT_EQ(PointsInVoxel(cloud, kUnitVoxel), (std::vector<uint32_t>{0, 2, 4}));
  VoxelBounds closed = kUnitVoxel;
  closed.closed_x1 = true;
  EXPECT_EQ(PointsInVoxel(cloud, closed), (std::vector<uint32_t>{0, 1, 2, 4}));
  closed.closed_y1 = closed.closed_z1 = true;
  EXPECT_EQ(PointsInVoxel(cloud, closed).size(), 6u);
}

TEST(VoxelFeatures, NeighbouringVoxelsShareNoPoint) {
  const PointCloud cloud = MakeCloud({{0.5, 0.5, 0.5}, {1, 0.5, 0.5}, {1.5, 0.5, 0.5}});
  const auto left = PointsInVoxel(cloud, kUnitVoxel);
  const auto right = PointsInVoxel(cloud, VoxelBounds{1, 0, 0, 2, 1, 1});
  EXPECT_EQ(left, (std::vector<uint32_t>{0}));
  EXPECT_EQ(right, (std::vector<uint32_t>{1, 2}));
}

TEST(VoxelFeatures, FewerThanFourPointsAreAllMissing) {
  std::vector<Point> points = Tetrahedron(0.25, 0.5);
  points.pop_back();
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(points), kUnitVoxel);
  for (size_t i = 0; i < f.size(); ++i) EXPECT_TRUE(std::isnan(f[i])) << "f" << i + 1;
  const FeatureVector empty = ComputeVoxelFeatures(PointCloud{}, kUnitVoxel);
  EXPECT_TRUE(std::isnan(empty[0]));
}

TEST(VoxelFeatures, DensityIsInsideOverAllFinitePoints) {
  std::vector<Point> points = Tetrahedron(0.25, 0.5);
  for (int i = 0; i < 6; ++i) points.push_back({5.0 + i, 0.5, 0.5});  // outside
  PointCloud cloud = MakeCloud(points);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.xyz.insert(cloud.xyz.end(), {nan, nan, nan});  // a hole: not a point of the cloud
  cloud.rgb.insert(cloud.rgb.end(), {0, 0, 0});
  EXPECT_EQ(CountFinitePoints(cloud), 10);
  const FeatureVector f = ComputeVoxelFeatures(cloud, kUnitVoxel);
  EXPECT_EQ(f[0], 4);
  EXPECT_DOUBLE_EQ(f[1], 0.4);
  const auto inside = PointsInVoxel(cloud, kUnitVoxel);
  EXPECT_DOUBLE_EQ(ComputeFeaturesOfPoints(cloud, inside, 16, kUnitVoxel)[1], 0.25);
}

TEST(VoxelFeatures, WithoutColourOnlyGeometry) {
  const FeatureVector f =
      ComputeVoxelFeatures(MakeCloud(Tetrahedron(0.25, 0.5), false), kUnitVoxel);
  for (size_t i = 0; i < 12; ++i) EXPECT_FALSE(std::isnan(f[i])) << "f" << i + 1;
  for (size_t i = 12; i < 30; ++i) EXPECT_TRUE(std::isnan(f[i])) << "f" << i + 1;
}

TEST(VoxelFeatures, CoincidentPointsHaveNoShapeRatios) {
  const std::vector<Point> points(5, Point{0.5, 0.5, 0.5, 10, 20, 30});
  const FeatureVector f = ComputeVoxelFeatures(MakeCloud(points), kUnitVoxel);
  EXPECT_TRUE(std::isnan(f[2]) && std::isnan(f[3]) && std::isnan(f[4]));
  EXPECT_EQ(f[5], 0.0);
  EXPECT_TRUE(std::isnan(f[6]));  // 0 / 0
  EXPECT_EQ(f[7], 0.0);
  EXPECT_EQ(f[8], 0.0);
  EXPECT_EQ(f[15], 0.0);
  EXPECT_DOUBLE_EQ(f[12], 10.0);
}

// The codes the features are summed from stay within their rounding of the conversions.
TEST(VoxelFeatures, ColourCodesRoundTheConversionsOfEveryColour) {
  for (int r = 0; r < 256; ++r) {
    for (int g = 0; g < 256; ++g) {
      for (int b = 0; b < 256; ++b) {
        const uint8_t rgb[3] = {static_cast<uint8_t>(r), static_cast<uint8_t>(g),
                                static_cast<uint8_t>(b)};
        const detail::ColourCode code = detail::EncodeColour(rgb);
        const std::array<double, 3> hsv = RgbToHsv(r, g, b), ycc = RgbToYCbCr(r, g, b);
        const double want[9] = {1.0 * r, 1.0 * g, 1.0 * b, hsv[0], hsv[1],
                                hsv[2],  ycc[0],  ycc[1],  ycc[2]};
        for (size_t c = 0; c < 9; ++c) {
          const double value = detail::kCodeOffset[c] + code[c] / detail::kCodeScale[c];
          // Half a step for H and S; the others are exact up to the division's rounding.
          const double step = c == 3 || c == 4 ? 0.5 / detail::kCodeScale[c] : 1e-12;
          ASSERT_LE(std::abs(value - want[c]), step * (1 + 1e-9))
              << "channel " << c << " of " << r << " " << g << " " << b;
        }
      }
    }
  }
}

// The radix selection against sorting, on spread, clustered and two-valued values, odd and even
// counts, below and above the size where it starts counting.
TEST(VoxelFeatures, MedianOfEqualsTheSortedMiddle) {
  std::mt19937 rng(3);
  for (int round = 0; round < 400; ++round) {
    const size_t n = 1 + rng() % (round < 200 ? 300 : 5000);
    std::vector<int64_t> values(n);
    for (int64_t& v : values) {
      switch (round % 4) {
        case 0:  // spread over a metre
          v = static_cast<int64_t>(rng() % (1u << 20)) - (1 << 19);
          break;
        case 1:  // a narrow cluster with far outliers
          v = rng() % 50 == 0 ? static_cast<int64_t>(rng())
                              : 1000 + static_cast<int64_t>(rng() % 9);
          break;
        case 2:  // two values
          v = rng() % 2 == 0 ? -5 : 1 << 20;
          break;
        default:  // one value
          v = 42;
      }
    }
    std::vector<int64_t> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const double want =
        n % 2 == 1
            ? static_cast<double>(sorted[n / 2])
            : 0.5 * (static_cast<double>(sorted[n / 2 - 1]) + static_cast<double>(sorted[n / 2]));
    ASSERT_EQ(detail::MedianOf(values), want) << "round " << round << " n " << n;
  }
}

// The definitions computed the straightforward way: coordinates in double, means first, then
// the sums around them (two passes), colours converted per point.
FeatureVector TwoPassFeatures(const PointCloud& cloud, const std::vector<uint32_t>& indices,
                              int64_t cloud_points) {
  FeatureVector f;
  f.fill(std::numeric_limits<double>::quiet_NaN());
  const double n = static_cast<double>(indices.size());
  std::vector<Eigen::Vector3d> p;
  for (const uint32_t i : indices) {
    p.emplace_back(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]);
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : p) mean += q / n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double sq = 0, fourth = 0;
  for (const auto& q : p) {
    scatter += (q - mean) * (q - mean).transpose();
    sq += (q - mean).squaredNorm();
    fourth += std::pow((q - mean).squaredNorm(), 2);
  }
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  const double sum = l.sum();
  f[0] = n;
  f[1] = n / static_cast<double>(cloud_points);
  f[2] = 3 * l(0) / sum;
  f[3] = 2 * (l(1) - l(0)) / sum;
  f[4] = (l(2) - l(1)) / sum;
  f[5] = std::sqrt(sq / (n - 1));
  f[6] = fourth / f[5];
  Eigen::Vector3d median, lo, hi;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> v;
    for (const auto& q : p) v.push_back(q(a));
    std::sort(v.begin(), v.end());
    median(a) = v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
    lo(a) = v.front();
    hi(a) = v.back();
  }
  double deviation = 0;
  for (const auto& q : p) deviation += (q - median).norm() / n;
  f[7] = deviation;
  f[8] = l(0) / n;
  for (int a = 0; a < 3; ++a) f[static_cast<size_t>(9 + a)] = hi(a) - lo(a);
  std::vector<std::array<double, 9>> colours;
  for (const uint32_t i : indices) {
    const double r = cloud.rgb[3 * i], g = cloud.rgb[3 * i + 1], b = cloud.rgb[3 * i + 2];
    const auto hsv = RgbToHsv(r, g, b);
    const auto ycc = RgbToYCbCr(r, g, b);
    colours.push_back({r, g, b, hsv[0], hsv[1], hsv[2], ycc[0], ycc[1], ycc[2]});
  }
  for (size_t c = 0; c < 9; ++c) {
    double m = 0, d = 0;
    for (const auto& v : colours) m += v[c] / n;
    for (const auto& v : colours) d += (v[c] - m) * (v[c] - m);
    const size_t first = 12 + 6 * (c / 3) + c % 3;
    f[first] = m;
    f[first + 3] = std::sqrt(d / (n - 1));
  }
  return f;
}

// Against TwoPassFeatures on random clouds and voxels. The tolerances are what the 2^-20 m grid
// and the 1/4096 degree and 2^-20 steps of H and S allow (docs/features.md, Exact sums), with
// room for the two-pass sums' own rounding; a wrong formula misses them by far more.
TEST(VoxelFeatures, EqualAStraightforwardTwoPassComputationOnRandomClouds) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (int round = 0; round < 300; ++round) {
    const double size = 0.05 + 0.75 * u(rng);
    VoxelBounds v{.x0 = u(rng) - 0.5, .y0 = u(rng) - 0.5, .z0 = 1.8 * u(rng)};
    v.x1 = v.x0 + size;
    v.y1 = v.y0 + size * (0.5 + u(rng));
    v.z1 = v.z0 + size * (0.5 + u(rng));
    std::vector<Point> points;
    const size_t count = 4 + rng() % 300;
    // A slanted slab with noise, so that the shape ratios are far from 0 and 1.
    for (size_t k = 0; k < count; ++k) {
      const double a = u(rng), b = u(rng), c = 0.3 * a + 0.2 * b + 0.1 * u(rng);
      points.push_back({v.x0 + (v.x1 - v.x0) * a, v.y0 + (v.y1 - v.y0) * b,
                        v.z0 + (v.z1 - v.z0) * c, static_cast<uint8_t>(rng() % 256),
                        static_cast<uint8_t>(rng() % 256), static_cast<uint8_t>(rng() % 256)});
    }
    const PointCloud cloud = MakeCloud(points);
    const std::vector<uint32_t> inside = PointsInVoxel(cloud, v);
    if (inside.size() < 4) continue;
    ++checked;
    const FeatureVector got = ComputeFeaturesOfPoints(cloud, inside, 1000, v);
    const FeatureVector want = TwoPassFeatures(cloud, inside, 1000);
    for (size_t k = 0; k < 30; ++k) {
      double tolerance = 1e-9 * std::max(1.0, std::abs(want[k]));  // exact sums: rounding only
      if (k >= 2 && k <= 4) tolerance = 2e-5;                      // ratios, from the grid
      if (k == 5 || k == 7 || (k >= 9 && k <= 11)) tolerance = 2 * detail::kGridUnit;  // lengths
      if (k == 6) tolerance = 1e-4 * std::abs(want[k]);
      if (k == 8) tolerance = 1e-6 * size * size;
      if (k == 18 || k == 21) tolerance = 0.5 / 4096;  // H's step
      if (k == 19 || k == 22) tolerance = 0x1p-21;     // S's step
      EXPECT_NEAR(got[k], want[k], tolerance) << "f" << k + 1 << " round " << round;
    }
  }
  EXPECT_GT(checked, 250);
}

}  // namespace
}  // namespace tessera
