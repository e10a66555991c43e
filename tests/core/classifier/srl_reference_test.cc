// The SRL reference semantics on hand-made models: the fast scorer against the direct definition,
// the quirks docs/srl_models.md lists, the label rule, and the model file round trip.
#include "core/classifier/srl_reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/classifier/attribute_model.h"
#include "core/classifier/classifier.h"

namespace tessera {
namespace {

// A standing person's worth of points: a column 0.4 m wide, 1.7 m tall, with colours.
PointCloud Column(uint32_t seed, size_t n = 4000) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> across(-0.2f, 0.2f), up(0.0f, 1.7f);
  std::uniform_int_distribution<int> byte(0, 255);
  PointCloud c;
  for (size_t i = 0; i < n; ++i) {
    const float z = up(random);
    c.xyz.insert(c.xyz.end(), {across(random) * 0.6f, across(random), z});
    c.rgb.insert(c.rgb.end(),
                 {static_cast<uint8_t>(byte(random)), static_cast<uint8_t>(byte(random)),
                  static_cast<uint8_t>(byte(random))});
  }
  c.width = static_cast<int>(n);
  c.height = 1;
  return c;
}

// A box on a 0.05 m lattice in x and y, its floor on a lattice of `z_step`, in the draws' order
// of the models below.
SrlVolume RandomBox(std::mt19937& random, float z_step) {
  std::uniform_int_distribution<int> step(0, 6), height(0, 16);
  SrlVolume volume;
  volume.x0 = -0.3f + 0.05f * static_cast<float>(step(random));
  volume.y0 = -0.3f + 0.05f * static_cast<float>(step(random));
  volume.z0 = z_step * static_cast<float>(height(random));
  volume.x1 = volume.x0 + 0.1f + 0.05f * static_cast<float>(step(random));
  volume.y1 = volume.y0 + 0.1f + 0.05f * static_cast<float>(step(random));
  volume.z1 = volume.z0 + 0.2f + 0.1f * static_cast<float>(step(random));
  return volume;
}

// Volumes on a 0.1 m lattice and between it, every feature in some volume, trees with thresholds
// near the values the column gives.
SrlModel RandomModel(uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> feature(0, kSrlFeatureCount - 1);
  SrlModel m;
  m.scale_z_to = 1.8f;
  for (int v = 0; v < 40; ++v) {
    SrlVolume volume = RandomBox(random, 0.1f);
    volume.active = (1u << feature(random)) | (1u << (v % kSrlFeatureCount));
    m.volumes.push_back(volume);
  }
  const PointCloud c = Column(seed + 1000);
  const PointCloud pre = SrlPreprocess(m, c);
  std::bernoulli_distribution coin(0.5);
  for (uint32_t v = 0; v < m.volumes.size(); ++v) {
    const auto values = SrlVolumeFeatures(m, pre, v);
    for (int f = 0; f < kSrlFeatureCount; ++f) {
      if (!((m.volumes[v].active >> f) & 1u)) continue;
      const double x = values[static_cast<size_t>(f)];
      SrlTree t{v,
                f,
                std::isfinite(x) ? static_cast<float>(x) : 0.0f,
                -0.3 - 0.01 * f,
                0.2 + 0.01 * v,
                coin(random)};
      m.trees.push_back(t);
    }
  }
  return m;
}

TEST(SrlScorer, GivesTheDirectSumOnRandomModelsAndClouds) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const SrlModel m = RandomModel(seed);
    SrlScorer scorer(m);
    for (uint32_t c = 0; c < 5; ++c) {
      // Clouds near the one the thresholds came from, so many values fall close to them.
      const PointCloud cloud = Column(seed + 1000 + 7 * c, c == 0 ? 4000 : 3000 + 200 * c);
      const double direct = SrlReferenceSum(m, cloud);
      EXPECT_EQ(static_cast<float>(scorer.Sum(cloud)), static_cast<float>(direct))
          << "model " << seed << ", cloud " << c;
    }
  }
}

// Points on the 0.05 m lattice the random volumes' faces lie on, many of them repeated (ties in
// the medians), with grey and coloured points; no z scaling, so z stays on the faces.
PointCloud Lattice(uint32_t seed, size_t n) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> across(0, 12), up(0, 34), byte(0, 255);
  std::bernoulli_distribution grey(0.5);
  PointCloud c;
  for (size_t i = 0; i < n; ++i) {
    c.xyz.insert(c.xyz.end(), {-0.3f + 0.05f * static_cast<float>(across(random)),
                               -0.3f + 0.05f * static_cast<float>(across(random)),
                               0.05f * static_cast<float>(up(random))});
    const auto r = static_cast<uint8_t>(byte(random));
    if (grey(random)) {
      c.rgb.insert(c.rgb.end(), {r, r, r});
    } else {
      c.rgb.insert(c.rgb.end(),
                   {r, static_cast<uint8_t>(byte(random)), static_cast<uint8_t>(byte(random))});
    }
  }
  c.width = static_cast<int>(n);
  c.height = 1;
  return c;
}

// Volumes with faces on the lattice; each volume computes every feature, and each feature has a
// tree whose threshold is the value the cloud gives.
SrlModel LatticeModel(uint32_t seed, const PointCloud& cloud) {
  std::mt19937 random(seed);
  SrlModel m;
  for (int v = 0; v < 30; ++v) {
    SrlVolume volume = RandomBox(random, 0.05f);
    volume.active = (1u << kSrlFeatureCount) - 1;
    m.volumes.push_back(volume);
  }
  for (uint32_t v = 0; v < m.volumes.size(); ++v) {
    const auto values = SrlVolumeFeatures(m, cloud, v);
    for (int f = 0; f < kSrlFeatureCount; ++f) {
      const double x = values[static_cast<size_t>(f)];
      // Not the grey points' colour values, which are rounding noise about 0 in either way.
      const bool noise = f >= 13 && std::abs(x) < 1e-6;
      m.trees.push_back({v, f, std::isfinite(x) && !noise ? static_cast<float>(x) : 0.5f,
                         -0.3 - 0.01 * f, 0.2 + 0.01 * v, (v + static_cast<uint32_t>(f)) % 2 == 0});
    }
  }
  return m;
}

TEST(SrlScorer, GivesTheDirectSumForPointsOnTheFacesWithTiesAndGreyPoints) {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const PointCloud cloud = Lattice(seed, 6000);
    const SrlModel m = LatticeModel(seed, cloud);
    SrlScorer scorer(m);
    EXPECT_EQ(static_cast<float>(scorer.Sum(cloud)), static_cast<float>(SrlReferenceSum(m, cloud)))
        << "model " << seed;
    // Another cloud on the same lattice: the thresholds are no longer its values.
    const PointCloud other = Lattice(seed + 100, 5000);
    EXPECT_EQ(static_cast<float>(scorer.Sum(other)), static_cast<float>(SrlReferenceSum(m, other)))
        << "model " << seed << ", other cloud";
  }
}

TEST(SrlScorer, GreyPointsHaveFiniteColourDeviations) {
  PointCloud cloud = Lattice(5, 2000);
  for (size_t i = 0; i < cloud.size(); ++i)
    cloud.rgb[3 * i + 1] = cloud.rgb[3 * i + 2] = cloud.rgb[3 * i];
  SrlModel m;
  m.volumes.push_back({-1, -1, 0, 1, 1, 2, (1u << 17) | (1u << 18)});
  // A finite deviation goes left; a missing one would go right.
  m.trees.push_back({0, 17, 1e6f, -1.0, 2.0, false});
  m.trees.push_back({0, 18, 1e6f, -1.0, 2.0, false});
  EXPECT_EQ(SrlReferenceSum(m, cloud), -2.0);
  EXPECT_EQ(SrlScorer(m).Sum(cloud), -2.0);
}

SrlModel OneVolume(uint32_t active, int feature, double left, double right, bool missing_left) {
  SrlModel m;
  m.volumes.push_back({-1, -1, 0, 1, 1, 2, active});
  m.trees.push_back({0, feature, 0.0f, left, right, missing_left});
  return m;
}

TEST(SrlReference, KurtosisWithoutTheDeviationIsMissingAsInTheReference) {
  const PointCloud cloud = Column(3);
  // Only kurtosis (5): its deviation is never summed, so it divides by 0 and is missing; the
  // missing value follows the child with more training samples.
  const SrlModel alone = OneVolume(1u << 5, 5, -1.0, 2.0, true);
  EXPECT_EQ(SrlReferenceSum(alone, cloud), -1.0);
  EXPECT_EQ(SrlScorer(alone).Sum(cloud), -1.0);
  const SrlModel right = OneVolume(1u << 5, 5, -1.0, 2.0, false);
  EXPECT_EQ(SrlScorer(right).Sum(cloud), 2.0);
  // With the deviation (4) in the same volume kurtosis is finite and positive: right.
  const SrlModel both = OneVolume((1u << 4) | (1u << 5), 5, -1.0, 2.0, true);
  EXPECT_EQ(SrlReferenceSum(both, cloud), 2.0);
  EXPECT_EQ(SrlScorer(both).Sum(cloud), 2.0);
}

TEST(SrlReference, ColourMeansAreSumsAndDeviationsAreFromTheSum) {
  PointCloud cloud;
  for (int i = 0; i < 4; ++i) {
    cloud.xyz.insert(cloud.xyz.end(), {0.01f * static_cast<float>(i), 0.0f, 0.5f});
    cloud.rgb.insert(cloud.rgb.end(), {100, 100, 100});
  }
  SrlModel m;
  m.volumes.push_back({-1, -1, 0, 1, 1, 2, (1u << 13) | (1u << 16)});
  const auto f = SrlVolumeFeatures(m, cloud, 0);
  EXPECT_DOUBLE_EQ(f[13], 400.0);  // four points of Y' 100
  // sqrt(1/3 * 4 * (100 - 400)^2)
  EXPECT_DOUBLE_EQ(f[16], std::sqrt(1.0 / 3.0 * 4.0 * 300.0 * 300.0));
  EXPECT_TRUE(std::isnan(f[0]));  // not active
}

TEST(SrlReference, VolumesAreClosedOnEveryFaceAndScalingIsByTheHighestPoint) {
  PointCloud cloud;
  for (const float x : {0.0f, 0.1f, 0.1f, 0.2f, 0.3f})
    cloud.xyz.insert(cloud.xyz.end(), {x, 0.0f, 0.9f});
  SrlModel m;
  m.volumes.push_back({0.1f, -0.1f, 0.0f, 0.2f, 0.1f, 2.0f, 1u});  // x in [0.1, 0.2]: 3 points
  m.min_points = 4;
  EXPECT_TRUE(std::isnan(SrlVolumeFeatures(m, cloud, 0)[0]));
  m.volumes[0].x0 = 0.0f;  // now 4
  EXPECT_EQ(SrlVolumeFeatures(m, cloud, 0)[0], 4.0);
  m.scale_z_to = 1.8f;
  const PointCloud pre = SrlPreprocess(m, cloud);
  EXPECT_EQ(pre.xyz[2], static_cast<float>(1.8f / 0.9f) * 0.9f);
  EXPECT_EQ(pre.xyz[0], 0.0f);  // x and y stay: the reference does not centre
}

TEST(SrlReference, TheLabelIsTheFloatSumAtLeastZero) {
  EXPECT_EQ(SrlLabel(0.0), 1);
  EXPECT_EQ(SrlLabel(-1e-50), 1);  // rounds to -0 in float, which is >= 0
  EXPECT_EQ(SrlLabel(-1e-3), 0);
}

TEST(SrlReference, AModelFileRoundTripsAndTheClassifierGivesTheSameSum) {
  AttributeModel model;
  model.attribute = "gender";
  model.reference = RandomModel(9);
  const std::string text = ModelToJson(model);
  const AttributeModel back = ModelFromJson(text);
  ASSERT_TRUE(back.reference.has_value());
  EXPECT_EQ(ModelToJson(back), text);
  Classifier classifier(back);
  const PointCloud cloud = Column(77);
  const double sum = SrlReferenceSum(*model.reference, cloud);
  const Classification c = classifier.Classify(cloud);
  EXPECT_EQ(c.score, static_cast<double>(static_cast<float>(sum)));
  EXPECT_EQ(c.label, SrlLabel(sum));
}

TEST(SrlReference, AModelFileThatIsWrongIsRefusedNamingThePlace) {
  AttributeModel model;
  model.attribute = "gender";
  model.reference = RandomModel(4);
  std::string text = ModelToJson(model);
  const std::string damaged = text.substr(0, text.find("\"missing\":\"")) + "\"missing\":\"up\"}]}";
  EXPECT_THROW(ModelFromJson(damaged), std::invalid_argument);
  std::string feature = text;
  const size_t at = feature.find("\"feature\":", feature.find("\"trees\"")) + 10;
  feature.replace(at, feature.find(',', at) - at, "19");
  try {
    ModelFromJson(feature);
    ADD_FAILURE() << "accepted feature 19";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trees[0].feature"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tessera
