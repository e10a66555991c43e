-- Tessera project database, schema 5: the person and hand detector (docs/detection.md).
-- Ground truth the detector is evaluated against: what a person was doing and how much of the
-- head was seen; whether a hand was seen; the scene's furniture and distractors.
ALTER TABLE detections ADD COLUMN posture TEXT
  CHECK (posture IS NULL OR posture IN ('standing', 'walking', 'sitting', 'bending'));
ALTER TABLE detections ADD COLUMN head_visible_fraction REAL;
-- The silhouette M of a detector detection, run-length encoded over the depth image
-- (schemas/project_database.md), so that an export cuts the person out without ground truth.
ALTER TABLE detections ADD COLUMN silhouette BLOB;
ALTER TABLE hands ADD COLUMN visible INTEGER CHECK (visible IS NULL OR visible IN (0, 1));
-- The detector's M_hand at a detected hand; NULL for ground-truth hands.
ALTER TABLE hands ADD COLUMN confidence REAL;

CREATE TABLE scene_objects (
  id INTEGER PRIMARY KEY,
  recording_id INTEGER NOT NULL REFERENCES recordings (id) ON DELETE CASCADE,
  kind TEXT NOT NULL,
  x REAL NOT NULL,
  y REAL NOT NULL,
  half_x REAL NOT NULL,
  half_y REAL NOT NULL,
  yaw_deg REAL NOT NULL,
  height REAL NOT NULL
);
CREATE INDEX scene_objects_by_recording ON scene_objects (recording_id);

-- One row per `tessera detect` of a recording: what made its detector detections and tracks.
CREATE TABLE detector_runs (
  id INTEGER PRIMARY KEY,
  recording_id INTEGER NOT NULL REFERENCES recordings (id) ON DELETE CASCADE,
  detector TEXT NOT NULL CHECK (detector IN ('own', 'pcl')),
  model_file TEXT NOT NULL,
  options TEXT NOT NULL DEFAULT '{}',
  detections INTEGER NOT NULL,
  tracks INTEGER NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX detector_runs_by_recording ON detector_runs (recording_id);
