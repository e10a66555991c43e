#include "tests/io/db/db_test_util.h"

#include <sqlite3.h>

#include <fstream>

#include "io/db/migrations.h"
#include "io/db/sqlite_handle.h"

namespace tessera::testing {

void CreateProjectAtVersion(const std::filesystem::path& path, int version) {
  auto db = sqlite::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  sqlite::Exec(db.get(), "PRAGMA journal_mode = WAL");
  sqlite::Transaction transaction(db.get());
  sqlite::Exec(db.get(), "PRAGMA application_id = " + std::to_string(db::kApplicationId));
  db::ApplyMigrations(db.get(), 0, version);
  transaction.Commit();
}

void RunSql(const std::filesystem::path& path, const std::string& sql) {
  auto db = sqlite::Open(path, SQLITE_OPEN_READWRITE);
  sqlite::Exec(db.get(), sql);
}

RecordingIndex MakeIndex(const std::filesystem::path& root, const std::string& dataset, long frames,
                         const std::vector<std::string>& persons) {
  RecordingIndex index;
  index.format = RecordingFormat::kTessera;
  index.root = root;
  index.name = root.filename().string();
  index.dataset = dataset;
  index.sensor = "synthetic";
  index.intrinsics = Intrinsics{640, 480, 525.0, 525.0, 319.5, 239.5};
  index.camera_to_world = CameraToWorld::Identity();
  index.sequence_kind = "walk";
  for (const std::string& code : persons) index.persons.push_back({code, ""});
  for (long i = 0; i < frames; ++i) {
    FrameEntry entry;
    entry.index = i;
    entry.timestamp = 0.1 * static_cast<double>(i);
    const std::string stem = std::to_string(100000 + i).substr(1);
    entry.rgb = "rgb/" + stem + ".png";
    entry.depth = "depth/" + stem + ".png";
    entry.mask = "masks/" + stem + ".png";
    for (size_t p = 0; p < persons.size(); ++p) {
      PersonObservation observation;
      observation.person_code = persons[p];
      observation.box = PixelBox{10, 20, 110, 320};
      observation.centroid_world = Eigen::Vector3d(3.0, 1.0 + static_cast<double>(p), 0.9);
      observation.head_top_world = Eigen::Vector3d(3.0, 1.0 + static_cast<double>(p), 1.8);
      observation.visible_fraction = 0.75;
      observation.orientation_deg = 90.0;
      Hand hand;
      hand.side = "left";
      hand.world = Eigen::Vector3d(2.9, 1.2, 1.0);
      hand.pixel = Eigen::Vector2d(50, 60);
      observation.hands.push_back(hand);
      entry.persons.push_back(observation);
    }
    index.frames.push_back(entry);
  }
  return index;
}

int64_t CountRows(sqlite3* db, const std::string& sql) {
  sqlite::Statement count(db, sql);
  count.Step();
  return count.Int(0);
}

void WriteFrameFiles(const RecordingIndex& index, const std::filesystem::path& root) {
  for (const FrameEntry& entry : index.frames) {
    for (const auto* file : {&entry.rgb, &entry.depth, &entry.mask, &entry.cloud}) {
      if (file->empty()) continue;
      std::filesystem::create_directories((root / *file).parent_path());
      std::ofstream(root / *file).put('x');
    }
  }
}

}  // namespace tessera::testing
