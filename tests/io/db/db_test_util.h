#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/db/project_database.h"

namespace tessera::testing {

// A project file at an older schema `version`, as an older Tessera would have created it.
void CreateProjectAtVersion(const std::filesystem::path& path, int version);

// Runs SQL on the file directly, bypassing ProjectDatabase (to fake other writers).
void RunSql(const std::filesystem::path& path, const std::string& sql);

// A recording of `frames` frames under `root` (files are not created) in which each listed person
// is seen in every frame, with a box, a world centroid and head, and one hand.
RecordingIndex MakeIndex(const std::filesystem::path& root, const std::string& dataset, long frames,
                         const std::vector<std::string>& persons);

// The first column of the first row `sql` gives (a count).
int64_t CountRows(sqlite3* db, const std::string& sql);

// Creates the files MakeIndex's frames name (empty files are enough for relink).
void WriteFrameFiles(const RecordingIndex& index, const std::filesystem::path& root);

}  // namespace tessera::testing
