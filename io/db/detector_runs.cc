// ProjectDatabase: what `tessera detect` stores, and the scene objects detection is judged by.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <unordered_map>

#include "core/tracking/track_inheritance.h"
#include "core/util/error.h"
#include "io/db/db_util.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace {

struct OldTrack {
  int64_t id = 0;
  std::string name;
  std::optional<int64_t> person_id;
  std::string person_code;
  tracking::TrackTrace trace;
};

// The recording's detector tracks that carry a person, with their head tops by frame.
std::vector<OldTrack> AssignedDetectorTracks(sqlite3* db, int64_t recording_id) {
  sqlite::Statement select(db, R"sql(
    SELECT t.id, t.name, t.person_id, p.code, d.frame_id, d.head_x, d.head_y, d.head_z
    FROM tracks t JOIN persons p ON p.id = t.person_id
    JOIN detections d ON d.track_id = t.id
    WHERE t.recording_id = ?1 AND t.source = 'detector' AND d.head_x IS NOT NULL
    ORDER BY t.id, d.id)sql");
  select.Bind(1, recording_id);
  std::vector<OldTrack> tracks;
  while (select.Step()) {
    if (tracks.empty() || tracks.back().id != select.Int(0)) {
      tracks.push_back({select.Int(0), select.Text(1), select.Int(2), select.Text(3), {}});
    }
    tracks.back().trace.heads.emplace_back(
        select.Int(4), Eigen::Vector3d(select.Double(5), select.Double(6), select.Double(7)));
  }
  return tracks;
}

std::vector<tracking::TrackTrace> NewTraces(const DetectorRun& run) {
  std::vector<tracking::TrackTrace> traces(static_cast<size_t>(run.tracks));
  for (const DetectorDetectionRow& d : run.detections) {
    if (d.track < 0 || !d.observation.head_top_world) continue;
    traces[static_cast<size_t>(d.track)].heads.emplace_back(d.frame_id,
                                                            *d.observation.head_top_world);
  }
  return traces;
}

std::string TrackName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "detector_%03d", index + 1);
  return name;
}

void CheckRun(const DetectorRun& run, const std::filesystem::path& where) {
  if (run.detector != "own" && run.detector != "pcl")
    throw std::invalid_argument("StoreDetectorRun: unknown detector " + run.detector);
  for (const DetectorDetectionRow& d : run.detections) {
    if (d.track < -1 || d.track >= run.tracks)
      throw std::invalid_argument("StoreDetectorRun: a detection names an unknown track");
    if (!d.observation.head_top_world)
      throw InputError(where, "a detector detection has no head top");
  }
}

class RunWriter {
 public:
  RunWriter(sqlite3* db, const DetectorRun& run) : db_(db), run_(run) {}

  int64_t InsertRun() {
    sqlite::Statement insert(db_, R"sql(
      INSERT INTO detector_runs (recording_id, detector, model_file, options, detections, tracks,
                                 created_at)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')))sql");
    insert.Bind(1, run_.recording_id)
        .Bind(2, run_.detector)
        .Bind(3, run_.model_file)
        .Bind(4, run_.options_json)
        .Bind(5, static_cast<int64_t>(run_.detections.size()))
        .Bind(6, run_.tracks)
        .Run();
    return sqlite::LastInsertId(db_);
  }

  std::vector<int64_t> InsertTracks(const std::vector<std::optional<int64_t>>& persons) {
    sqlite::Statement insert(db_, R"sql(
      INSERT INTO tracks (recording_id, name, person_id, source) VALUES (?1, ?2, ?3, 'detector'))sql");
    std::vector<int64_t> ids;
    for (int t = 0; t < run_.tracks; ++t) {
      insert.Bind(1, run_.recording_id)
          .Bind(2, TrackName(t))
          .Bind(3, persons[static_cast<size_t>(t)])
          .Run();
      ids.push_back(sqlite::LastInsertId(db_));
    }
    return ids;
  }

  void InsertDetections(const std::vector<int64_t>& track_ids,
                        const std::vector<std::optional<int64_t>>& persons) {
    sqlite::Statement insert(db_, R"sql(
      INSERT INTO detections (frame_id, source, person_id, track_id, coordinates, box_x0, box_y0,
                              box_x1, box_y1, head_x, head_y, head_z, centroid_x, centroid_y,
                              centroid_z, distance, bearing_deg, score, silhouette)
      VALUES (?1, 'detector', ?2, ?3, 'world', ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14,
              ?15, ?16, ?17))sql");
    sqlite::Statement hand(db_, R"sql(
      INSERT INTO hands (detection_id, side, x, y, z, u, v, confidence)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8))sql");
    for (const DetectorDetectionRow& d : run_.detections) {
      const PersonObservation& o = d.observation;
      insert.Bind(1, d.frame_id);
      if (d.track >= 0) {
        insert.Bind(2, persons[static_cast<size_t>(d.track)])
            .Bind(3, track_ids[static_cast<size_t>(d.track)]);
      }
      if (o.box) insert.Bind(4, o.box->x0).Bind(5, o.box->y0).Bind(6, o.box->x1).Bind(7, o.box->y1);
      const Eigen::Vector3d& head = *o.head_top_world;
      insert.Bind(8, head.x()).Bind(9, head.y()).Bind(10, head.z());
      if (o.centroid_world) {
        const Eigen::Vector3d& c = *o.centroid_world;
        insert.Bind(11, c.x()).Bind(12, c.y()).Bind(13, c.z());
        insert.Bind(14, c.head<2>().norm())
            .Bind(15, std::atan2(c.y(), c.x()) * 180.0 / std::numbers::pi);
      }
      insert.Bind(16, d.score).BindBlob(17, d.silhouette).Run();
      const int64_t id = sqlite::LastInsertId(db_);
      for (const Hand& h : o.hands) {
        hand.Bind(1, id).Bind(2, h.side);
        if (h.world) hand.Bind(3, h.world->x()).Bind(4, h.world->y()).Bind(5, h.world->z());
        if (h.pixel) hand.Bind(6, h.pixel->x()).Bind(7, h.pixel->y());
        hand.Bind(8, h.confidence).Run();
      }
    }
  }

  // Counts of what the previous run left, then removed (ground truth and manual rows stay).
  std::pair<int64_t, int64_t> RemovePrevious() {
    sqlite::Statement count(db_, R"sql(
      SELECT (SELECT count(*) FROM detections d JOIN frames f ON f.id = d.frame_id
              WHERE f.recording_id = ?1 AND d.source = 'detector'),
             (SELECT count(*) FROM tracks WHERE recording_id = ?1 AND source = 'detector'))sql");
    count.Bind(1, run_.recording_id);
    count.Step();
    const std::pair<int64_t, int64_t> removed{count.Int(0), count.Int(1)};
    count.Reset();
    sqlite::Statement detections(db_, R"sql(
      DELETE FROM detections WHERE source = 'detector'
      AND frame_id IN (SELECT id FROM frames WHERE recording_id = ?1))sql");
    detections.Bind(1, run_.recording_id).Run();
    sqlite::Statement tracks(db_,
                             "DELETE FROM tracks WHERE recording_id = ?1 AND source = 'detector'");
    tracks.Bind(1, run_.recording_id).Run();
    return removed;
  }

 private:
  sqlite3* db_;
  const DetectorRun& run_;
};

}  // namespace

DetectorRunStored ProjectDatabase::StoreDetectorRun(const DetectorRun& run, bool force) {
  CheckRun(run, path_);
  DetectorRunStored stored;
  Write([&] {
    sqlite::Statement recording(db_, "SELECT 1 FROM recordings WHERE id = ?1");
    recording.Bind(1, run.recording_id);
    if (!recording.Step())
      throw InputError(path_, "there is no recording " + std::to_string(run.recording_id));
    const std::vector<OldTrack> old = AssignedDetectorTracks(db_, run.recording_id);
    std::vector<tracking::TrackTrace> old_traces;
    for (const OldTrack& t : old) old_traces.push_back(t.trace);
    const tracking::Inheritance inheritance = tracking::InheritTracks(old_traces, NewTraces(run));
    std::vector<std::optional<int64_t>> persons(static_cast<size_t>(run.tracks));
    for (int t = 0; t < run.tracks; ++t) {
      const int parent = inheritance.parent[static_cast<size_t>(t)];
      if (parent < 0) continue;
      persons[static_cast<size_t>(t)] = old[static_cast<size_t>(parent)].person_id;
      stored.inherited.emplace_back(TrackName(t), old[static_cast<size_t>(parent)].person_code);
    }
    for (const size_t lost : inheritance.lost)
      stored.dropped_persons.push_back(old[lost].person_code);
    if (!stored.dropped_persons.empty() && !force) {
      std::string names;
      for (const size_t lost : inheritance.lost)
        names += (names.empty() ? "" : ", ") + old[lost].name + " (" + old[lost].person_code + ")";
      throw InputError("recording " + std::to_string(run.recording_id),
                       "detecting again would drop the persons of tracks no new track overlaps: " +
                           names + "; give --force to detect anyway");
    }
    RunWriter writer(db_, run);
    std::tie(stored.replaced_detections, stored.replaced_tracks) = writer.RemovePrevious();
    stored.run_id = writer.InsertRun();
    const std::vector<int64_t> track_ids = writer.InsertTracks(persons);
    writer.InsertDetections(track_ids, persons);
    stored.detections = static_cast<int64_t>(run.detections.size());
    stored.tracks = run.tracks;
  });
  return stored;
}

std::vector<SceneObject> ProjectDatabase::SceneObjects(int64_t recording_id) const {
  sqlite::Statement select(reader(), R"sql(
    SELECT kind, x, y, half_x, half_y, yaw_deg, height FROM scene_objects
    WHERE recording_id = ?1 ORDER BY id)sql");
  select.Bind(1, recording_id);
  std::vector<SceneObject> objects;
  while (select.Step()) {
    SceneObject o;
    o.kind = select.Text(0);
    o.position = {select.Double(1), select.Double(2)};
    o.half_extent = {select.Double(3), select.Double(4)};
    o.yaw_deg = select.Double(5);
    o.height = select.Double(6);
    objects.push_back(o);
  }
  return objects;
}

}  // namespace tessera
