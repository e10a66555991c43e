#include "core/classifier/attribute_model.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/classifier/model_json.h"

namespace tessera {
namespace {

using Json = nlohmann::ordered_json;

ModelVoxel ToModelVoxel(const TessellationSet& set, size_t index) {
  const Voxel& v = set.voxels[index];
  ModelVoxel out;
  out.bounds = v;  // slices off the tessellation index, kept separately
  out.tessellation = v.tessellation;
  out.set_index = static_cast<int64_t>(index);
  return out;
}

// JSON has no NaN or infinity (nlohmann would write null): refuse rather than write a file that
// ModelFromJson cannot read back.
double Finite(double value, const std::string& path) {
  if (!std::isfinite(value)) throw std::invalid_argument("ModelToJson: " + path + " is not finite");
  return value;
}

Json PreprocessingJson(const AttributeModel& m) {
  Json box = {{"width", Finite(m.box.box_width, "box width")},
              {"depth", Finite(m.box.box_depth, "box depth")},
              {"height", Finite(m.box.box_height, "box height")}};
  return {{"scale", m.preprocessing.scale},
          {"scale_height", Finite(m.preprocessing.scale_height, "scale_height")},
          {"box", box},
          {"theta", Finite(m.box.theta, "theta")},
          {"min_points", m.min_points}};
}

Json VoxelJson(const ModelVoxel& v, size_t i) {
  const std::string path = "voxels[" + std::to_string(i) + "].bounds";
  const VoxelBounds& b = v.bounds;
  Json bounds = Json::array();
  for (const double x : {b.x0, b.y0, b.z0, b.x1, b.y1, b.z1}) bounds.push_back(Finite(x, path));
  return {{"bounds", bounds},
          {"closed", {b.closed_x1, b.closed_y1, b.closed_z1}},
          {"tessellation", v.tessellation},
          {"set_index", v.set_index}};
}

Json StumpJson(const ModelStump& s, size_t i) {
  const std::string path = "stumps[" + std::to_string(i) + "].";
  return {{"voxel", s.voxel},
          {"feature", s.feature},
          {"threshold", Finite(s.threshold, path + "threshold")},
          {"left", Finite(s.left, path + "left")},
          {"right", Finite(s.right, path + "right")},
          {"missing", Finite(s.missing, path + "missing")},
          {"weight", Finite(s.weight, path + "weight")}};
}

Json ProvenanceJson(const std::string& text) {
  Json provenance;
  try {
    provenance = Json::parse(text.empty() ? std::string("{}") : text);
  } catch (const Json::parse_error& e) {
    throw std::invalid_argument(std::string("ModelToJson: provenance is not JSON: ") + e.what());
  }
  if (!provenance.is_object()) {
    throw std::invalid_argument("ModelToJson: provenance is not a JSON object");
  }
  return provenance;
}

// One voxel or stump per line keeps model files short and their diffs readable.
template <typename Items, typename ToJson>
std::string ArrayLines(const Items& items, ToJson to_json) {
  if (items.empty()) return "[]";
  std::string out = "[\n";
  for (size_t i = 0; i < items.size(); ++i) {
    out += "    " + to_json(items[i], i).dump();
    out += i + 1 < items.size() ? ",\n" : "\n";
  }
  return out + "  ]";
}

std::string Indented(const std::string& text) {
  std::string out;
  for (const char c : text) {
    out += c;
    if (c == '\n') out += "  ";
  }
  return out;
}

std::string ModelText(const AttributeModel& model) {
  const Json head = {{"format", kModelFormat},
                     {"schema_version", kModelSchemaVersion},
                     {"attribute", model.attribute},
                     {"feature_set", model.feature_set},
                     {"boost", ModelBoostName(model.kind)}};
  std::string out = "{\n";
  for (const auto& [key, value] : head.items()) {
    out += "  " + Json(key).dump() + ": " + value.dump() + ",\n";
  }
  out += "  \"preprocessing\": " + PreprocessingJson(model).dump() + ",\n";
  out += "  \"voxels\": " + ArrayLines(model.voxels, VoxelJson) + ",\n";
  out += "  \"stumps\": " + ArrayLines(model.stumps, StumpJson) + ",\n";
  out += "  \"provenance\": " + Indented(ProvenanceJson(model.provenance_json).dump(2)) + "\n}\n";
  return out;
}

}  // namespace

const char* ModelBoostName(BoostKind kind) {
  return kind == BoostKind::kReal ? "real" : "discrete";
}

AttributeModel MakeAttributeModel(const BoostModel& boost, const TessellationSet& set,
                                  std::string attribute, std::string feature_set,
                                  const PreprocessOptions& preprocessing) {
  AttributeModel model;
  model.attribute = std::move(attribute);
  model.feature_set = std::move(feature_set);
  model.kind = boost.kind;
  model.preprocessing = preprocessing;
  model.box = set.options;
  std::unordered_map<size_t, int> compact;  // set voxel -> model voxel, in order of first use
  for (size_t i = 0; i < boost.stumps.size(); ++i) {
    const Stump& s = boost.stumps[i];
    const size_t voxel = s.column / size_t{kFeatureCount};
    if (voxel >= set.voxels.size()) {
      throw std::invalid_argument("MakeAttributeModel: stump " + std::to_string(i) + ": column " +
                                  std::to_string(s.column) + " is beyond the tessellation set (" +
                                  std::to_string(FeatureColumnCount(set)) + " columns)");
    }
    auto [it, added] = compact.try_emplace(voxel, static_cast<int>(model.voxels.size()));
    if (added) model.voxels.push_back(ToModelVoxel(set, voxel));
    model.stumps.push_back({.voxel = it->second,
                            .feature = static_cast<int>(s.column % uint32_t{kFeatureCount}),
                            .threshold = s.threshold,
                            .left = s.left,
                            .right = s.right,
                            .missing = s.missing,
                            .weight = s.weight});
  }
  return model;
}

std::string ModelToJson(const AttributeModel& model) {
  try {
    return model.reference ? ReferenceModelText(model) : ModelText(model);
  } catch (const Json::exception& e) {  // e.g. an attribute name that is not UTF-8
    throw std::invalid_argument(std::string("ModelToJson: ") + e.what());
  }
}

}  // namespace tessera
