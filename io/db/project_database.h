#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/types/camera.h"
#include "core/types/ground_truth.h"
#include "io/readers/recording.h"

struct sqlite3;

namespace tessera {

// A recording as the project stores it.
struct RecordingRow {
  int64_t id = 0;
  RecordingFormat format = RecordingFormat::kTessera;
  std::filesystem::path root;
  std::string name;
  std::string dataset;
  std::string sensor;
  std::optional<Intrinsics> intrinsics;
  std::optional<CameraToWorld> camera_to_world;
  std::string extrinsics_source;  // "recording", "floor_fit" or "" (none)
  std::string sequence_kind;
  bool frames_are_crops = false;
  double depth_scale = 0.001;
  std::string fingerprint;
  std::string imported_at;  // ISO 8601 UTC
  int64_t frame_count = 0;

  FrameSource Source() const;
};

struct FrameRow {
  int64_t id = 0;
  int64_t recording_id = 0;
  FrameEntry entry;  // paths relative to the recording root; persons not filled
  int persons = 0;   // number of detections in the frame
};

// A person as the project stores it (codes with the import prefix applied).
struct PersonRow {
  int64_t id = 0;
  std::string code;
  std::string subject;
  std::string dataset;
  std::optional<int64_t> first_recording_id;
};

struct AttributeRow {
  int64_t id = 0;
  std::string name;
  std::string description;
};

enum class VoteValue { kYes, kNo, kUnsure };
const char* ToString(VoteValue value);  // "yes", "no", "unsure": the text stored in votes.value

// The curator's decision on a detection (docs/studio.md, Review); a rejected one is left out of
// the export.
enum class DetectionReview { kAccepted, kRejected };
const char* ToString(DetectionReview review);  // "accepted", "rejected": detections.review
// Parses a reviewer's word (accept, accepted, reject, rejected); InputError otherwise.
DetectionReview ParseDetectionReview(const std::string& text);

// One entry of a vote's history (table vote_history, written by triggers).
struct VoteChange {
  std::string person_code;
  std::string attribute;
  std::string annotator;
  std::optional<VoteValue> old_value;  // empty: first vote
  std::optional<VoteValue> new_value;  // empty: vote withdrawn
  std::string changed_at;              // ISO 8601 UTC
};

// A current vote (table votes).
struct VoteRow {
  std::string person_code;
  std::string attribute;
  std::string annotator;
  VoteValue value = VoteValue::kUnsure;
  std::string updated_at;  // ISO 8601 UTC
};

// One line of a votes import: set `value`, or withdraw the vote when it is empty ("none").
struct VoteEdit {
  std::string annotator;
  std::string person_code;
  std::string attribute;
  std::optional<VoteValue> value;
  long line = 0;  // line of the CSV file, for error messages; 0 when not from a file
};

struct VoteEditCounts {
  int64_t set = 0, changed = 0, withdrawn = 0, unchanged = 0;
};

// A decided label of a person: an adjudication, a reference label of an imported dataset or a
// synthetic person's true attribute.
struct Decision {
  std::string person_code;
  std::string attribute;
  int value = 0;       // 1 yes, 0 no
  std::string source;  // adjudications: the adjudicator ("" when unknown); reference: its source
  std::string note;    // adjudications only
  std::string decided_at;  // adjudications only, ISO 8601 UTC
};

// An evaluation (or any run whose results the report and failure browser read): table
// experiments. Options and results are JSON object texts.
struct ExperimentRow {
  int64_t id = 0;
  std::string name;  // unique in the project
  std::string kind;  // "evaluate"
  std::string options_json = "{}";
  std::string dataset_file;
  std::string results_json = "{}";
  std::string created_at;  // ISO 8601 UTC
};

// One prediction of an experiment (table predictions): a test sample of one round of one cell.
struct PredictionRow {
  std::string cell;    // e.g. "ours/ycbcr/seq1"
  int run = 0;         // the round
  int64_t sample = 0;  // row of /samples in the experiment's dataset file
  std::string attribute;
  std::string person_code;  // empty when the person is no longer in the project
  std::optional<int64_t> detection_id;
  bool train = false;  // split
  int label = 0;
  int predicted = 0;
  double score = 0.0;  // the classifier's signed confidence
};

struct TrackRow {
  int64_t id = 0;
  int64_t recording_id = 0;
  std::string name;
  std::string person_code;  // empty when unassigned
  DetectionSource source = DetectionSource::kGroundTruth;
  int64_t detections = 0;
};

struct PersonStats {
  PersonRow person;
  int64_t tracks = 0, detections = 0, votes = 0;
};

// `observation.camera_frame` is true when the recording had no extrinsics and the ground truth
// came in the camera frame (kept as given). A centroid known in x/y only (SRL crop poses) has
// z = NaN.
struct DetectionRow {
  int64_t id = 0;
  int64_t frame_id = 0;
  DetectionSource source = DetectionSource::kGroundTruth;
  std::string person_code;  // empty when not assigned to a person
  std::string track;
  PersonObservation observation;  // world frame
  std::optional<double> bearing_deg;
  std::optional<double> score;
  std::optional<int> mask_value;  // the person's value in the frame's instance mask, when known
  // Detector detections: the silhouette M, run-length encoded (detection::EncodeRunLength).
  std::vector<uint8_t> silhouette;
  std::optional<DetectionReview> review;  // none: not reviewed
};

struct FrameFilter {
  std::optional<int64_t> recording_id;
  std::optional<int> sequence;
  std::optional<long> first_index;  // inclusive
  std::optional<long> last_index;   // inclusive
  std::optional<std::string> person_code;
  bool with_persons_only = false;
  std::optional<int64_t> limit;
};

struct ProjectSummary {
  int schema_version = 0;  // of the file: as opened, or the latest once a write migrated it
  int64_t recordings = 0, frames = 0, persons = 0, subjects = 0, tracks = 0, detections = 0;
  int64_t hands = 0, annotators = 0, attributes = 0, votes = 0, reference_labels = 0;
};

// One detection of a `tessera detect` run, ready to be stored (source `detector`).
struct DetectorDetectionRow {
  int64_t frame_id = 0;
  int track = -1;  // index into the run's tracks, -1 = none (an unconfirmed track's detection)
  PersonObservation observation;  // box, head top, centroid, distance, hands with confidence
  double score = 0.0;
  std::vector<uint8_t> silhouette;  // run-length encoded (detection::EncodeRunLength)
};

// Everything one detector run found in one recording; stored in one transaction.
struct DetectorRun {
  int64_t recording_id = 0;
  std::string detector;  // "own" or "pcl"
  std::string model_file;
  std::string options_json = "{}";
  int tracks = 0;
  std::vector<DetectorDetectionRow> detections;
};

struct DetectorRunStored {
  int64_t run_id = 0;
  int64_t detections = 0, tracks = 0;
  int64_t replaced_detections = 0, replaced_tracks = 0;  // of the previous run, now removed
  // New tracks that took over the person of an old one (docs/detection.md, re-running), and the
  // persons of old tracks that no new track overlapped (stored only with `force`).
  std::vector<std::pair<std::string, std::string>> inherited;  // (new track, person code)
  std::vector<std::string> dropped_persons;
};

// What the import job adds to a recording's index before it is stored.
struct RecordingImport {
  std::string person_prefix;                     // prepended to every person code of the recording
  std::optional<CameraToWorld> camera_to_world;  // overrides the index's (floor fit)
  std::string extrinsics_source;
  std::string fingerprint;  // identifies the folder's content, to make re-import a no-op
};

// The project database (docs/design.md, Project database). One SQLite file, WAL mode, foreign keys
// on, busy timeout, so the GUI and CLI jobs can share it.
//
// Transaction rules: every public write method is one `BEGIN IMMEDIATE` transaction (a deferred one
// that upgrades fails with SQLITE_BUSY_SNAPSHOT, which no timeout cures). Pending schema migrations
// run inside the first write transaction, so a command that fails leaves the file as it was.
// Opening never writes: a read-only handle to an older schema migrates an in-memory copy.
class ProjectDatabase {
 public:
  // kSnapshot: how the shards of a sharded job read a project (docs/scaling.md): SQLite's
  // immutable=1, no locks and no -wal or -shm files, so that many nodes can read one file over a
  // network filesystem, where WAL's shared memory does not work. The file must not change while
  // they read it; one with a write-ahead log beside it (a program has it open) is refused.
  enum class Access { kRead, kWrite, kSnapshot };
  using FileId = std::pair<uint64_t, uint64_t>;  // device and inode

  // Creates a new project at `path`; InputError if the file exists or the folder is missing.
  static void Create(const std::filesystem::path& path);
  // Opens an existing project. InputError when the file is missing, not SQLite, not a Tessera
  // project, or written by a newer schema than this build knows.
  static ProjectDatabase Open(const std::filesystem::path& path, Access access);
  // The newest schema version this build knows (PRAGMA user_version after all migrations).
  static int LatestSchemaVersion();

  ProjectDatabase(ProjectDatabase&&) noexcept;
  ProjectDatabase& operator=(ProjectDatabase&&) noexcept;
  ~ProjectDatabase();

  const std::filesystem::path& path() const { return path_; }
  int SchemaVersion() const;  // of the file as opened (before pending migrations)

  // Runs `body`, whose reads then all see one snapshot of the project: writers that commit
  // meanwhile are seen by none or all of them (labels from votes, persons and decisions).
  void ReadSnapshot(const std::function<void()>& body) const;

  // --- recordings and frames ---
  // Stores the recording, its frames, persons, tracks, ground-truth detections and hands,
  // reference labels and true attributes in one transaction. Refuses (InputError) a person code
  // that exists from another dataset. Returns the new recording id.
  int64_t AddRecording(const RecordingIndex& index, const RecordingImport& import);
  // The same for several recordings in one transaction: all are stored or none. Returns their ids.
  std::vector<int64_t> AddRecordings(
      const std::vector<std::pair<const RecordingIndex*, RecordingImport>>& recordings);
  std::optional<int64_t> FindRecordingByFingerprint(const std::string& fingerprint) const;
  std::vector<RecordingRow> Recordings() const;
  RecordingRow Recording(int64_t id) const;  // InputError when there is none
  // Moves the recording's root; InputError unless every frame's files exist under the new root.
  void RelinkRecording(int64_t id, const std::filesystem::path& new_root);
  std::vector<FrameRow> Frames(const FrameFilter& filter) const;
  FrameRow FrameAt(int64_t recording_id, long index) const;  // InputError when there is none
  std::vector<DetectionRow> Detections(int64_t frame_id) const;

  // --- persons, attributes, annotators, votes ---
  std::vector<PersonRow> Persons() const;
  std::vector<AttributeRow> Attributes() const;
  // Adds an annotator, or returns the id of the one of that name.
  int64_t AddAnnotator(const std::string& name);
  // Casts or changes a vote; the change is kept in vote_history. InputError for an unknown person,
  // attribute or annotator.
  void SetVote(const std::string& person_code, const std::string& attribute,
               const std::string& annotator, VoteValue value);
  // Removes a vote (kept in vote_history as withdrawn); false when there was none.
  bool WithdrawVote(const std::string& person_code, const std::string& attribute,
                    const std::string& annotator);
  // Oldest first.
  std::vector<VoteChange> VoteHistory(const std::string& person_code) const;
  // Every current vote, ordered by person code, attribute id, annotator name.
  std::vector<VoteRow> Votes() const;
  // Applies every edit in one transaction (votes import): all or none. Unknown annotators are
  // created; an unknown person or attribute throws InputError naming it (and edit.line when set).
  // Returns how many votes were set, changed, withdrawn, and left as they were.
  VoteEditCounts ApplyVoteEdits(const std::vector<VoteEdit>& edits);

  // Adds a lab's own attribute. InputError unless `name` is safe as an HDF5 name
  // ([a-z][a-z0-9_]{0,62}) and new.
  int64_t AddAttribute(const std::string& name, const std::string& description);

  // --- persons (io/db/persons.cc) ---
  // Links a track of a recording to a person (and every detection of the track); creates the
  // person (its own subject, dataset "manual") when the code is new. InputError for an unknown
  // recording or track.
  void AssignTrack(int64_t recording_id, const std::string& track, const std::string& person_code);
  // Tracks of a recording (all recordings when empty), with their person and detection count.
  std::vector<TrackRow> Tracks(std::optional<int64_t> recording_id) const;
  // Per person: subject, dataset, tracks, detections, votes.
  std::vector<PersonStats> PersonsWithStats() const;
  void RenamePerson(const std::string& code, const std::string& new_code);
  // `absorbed` is the same person as `kept`: its tracks, detections, votes, adjudications,
  // reference labels and true attributes move to `kept` and `absorbed` is removed. Refuses
  // (InputError, nothing changed) when the two disagree on a vote of one annotator, an
  // adjudication, a reference label or a true attribute.
  void MergePersons(const std::string& kept, const std::string& absorbed);
  // Moves a person to a subject, created when new; a subject left with no person is removed.
  void SetSubject(const std::string& person_code, const std::string& subject_code);

  // --- tracks and the review of detections (io/db/tracks.cc) ---
  // `absorbed` and `kept` are one person's track of a recording (a tracker lost and found them):
  // the absorbed track's detections join `kept`, which keeps its person or takes the absorbed
  // one's, and `absorbed` is removed. Refused (InputError, nothing changed) for tracks of two
  // sources, of two different persons, or that both have a detection in one frame.
  void MergeTracks(int64_t recording_id, const std::string& kept, const std::string& absorbed);
  // Splits a track at a frame (a tracker that jumped from one human to another): its detections
  // from frame index `from_frame` on move to a new track `new_name` of the same source, with no
  // person. Refused when no detection or every one would move.
  void SplitTrack(int64_t recording_id, const std::string& track, long from_frame,
                  const std::string& new_name);
  void RenameTrack(int64_t recording_id, const std::string& track, const std::string& new_name);
  // Sets (or with nullopt clears) the review of detections by `reviewer`, all or nothing: an
  // unknown id is an InputError naming it. Returns how many detections changed.
  int64_t ReviewDetections(const std::vector<int64_t>& detection_ids,
                           std::optional<DetectionReview> review, const std::string& reviewer);

  // --- detector output (io/db/detector_runs.cc) ---
  // Replaces the recording's detector detections and tracks by the run's: ground truth stays.
  // New tracks inherit the persons of the old tracks they overlap most; when an old track with a
  // person has no successor the run is refused (InputError, nothing changed) unless `force`.
  DetectorRunStored StoreDetectorRun(const DetectorRun& run, bool force);
  // Every detection of a recording's frames (of one source when given), with hands, in frame
  // then id order; the frame's index is `frame_index` of each pair.
  std::vector<std::pair<long, DetectionRow>> RecordingDetections(
      int64_t recording_id, std::optional<DetectionSource> source) const;
  std::vector<SceneObject> SceneObjects(int64_t recording_id) const;

  // --- labels (io/db/labels.cc) ---
  // value 1/0 decides; nullopt withdraws the adjudication (false when there was none).
  bool Adjudicate(const std::string& person_code, const std::string& attribute,
                  std::optional<int> value, const std::string& adjudicator,
                  const std::string& note);
  std::vector<Decision> Adjudications() const;
  std::vector<Decision> ReferenceLabels() const;  // Decision::source = the dataset's source name
  std::vector<Decision> GroundTruthAttributes() const;

  // --- experiments (io/db/experiments.cc) ---
  // Stores an experiment with all its predictions in one transaction; InputError when the name
  // is taken or a prediction names an unknown attribute. Returns its id.
  int64_t AddExperiment(const ExperimentRow& experiment,
                        const std::vector<PredictionRow>& predictions);
  std::vector<ExperimentRow> Experiments() const;  // oldest first
  // By name, or by id when `name_or_id` is a number; InputError when there is none.
  ExperimentRow FindExperiment(const std::string& name_or_id) const;
  // The experiment's predictions of `attribute` (all when empty), ordered by attribute, cell,
  // run and sample.
  std::vector<PredictionRow> Predictions(int64_t experiment_id,
                                         const std::string& attribute = "") const;
  // Removes an experiment and its predictions; false when there was none.
  bool RemoveExperiment(int64_t experiment_id);
  ProjectSummary Summary() const;
  // SQLite's `PRAGMA data_version`: it changes when another connection (a CLI job, another
  // Studio) has committed to the file since this one last looked, so a view can poll it.
  int64_t DataVersion() const;

  // The raw connection, for the database's own tests and migrations only. For a kRead handle of
  // an older schema it is the migrated in-memory copy.
  sqlite3* handle() const { return db_; }

 private:
  ProjectDatabase(std::filesystem::path path, sqlite3* db, sqlite3* snapshot, int version,
                  Access access, FileId id);
  static ProjectDatabase OpenCounted(const std::filesystem::path& path, Access access, FileId id);
  void Close() noexcept;
  // Runs `body` in one BEGIN IMMEDIATE transaction on the file, after any pending migrations;
  // rolls everything back when it throws.
  void Write(const std::function<void()>& body);
  // The connection reads go to: the migrated snapshot until a write has migrated the file.
  sqlite3* reader() const { return snapshot_ != nullptr ? snapshot_ : db_; }

  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
  // A kWrite handle of an older schema reads from a migrated in-memory copy taken at Open until
  // its first write migrates the file itself.
  sqlite3* snapshot_ = nullptr;
  int version_ = 0;
  bool migrated_ = false;
  Access access_ = Access::kRead;
  FileId id_{0, 0};
  bool counted_ = false;  // among this process's connections to the file (project_database.cc)
};

}  // namespace tessera
