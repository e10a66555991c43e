// ModelFromJson: the model file reader. Every check names the JSON path of what is wrong, so
// that the one line at the edge (DESIGN.md, Errors) tells a user where to look.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/classifier/attribute_model.h"
#include "core/classifier/model_json.h"

namespace tessera {
namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

std::string Item(const std::string& array, size_t i) {
  return array + "[" + std::to_string(i) + "]";
}

// Objects: every listed field must be there and nothing else may be (a misspelt optional field
// would otherwise be ignored without a word).
const Json& Object(const Json& v, const std::string& path,
                   std::initializer_list<const char*> fields) {
  if (!v.is_object()) Fail(path, "expected an object");
  for (const char* field : fields) {
    if (!v.contains(field)) Fail(path, std::string("missing field ") + field);
  }
  for (const auto& [key, value] : v.items()) {
    bool known = false;
    for (const char* field : fields) known = known || key == field;
    if (!known) Fail(path, "unknown field " + key);
  }
  return v;
}

std::string Path(const std::string& parent, const char* field) {
  return parent.empty() ? field : parent + "." + field;
}

double Number(const Json& object, const std::string& parent, const char* field) {
  const Json& v = object.at(field);
  const std::string path = Path(parent, field);
  if (!v.is_number()) Fail(path, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) Fail(path, "not a finite number");
  return x;
}

int64_t Integer(const Json& object, const std::string& parent, const char* field, int64_t lo,
                int64_t hi) {
  const Json& v = object.at(field);
  const std::string path = Path(parent, field);
  if (!v.is_number_integer()) Fail(path, "expected an integer");
  if (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(hi)) {
    Fail(path, v.dump() + " is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  const auto x = v.get<int64_t>();
  if (x < lo || x > hi) {
    Fail(path,
         std::to_string(x) + " is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return x;
}

// An index into an array of `count` items of the model.
int Index(const Json& v, const std::string& path, size_t count, const char* items) {
  if (!v.is_number_integer()) Fail(path, "expected an integer");
  const bool in_range = v.is_number_unsigned() ? v.get<uint64_t>() < count
                                               : v.get<int64_t>() >= 0 &&
                                                     v.get<int64_t>() < static_cast<int64_t>(count);
  if (!in_range) {
    Fail(path, v.dump() + " is out of range (" + std::to_string(count) + " " + items + ")");
  }
  return v.get<int>();
}

bool Bool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) Fail(path, "expected true or false");
  return v.get<bool>();
}

std::string String(const Json& object, const char* field) {
  const Json& v = object.at(field);
  if (!v.is_string()) Fail(field, "expected a string");
  return v.get<std::string>();
}

// Checked before anything else, so that another kind of JSON file, or a newer model file, is
// reported as such and not by its first unexpected field.
void CheckFormatAndVersion(const Json& root) {
  if (!root.is_object()) Fail("model", "expected a JSON object");
  if (!root.contains("format") || !root.at("format").is_string() ||
      root.at("format").get<std::string>() != kModelFormat) {
    Fail("format", std::string("expected ") + kModelFormat);
  }
  if (!root.contains("schema_version")) Fail("model", "missing field schema_version");
  const Json& version = root.at("schema_version");
  if (!version.is_number_integer()) Fail("schema_version", "expected an integer");
  if (version.dump() != std::to_string(kModelSchemaVersion)) {
    throw std::invalid_argument("schema_version " + version.dump() +
                                " is not supported (this Tessera reads " +
                                std::to_string(kModelSchemaVersion) + ")");
  }
}

void ReadHeader(const Json& root, AttributeModel& m) {
  m.attribute = String(root, "attribute");
  if (m.attribute.empty()) Fail("attribute", "empty");
  m.feature_set = String(root, "feature_set");
  const std::string boost = String(root, "boost");
  if (boost == ModelBoostName(BoostKind::kReal)) {
    m.kind = BoostKind::kReal;
  } else if (boost == ModelBoostName(BoostKind::kDiscrete)) {
    m.kind = BoostKind::kDiscrete;
  } else {
    Fail("boost", "expected real or discrete, not " + boost);
  }
}

void ReadPreprocessing(const Json& root, AttributeModel& m) {
  const std::string path = "preprocessing";
  const Json& p =
      Object(root.at(path), path, {"scale", "scale_height", "box", "theta", "min_points"});
  m.preprocessing.scale = Bool(p.at("scale"), path + ".scale");
  m.preprocessing.scale_height = Number(p, path, "scale_height");
  if (!(m.preprocessing.scale_height > 0)) Fail(path + ".scale_height", "must be positive");
  const Json& box = Object(p.at("box"), path + ".box", {"width", "depth", "height"});
  m.box = TessellationOptions{};
  m.box.box_width = Number(box, path + ".box", "width");
  m.box.box_depth = Number(box, path + ".box", "depth");
  m.box.box_height = Number(box, path + ".box", "height");
  m.box.theta = Number(p, path, "theta");
  try {
    CheckBox(m.box.box_width, m.box.box_depth, m.box.box_height);
  } catch (const std::invalid_argument& e) {
    Fail(path + ".box", e.what());
  }
  try {
    CheckTheta(m.box.theta);
  } catch (const std::invalid_argument& e) {
    Fail(path + ".theta", e.what());
  }
  // Fewer than 4 points leave features undefined (f6 and f7 divide by n − 1, the plane needs 3).
  m.min_points = static_cast<int>(
      Integer(p, path, "min_points", kMinVoxelPoints, std::numeric_limits<int32_t>::max()));
}

ModelVoxel ReadVoxel(const Json& v, const std::string& path) {
  Object(v, path, {"bounds", "closed", "tessellation", "set_index"});
  const Json& bounds = v.at("bounds");
  if (!bounds.is_array() || bounds.size() != 6) Fail(path + ".bounds", "expected 6 numbers");
  double b[6];
  for (size_t i = 0; i < 6; ++i) {
    if (!bounds[i].is_number()) Fail(path + ".bounds", "expected 6 numbers");
    b[i] = bounds[i].get<double>();
    if (!std::isfinite(b[i])) Fail(path + ".bounds", "not finite");
  }
  for (size_t axis = 0; axis < 3; ++axis) {
    if (!(b[axis + 3] > b[axis])) {
      Fail(path + ".bounds",
           std::string("the upper ") + "xyz"[axis] + " bound is not above the lower");
    }
  }
  const Json& closed = v.at("closed");
  if (!closed.is_array() || closed.size() != 3) Fail(path + ".closed", "expected 3 booleans");
  ModelVoxel voxel;
  voxel.bounds = {.x0 = b[0],
                  .y0 = b[1],
                  .z0 = b[2],
                  .x1 = b[3],
                  .y1 = b[4],
                  .z1 = b[5],
                  .closed_x1 = Bool(closed[0], path + ".closed"),
                  .closed_y1 = Bool(closed[1], path + ".closed"),
                  .closed_z1 = Bool(closed[2], path + ".closed")};
  voxel.tessellation =
      static_cast<int>(Integer(v, path, "tessellation", 0, std::numeric_limits<int32_t>::max()));
  voxel.set_index = Integer(v, path, "set_index", 0, std::numeric_limits<int64_t>::max());
  return voxel;
}

ModelStump ReadStump(const Json& v, const std::string& path, size_t voxels) {
  Object(v, path, {"voxel", "feature", "threshold", "left", "right", "missing", "weight"});
  ModelStump s;
  s.voxel = Index(v.at("voxel"), path + ".voxel", voxels, "voxels");
  s.feature = static_cast<int>(Integer(v, path, "feature", 0, kFeatureCount - 1));
  s.threshold = Number(v, path, "threshold");
  s.left = Number(v, path, "left");
  s.right = Number(v, path, "right");
  s.missing = Number(v, path, "missing");
  s.weight = Number(v, path, "weight");
  return s;
}

void ReadVoxelsAndStumps(const Json& root, AttributeModel& m) {
  const Json& voxels = root.at("voxels");
  if (!voxels.is_array()) Fail("voxels", "expected an array");
  for (size_t i = 0; i < voxels.size(); ++i) {
    m.voxels.push_back(ReadVoxel(voxels[i], Item("voxels", i)));
  }
  const Json& stumps = root.at("stumps");
  if (!stumps.is_array()) Fail("stumps", "expected an array");
  if (stumps.empty()) Fail("stumps", "a model needs at least one stump");
  for (size_t i = 0; i < stumps.size(); ++i) {
    m.stumps.push_back(ReadStump(stumps[i], Item("stumps", i), m.voxels.size()));
  }
}

Json Parse(std::string_view text) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e999
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix; the rest says where.
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (what.starts_with("[json.exception") && bracket != std::string::npos) {
      what.erase(0, bracket + 2);
    }
    throw std::invalid_argument("not JSON: " + what);
  }
}

}  // namespace

AttributeModel ModelFromJson(std::string_view text) {
  const Json root = Parse(text);
  CheckFormatAndVersion(root);
  Object(root, "model",
         {"format", "schema_version", "attribute", "feature_set", "boost", "preprocessing",
          "voxels", "stumps", "provenance"});
  AttributeModel model;
  ReadHeader(root, model);
  ReadPreprocessing(root, model);
  ReadVoxelsAndStumps(root, model);
  if (!root.at("provenance").is_object()) Fail("provenance", "expected an object");
  model.provenance_json = root.at("provenance").dump();
  return model;
}

}  // namespace tessera
