-- Tessera project database, schema 6: the curator's review of detections (docs/studio.md, Review).
-- A detection is accepted or rejected by a reviewer, or not reviewed (NULL). A rejected
-- detection is not the person it claims to be (a false detection, a box on the wrong human): the
-- export leaves it out, everything else keeps it so the decision can be undone.
ALTER TABLE detections ADD COLUMN review TEXT CHECK (review IS NULL OR review IN ('accepted', 'rejected'));
ALTER TABLE detections ADD COLUMN reviewed_by TEXT;
ALTER TABLE detections ADD COLUMN reviewed_at TEXT;
