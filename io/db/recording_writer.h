#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera::db {

// Checks what can be checked of an index without the database (before any transaction).
void ValidateIndex(const RecordingIndex& index);

// Stores one recording and everything that comes with it. Runs inside the caller's write
// transaction; statements are prepared once and reused for every frame.
class RecordingWriter {
 public:
  RecordingWriter(sqlite3* db, const RecordingIndex& index, const RecordingImport& import);
  int64_t Store();

 private:
  struct Track {
    int64_t id = 0;
    std::optional<int64_t> person_id;
  };

  void RefuseReimport();
  int64_t InsertRecording();
  void ResolveDeclaredPersons();
  int64_t ResolvePerson(const std::string& raw_code, const std::optional<std::string>& raw_subject);
  int64_t ResolveSubject(const std::string& code);
  std::optional<int64_t> TrackFor(const PersonObservation& observation,
                                  std::optional<int64_t> person_id);
  void InsertFrame(const FrameEntry& entry);
  // Camera-frame ground truth is converted with the recording's extrinsics; without them it is
  // kept as given (coordinates = 'camera'): a made-up transform would put wrong numbers in world
  // columns.
  void InsertDetection(int64_t frame_id, const PersonObservation& given, bool frame_has_mask);
  std::optional<int> MaskValue(const std::string& raw_code) const;
  void InsertHands(int64_t detection_id, const std::vector<Hand>& hands);
  void InsertSceneObjects();
  void InsertLabels();
  void InsertTrueAttributes();
  int64_t AttributeId(const std::string& name);
  // Inserts one label unless the same one is there; refuses a different value already there.
  // Both statements take ?1 person, ?2 attribute, then ?3 source when `source` is given; `insert`
  // takes the value last.
  void InsertUniqueLabel(sqlite::Statement& insert, sqlite::Statement& existing,
                         const std::string& raw_code, const std::string& attribute, int value,
                         const std::optional<std::string>& source);

  sqlite3* db_;
  const RecordingIndex& index_;
  const RecordingImport& import_;
  std::optional<CameraToWorld> camera_to_world_;
  int64_t recording_id_ = 0;
  std::unordered_map<std::string, int64_t> persons_;  // raw code -> id
  std::unordered_map<std::string, Track> tracks_;     // track name -> track
  std::unordered_map<std::string, int64_t> attributes_;
  sqlite::Statement insert_frame_;
  sqlite::Statement insert_detection_;
  sqlite::Statement insert_hand_;
};

}  // namespace tessera::db
