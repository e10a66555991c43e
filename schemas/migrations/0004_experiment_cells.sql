-- Tessera project database, schema 4: an evaluation holds many cells (method, feature set, subset)
-- per attribute and round, so a prediction names its cell. The table had no writer before this
-- schema, so it is rebuilt rather than altered (SQLite cannot change a UNIQUE constraint).
DROP TABLE predictions;
CREATE TABLE predictions (
  id INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments (id) ON DELETE CASCADE,
  cell TEXT NOT NULL,
  run INTEGER NOT NULL DEFAULT 0,
  sample INTEGER NOT NULL,
  attribute_id INTEGER NOT NULL REFERENCES attributes (id),
  person_id INTEGER REFERENCES persons (id) ON DELETE SET NULL,
  detection_id INTEGER REFERENCES detections (id) ON DELETE SET NULL,
  split TEXT NOT NULL DEFAULT 'test' CHECK (split IN ('train', 'test')),
  label INTEGER NOT NULL CHECK (label IN (0, 1)),
  predicted INTEGER NOT NULL CHECK (predicted IN (0, 1)),
  score REAL,
  UNIQUE (experiment_id, cell, run, sample, attribute_id)
);
CREATE INDEX predictions_by_attribute ON predictions (experiment_id, attribute_id, cell);
CREATE UNIQUE INDEX experiments_by_name ON experiments (name);
