#include "io/db/db_util.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/util/error.h"
#include "io/db/sqlite_handle.h"

namespace tessera::db {
namespace {

std::optional<int64_t> FindId(sqlite3* db, std::string_view sql, const std::string& key) {
  sqlite::Statement find(db, sql);
  find.Bind(1, key);
  if (!find.Step()) return std::nullopt;
  return find.Int(0);
}

}  // namespace

void ThrowDamaged(std::string_view what) {
  throw std::runtime_error("damaged project database: " + std::string(what));
}

RecordingFormat ParseFormatCode(std::string_view code) {
  // The stored codes are the `--format` names (ToString), so the file and the CLI agree.
  for (const auto format :
       {RecordingFormat::kTum, RecordingFormat::kCad60, RecordingFormat::kSrl,
        RecordingFormat::kPcd, RecordingFormat::kGrabber, RecordingFormat::kTessera}) {
    if (code == ToString(format)) return format;
  }
  ThrowDamaged("unknown recording format '" + std::string(code) + "'");
}

DetectionSource ParseSourceCode(std::string_view code) {
  for (const auto source :
       {DetectionSource::kGroundTruth, DetectionSource::kDetector, DetectionSource::kManual}) {
    if (code == ToString(source)) return source;
  }
  ThrowDamaged("unknown detection source '" + std::string(code) + "'");
}

std::optional<VoteValue> ParseVoteCode(std::string_view code) {
  if (code.empty()) return std::nullopt;
  for (const auto value : {VoteValue::kYes, VoteValue::kNo, VoteValue::kUnsure}) {
    if (code == ToString(value)) return value;
  }
  ThrowDamaged("unknown vote value '" + std::string(code) + "'");
}

DetectionReview ParseReviewCode(std::string_view code) {
  for (const auto review : {DetectionReview::kAccepted, DetectionReview::kRejected}) {
    if (code == ToString(review)) return review;
  }
  ThrowDamaged("unknown detection review '" + std::string(code) + "'");
}

void CheckCode(const std::filesystem::path& project, const std::string& what,
               const std::string& code) {
  if (code.empty()) throw InputError(project, "a " + what + " code cannot be empty");
  const bool plain = std::none_of(code.begin(), code.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f || c == ' ';
  });
  if (!plain) {
    throw InputError(project, what + " code '" + code + "' holds blanks or control characters");
  }
}

std::string ExtrinsicsToJson(const CameraToWorld& matrix) {
  nlohmann::json values = nlohmann::json::array();
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) values.push_back(matrix(row, col));
  }
  return values.dump();
}

CameraToWorld ExtrinsicsFromJson(std::string_view json) {
  const auto values = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!values.is_array() || values.size() != 16) ThrowDamaged("camera_to_world is not 16 numbers");
  CameraToWorld matrix;
  for (int i = 0; i < 16; ++i) {
    const auto& value = values[static_cast<size_t>(i)];
    if (!value.is_number()) ThrowDamaged("camera_to_world is not 16 numbers");
    matrix(i / 4, i % 4) = value.get<double>();
  }
  return matrix;
}

std::optional<int64_t> FindPersonId(sqlite3* db, const std::string& code) {
  return FindId(db, "SELECT id FROM persons WHERE code = ?1", code);
}

std::optional<int64_t> FindAttributeId(sqlite3* db, const std::string& name) {
  return FindId(db, "SELECT id FROM attributes WHERE name = ?1", name);
}

std::optional<int64_t> FindAnnotatorId(sqlite3* db, const std::string& name) {
  return FindId(db, "SELECT id FROM annotators WHERE name = ?1", name);
}

}  // namespace tessera::db
