// ModelFromJson: the model file reader. Every check names the JSON path of what is wrong, so
// that the one line at the edge (docs/design.md, Errors) tells a user where to look.

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/classifier/attribute_model.h"
#include "core/classifier/model_json.h"
#include "core/util/json_checks.h"

namespace tessera {
namespace {

using namespace json_checks;

void ReadHeader(const Json& root, AttributeModel& m) {
  m.attribute = String(root, "", "attribute");
  if (m.attribute.empty()) Fail("attribute", "empty");
  m.feature_set = String(root, "", "feature_set");
  const std::string boost = String(root, "", "boost");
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

}  // namespace

AttributeModel ModelFromJson(std::string_view text) {
  const Json root = Parse(text);
  const bool ours =
      root.is_object() && root.contains("format") && root.at("format") == kModelFormat;
  if (ours && root.contains("schema_version") && root.at("schema_version").is_number_integer() &&
      root.at("schema_version") != kModelSchemaVersion &&
      root.at("schema_version") != kReferenceModelSchemaVersion) {
    throw std::invalid_argument("schema_version " + root.at("schema_version").dump() +
                                " is not supported (this Tessera reads 1 and 2)");
  }
  if (ours && root.contains("schema_version") &&
      root.at("schema_version") == kReferenceModelSchemaVersion) {
    CheckFormatAndVersion(root, "model", kModelFormat, "schema_version",
                          kReferenceModelSchemaVersion);
    AttributeModel model;
    ReadReferenceModel(root, model);
    return model;
  }
  CheckFormatAndVersion(root, "model", kModelFormat, "schema_version", kModelSchemaVersion);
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
