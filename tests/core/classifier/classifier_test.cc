#include "core/classifier/classifier.h"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>

#include "core/classifier/colour_codes.h"
#include "core/classifier/model_features.h"
#include "core/classifier/voxel_lookup.h"
#include "core/features/preprocess.h"
#include "core/features/voxel_features.h"
#include "tests/core/classifier/classifier_test_support.h"

namespace tessera {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

struct CloudSpec {
  size_t points = 3000;
  bool colour = true;
  bool holes = false;     // organized, with NaN points
  double height = 1.7;    // of the person (the z scaling stretches it to 1.8)
  double on_faces = 0.2;  // share of coordinates snapped to the 12.5 mm grid of voxel faces
  double outside = 0.05;  // share of points outside B (cut by the crop)
};

// Person-like: points on a vertical elliptic tube with a few clumps, coloured by height.
PointCloud RandomCloud(std::mt19937& rng, const CloudSpec& spec) {
  std::uniform_real_distribution<double> u(0, 1);
  PointCloud c;
  for (size_t i = 0; i < spec.points; ++i) {
    const double a = 2 * std::numbers::pi * u(rng), z = spec.height * std::pow(u(rng), 0.8);
    const double r = 0.12 + 0.1 * u(rng) * (z > 1.0 && z < 1.4 ? 1.5 : 1.0);
    double p[3] = {0.7 * r * std::cos(a), r * std::sin(a), z};
    for (double& q : p) {
      if (u(rng) < spec.on_faces) q = std::round(q / 0.0125) * 0.0125;
    }
    if (u(rng) < spec.outside) p[static_cast<size_t>(rng() % 3)] += u(rng) < 0.5 ? -1.0 : 2.5;
    if (spec.holes && u(rng) < 0.1) p[0] = p[1] = p[2] = static_cast<double>(kNan);
    for (const double q : p) c.xyz.push_back(static_cast<float>(q));
    if (spec.colour) {
      const auto level = static_cast<int>(255 * z / spec.height);
      for (const int ch : {level, 255 - level, static_cast<int>(rng() % 256)}) {
        c.rgb.push_back(
            static_cast<uint8_t>(std::clamp(ch + static_cast<int>(rng() % 40) - 20, 0, 255)));
      }
    }
  }
  if (spec.holes) {
    c.width = 50;
    c.height = static_cast<int>(spec.points / 50);
  } else {
    c.width = static_cast<int>(spec.points);
    c.height = 1;
  }
  return c;
}

PointCloud Preprocessed(const PointCloud& raw, const AttributeModel& m) {
  const PointCloud scaled =
      m.preprocessing.scale ? ScaleToHeight(raw, m.preprocessing.scale_height) : raw;
  return CropToBox(scaled, m.box);
}

// The training side's computation: Preprocess, every feature of each voxel, float32, stumps.
double ReferenceScore(const AttributeModel& m, const PointCloud& raw) {
  const PointCloud cloud = Preprocessed(raw, m);
  const int64_t n = CountFinitePoints(cloud);
  std::map<int, FeatureVector> features;
  double score = 0;
  for (const ModelStump& s : m.stumps) {
    const VoxelBounds& b = m.voxels[static_cast<size_t>(s.voxel)].bounds;
    if (!features.contains(s.voxel)) {
      features[s.voxel] = ComputeFeaturesOfPoints(cloud, PointsInVoxel(cloud, b), n, b);
    }
    const Stump stump{0, s.threshold, s.left, s.right, s.missing, s.weight};
    score += stump.Output(
        static_cast<double>(static_cast<float>(features[s.voxel][static_cast<size_t>(s.feature)])));
  }
  return score;
}

// Stumps over voxels of the default set, features 0..29 in turn; most voxels hold points of
// `cloud`, and most thresholds sit at (or next to) the float value of their feature there, so
// that float rounding and the <= decide the branch.
AttributeModel RandomModel(std::mt19937& rng, const PointCloud& cloud, bool scale, size_t stumps) {
  const TessellationSet& set = DefaultSet();
  AttributeModel probe;
  probe.preprocessing.scale = scale;
  const PointCloud pre = Preprocessed(cloud, probe);
  const int64_t n = CountFinitePoints(pre);
  std::uniform_real_distribution<double> u(-2, 2);
  BoostModel boost;
  for (size_t i = 0; i < stumps; ++i) {
    size_t voxel = rng() % set.voxels.size();
    std::vector<uint32_t> points = PointsInVoxel(pre, set.voxels[voxel]);
    for (int tries = 0; tries < 20 && points.size() < 4 && rng() % 8 != 0; ++tries) {
      voxel = rng() % set.voxels.size();
      points = PointsInVoxel(pre, set.voxels[voxel]);
    }
    if (i > 0 && rng() % 3 == 0) voxel = boost.stumps[rng() % i].column / kFeatureCount;
    const int feature = static_cast<int>(i % kFeatureCount);
    const double value = ComputeFeaturesOfPoints(pre, PointsInVoxel(pre, set.voxels[voxel]), n,
                                                 set.voxels[voxel])[static_cast<size_t>(feature)];
    double threshold = std::isnan(value) ? u(rng) : static_cast<double>(static_cast<float>(value));
    if (rng() % 3 == 0) threshold = std::nextafter(threshold, -1e300);
    boost.stumps.push_back({static_cast<uint32_t>(FeatureColumn(voxel, feature)), threshold, u(rng),
                            u(rng), u(rng), 0.5 + u(rng) * u(rng)});
  }
  return MakeAttributeModel(boost, set, "random_label", "all", {.scale = scale});
}

TEST(Classifier, ScoreEqualsTheReferenceComputation) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    CloudSpec spec;
    spec.colour = seed % 3 != 0;
    spec.holes = seed % 2 == 0;
    spec.height = 1.2 + 0.05 * seed;
    const PointCloud cloud = RandomCloud(rng, spec);
    for (const bool scale : {true, false}) {
      const AttributeModel model = RandomModel(rng, cloud, scale, 90);
      Classifier classifier(model);
      const Classification c = classifier.Classify(cloud);
      const double reference = ReferenceScore(model, cloud);
      EXPECT_EQ(c.score, reference) << "seed " << seed << " scale " << scale;
      EXPECT_EQ(c.label, reference > 0 ? 1 : 0);
      // Other clouds through the same classifier, then this one again: nothing is left over.
      std::mt19937 other(seed + 100);
      for (int k = 0; k < 3; ++k) {
        const PointCloud next = RandomCloud(other, spec);
        EXPECT_EQ(classifier.Classify(next).score, ReferenceScore(model, next));
      }
      EXPECT_EQ(classifier.Classify(cloud).score, reference);
    }
  }
}

TEST(Classifier, PointsOnFacesGoWhereTheReferencePutsThem) {
  std::mt19937 rng(42);
  CloudSpec spec;
  spec.on_faces = 0.9;
  spec.points = 6000;
  const PointCloud cloud = RandomCloud(rng, spec);
  const AttributeModel model = RandomModel(rng, cloud, false, 300);
  EXPECT_EQ(Classifier(model).Classify(cloud).score, ReferenceScore(model, cloud));
}

// Points with one non-finite coordinate and a high z must not set the scaling's top, and must be
// cropped; some sit at the end of the cloud, where the classifier handles points one by one.
TEST(Classifier, PartlyNonFinitePointsAreIgnoredLikeTheReference) {
  std::mt19937 rng(13);
  for (const size_t extra : {size_t{0}, size_t{1}, size_t{2}, size_t{3}, size_t{5}}) {
    PointCloud cloud = RandomCloud(rng, {});
    const float inf = std::numeric_limits<float>::infinity();
    const std::array<std::array<float, 3>, 5> odd = {{{kNan, 0.0f, 2.5f},
                                                      {0.0f, inf, 2.6f},
                                                      {-inf, 0.1f, 1.9f},
                                                      {0.0f, 0.0f, inf},
                                                      {0.0f, 0.0f, -inf}}};
    for (size_t k = 0; k < odd.size(); ++k) {
      const size_t at = 3 * (rng() % cloud.size());
      std::copy(odd[k].begin(), odd[k].end(), cloud.xyz.begin() + static_cast<long>(at));
    }
    for (size_t k = 0; k < extra; ++k) {
      cloud.xyz.insert(cloud.xyz.end(), odd[k].begin(), odd[k].end());
      cloud.rgb.insert(cloud.rgb.end(), {10, 20, 30});
    }
    const AttributeModel model = RandomModel(rng, cloud, true, 60);
    EXPECT_EQ(Classifier(model).Classify(cloud).score, ReferenceScore(model, cloud)) << extra;
  }
}

TEST(Classifier, EmptyCloudTakesEveryMissingOutput) {
  std::mt19937 rng(3);
  const AttributeModel model = RandomModel(rng, RandomCloud(rng, {}), true, 60);
  double expected = 0;
  for (const ModelStump& s : model.stumps) expected += s.weight * s.missing;
  Classifier classifier(model);
  EXPECT_EQ(classifier.Classify(PointCloud{}).score, expected);
  PointCloud holes;
  holes.xyz.assign(300, kNan);
  EXPECT_EQ(classifier.Classify(holes).score, expected);
}

TEST(Classifier, ColourFeaturesAreMissingWithoutColour) {
  std::mt19937 rng(5);
  PointCloud cloud = RandomCloud(rng, {});
  AttributeModel model = RandomModel(rng, cloud, true, 60);
  cloud.rgb.clear();
  double colour_missing = 0;
  for (ModelStump& s : model.stumps) {
    if (s.feature >= 12) colour_missing += s.weight * s.missing;
    if (s.feature < 12) s.weight = 0;  // only the colour stumps count
  }
  EXPECT_EQ(Classifier(model).Classify(cloud).score, colour_missing);
}

TEST(Classifier, ZScalingIsSwitchable) {
  // A person 0.9 m tall: only the z scaling brings points into a voxel at 1.5-1.8 m.
  std::mt19937 rng(9);
  CloudSpec spec;
  spec.height = 0.9;
  spec.outside = 0;
  const PointCloud cloud = RandomCloud(rng, spec);
  const TessellationSet& set = DefaultSet();
  const PointCloud scaled = CropToBox(ScaleToHeight(cloud), set.options);
  size_t high = 0;
  while (!(set.voxels[high].z0 >= 1.4 && PointsInVoxel(scaled, set.voxels[high]).size() > 10)) {
    ++high;
  }
  BoostModel boost;
  boost.stumps = {{static_cast<uint32_t>(FeatureColumn(high, 0)), 10, 1, 2, 4, 1}};
  for (const bool scale : {true, false}) {
    const AttributeModel model = MakeAttributeModel(boost, set, "a", "all", {.scale = scale});
    const double score = Classifier(model).Classify(cloud).score;
    EXPECT_EQ(score, ReferenceScore(model, cloud));
    EXPECT_EQ(score, scale ? 2.0 : 4.0);  // many points (right) against none (missing)
  }
}

TEST(Classifier, HonoursTheModelsMinimumPointCount) {
  PointCloud cloud;
  for (int i = 0; i < 6; ++i) {
    for (const float q :
         {0.01f * static_cast<float>(i), 0.0f, 1.0f + 0.01f * static_cast<float>(i)})
      cloud.xyz.push_back(q);
  }
  const TessellationSet& set = DefaultSet();
  size_t voxel = 0;
  while (PointsInVoxel(cloud, set.voxels[voxel]).size() != 6) ++voxel;
  BoostModel boost;
  boost.stumps = {{static_cast<uint32_t>(FeatureColumn(voxel, 0)), 100, 1, 2, 4, 1}};
  AttributeModel model = MakeAttributeModel(boost, set, "a", "all", {.scale = false});
  EXPECT_EQ(Classifier(model).Classify(cloud).score, 1.0);
  model.min_points = 7;
  EXPECT_EQ(Classifier(model).Classify(cloud).score, 4.0);
}

TEST(Classifier, RefusesCloudsWithTooFewColours) {
  std::mt19937 rng(1);
  PointCloud cloud = RandomCloud(rng, {});
  Classifier classifier(RandomModel(rng, cloud, true, 5));
  cloud.rgb.resize(cloud.rgb.size() - 3);
  EXPECT_THROW(classifier.Classify(cloud), std::invalid_argument);
}

// 3 million points: more than the lists' 64-bit sums take for the default B (2.6 million).
TEST(Classifier, RefusesACloudTooLargeForItsSums) {
  std::mt19937 rng(2);
  Classifier classifier(RandomModel(rng, RandomCloud(rng, {}), true, 5));
  PointCloud huge;
  huge.xyz.assign(3 * size_t{3'000'000}, 0.5f);
  EXPECT_THROW(classifier.Classify(huge), std::invalid_argument);
}

TEST(Classifier, RefusesAModelWithBadIndices) {
  std::mt19937 rng(1);
  AttributeModel model = RandomModel(rng, RandomCloud(rng, {}), true, 5);
  model.stumps[2].voxel = static_cast<int>(model.voxels.size());
  EXPECT_THROW(Classifier{model}, std::invalid_argument);
  model.stumps[2].voxel = 0;
  model.stumps[2].feature = 30;
  EXPECT_THROW(Classifier{model}, std::invalid_argument);
}

TEST(Classifier, IsMovable) {
  std::mt19937 rng(11);
  const PointCloud cloud = RandomCloud(rng, {});
  const AttributeModel model = RandomModel(rng, cloud, true, 20);
  Classifier a(model);
  Classifier b = std::move(a);
  EXPECT_EQ(b.Classify(cloud).score, ReferenceScore(model, cloud));
  EXPECT_EQ(b.model().stumps.size(), 20u);
}

// Every wanted feature of a sample of the default voxels against ComputeFeaturesOfPoints, bit
// for bit: all 30 of some voxels, one of others, so that every feature is asked for alone too
// (then only its own sums are made).
TEST(ModelFeatures, EqualComputeFeaturesOfPointsBitForBit) {
  const TessellationSet& set = DefaultSet();
  std::mt19937 rng(21);
  for (int round = 0; round < 4; ++round) {
    CloudSpec spec;
    spec.colour = round != 3;
    spec.holes = round == 2;
    const PointCloud cloud = CropToBox(ScaleToHeight(RandomCloud(rng, spec)), set.options);
    const int64_t n = CountFinitePoints(cloud);
    std::vector<VoxelBounds> voxels;
    std::vector<FeatureMask> masks;
    for (size_t v = static_cast<size_t>(round); v < set.voxels.size(); v += 23) {
      voxels.push_back(set.voxels[v]);
      const int feature = static_cast<int>(voxels.size() % (kFeatureCount + 1)) - 1;
      masks.push_back(feature < 0 ? kAllFeatures : FeatureBit(feature));
    }
    ModelFeatures features(set.options, voxels, masks, kMinVoxelPoints);
    std::vector<double> values(voxels.size() * kFeatureCount);
    const ScaledCloudView view{cloud.xyz.data(), cloud.HasColour() ? cloud.rgb.data() : nullptr,
                               1.0};
    features.Compute(view, static_cast<uint32_t>(cloud.size()), values);
    int checked = 0;
    for (size_t v = 0; v < voxels.size(); ++v) {
      const std::vector<uint32_t> points = PointsInVoxel(cloud, voxels[v]);
      const FeatureVector expected = ComputeFeaturesOfPoints(cloud, points, n, voxels[v]);
      checked += points.size() >= 4;
      for (int k = 0; k < kFeatureCount; ++k) {
        if (!(masks[v] & FeatureBit(k))) continue;
        const double got = values[v * kFeatureCount + static_cast<size_t>(k)];
        EXPECT_TRUE(SameBits(got, expected[static_cast<size_t>(k)]))
            << "voxel " << v << " f" << k + 1 << ": " << got << " vs "
            << expected[static_cast<size_t>(k)];
      }
    }
    EXPECT_GT(checked, 100);
  }
}

// The vector code's H and S codes against the scalar definition, on every 24-bit colour.
TEST(ColourCodes, VectorCodesEqualTheScalarOnesForEveryColour) {
  std::vector<int32_t> rgb(256 * 256), h(256 * 256), s(256 * 256);
  for (int red = 0; red < 256; ++red) {
    for (int k = 0; k < 256 * 256; ++k) rgb[static_cast<size_t>(k)] = red | k << 8;
    // An odd count, so that the last vector is partly filled.
    const size_t count = red % 2 == 0 ? rgb.size() : rgb.size() - 3;
    EncodeHueSaturation(rgb.data(), count, h.data(), s.data());
    for (size_t k = 0; k < count; ++k) {
      const int g = static_cast<int>(k % 256), b = static_cast<int>(k / 256);
      ASSERT_EQ(h[k], detail::HueCode(red, g, b)) << red << " " << g << " " << b;
      ASSERT_EQ(s[k], detail::SaturationCode(red, g, b)) << red << " " << g << " " << b;
    }
  }
}

TEST(PointBinner, ScalesZOnTheFlyAsScaleToHeightDoesAndPutsPointsOnTheGrid) {
  std::mt19937 rng(8);
  CloudSpec spec;
  spec.outside = 0;
  spec.height = 1.3;
  const PointCloud raw = RandomCloud(rng, spec);
  const PointCloud scaled = ScaleToHeight(raw);
  float top = 0;
  for (size_t i = 0; i < raw.size(); ++i) top = std::max(top, raw.xyz[3 * i + 2]);
  const ScaledCloudView view{raw.xyz.data(), nullptr, 1.8 / static_cast<double>(top)};
  PointBinner binner(DefaultSet().options, {DefaultSet().voxels[0]});
  binner.Bin(view, static_cast<uint32_t>(raw.size() - 2));  // a scalar tail too
  for (uint32_t i = 0; i + 2 < raw.size(); ++i) {
    ASSERT_EQ(view.ScaledZ(raw.xyz[3 * i + 2]), scaled.xyz[3 * i + 2]);
    for (size_t a = 0; a < 3; ++a) {
      ASSERT_EQ(binner.grid()[a][i],
                detail::GridCoordinate(static_cast<double>(scaled.xyz[3 * i + a])))
          << i;
    }
  }
}

// Voxels with faces on the 12.5 mm lattice of the default tessellations, a double ulp either side
// of it or on a float, closed or not, inside, protruding from or outside B.
std::vector<VoxelBounds> AwkwardVoxels(std::mt19937& rng, size_t count) {
  std::uniform_int_distribution<int> step(-36, 160);
  auto face = [&](double scale) {
    double v = step(rng) * 0.0125 * scale;
    switch (rng() % 4) {
      case 0:
        return std::nextafter(v, 10.0);
      case 1:
        return std::nextafter(v, -10.0);
      case 2:
        return static_cast<double>(static_cast<float>(v));
      default:
        return v;
    }
  };
  std::vector<VoxelBounds> voxels;
  while (voxels.size() < count) {
    VoxelBounds b{.x0 = face(0.25), .y0 = face(0.25), .z0 = face(1), .x1 = 0, .y1 = 0, .z1 = 0};
    b.x1 = b.x0 + static_cast<double>(1 + rng() % 20) * 0.0125 * (rng() % 5 == 0 ? 1e-6 : 1);
    b.y1 = std::max(face(0.25), std::nextafter(b.y0, 10.0));
    b.z1 = b.z0 + static_cast<double>(1 + rng() % 40) * 0.0125;
    b.closed_x1 = rng() % 2;
    b.closed_y1 = rng() % 2;
    b.closed_z1 = rng() % 2;
    voxels.push_back(b);
  }
  return voxels;
}

// Points of the closed B, many on the lattice, on a voxel face or a float next to one.
std::vector<std::array<float, 3>> AwkwardPoints(std::mt19937& rng,
                                                const std::vector<VoxelBounds>& voxels,
                                                size_t count) {
  std::uniform_real_distribution<double> u(0, 1);
  const float lo[3] = {-0.3f, -0.3f, 0.0f}, hi[3] = {0.3f, 0.3f, 1.8f};
  const double range[3] = {0.6, 0.6, 1.8};
  std::vector<std::array<float, 3>> points;
  for (size_t k = 0; k < count; ++k) {
    std::array<float, 3> p;
    const VoxelBounds& b = voxels[rng() % voxels.size()];
    const double faces[3][2] = {{b.x0, b.x1}, {b.y0, b.y1}, {b.z0, b.z1}};
    for (size_t a = 0; a < 3; ++a) {
      double q = static_cast<double>(lo[a]) + range[a] * u(rng);
      if (u(rng) < 0.3) q = std::round(q / 0.0125) * 0.0125;
      if (u(rng) < 0.3) q = faces[a][rng() % 2];
      float f = static_cast<float>(q);
      if (rng() % 3 == 0) f = std::nextafter(f, rng() % 2 ? 10.0f : -10.0f);
      p[a] = std::clamp(f, lo[a], hi[a]);
    }
    points.push_back(p);
  }
  return points;
}

void ExpectLookupIsExact(const std::vector<VoxelBounds>& voxels,
                         const std::vector<std::array<float, 3>>& points) {
  const VoxelLookup lookup(DefaultSet().options, voxels);
  for (const auto& [x, y, z] : points) {
    const std::span<const uint32_t> set = lookup.Voxels(lookup.SetOf(x, y, z));
    const std::vector<uint32_t> found(set.begin(), set.end());
    std::vector<uint32_t> expected;
    for (uint32_t v = 0; v < voxels.size(); ++v) {
      if (voxels[v].Contains(static_cast<double>(x), static_cast<double>(y),
                             static_cast<double>(z)))
        expected.push_back(v);
    }
    ASSERT_EQ(found, expected) << "point " << x << " " << y << " " << z;
  }
}

#if defined(__SSE2__)
TEST(VoxelLookup, FourAtOnceGiveWhatOneAtATimeGives) {
  std::mt19937 rng(12);
  const std::vector<VoxelBounds> voxels = AwkwardVoxels(rng, 100);
  const std::vector<std::array<float, 3>> p = AwkwardPoints(rng, voxels, 40000);
  const VoxelLookup lookup(DefaultSet().options, voxels);
  const VoxelLookup::Lanes lanes = lookup.MakeLanes();
  for (size_t k = 0; k + 4 <= p.size(); k += 4) {
    // A random half of the lanes is dropped: they must get list 0.
    const bool keep[4] = {rng() % 2 == 0, rng() % 2 == 0, rng() % 2 == 0, rng() % 2 == 0};
    const __m128 mask = _mm_castsi128_ps(_mm_setr_epi32(-keep[0], -keep[1], -keep[2], -keep[3]));
    uint32_t sets[4];
    lookup.SetsOf(lanes, _mm_setr_ps(p[k][0], p[k + 1][0], p[k + 2][0], p[k + 3][0]),
                  _mm_setr_ps(p[k][1], p[k + 1][1], p[k + 2][1], p[k + 3][1]),
                  _mm_setr_ps(p[k][2], p[k + 1][2], p[k + 2][2], p[k + 3][2]), mask, sets);
    for (size_t j = 0; j < 4; ++j) {
      ASSERT_EQ(sets[j], keep[j] ? lookup.SetOf(p[k + j][0], p[k + j][1], p[k + j][2]) : 0u);
    }
  }
}
#endif

TEST(VoxelLookup, FindsExactlyTheTessellationVoxelsThatContainAPoint) {
  const TessellationSet& set = DefaultSet();
  std::mt19937 rng(4);
  for (const size_t count : {size_t{1}, size_t{60}, size_t{400}}) {
    std::vector<VoxelBounds> voxels;
    for (size_t i = 0; i < count; ++i) voxels.push_back(set.voxels[rng() % set.voxels.size()]);
    ExpectLookupIsExact(voxels, AwkwardPoints(rng, voxels, 20000));
  }
}

TEST(VoxelLookup, FindsExactlyAwkwardVoxelsThatContainAPoint) {
  std::mt19937 rng(6);
  for (const size_t count : {size_t{3}, size_t{50}, size_t{300}}) {
    const std::vector<VoxelBounds> voxels = AwkwardVoxels(rng, count);
    ExpectLookupIsExact(voxels, AwkwardPoints(rng, voxels, 20000));
  }
}

}  // namespace
}  // namespace tessera
