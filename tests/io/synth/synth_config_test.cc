#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/synth/population.h"
#include "core/util/error.h"
#include "io/synth/synth_config_json.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// sample_data/ and schemas/ of the checkout this test was built from.
fs::path SourceDir() { return testing::SourcePath(""); }

json LoadJson(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

class SynthConfigTest : public ::testing::Test {
 protected:
  // Writes `config` and reads it back; the InputError's message when it is refused ("" if not).
  std::string Refusal(const json& config) { return RefusalOfText(config.dump(2)); }
  std::string RefusalOfText(const std::string& text) {
    const fs::path path = dir_ / "config.json";
    testing::WriteFileBytes(path, text);
    try {
      ReadSynthConfig(path);
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), path.string());
      return e.what();
    }
    return "";
  }
  json Tiny() const { return LoadJson(SourceDir() / "sample_data" / "tiny.json"); }

  testing::TempDir dir_;
};

TEST_F(SynthConfigTest, EverySampleConfigLoads) {
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(SourceDir() / "sample_data")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const synth::SynthConfig config = ReadSynthConfig(entry.path());
    EXPECT_FALSE(config.dataset.empty());
    EXPECT_EQ(config.population.table.cells.size(), 18u);
    // The SRL data was recorded with a Kinect v2, the detector's home scenes with a v1.
    EXPECT_EQ(config.sensor.name,
              entry.path().filename() == "detect.json" ? "kinect_v1" : "kinect_v2");
    EXPECT_FALSE(synth::DrawPopulation(config.population, config.seed).empty());
    ++loaded;
  }
  EXPECT_EQ(loaded, 5);
}

TEST_F(SynthConfigTest, SrlConfigHasThePapersSize) {
  const auto c = ReadSynthConfig(SourceDir() / "sample_data" / "srl.json");
  EXPECT_EQ(c.population.persons, 137);
  EXPECT_EQ(c.population.subjects, 118);
  EXPECT_EQ(c.srl_sequences[0].frames, 8);
  // Sequences 2-4 last as long as the real recordings' medians (docs/accuracy.md, Recording
  // lengths), at 15 Hz subsampled by 5.
  const int real_frames_at_15_hz[] = {370, 290, 200};
  for (size_t i = 1; i < 4; ++i) {
    EXPECT_EQ(c.srl_sequences[i].frames * c.srl_sequences[i].step, real_frames_at_15_hz[i - 1]);
    EXPECT_EQ(c.srl_sequences[i].step, 5);
    EXPECT_EQ(c.srl_sequences[i].rate_hz, 15.0);
  }
  EXPECT_EQ(c.home.recordings, 0);
  EXPECT_TRUE(c.srl_layout);
  EXPECT_EQ(c.annotators.names.size(), 3u);
  EXPECT_NEAR(c.population.male.stature.mean, 1.756, 1e-9);
  EXPECT_NEAR(c.population.female.stature.sd, 0.064, 1e-9);
  EXPECT_NEAR(c.population.glasses[1], 0.4118, 1e-9);
  EXPECT_EQ(c.population.age_values.size(), c.population.age_weights.size());
}

TEST_F(SynthConfigTest, TinyAndBench) {
  const auto tiny = ReadSynthConfig(SourceDir() / "sample_data" / "tiny.json");
  EXPECT_EQ(tiny.population.persons, 4);
  EXPECT_EQ(tiny.population.subjects, 3);
  EXPECT_EQ(tiny.home.recordings, 1);
  EXPECT_EQ(tiny.home.frames, 10);
  const auto bench = ReadSynthConfig(SourceDir() / "sample_data" / "bench.json");
  for (const auto& s : bench.srl_sequences) EXPECT_FALSE(s.enabled);
  EXPECT_EQ(bench.home.recordings, 2);  // two, so that both cores have a recording to render
  EXPECT_EQ(bench.home.persons_per_recording, 2);
  EXPECT_EQ(bench.home.frames, 100);
  EXPECT_GT(bench.home.distractors, 0);
}

TEST_F(SynthConfigTest, AbsentMembersTakeTheDefaults) {
  json c = Tiny();
  for (const char* key : {"annotators", "sensor", "mount", "sequences", "home", "seed"})
    c.erase(key);
  c["population"].erase("subjects");
  c["population"].erase("ambiguity");
  const fs::path path = dir_ / "minimal.json";
  testing::WriteFileBytes(path, c.dump());
  const auto config = ReadSynthConfig(path);
  EXPECT_EQ(config.population.subjects, 4);
  EXPECT_EQ(config.seed, 1u);
  EXPECT_EQ(config.sensor.name, "kinect_v2");
  EXPECT_EQ(config.annotators.names.size(), 3u);
  EXPECT_EQ(config.srl_sequences[0].frames, 8);  // one per 45 degree step
  EXPECT_EQ(config.srl_sequences[1].frames, 100);
  EXPECT_EQ(config.srl_sequences[1].step, 5);
  EXPECT_EQ(config.population.ambiguity.cardigan, synth::Ambiguity{}.cardigan);
}

TEST_F(SynthConfigTest, SensorPresetAndOverrides) {
  json c = Tiny();
  c["sensor"] = {{"preset", "kinect_v1"}, {"max_range", 3.5}, {"intrinsics", {{"fx", 500.0}}}};
  const fs::path path = dir_ / "v1.json";
  testing::WriteFileBytes(path, c.dump());
  const auto config = ReadSynthConfig(path);
  EXPECT_EQ(config.sensor.name, "kinect_v1");
  EXPECT_EQ(config.sensor.max_range, 3.5);
  EXPECT_EQ(config.sensor.intrinsics.fx, 500.0);
  EXPECT_EQ(config.sensor.intrinsics.width, synth::KinectV1().intrinsics.width);
  EXPECT_EQ(config.sensor.intrinsics.cx, synth::KinectV1().intrinsics.cx);

  // A new image size without a principal point is centred, not left at the preset's centre.
  c["sensor"] = {{"intrinsics", {{"width", 320}, {"height", 240}, {"fx", 262.5}, {"fy", 262.5}}}};
  testing::WriteFileBytes(path, c.dump());
  const auto small = ReadSynthConfig(path);
  EXPECT_EQ(small.sensor.intrinsics.cx, 159.5);
  EXPECT_EQ(small.sensor.intrinsics.cy, 119.5);
}

TEST_F(SynthConfigTest, UnknownKeysAreNamed) {
  json c = Tiny();
  c["population"]["foo"] = 1;
  EXPECT_EQ(Refusal(c), "unknown key 'population.foo'");
  c = Tiny();
  c["population"]["anthropometry"]["male"]["stature"]["median"] = 1.7;
  EXPECT_EQ(Refusal(c), "unknown key 'population.anthropometry.male.stature.median'");
  c = Tiny();
  c["sequences"]["5"] = json::object();
  EXPECT_EQ(Refusal(c), "unknown key 'sequences.5'");
  c = Tiny();
  c["population"]["attributes"]["cells"][2]["weight"] = 1;
  EXPECT_EQ(Refusal(c), "unknown key 'population.attributes.cells[2].weight'");
  c = Tiny();
  c["colour"] = true;
  EXPECT_EQ(Refusal(c), "unknown key 'colour'");
}

TEST_F(SynthConfigTest, WrongTypesAreNamed) {
  json c = Tiny();
  c["population"]["persons"] = "40";
  EXPECT_EQ(Refusal(c), "'population.persons' must be an integer");
  c = Tiny();
  c["srl_layout"] = 1;
  EXPECT_EQ(Refusal(c), "'srl_layout' must be true or false");
  c = Tiny();
  c["mount"]["height"] = 1.2;
  EXPECT_NE(Refusal(c).find("'mount.height' must be [min, max]"), std::string::npos);
  c = Tiny();
  c["population"]["ambiguity"] = 0.1;
  EXPECT_EQ(Refusal(c), "'population.ambiguity' must be a JSON object");
  c = Tiny();
  c["seed"] = -3;
  EXPECT_EQ(Refusal(c), "'seed' must be a whole number of at least 0");
  c = Tiny();
  c["sources"] = {"a", 2};
  EXPECT_EQ(Refusal(c), "'sources[1]' must be a string");
}

TEST_F(SynthConfigTest, OutOfRangeValuesAreNamed) {
  const std::vector<std::pair<std::string, std::function<void(json&)>>> cases = {
      {"mount.height",
       [](json& c) {
         c["mount"]["height"] = {0.1, 1.0};
       }},
      {"mount.height",
       [](json& c) {
         c["mount"]["height"] = {1.5, 1.0};
       }},
      {"mount.pitch_deg",
       [](json& c) {
         c["mount"]["pitch_deg"] = {-10, 50};
       }},
      {"mount.roll_max_deg", [](json& c) { c["mount"]["roll_max_deg"] = -1; }},
      {"population.persons", [](json& c) { c["population"]["persons"] = 0; }},
      {"population.subjects", [](json& c) { c["population"]["subjects"] = 5; }},
      {"population.subjects", [](json& c) { c["population"]["subjects"] = 1; }},
      {"sequences.2.frames", [](json& c) { c["sequences"]["2"]["frames"] = 0; }},
      {"sequences.3.step", [](json& c) { c["sequences"]["3"]["step"] = 0; }},
      {"sequences.4.rate_hz", [](json& c) { c["sequences"]["4"]["rate_hz"] = 0; }},
      {"home.rate_hz", [](json& c) { c["home"]["rate_hz"] = -15; }},
      {"home.persons_per_recording", [](json& c) { c["home"]["persons_per_recording"] = 5; }},
      {"population.black_hair", [](json& c) { c["population"]["black_hair"] = 1.5; }},
      {"population.skin_tones",
       [](json& c) {
         c["population"]["skin_tones"] = json::array({1, 2, 3});
       }},
      {"srl_lighting", [](json& c) { c["srl_lighting"] = "sunny"; }},
      {"population.skin_tones", [](json& c) { c["population"]["skin_tones"] = json(11, 1.0); }},
      {"population.skin_tones", [](json& c) { c["population"]["skin_tones"] = json(10, 0.0); }},
      {"population.skin_tones[4]",
       [](json& c) {
         c["population"]["skin_tones"] = json(10, 1.0);
         c["population"]["skin_tones"][4] = -1;
       }},
      {"population.glasses.male", [](json& c) { c["population"]["glasses"]["male"] = -0.1; }},
      {"population.ambiguity.cardigan",
       [](json& c) { c["population"]["ambiguity"]["cardigan"] = 2; }},
      {"annotators.clear_error", [](json& c) { c["annotators"]["clear_error"] = 1.2; }},
      {"annotators.ambiguous_error", [](json& c) { c["annotators"]["ambiguous_error"] = 0.9; }},
      {"annotators.names[1]", [](json& c) { c["annotators"]["names"][1] = "annotator_1"; }},
      {"annotators.names[0]", [](json& c) { c["annotators"]["names"][0] = ""; }},
      {"population.attributes.cells[0].pattern",
       [](json& c) { c["population"]["attributes"]["cells"][0]["pattern"] = "0001"; }},
      {"population.attributes.cells[1].pattern",
       [](json& c) { c["population"]["attributes"]["cells"][1]["pattern"] = "00201"; }},
      {"population.attributes.cells[1].pattern",
       [](json& c) { c["population"]["attributes"]["cells"][1]["pattern"] = "00010"; }},
      {"population.attributes.cells[3].count",
       [](json& c) { c["population"]["attributes"]["cells"][3]["count"] = -1; }},
      {"population.attributes.cells",
       [](json& c) {
         for (auto& cell : c["population"]["attributes"]["cells"]) cell["count"] = 0;
       }},
      {"population.attributes.names[1]",
       [](json& c) { c["population"]["attributes"]["names"][1] = "long hair"; }},
      {"population.attributes.names[2]",
       [](json& c) { c["population"]["attributes"]["names"][2] = "gender"; }},
      {"population.anthropometry.female.hip_width.sd",
       [](json& c) { c["population"]["anthropometry"]["female"]["hip_width"]["sd"] = -0.01; }},
      {"population.anthropometry.male.stature.mean",
       [](json& c) { c["population"]["anthropometry"]["male"]["stature"]["mean"] = 0; }},
      {"population.anthropometry.female",
       [](json& c) { c["population"]["anthropometry"].erase("female"); }},
      {"population.age.counts", [](json& c) { c["population"]["age"]["counts"].erase(0); }},
      {"population.age.values[0]", [](json& c) { c["population"]["age"]["values"][0] = 130; }},
      {"population.code_prefix", [](json& c) { c["population"]["code_prefix"] = "a/b"; }},
      {"sensor.preset", [](json& c) { c["sensor"]["preset"] = "realsense"; }},
      {"sensor.max_range", [](json& c) { c["sensor"]["max_range"] = 0.3; }},
      {"sensor.flying_pixel_rate", [](json& c) { c["sensor"]["flying_pixel_rate"] = 3; }},
      {"dataset", [](json& c) { c.erase("dataset"); }},
      {"dataset", [](json& c) { c["dataset"] = "my data"; }},
      {"population", [](json& c) { c.erase("population"); }},
  };
  // Each edit of tiny.json must be refused with a message that names the member.
  const json tiny = Tiny();
  for (const auto& [member, edit] : cases) {
    json c = tiny;
    edit(c);
    const std::string message = Refusal(c);
    EXPECT_NE(message.find("'" + member + "'"), std::string::npos) << member << ": " << message;
  }
}

TEST_F(SynthConfigTest, MalformedJsonNamesTheLine) {
  const std::string message = RefusalOfText("{\n  \"dataset\": \"x\",\n  \"population\": {,\n}\n");
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
}

TEST_F(SynthConfigTest, MissingFileIsAnInputError) {
  const fs::path path = dir_ / "absent.json";
  try {
    ReadSynthConfig(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), path.string());
  }
}

// ---------------------------------------------------------------------------------------------
// The schema and the parser agree: a config with every member the schema lists is accepted, has
// exactly the schema's keys at every level, and an unknown key at any level is refused.

const json& Resolve(const json& schema, const json& node) {
  if (!node.contains("$ref")) return node;
  const std::string ref = node["$ref"];  // "#/$defs/name"
  return schema["$defs"][ref.substr(std::string("#/$defs/").size())];
}

// Every member beyond the samples' own, so that the full config covers the whole schema.
json FullConfig(const json& tiny) {
  json c = tiny;
  c["sensor"] = {{"preset", "kinect_v2"},
                 {"intrinsics",
                  {{"width", 512},
                   {"height", 424},
                   {"fx", 365.0},
                   {"fy", 365.0},
                   {"cx", 255.5},
                   {"cy", 211.5}}},
                 {"min_range", 0.5},
                 {"max_range", 4.5},
                 {"axial_a", 0.0012},
                 {"axial_b", 0.0019},
                 {"axial_z0", 0.4},
                 {"lateral_sigma_px", 0.8},
                 {"disparity_quantisation", false},
                 {"disparity_q", 0.0},
                 {"grazing_cutoff_deg", 78.0},
                 {"dark_ir_threshold", 0.12},
                 {"flying_pixel_rate", 0.5},
                 {"colour_noise", 2.0}};
  c["population"]["skin_tones"] = json(10, 1.0);
  c["srl_lighting"] = "controlled";
  return c;
}

// Calls `visit(schema_object, config_object, path)` for every object of the config.
void Walk(const json& schema, const json& node, const json& value, const std::string& path,
          const std::function<void(const json&, const json&, const std::string&)>& visit) {
  const json& s = Resolve(schema, node);
  if (value.is_object() && s.contains("properties")) {
    visit(s, value, path);
    for (const auto& [key, child] : value.items()) {
      if (s["properties"].contains(key)) {
        Walk(schema, s["properties"][key], child, path.empty() ? key : path + "." + key, visit);
      }
    }
  } else if (value.is_array() && s.contains("items") && s["items"].is_object()) {
    for (size_t i = 0; i < value.size(); ++i) {
      Walk(schema, s["items"], value[i], path + "[" + std::to_string(i) + "]", visit);
    }
  }
}

TEST_F(SynthConfigTest, SchemaListsExactlyTheKeysTheParserAccepts) {
  const json schema = LoadJson(SourceDir() / "schemas" / "synth_config.schema.json");
  const json full = FullConfig(Tiny());
  ASSERT_EQ(Refusal(full), "");
  int objects = 0;
  Walk(schema, schema, full, "", [&](const json& s, const json& value, const std::string& path) {
    ++objects;
    std::set<std::string> listed, present;
    for (const auto& [key, unused] : s["properties"].items()) listed.insert(key);
    for (const auto& [key, unused] : value.items()) present.insert(key);
    EXPECT_EQ(listed, present) << "at '" << path << "'";
    EXPECT_EQ(s.value("additionalProperties", true), false) << path;
    for (const auto& key : s.value("required", json::array())) {
      EXPECT_TRUE(value.contains(key.get<std::string>())) << path << "." << key;
    }
  });
  EXPECT_GT(objects, 20);
}

TEST_F(SynthConfigTest, EveryObjectRefusesUnknownKeys) {
  const json schema = LoadJson(SourceDir() / "schemas" / "synth_config.schema.json");
  const json full = FullConfig(Tiny());
  std::vector<std::string> paths;
  Walk(schema, schema, full, "",
       [&](const json&, const json&, const std::string& path) { paths.push_back(path); });
  for (const auto& path : paths) {
    json c = full;
    // The JSON pointer of the object: "population.attributes.cells[2]" -> /population/.../2
    std::string pointer;
    for (char ch : path) pointer += ch == '.' || ch == '[' ? '/' : ch;
    std::erase(pointer, ']');
    if (!pointer.empty()) pointer = "/" + pointer;
    c[json::json_pointer(pointer)]["zzz"] = 1;
    const std::string where = path.empty() ? "zzz" : path + ".zzz";
    EXPECT_EQ(Refusal(c), "unknown key '" + where + "'");
  }
}

}  // namespace
}  // namespace tessera
