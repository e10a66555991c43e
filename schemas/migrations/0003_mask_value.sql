-- Tessera project database, schema 3: which value of the frame's instance mask is a detection's
-- person, so an export cuts the person out by the mask. NULL when the frame has no mask or the
-- recording does not say (projects imported under schema 2: their export segments around the
-- detection instead).
ALTER TABLE detections ADD COLUMN mask_value INTEGER CHECK (mask_value IS NULL OR mask_value > 0);

-- Adjudications and the annotators' vote counts are read per attribute by `tessera labels`.
CREATE INDEX adjudications_by_attribute ON adjudications (attribute_id, person_id);
