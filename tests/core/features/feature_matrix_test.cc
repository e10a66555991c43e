// The feature row of a sample against the voxel-by-voxel definition, the pre-processing and the
// feature sets of Fig. 3.
#include "core/features/feature_matrix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include "core/features/feature_sets.h"

namespace tessera {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

struct Range {
  float lo, hi;
};

// Where RandomCloud draws each axis from: the closed B of `o`, x, y, z.
std::array<Range, 3> BoxRanges(const TessellationOptions& o) {
  return {{{static_cast<float>(-o.box_depth / 2), static_cast<float>(o.box_depth / 2)},
           {static_cast<float>(-o.box_width / 2), static_cast<float>(o.box_width / 2)},
           {0.0f, static_cast<float>(o.box_height)}}};
}

// Cut planes of `set` along one axis (0 x, 1 y, 2 z) within `range` that a float holds exactly,
// so a point can lie on them; for the others, the floats nearest to them on either side.
std::vector<float> FacesOf(const TessellationSet& set, int axis, Range range) {
  std::set<double> planes;
  for (const Voxel& v : set.voxels) {
    planes.insert(axis == 0 ? v.x0 : axis == 1 ? v.y0 : v.z0);
    planes.insert(axis == 0 ? v.x1 : axis == 1 ? v.y1 : v.z1);
  }
  std::vector<float> faces;
  for (const double plane : planes) {
    const auto f = static_cast<float>(plane);
    if (f < range.lo || f > range.hi) continue;
    faces.push_back(f);
    if (static_cast<double>(f) != plane) {
      faces.push_back(std::nextafter(f, -1e9f));
      faces.push_back(std::nextafter(f, 1e9f));
    }
  }
  return faces;
}

// `points` random points of `ranges`, a sixth of the coordinates moved onto a cut plane or an
// outer face of `set`; random colours when `colour`; every 50th point NaN when `holes`.
PointCloud RandomCloud(const TessellationSet& set, const std::array<Range, 3>& ranges,
                       size_t points, uint32_t seed, bool colour, bool holes = false) {
  std::mt19937 rng(seed);
  std::array<std::vector<float>, 3> faces;
  for (int a = 0; a < 3; ++a) {
    faces[static_cast<size_t>(a)] = FacesOf(set, a, ranges[static_cast<size_t>(a)]);
  }
  std::uniform_int_distribution<int> byte(0, 255), die(0, 5);
  PointCloud cloud;
  for (size_t i = 0; i < points; ++i) {
    for (size_t a = 0; a < 3; ++a) {
      float v = std::uniform_real_distribution<float>(ranges[a].lo, ranges[a].hi)(rng);
      if (die(rng) == 0) {
        v = faces[a][std::uniform_int_distribution<size_t>(0, faces[a].size() - 1)(rng)];
      }
      cloud.xyz.push_back(holes && i % 50 == 7 ? kNan : v);
    }
    if (colour) {
      for (int c = 0; c < 3; ++c) cloud.rgb.push_back(static_cast<uint8_t>(byte(rng)));
    }
  }
  cloud.width = static_cast<int>(points);
  cloud.height = 1;
  return cloud;
}

PointCloud RandomCloud(const TessellationSet& set, size_t points, uint32_t seed, bool colour,
                       bool holes = false) {
  return RandomCloud(set, BoxRanges(set.options), points, seed, colour, holes);
}

bool Same(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// The row as the definition gives it: every voxel on its own, by Voxel::Contains.
void ExpectRowIsPerVoxel(const PointCloud& cloud, const TessellationSet& set) {
  std::vector<float> row(FeatureColumnCount(set), 0.0f);
  ComputeFeatureRow(cloud, set, row);
  const int64_t n = CountFinitePoints(cloud);
  int mismatches = 0;
  for (size_t v = 0; v < set.voxels.size() && mismatches < 10; ++v) {
    const FeatureVector expected =
        ComputeFeaturesOfPoints(cloud, PointsInVoxel(cloud, set.voxels[v]), n, set.voxels[v]);
    for (int f = 0; f < kFeatureCount; ++f) {
      const auto e = static_cast<float>(expected[static_cast<size_t>(f)]);
      const float a = row[FeatureColumn(v, f)];
      if (!Same(e, a)) {
        ADD_FAILURE() << "voxel " << v << " f" << f + 1 << ": " << a << ", expected " << e;
        ++mismatches;
      }
    }
  }
}

TEST(FeatureRow, EqualsTheFeaturesOfEachVoxelOnTheDefaultSet) {
  const TessellationSet set = GenerateTessellations();
  ExpectRowIsPerVoxel(RandomCloud(set, 3000, 1, true), set);
}

TEST(FeatureRow, EqualsTheFeaturesOfEachVoxelWithoutColourAndWithHoles) {
  const TessellationSet set = GenerateTessellations();
  ExpectRowIsPerVoxel(RandomCloud(set, 2000, 2, false, true), set);
}

TEST(FeatureRow, EqualsTheFeaturesOfEachVoxelOfAnotherBox) {
  TessellationOptions options;  // faces at 0.25 and 1.5: exact in float
  options.box_width = 0.5;
  options.box_depth = 0.5;
  options.box_height = 1.5;
  options.theta = 0.15;
  const TessellationSet set = GenerateTessellations(options);
  ExpectRowIsPerVoxel(RandomCloud(set, 2500, 3, true), set);
}

// Points outside B (a cloud that was not cropped) fall in protruding cells or in none.
TEST(FeatureRow, EqualsTheFeaturesOfEachVoxelOutsideTheBox) {
  const TessellationSet set = GenerateTessellations();
  TessellationOptions wider;  // 0.2 m beyond B on every side
  wider.box_width = wider.box_depth = 1.0;
  wider.box_height = 2.2;
  std::array<Range, 3> ranges = BoxRanges(wider);
  ranges[2] = {-0.2f, 2.0f};
  ExpectRowIsPerVoxel(RandomCloud(set, ranges, 2000, 4, true), set);
}

// A hand-made set whose voxels overlap and are not a grid: each voxel is scanned on its own.
TEST(FeatureRow, HandMadeVoxelsThatAreNoGridStillFollowTheDefinition) {
  TessellationSet set = GenerateTessellations();
  set.tessellations.resize(1);
  Voxel a, b;
  a.x0 = -0.3, a.y0 = -0.3, a.z0 = 0.0, a.x1 = 0.1, a.y1 = 0.3, a.z1 = 1.0;
  b.x0 = -0.1, b.y0 = -0.2, b.z0 = 0.5, b.x1 = 0.3, b.y1 = 0.3, b.z1 = 1.8, b.closed_z1 = true;
  set.voxels = {a, b};
  set.tessellations[0].first_voxel = 0;
  set.tessellations[0].voxel_count = 2;
  ExpectRowIsPerVoxel(RandomCloud(GenerateTessellations(), 1000, 5, true), set);
}

// Each finite point of B lies in exactly one voxel of each tessellation, so per tessellation
// the counts (f1 where the voxel has features, the Contains count where it has too few points)
// add up to the points of the cloud. The box has float-exact faces (see the next test).
TEST(FeatureRow, EachPointIsCountedOnceInEachTessellation) {
  TessellationOptions options;
  options.box_width = 0.5;
  options.box_depth = 0.5;
  options.box_height = 1.5;
  const TessellationSet set = GenerateTessellations(options);
  const PointCloud cloud = RandomCloud(set, 4000, 6, true, true);
  std::vector<float> row(FeatureColumnCount(set));
  ComputeFeatureRow(cloud, set, row);
  for (const Tessellation& t : set.tessellations) {
    int64_t total = 0;
    for (size_t v = t.first_voxel; v < t.first_voxel + t.voxel_count; ++v) {
      const auto inside = static_cast<int64_t>(PointsInVoxel(cloud, set.voxels[v]).size());
      const float f1 = row[FeatureColumn(v, 0)];
      if (inside >= kMinVoxelPoints) {
        EXPECT_EQ(f1, static_cast<float>(inside));
        EXPECT_EQ(row[FeatureColumn(v, 1)],
                  static_cast<float>(static_cast<double>(inside) / 3920.0));
      } else {
        EXPECT_TRUE(std::isnan(f1));
      }
      total += std::isnan(f1) ? inside : static_cast<int64_t>(f1);
    }
    EXPECT_EQ(total, 3920) << "tessellation " << t.index;  // 4000 less 80 NaN points
  }
}

// CropToBox compares as doubles, as the voxels do: 0.29999998f is inside B and in exactly one
// voxel of each tessellation; 0.3f (> 0.3) is outside B, where only protruding grids reach.
TEST(FeatureRow, APointOnAFaceIsInBExactlyWhenItIsInAVoxel) {
  const TessellationSet set = GenerateTessellations();  // x faces at ±0.3
  for (const float x : {0.3f, 0.29999998f, -0.3f, -0.29999998f}) {
    PointCloud cloud;
    cloud.xyz = {x, 0.0f, 0.5f};
    cloud.width = 1;
    cloud.height = 1;
    const bool inside = CropToBox(cloud, set.options).size() == 1;
    int holders = 0;
    for (const Voxel& v : set.voxels) {
      holders += v.Contains(static_cast<double>(x), 0.0, 0.5) ? 1 : 0;
    }
    if (inside) {
      EXPECT_EQ(holders, static_cast<int>(set.tessellations.size())) << x;
    } else {
      EXPECT_LT(holders, static_cast<int>(set.tessellations.size())) << x;
    }
    EXPECT_EQ(inside, std::abs(x) < 0.3f) << x;
  }
}

TEST(FeatureRow, AnEmptyCloudHasEveryFeatureMissing) {
  const TessellationSet set = GenerateTessellations();
  std::vector<float> row(FeatureColumnCount(set), 1.0f);
  ComputeFeatureRow(PointCloud{}, set, row);
  for (const float v : row) ASSERT_TRUE(std::isnan(v));
}

// The row is made in an order of its own (FinitePointsByHeight): the cloud's must not matter, bit
// for bit.
TEST(FeatureRow, TheOrderOfThePointsChangesNoBit) {
  const TessellationSet set = GenerateTessellations();
  const PointCloud cloud = RandomCloud(set, 3000, 11, true, true);
  std::vector<uint32_t> order(cloud.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  PointCloud shuffled = cloud;
  for (size_t k = 0; k < order.size(); ++k) {
    for (size_t a = 0; a < 3; ++a) {
      shuffled.xyz[3 * k + a] = cloud.xyz[3 * size_t{order[k]} + a];
      shuffled.rgb[3 * k + a] = cloud.rgb[3 * size_t{order[k]} + a];
    }
  }
  std::vector<float> a(FeatureColumnCount(set)), b(FeatureColumnCount(set));
  ComputeFeatureRow(cloud, set, a);
  ComputeFeatureRow(shuffled, set, b);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

TEST(FeatureRow, ColumnsAreVoxelMajor) {
  EXPECT_EQ(FeatureColumn(0, 0), 0u);
  EXPECT_EQ(FeatureColumn(2, 5), 65u);
  EXPECT_EQ(FeatureColumnCount(GenerateTessellations()), 12373u * 30u);
}

TEST(FeatureRow, ARowOfTheWrongSizeIsRefused) {
  const TessellationSet set = GenerateTessellations();
  std::vector<float> row(FeatureColumnCount(set) - 1);
  EXPECT_THROW(ComputeFeatureRow(PointCloud{}, set, row), std::invalid_argument);
}

PointCloud Person() {
  PointCloud cloud;
  cloud.xyz = {0.0f, 0.0f, 0.0f, 0.1f, 0.1f, 0.85f, 0.5f, 0.0f, 0.5f,
               kNan, kNan, kNan, 0.0f, 0.0f, 1.7f,  0.0f, 0.0f, 1.75f};
  cloud.rgb = {1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 5, 5, 5, 6, 6, 6};
  cloud.width = 6;
  cloud.height = 1;
  return cloud;
}

TEST(Preprocess, ScalesThenCropsToTheBox) {
  const TessellationOptions box;
  const PointCloud out = Preprocess(Person(), {}, box);
  // 1.75 m tall: z stretched by 1.8 / 1.75; x = 0.5 lies outside B and the NaN point goes.
  ASSERT_EQ(out.size(), 4u);
  EXPECT_FLOAT_EQ(out.xyz[5], 0.85f * 1.8f / 1.75f);
  EXPECT_FLOAT_EQ(out.xyz[11], 1.8f);
  EXPECT_EQ(out.rgb, (std::vector<uint8_t>{1, 1, 1, 2, 2, 2, 5, 5, 5, 6, 6, 6}));
  EXPECT_EQ(out.xyz, CropToBox(ScaleToHeight(Person(), 1.8), box).xyz);
}

TEST(Preprocess, WithoutScalingOnlyCrops) {
  TessellationOptions box;
  box.box_height = 1.72;  // the 1.75 m point is above B unless the cloud is scaled
  PreprocessOptions options;
  options.scale = false;
  const PointCloud out = Preprocess(Person(), options, box);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.xyz[8], 1.7f);
  options.scale = true;
  options.scale_height = 1.5;
  const PointCloud scaled = Preprocess(Person(), options, box);
  ASSERT_EQ(scaled.size(), 4u);
  EXPECT_FLOAT_EQ(scaled.xyz[11], 1.5f);
}

std::vector<int> Span(int first, int last) {  // 0-based, inclusive
  std::vector<int> out;
  for (int i = first; i <= last; ++i) out.push_back(i);
  return out;
}

std::vector<int> Concat(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(FeatureSets, NamesContentsAndScaling) {
  const std::vector<FeatureSetInfo>& sets = FeatureSets();
  ASSERT_EQ(sets.size(), 7u);
  const std::vector<std::string> names = {"baseline", "extents", "scaling", "rgb",
                                          "hsv",      "ycbcr",   "all"};
  for (size_t i = 0; i < sets.size(); ++i) {
    EXPECT_EQ(sets[i].name, names[i]);
    EXPECT_EQ(static_cast<size_t>(sets[i].set), i);
    EXPECT_EQ(&FeatureSetOf(sets[i].set), &sets[i]);
    EXPECT_EQ(&FeatureSetNamed(names[i]), &sets[i]);
    EXPECT_TRUE(std::is_sorted(sets[i].features.begin(), sets[i].features.end()));
  }
  EXPECT_EQ(FeatureSetOf(FeatureSet::kBaseline).features, Span(0, 8));
  EXPECT_FALSE(FeatureSetOf(FeatureSet::kBaseline).scaled);
  EXPECT_EQ(FeatureSetOf(FeatureSet::kExtents).features, Span(0, 11));
  EXPECT_FALSE(FeatureSetOf(FeatureSet::kExtents).scaled);
  EXPECT_EQ(FeatureSetOf(FeatureSet::kScaling).features, Span(0, 11));
  EXPECT_TRUE(FeatureSetOf(FeatureSet::kScaling).scaled);
  EXPECT_EQ(FeatureSetOf(FeatureSet::kRgb).features, Span(0, 17));
  EXPECT_EQ(FeatureSetOf(FeatureSet::kHsv).features, Concat(Span(0, 11), Span(18, 23)));
  EXPECT_EQ(FeatureSetOf(FeatureSet::kYcbcr).features, Concat(Span(0, 11), Span(24, 29)));
  EXPECT_EQ(FeatureSetOf(FeatureSet::kAll).features, Span(0, 29));
  for (const FeatureSet s :
       {FeatureSet::kRgb, FeatureSet::kHsv, FeatureSet::kYcbcr, FeatureSet::kAll}) {
    EXPECT_TRUE(FeatureSetOf(s).scaled);
  }
}

TEST(FeatureSets, AnUnknownNameListsTheValidOnes) {
  try {
    FeatureSetNamed("colour");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown feature set 'colour' (one of baseline, extents, scaling, rgb, hsv, "
                 "ycbcr, all)");
  }
}

}  // namespace
}  // namespace tessera
