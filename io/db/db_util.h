#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/types/camera.h"
#include "core/types/ground_truth.h"
#include "io/db/project_database.h"
#include "io/readers/recording.h"

struct sqlite3;

// Helpers shared by the project database's source files; not part of its interface.
namespace tessera::db {

// The texts stored in the database are the names ToString gives (the CLI's --format names too):
// renaming one needs a migration.
RecordingFormat ParseFormatCode(std::string_view code);  // throws on a damaged value
DetectionSource ParseSourceCode(std::string_view code);
std::optional<VoteValue> ParseVoteCode(std::string_view code);  // empty for NULL text ""
DetectionReview ParseReviewCode(std::string_view code);         // throws on a damaged value

// Camera-to-world as a JSON array of 16 numbers, row by row, printed to round-trip exactly.
std::string ExtrinsicsToJson(const CameraToWorld& matrix);
CameraToWorld ExtrinsicsFromJson(std::string_view json);

// Ids by name; empty when there is none.
std::optional<int64_t> FindPersonId(sqlite3* db, const std::string& code);
std::optional<int64_t> FindAttributeId(sqlite3* db, const std::string& name);
std::optional<int64_t> FindAnnotatorId(sqlite3* db, const std::string& name);

// Codes (persons, subjects, tracks) are shown in tables, CSV files and HDF5 strings: an
// InputError for an empty one or one with blanks or control characters, which would make two
// codes look alike. `what` names the kind ("person").
void CheckCode(const std::filesystem::path& project, const std::string& what,
               const std::string& code);

// An exception for a value in the file that this build never writes: the project is damaged.
[[noreturn]] void ThrowDamaged(std::string_view what);

}  // namespace tessera::db
