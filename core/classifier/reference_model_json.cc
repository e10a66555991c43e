// The model file of a model with the SRL reference implementation's semantics (schema version 2,
// docs/model_file.md): its volumes with their active features and its trees, one per line.

#include <cmath>
#include <limits>
#include <string>

#include "core/classifier/model_json.h"
#include "core/util/json_checks.h"

namespace tessera {
namespace {

using namespace json_checks;

const char* kSemantics = "srl_reference";

Json VolumeJson(const SrlVolume& v) {
  Json features = Json::array();
  for (int f = 0; f < kSrlFeatureCount; ++f)
    if ((v.active >> f) & 1u) features.push_back(f);
  return {{"bounds", {v.x0, v.y0, v.z0, v.x1, v.y1, v.z1}}, {"features", features}};
}

Json TreeJson(const SrlTree& t) {
  return {{"volume", t.volume},
          {"feature", t.feature},
          {"threshold", t.threshold},
          {"left", t.left},
          {"right", t.right},
          {"missing", t.missing_goes_left ? "left" : "right"},
          {"samples", {t.left_samples, t.right_samples}}};
}

template <typename Items, typename ToJson>
std::string Lines(const Items& items, ToJson to_json) {
  std::string out = "[\n";
  for (size_t i = 0; i < items.size(); ++i)
    out += "    " + to_json(items[i]).dump() + (i + 1 < items.size() ? ",\n" : "\n");
  return out + "  ]";
}

float Float(const Json& object, const std::string& parent, const char* field) {
  const double v = Number(object, parent, field);
  const auto f = static_cast<float>(v);
  if (static_cast<double>(f) != v) Fail(Path(parent, field), "is not a float32 value");
  return f;
}

SrlVolume ReadVolume(const Json& v, const std::string& path) {
  Object(v, path, {"bounds", "features"});
  const Json& b = v.at("bounds");
  if (!b.is_array() || b.size() != 6) Fail(path + ".bounds", "expected 6 numbers");
  float c[6];
  for (size_t i = 0; i < 6; ++i) {
    if (!b[i].is_number()) Fail(path + ".bounds", "expected 6 numbers");
    const double d = b[i].get<double>();
    c[i] = static_cast<float>(d);
    if (static_cast<double>(c[i]) != d) Fail(path + ".bounds", "not float32 values");
  }
  SrlVolume volume{c[0], c[1], c[2], c[3], c[4], c[5], 0};
  const Json& features = v.at("features");
  if (!features.is_array() || features.empty()) Fail(path + ".features", "expected feature ids");
  for (size_t i = 0; i < features.size(); ++i) {
    const std::string item = Item(path + ".features", i);
    if (!features[i].is_number_integer()) Fail(item, "expected an integer");
    const int64_t f = features[i].get<int64_t>();
    if (f < 0 || f >= kSrlFeatureCount) Fail(item, std::to_string(f) + " is out of range 0..18");
    volume.active |= 1u << f;
  }
  return volume;
}

SrlTree ReadTree(const Json& v, const std::string& path, size_t volumes) {
  Object(v, path, {"volume", "feature", "threshold", "left", "right", "missing", "samples"});
  SrlTree t;
  t.volume = static_cast<uint32_t>(Index(v.at("volume"), path + ".volume", volumes, "volumes"));
  t.feature = static_cast<int>(Integer(v, path, "feature", 0, kSrlFeatureCount - 1));
  t.threshold = Float(v, path, "threshold");
  t.left = Number(v, path, "left");
  t.right = Number(v, path, "right");
  const std::string missing = String(v, path, "missing");
  if (missing != "left" && missing != "right") Fail(path + ".missing", "expected left or right");
  t.missing_goes_left = missing == "left";
  const Json& samples = v.at("samples");
  if (!samples.is_array() || samples.size() != 2 || !samples[0].is_number_unsigned() ||
      !samples[1].is_number_unsigned())
    Fail(path + ".samples", "expected two counts");
  t.left_samples = samples[0].get<int64_t>();
  t.right_samples = samples[1].get<int64_t>();
  return t;
}

}  // namespace

std::string ReferenceModelText(const AttributeModel& model) {
  const SrlModel& m = *model.reference;
  Json reference = {{"scale_z_to", m.scale_z_to}, {"min_points", m.min_points}};
  // JSON has no infinity: an open end of the crop is left out.
  if (std::isfinite(m.crop_z_min)) reference["crop_z_min"] = m.crop_z_min;
  if (std::isfinite(m.crop_z_max)) reference["crop_z_max"] = m.crop_z_max;
  std::string out = "{\n";
  out += "  \"format\": " + Json(kModelFormat).dump() + ",\n";
  out += "  \"schema_version\": " + std::to_string(kReferenceModelSchemaVersion) + ",\n";
  out += "  \"attribute\": " + Json(model.attribute).dump() + ",\n";
  out += "  \"semantics\": " + Json(kSemantics).dump() + ",\n";
  out += "  \"reference\": " + reference.dump() + ",\n";
  out += "  \"volumes\": " + Lines(m.volumes, VolumeJson) + ",\n";
  out += "  \"trees\": " + Lines(m.trees, TreeJson) + ",\n";
  out += "  \"provenance\": " + Json::parse(model.provenance_json).dump() + "\n}\n";
  return out;
}

void ReadReferenceModel(const Json& root, AttributeModel& model) {
  Object(root, "model",
         {"format", "schema_version", "attribute", "semantics", "reference", "volumes", "trees",
          "provenance"});
  model.attribute = String(root, "", "attribute");
  if (model.attribute.empty()) Fail("attribute", "empty");
  if (String(root, "", "semantics") != kSemantics)
    Fail("semantics", std::string("expected ") + kSemantics);
  const Json& r = root.at("reference");
  if (!r.is_object()) Fail("reference", "expected an object");
  for (const auto& [key, value] : r.items()) {
    if (key != "scale_z_to" && key != "min_points" && key != "crop_z_min" && key != "crop_z_max")
      Fail("reference", "unknown field " + key);
  }
  SrlModel m;
  m.scale_z_to = Float(r, "reference", "scale_z_to");
  m.min_points = static_cast<int>(
      Integer(r, "reference", "min_points", 4, std::numeric_limits<int32_t>::max()));
  if (r.contains("crop_z_min")) m.crop_z_min = Float(r, "reference", "crop_z_min");
  if (r.contains("crop_z_max")) m.crop_z_max = Float(r, "reference", "crop_z_max");
  const Json& volumes = root.at("volumes");
  if (!volumes.is_array() || volumes.empty()) Fail("volumes", "expected an array of volumes");
  for (size_t i = 0; i < volumes.size(); ++i)
    m.volumes.push_back(ReadVolume(volumes[i], Item("volumes", i)));
  const Json& trees = root.at("trees");
  if (!trees.is_array() || trees.empty()) Fail("trees", "expected an array of trees");
  for (size_t i = 0; i < trees.size(); ++i)
    m.trees.push_back(ReadTree(trees[i], Item("trees", i), m.volumes.size()));
  try {
    CheckSrlModel(m);
  } catch (const std::invalid_argument& e) {
    Fail("model", e.what());
  }
  if (!root.at("provenance").is_object()) Fail("provenance", "expected an object");
  model.provenance_json = root.at("provenance").dump();
  model.reference = std::move(m);
}

}  // namespace tessera
