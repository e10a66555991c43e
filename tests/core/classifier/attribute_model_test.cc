#include "core/classifier/attribute_model.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>

#include "tests/core/classifier/classifier_test_support.h"

namespace tessera {
namespace {

using Json = nlohmann::ordered_json;

// A small valid model: 7 voxels of the default set, one stump on each.
AttributeModel SmallModel() {
  BoostModel boost;
  boost.kind = BoostKind::kDiscrete;
  const size_t voxels[] = {10, 200, 3000, 4000, 5000, 6000, 12000};
  for (size_t i = 0; i < 7; ++i) {
    const auto column = static_cast<uint32_t>(FeatureColumn(voxels[i], static_cast<int>(i * 4)));
    boost.stumps.push_back({column, 0.25 * static_cast<double>(i), -1, 1, 0.5, 0.75});
  }
  AttributeModel m = MakeAttributeModel(boost, DefaultSet(), "long_hair", "all", {});
  m.provenance_json = R"({"dataset":"srl.h5","counts":{"train":120,"test":30},"tool":"0.1.0"})";
  return m;
}

std::string ErrorOf(const std::string& text) {
  try {
    ModelFromJson(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string Damaged(const std::function<void(Json&)>& damage) {
  Json j = Json::parse(ModelToJson(SmallModel()));
  damage(j);
  return ErrorOf(j.dump());
}

void ExpectSameModel(const AttributeModel& a, const AttributeModel& b) {
  EXPECT_EQ(a.attribute, b.attribute);
  EXPECT_EQ(a.feature_set, b.feature_set);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.preprocessing.scale, b.preprocessing.scale);
  EXPECT_TRUE(SameBits(a.preprocessing.scale_height, b.preprocessing.scale_height));
  EXPECT_TRUE(SameBits(a.box.box_width, b.box.box_width));
  EXPECT_TRUE(SameBits(a.box.box_depth, b.box.box_depth));
  EXPECT_TRUE(SameBits(a.box.box_height, b.box.box_height));
  EXPECT_TRUE(SameBits(a.box.theta, b.box.theta));
  EXPECT_EQ(a.min_points, b.min_points);
  ASSERT_EQ(a.voxels.size(), b.voxels.size());
  for (size_t i = 0; i < a.voxels.size(); ++i) {
    const VoxelBounds &p = a.voxels[i].bounds, &q = b.voxels[i].bounds;
    for (const auto& [x, y] : {std::pair{p.x0, q.x0},
                               {p.y0, q.y0},
                               {p.z0, q.z0},
                               {p.x1, q.x1},
                               {p.y1, q.y1},
                               {p.z1, q.z1}}) {
      EXPECT_TRUE(SameBits(x, y)) << "voxel " << i << ": " << x << " vs " << y;
    }
    EXPECT_EQ(p.closed_x1, q.closed_x1);
    EXPECT_EQ(p.closed_y1, q.closed_y1);
    EXPECT_EQ(p.closed_z1, q.closed_z1);
    EXPECT_EQ(a.voxels[i].tessellation, b.voxels[i].tessellation);
    EXPECT_EQ(a.voxels[i].set_index, b.voxels[i].set_index);
  }
  ASSERT_EQ(a.stumps.size(), b.stumps.size());
  for (size_t i = 0; i < a.stumps.size(); ++i) {
    const ModelStump &s = a.stumps[i], &t = b.stumps[i];
    EXPECT_EQ(s.voxel, t.voxel);
    EXPECT_EQ(s.feature, t.feature);
    for (const auto& [x, y] : {std::pair{s.threshold, t.threshold},
                               {s.left, t.left},
                               {s.right, t.right},
                               {s.missing, t.missing},
                               {s.weight, t.weight}}) {
      EXPECT_TRUE(SameBits(x, y)) << "stump " << i << ": " << x << " vs " << y;
    }
  }
}

TEST(AttributeModel, MakeKeepsOnlyUsedVoxelsInOrderOfFirstUse) {
  const TessellationSet& set = DefaultSet();
  BoostModel boost;
  boost.stumps = {{static_cast<uint32_t>(FeatureColumn(500, 3)), 1, 2, 3, 4, 1},
                  {static_cast<uint32_t>(FeatureColumn(20, 0)), 1, 2, 3, 4, 1},
                  {static_cast<uint32_t>(FeatureColumn(500, 29)), 1, 2, 3, 4, 1},
                  {static_cast<uint32_t>(FeatureColumn(set.voxels.size() - 1, 12)), 5, 6, 7, 8, 9}};
  const PreprocessOptions pre{.scale = false, .scale_height = 1.7};
  const AttributeModel m = MakeAttributeModel(boost, set, "gender", "rgb", pre);
  EXPECT_EQ(m.attribute, "gender");
  EXPECT_EQ(m.feature_set, "rgb");
  EXPECT_FALSE(m.preprocessing.scale);
  EXPECT_EQ(m.preprocessing.scale_height, 1.7);
  EXPECT_EQ(m.box.box_height, set.options.box_height);
  ASSERT_EQ(m.voxels.size(), 3u);
  EXPECT_EQ(m.voxels[0].set_index, 500);
  EXPECT_EQ(m.voxels[1].set_index, 20);
  EXPECT_EQ(m.voxels[2].set_index, static_cast<int64_t>(set.voxels.size() - 1));
  for (const ModelVoxel& v : m.voxels) {
    const Voxel& w = set.voxels[static_cast<size_t>(v.set_index)];
    EXPECT_EQ(v.tessellation, w.tessellation);
    EXPECT_EQ(v.bounds.x0, w.x0);
    EXPECT_EQ(v.bounds.z1, w.z1);
    EXPECT_EQ(v.bounds.closed_z1, w.closed_z1);
  }
  ASSERT_EQ(m.stumps.size(), 4u);
  EXPECT_EQ(m.stumps[0].voxel, 0);
  EXPECT_EQ(m.stumps[0].feature, 3);
  EXPECT_EQ(m.stumps[1].voxel, 1);
  EXPECT_EQ(m.stumps[1].feature, 0);
  EXPECT_EQ(m.stumps[2].voxel, 0);
  EXPECT_EQ(m.stumps[2].feature, 29);
  EXPECT_EQ(m.stumps[3].voxel, 2);
  EXPECT_EQ(m.stumps[3].feature, 12);
  EXPECT_EQ(m.stumps[3].threshold, 5);
  EXPECT_EQ(m.stumps[3].missing, 8);
  EXPECT_EQ(m.stumps[3].weight, 9);
}

TEST(AttributeModel, MakeRefusesAColumnBeyondTheSet) {
  BoostModel boost;
  boost.stumps = {{static_cast<uint32_t>(FeatureColumnCount(DefaultSet())), 0, 0, 0, 0, 1}};
  EXPECT_THROW(MakeAttributeModel(boost, DefaultSet(), "a", "all", {}), std::invalid_argument);
}

TEST(AttributeModel, JsonRoundTripIsExact) {
  std::mt19937_64 rng(7);
  AttributeModel m = SmallModel();
  m.kind = BoostKind::kReal;
  m.preprocessing = {.scale = false, .scale_height = 1.7500000000000002};
  m.box.theta = 0.05;
  m.min_points = 9;
  const double special[] = {0.1,
                            1.0 / 3,
                            -0.0,
                            5e-324,
                            2.2250738585072014e-308,
                            1e300,
                            -1e-300,
                            1e17,
                            123456789012345678.0,
                            0.30000000000000004};
  std::uniform_int_distribution<uint64_t> bits;
  for (size_t i = 0; i < m.stumps.size(); ++i) {
    ModelStump& s = m.stumps[i];
    s.threshold = special[i];
    double random;
    do {
      random = std::bit_cast<double>(bits(rng));
    } while (!std::isfinite(random));
    s.left = random;
    s.right = -std::ldexp(static_cast<double>(bits(rng) >> 11), -60);
    s.missing = special[(i + 5) % 10];
  }
  m.voxels[2].bounds.closed_x1 = true;
  const std::string text = ModelToJson(m);
  const AttributeModel back = ModelFromJson(text);
  ExpectSameModel(m, back);
  EXPECT_EQ(Json::parse(back.provenance_json), Json::parse(m.provenance_json));
  EXPECT_EQ(ModelToJson(back), text);  // a second trip changes no byte
}

TEST(AttributeModel, FileHasTheDocumentedShape) {
  const Json j = Json::parse(ModelToJson(SmallModel()));
  EXPECT_EQ(j["format"], "tessera-attribute-model");
  EXPECT_EQ(j["schema_version"], 1);
  EXPECT_EQ(j["boost"], "discrete");
  EXPECT_EQ(j["preprocessing"]["box"]["width"], 0.6);
  EXPECT_EQ(j["preprocessing"]["min_points"], 4);
  EXPECT_EQ(j["voxels"].size(), 7u);
  EXPECT_EQ(j["voxels"][0]["bounds"].size(), 6u);
  EXPECT_EQ(j["voxels"][0]["set_index"], 10);
  EXPECT_EQ(j["stumps"][1]["feature"], 4);
  EXPECT_EQ(j["provenance"]["counts"]["train"], 120);
}

TEST(AttributeModel, WriterRefusesWhatJsonCannotHold) {
  AttributeModel m = SmallModel();
  m.stumps[0].threshold = std::numeric_limits<double>::quiet_NaN();
  try {
    ModelToJson(m);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ModelToJson: stumps[0].threshold is not finite");
  }
  m = SmallModel();
  m.provenance_json = "[1, 2]";
  EXPECT_THROW(ModelToJson(m), std::invalid_argument);
}

TEST(AttributeModel, RefusesWhatIsNotAModelFile) {
  const std::string text = ModelToJson(SmallModel());
  EXPECT_TRUE(ErrorOf(text.substr(0, text.size() / 2)).starts_with("not JSON: parse error at line"))
      << ErrorOf(text.substr(0, text.size() / 2));
  EXPECT_TRUE(ErrorOf("").starts_with("not JSON: ")) << ErrorOf("");
  EXPECT_EQ(ErrorOf("[1, 2]"), "model: expected a JSON object");
  EXPECT_EQ(ErrorOf(R"({"format": "tessera-recording"})"),
            "format: expected tessera-attribute-model");
  EXPECT_EQ(ErrorOf("{}"), "format: expected tessera-attribute-model");
  EXPECT_EQ(Damaged([](Json& j) { j["schema_version"] = 3; }),
            "schema_version 3 is not supported (this Tessera reads 1 and 2)");
  // Version 2 is the SRL reference's semantics (docs/model_file.md), with its own fields.
  EXPECT_EQ(Damaged([](Json& j) { j["schema_version"] = 2; }), "model: missing field semantics");
  EXPECT_EQ(Damaged([](Json& j) { j["schema_version"] = "1"; }),
            "schema_version: expected an integer");
  EXPECT_EQ(Damaged([](Json& j) { j.erase("schema_version"); }),
            "model: missing field schema_version");
}

TEST(AttributeModel, RefusesMissingAndUnknownFields) {
  EXPECT_EQ(Damaged([](Json& j) { j.erase("preprocessing"); }),
            "model: missing field preprocessing");
  EXPECT_EQ(Damaged([](Json& j) { j.erase("provenance"); }), "model: missing field provenance");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][0].erase("weight"); }),
            "stumps[0]: missing field weight");
  EXPECT_EQ(Damaged([](Json& j) { j["preprocessing"]["box"].erase("height"); }),
            "preprocessing.box: missing field height");
  EXPECT_EQ(Damaged([](Json& j) { j["voxels"][4].erase("closed"); }),
            "voxels[4]: missing field closed");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][2]["tresh"] = 1; }),
            "stumps[2]: unknown field tresh");
  EXPECT_EQ(Damaged([](Json& j) { j["comment"] = "x"; }), "model: unknown field comment");
}

TEST(AttributeModel, RefusesBadStumps) {
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][3]["voxel"] = 12; }),
            "stumps[3].voxel: 12 is out of range (7 voxels)");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][0]["voxel"] = -1; }),
            "stumps[0].voxel: -1 is out of range (7 voxels)");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][0]["voxel"] = 18446744073709551615u; }),
            "stumps[0].voxel: 18446744073709551615 is out of range (7 voxels)");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][0]["voxel"] = 1.0; }),
            "stumps[0].voxel: expected an integer");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][1]["feature"] = 30; }),
            "stumps[1].feature: 30 is out of range 0..29");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][1]["feature"] = -1; }),
            "stumps[1].feature: -1 is out of range 0..29");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][2]["threshold"] = nullptr; }),
            "stumps[2].threshold: expected a number");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"][2]["left"] = "1"; }),
            "stumps[2].left: expected a number");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"] = Json::array(); }),
            "stumps: a model needs at least one stump");
  EXPECT_EQ(Damaged([](Json& j) { j["stumps"] = Json::object(); }), "stumps: expected an array");
}

TEST(AttributeModel, RefusesNonFiniteNumbers) {
  std::string text = ModelToJson(SmallModel());
  const std::string key = "\"threshold\":";
  const size_t at = text.find(key, text.find(key) + 1) + key.size();  // stumps[1]
  const size_t end = text.find(',', at);
  EXPECT_TRUE(ErrorOf(text.substr(0, at) + "NaN" + text.substr(end)).starts_with("not JSON: "));
  EXPECT_EQ(ErrorOf(text.substr(0, at) + "1e999" + text.substr(end)),
            "not JSON: number overflow parsing '1e999'");
  EXPECT_EQ(ErrorOf(text.substr(0, at) + "-1e400" + text.substr(end)),
            "not JSON: number overflow parsing '-1e400'");
}

TEST(AttributeModel, RefusesBadVoxels) {
  EXPECT_EQ(Damaged([](Json& j) { j["voxels"][1]["bounds"][4] = j["voxels"][1]["bounds"][1]; }),
            "voxels[1].bounds: the upper y bound is not above the lower");
  EXPECT_EQ(Damaged([](Json& j) { j["voxels"][1]["bounds"].erase(5); }),
            "voxels[1].bounds: expected 6 numbers");
  EXPECT_EQ(Damaged([](Json& j) { j["voxels"][1]["closed"][2] = 1; }),
            "voxels[1].closed: expected true or false");
  EXPECT_EQ(Damaged([](Json& j) { j["voxels"][0]["tessellation"] = -3; }),
            "voxels[0].tessellation: -3 is out of range 0..2147483647");
  EXPECT_EQ(Damaged([](Json& j) { j["voxels"] = "none"; }), "voxels: expected an array");
}

TEST(AttributeModel, RefusesBadPreprocessing) {
  EXPECT_EQ(Damaged([](Json& j) { j["preprocessing"]["box"]["width"] = 0; }),
            "preprocessing.box: width must be greater than 0 and at most 3 m, got 0");
  EXPECT_TRUE(Damaged([](Json& j) {
                j["preprocessing"]["theta"] = 0.1000001;
              }).starts_with("preprocessing.theta: theta must be a whole number of micrometres"));
  EXPECT_EQ(Damaged([](Json& j) { j["preprocessing"]["theta"] = 2; }),
            "preprocessing.theta: theta must be greater than 0 and at most 1 m, got 2");
  EXPECT_EQ(Damaged([](Json& j) { j["preprocessing"]["scale_height"] = -1; }),
            "preprocessing.scale_height: must be positive");
  EXPECT_EQ(Damaged([](Json& j) { j["preprocessing"]["scale"] = "yes"; }),
            "preprocessing.scale: expected true or false");
  EXPECT_EQ(Damaged([](Json& j) { j["preprocessing"]["min_points"] = 3; }),
            "preprocessing.min_points: 3 is out of range 4..2147483647");
  EXPECT_EQ(Damaged([](Json& j) { j["boost"] = "gentle"; }),
            "boost: expected real or discrete, not gentle");
  EXPECT_EQ(Damaged([](Json& j) { j["attribute"] = ""; }), "attribute: empty");
  EXPECT_EQ(Damaged([](Json& j) { j["provenance"] = Json::array(); }),
            "provenance: expected an object");
}

TEST(AttributeModel, AcceptsAVoxelNoStumpUses) {
  Json j = Json::parse(ModelToJson(SmallModel()));
  j["voxels"].push_back(j["voxels"][0]);
  const AttributeModel m = ModelFromJson(j.dump());
  EXPECT_EQ(m.voxels.size(), 8u);
}

}  // namespace
}  // namespace tessera
