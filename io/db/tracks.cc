// ProjectDatabase: the curator's edits of tracks (merge, split, rename) and detection reviews.
#include <string>

#include "core/util/error.h"
#include "io/db/db_util.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace {

struct TrackInfo {
  int64_t id = 0;
  std::optional<int64_t> person_id;
  std::string source;
};

TrackInfo TrackOrThrow(sqlite3* db, const std::filesystem::path& project, int64_t recording_id,
                       const std::string& name) {
  sqlite::Statement recording(db, "SELECT 1 FROM recordings WHERE id = ?1");
  recording.Bind(1, recording_id);
  if (!recording.Step()) {
    throw InputError(project,
                     "there is no recording " + std::to_string(recording_id) + " in the project");
  }
  sqlite::Statement find(
      db, "SELECT id, person_id, source FROM tracks WHERE recording_id = ?1 AND name = ?2");
  find.Bind(1, recording_id).Bind(2, name);
  if (!find.Step()) {
    throw InputError(project, "recording " + std::to_string(recording_id) + " has no track '" +
                                  name + "' (see 'tessera tracks list')");
  }
  return {find.Int(0), find.OptInt(1), find.Text(2)};
}

void CheckNewTrackName(sqlite3* db, const std::filesystem::path& project, int64_t recording_id,
                       const std::string& name) {
  db::CheckCode(project, "track", name);
  sqlite::Statement taken(db, "SELECT 1 FROM tracks WHERE recording_id = ?1 AND name = ?2");
  taken.Bind(1, recording_id).Bind(2, name);
  if (taken.Step()) {
    throw InputError(project, "recording " + std::to_string(recording_id) + " has a track '" +
                                  name + "' already");
  }
}

std::string PersonCode(sqlite3* db, int64_t person_id) {
  sqlite::Statement code(db, "SELECT code FROM persons WHERE id = ?1");
  code.Bind(1, person_id).Step();
  return code.Text(0);
}

}  // namespace

void ProjectDatabase::MergeTracks(int64_t recording_id, const std::string& kept,
                                  const std::string& absorbed) {
  Write([&] {
    const TrackInfo k = TrackOrThrow(db_, path_, recording_id, kept);
    const TrackInfo a = TrackOrThrow(db_, path_, recording_id, absorbed);
    const std::string refusal = "cannot merge track '" + absorbed + "' into '" + kept + "': ";
    if (k.id == a.id) throw InputError(path_, "cannot merge track '" + kept + "' with itself");
    if (k.source != a.source) {
      throw InputError(path_, refusal + "one is " + k.source + ", the other " + a.source);
    }
    if (k.person_id && a.person_id && *k.person_id != *a.person_id) {
      throw InputError(path_, refusal + "they are persons '" + PersonCode(db_, *k.person_id) +
                                  "' and '" + PersonCode(db_, *a.person_id) +
                                  "' (merge the persons, or assign one track first)");
    }
    // One person is one detection per frame: two detections of one frame are two humans.
    sqlite::Statement shared(db_, R"sql(
      SELECT f.frame_index FROM detections k JOIN detections a ON a.frame_id = k.frame_id
      JOIN frames f ON f.id = k.frame_id
      WHERE k.track_id = ?1 AND a.track_id = ?2 ORDER BY f.frame_index LIMIT 1)sql");
    shared.Bind(1, k.id).Bind(2, a.id);
    if (shared.Step()) {
      throw InputError(path_, refusal + "both are seen in frame " + std::to_string(shared.Int(0)) +
                                  ", so they are two people");
    }
    const std::optional<int64_t> person = k.person_id ? k.person_id : a.person_id;
    sqlite::Statement move(db_, "UPDATE detections SET track_id = ?1 WHERE track_id = ?2");
    move.Bind(1, k.id).Bind(2, a.id).Run();
    sqlite::Statement link(db_, "UPDATE tracks SET person_id = ?2 WHERE id = ?1");
    link.Bind(1, k.id).Bind(2, person).Run();
    sqlite::Statement detections(db_, "UPDATE detections SET person_id = ?2 WHERE track_id = ?1");
    detections.Bind(1, k.id).Bind(2, person).Run();
    sqlite::Statement remove(db_, "DELETE FROM tracks WHERE id = ?1");
    remove.Bind(1, a.id).Run();
  });
}

void ProjectDatabase::SplitTrack(int64_t recording_id, const std::string& track, long from_frame,
                                 const std::string& new_name) {
  Write([&] {
    const TrackInfo t = TrackOrThrow(db_, path_, recording_id, track);
    CheckNewTrackName(db_, path_, recording_id, new_name);
    sqlite::Statement count(db_, R"sql(
      SELECT count(*), coalesce(sum(f.frame_index >= ?2), 0) FROM detections d
      JOIN frames f ON f.id = d.frame_id WHERE d.track_id = ?1)sql");
    count.Bind(1, t.id).Bind(2, static_cast<int64_t>(from_frame)).Step();
    const int64_t all = count.Int(0), moving = count.Int(1);
    if (moving == 0 || moving == all) {
      throw InputError(
          path_, "track '" + track + "' has " + (moving == 0 ? "no detection" : "every detection") +
                     " from frame " + std::to_string(from_frame) + " on: nothing to split");
    }
    sqlite::Statement insert(
        db_,
        "INSERT INTO tracks (recording_id, name, person_id, source) VALUES (?1, ?2, NULL, ?3)");
    insert.Bind(1, recording_id).Bind(2, new_name).Bind(3, t.source).Run();
    const int64_t new_id = sqlite::LastInsertId(db_);
    // The moved part is somebody the curator has not named yet: no person, until assigned.
    sqlite::Statement move(db_, R"sql(
      UPDATE detections SET track_id = ?2, person_id = NULL
      WHERE track_id = ?1 AND frame_id IN (SELECT id FROM frames WHERE frame_index >= ?3
                                             AND recording_id = ?4))sql");
    move.Bind(1, t.id)
        .Bind(2, new_id)
        .Bind(3, static_cast<int64_t>(from_frame))
        .Bind(4, recording_id);
    move.Run();
  });
}

void ProjectDatabase::RenameTrack(int64_t recording_id, const std::string& track,
                                  const std::string& new_name) {
  Write([&] {
    const TrackInfo t = TrackOrThrow(db_, path_, recording_id, track);
    CheckNewTrackName(db_, path_, recording_id, new_name);
    sqlite::Statement rename(db_, "UPDATE tracks SET name = ?1 WHERE id = ?2");
    rename.Bind(1, new_name).Bind(2, t.id).Run();
  });
}

int64_t ProjectDatabase::ReviewDetections(const std::vector<int64_t>& detection_ids,
                                          std::optional<DetectionReview> review,
                                          const std::string& reviewer) {
  if (review) db::CheckCode(path_, "reviewer", reviewer);
  int64_t changed = 0;
  Write([&] {
    sqlite::Statement exists(db_, "SELECT review FROM detections WHERE id = ?1");
    sqlite::Statement set(db_, R"sql(
      UPDATE detections SET review = ?2, reviewed_by = ?3,
        reviewed_at = CASE WHEN ?2 IS NULL THEN NULL ELSE strftime('%Y-%m-%dT%H:%M:%SZ', 'now') END
      WHERE id = ?1)sql");
    const std::optional<std::string> text =
        review ? std::optional<std::string>(ToString(*review)) : std::nullopt;
    const std::optional<std::string> by =
        review ? std::optional<std::string>(reviewer) : std::nullopt;
    for (const int64_t id : detection_ids) {
      exists.Reset();
      exists.Bind(1, id);
      if (!exists.Step()) {
        throw InputError(path_, "there is no detection " + std::to_string(id) + " in the project");
      }
      const std::optional<std::string> before =
          exists.IsNull(0) ? std::nullopt : std::optional<std::string>(exists.Text(0));
      if (before == text) continue;
      set.Reset();
      set.Bind(1, id).Bind(2, text).Bind(3, by).Run();
      ++changed;
    }
  });
  return changed;
}

}  // namespace tessera
