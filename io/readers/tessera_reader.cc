// Tessera's own recording folder; the format is defined in schemas/tessera_recording.md and
// schemas/recording.schema.json.
#include <Eigen/Core>
#include <Eigen/LU>  // determinant()
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "core/util/error.h"
#include "io/readers/format_readers.h"
#include "io/readers/json_fields.h"
#include "io/readers/reader_util.h"
#include "io/readers/tessera_ground_truth.h"

namespace tessera {
namespace fs = std::filesystem;
using readers::JsonFields;

namespace {

constexpr long kFormatVersion = 1;

nlohmann::json ReadJsonFile(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, fs::exists(file) ? "cannot read the file" : "file is missing");
  std::stringstream text;
  text << in.rdbuf();
  return readers::ParseJson(text.str(), file.string());
}

void CheckVersion(const JsonFields& top) {
  const long version = top.Integer("format_version");
  if (version > kFormatVersion) {
    top.Fail("format_version", "is " + std::to_string(version) +
                                   ": the folder was written by a newer Tessera (this one reads " +
                                   std::to_string(kFormatVersion) + ")");
  }
  if (version < 1) top.Fail("format_version", "must be 1");
}

Intrinsics IntrinsicsOf(const JsonFields& fields) {
  Intrinsics k;
  const long width = fields.Integer("width");
  const long height = fields.Integer("height");
  if (width <= 0 || width > 1 << 16) fields.Fail("width", "must be a positive image width");
  if (height <= 0 || height > 1 << 16) fields.Fail("height", "must be a positive image height");
  k.width = static_cast<int>(width);
  k.height = static_cast<int>(height);
  k.fx = fields.Number("fx");
  k.fy = fields.Number("fy");
  k.cx = fields.Number("cx");
  k.cy = fields.Number("cy");
  if (k.fx <= 0.0) fields.Fail("fx", "must be positive");
  if (k.fy <= 0.0) fields.Fail("fy", "must be positive");
  return k;
}

// A rigid transform: the rotation must be orthonormal with determinant +1 and the last row
// (0, 0, 0, 1); the tolerance admits values written with a few decimals.
bool IsRigid(const CameraToWorld& m) {
  constexpr double kTolerance = 1e-4;
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const bool orthonormal =
      (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < kTolerance;
  const bool last_row =
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() < kTolerance;
  return orthonormal && last_row && r.determinant() > 0.0;
}

std::optional<CameraToWorld> ExtrinsicsOf(const JsonFields& top) {
  const char* key = "camera_to_world";
  if (!top.Has(key)) return std::nullopt;
  const nlohmann::json& rows = top.object().at(key);
  const auto is_row = [](const nlohmann::json& row) {
    if (!row.is_array() || row.size() != 4) return false;
    for (const auto& value : row) {
      if (!value.is_number() || !std::isfinite(value.get<double>())) return false;
    }
    return true;
  };
  if (!rows.is_array() || rows.size() != 4) top.Fail(key, "must be 4 rows of 4 numbers");
  CameraToWorld m;
  for (size_t r = 0; r < 4; ++r) {
    if (!is_row(rows[r])) top.Fail(key, "must be 4 rows of 4 numbers");
    for (size_t c = 0; c < 4; ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c].get<double>();
    }
  }
  if (!IsRigid(m)) top.Fail(key, "is not a rigid transform (rotation and translation)");
  return m;
}

bool IsCode(const std::string& code) {
  for (const char c : code) {
    const auto u = static_cast<unsigned char>(c);
    if (!std::isalnum(u) && c != '_' && c != '-' && c != '.') return false;
  }
  return !code.empty();
}

void ReadAttributes(const JsonFields& person, const std::string& code, RecordingIndex& index) {
  if (!person.Has("attributes")) return;
  const JsonFields attributes = person.Object("attributes");
  for (const auto& [name, value] : attributes.object().items()) {
    int code_value = -1;
    if (value.is_boolean()) code_value = value.get<bool>() ? 1 : 0;
    if (value.is_number_integer() && (value.get<long>() == 0 || value.get<long>() == 1)) {
      code_value = value.get<int>();
    }
    if (code_value < 0) attributes.Fail(name, "must be 0, 1, true or false");
    index.true_attributes.push_back({code, name, code_value});
  }
}

void ReadPersons(const JsonFields& top, RecordingIndex& index) {
  std::set<std::string> codes;
  for (size_t i = 0; i < top.OptionalArray("persons").size(); ++i) {
    const JsonFields person = top.Element("persons", i);
    const std::string code = person.String("code");
    if (!IsCode(code)) person.Fail("code", "may hold only letters, digits, '_', '-' and '.'");
    if (!codes.insert(code).second) person.Fail("code", "'" + code + "' is listed twice");
    index.persons.push_back({code, person.OptionalString("subject").value_or("")});
    ReadAttributes(person, code, index);
  }
}

void ReadObjects(const JsonFields& top, RecordingIndex& index) {
  for (size_t i = 0; i < top.OptionalArray("objects").size(); ++i) {
    const JsonFields object = top.Element("objects", i);
    SceneObject o;
    o.kind = object.String("kind");
    const auto position = object.OptionalVector2("position");
    const auto half = object.OptionalVector2("half_extent");
    if (!position) object.Fail("position", "is required");
    if (!half || half->minCoeff() < 0.0) object.Fail("half_extent", "must be two numbers >= 0");
    o.position = *position;
    o.half_extent = *half;
    o.yaw_deg = object.OptionalNumber("yaw_deg").value_or(0.0);
    o.height = object.Number("height");
    if (o.height < 0.0) object.Fail("height", "must not be negative");
    index.objects.push_back(o);
  }
}

void ReadRecordingJson(const fs::path& file, const ReaderOptions& options, RecordingIndex& index) {
  const nlohmann::json document = ReadJsonFile(file);
  const JsonFields top(document, file.string(), "");
  CheckVersion(top);
  index.dataset = top.String("dataset");
  if (const auto name = top.OptionalString("name"); name && !name->empty()) index.name = *name;
  index.sensor = top.OptionalString("sensor").value_or("");
  if (index.sensor.empty()) index.sensor = "unknown";
  index.intrinsics = IntrinsicsOf(top.Object("intrinsics"));
  if (options.intrinsics) {
    // An override without a size keeps the file's: the images are what they are.
    const Intrinsics from_file = *index.intrinsics;
    index.intrinsics = *options.intrinsics;
    if (index.intrinsics->width <= 0 || index.intrinsics->height <= 0) {
      index.intrinsics->width = from_file.width;
      index.intrinsics->height = from_file.height;
    }
  }
  index.camera_to_world = ExtrinsicsOf(top);
  if (top.String("depth_unit") != "mm") top.Fail("depth_unit", "must be \"mm\"");
  index.depth_scale = 0.001;
  index.sequence_kind = top.OptionalString("sequence_kind").value_or("");
  ReadPersons(top, index);
  ReadObjects(top, index);
}

}  // namespace

RecordingIndex IndexTessera(const fs::path& folder, const ReaderOptions& options) {
  readers::RequireFolder(folder, "Tessera");
  RecordingIndex index;
  index.format = RecordingFormat::kTessera;
  index.root = folder;
  index.name = readers::FolderName(folder);
  ReadRecordingJson(folder / "recording.json", options, index);
  if (!fs::is_directory(folder / "depth")) throw InputError(folder / "depth", "folder is missing");
  tessera_format::FrameFiles files;
  files.rgb = fs::is_directory(folder / "rgb");
  files.masks = fs::is_directory(folder / "masks");
  index.frames = tessera_format::ReadGroundTruth(folder / "ground_truth.jsonl", index, files);
  return index;
}

}  // namespace tessera
