#include "io/db/recording_writer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_set>

#include "core/util/error.h"
#include "io/db/db_util.h"

namespace tessera::db {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::optional<double> Finite(const std::optional<double>& value) {
  if (value && std::isfinite(*value)) return value;
  return std::nullopt;
}

// Extrinsics are rigid, so the bottom row is not applied.
Eigen::Vector3d Transform(const CameraToWorld& camera_to_world, const Eigen::Vector3d& point) {
  return camera_to_world.topLeftCorner<3, 3>() * point + camera_to_world.topRightCorner<3, 1>();
}

PersonObservation ToWorld(PersonObservation observation, const CameraToWorld& camera_to_world) {
  const auto apply = [&](std::optional<Eigen::Vector3d>& point) {
    if (point) point = Transform(camera_to_world, *point);
  };
  apply(observation.head_top_world);
  apply(observation.centroid_world);
  for (Hand& hand : observation.hands) apply(hand.world);
  observation.camera_frame = false;
  return observation;
}

// An SRL crop's pose describes the crop's person; its position is known in x/y only.
void MergeCropPose(PersonObservation& observation, const CropPose& pose) {
  const auto x = Finite(pose.position_x);
  const auto y = Finite(pose.position_y);
  if (!observation.centroid_world && x && y)
    observation.centroid_world = Eigen::Vector3d(*x, *y, kNaN);
  if (!observation.distance) observation.distance = Finite(pose.sensor_distance);
  if (!observation.orientation_deg) observation.orientation_deg = Finite(pose.theta_deg);
}

std::optional<Eigen::Vector2d> HorizontalCentroid(const PersonObservation& observation) {
  if (observation.camera_frame || !observation.centroid_world) return std::nullopt;
  const Eigen::Vector2d xy = observation.centroid_world->head<2>();
  if (!xy.allFinite()) return std::nullopt;
  return xy;
}

void BindPoint(sqlite::Statement& statement, int first,
               const std::optional<Eigen::Vector3d>& point) {
  for (int i = 0; i < 3; ++i) {
    statement.Bind(first + i, point ? std::optional<double>((*point)(i)) : std::nullopt);
  }
}

void ValidateFrames(const RecordingIndex& index) {
  std::unordered_set<long> seen;
  for (const FrameEntry& entry : index.frames) {
    if (entry.index < 0 || !seen.insert(entry.index).second) {
      throw InputError(index.root, "frame index " + std::to_string(entry.index) +
                                       " is negative or appears twice");
    }
    if (!std::isfinite(entry.timestamp)) {
      throw InputError(index.root,
                       "frame " + std::to_string(entry.index) + " has no valid timestamp");
    }
    for (const auto* path : {&entry.rgb, &entry.depth, &entry.mask, &entry.cloud}) {
      if (path->is_absolute())
        throw std::invalid_argument("frame path " + path->string() + " is not relative");
    }
    for (const PersonObservation& observation : entry.persons) {
      if (observation.box && (observation.box->x1 < observation.box->x0 ||
                              observation.box->y1 < observation.box->y0)) {
        throw InputError(index.root, "frame " + std::to_string(entry.index) +
                                         " has a box with its corners swapped");
      }
      if (!observation.posture.empty() &&
          std::find(std::begin(kPostures), std::end(kPostures), observation.posture) ==
              std::end(kPostures)) {
        throw InputError(index.root, "posture '" + observation.posture + "' is not one of " +
                                         "standing, walking, sitting, bending");
      }
      for (const Hand& hand : observation.hands) {
        if (hand.side != "" && hand.side != "left" && hand.side != "right") {
          throw InputError(index.root, "hand side '" + hand.side + "' is not left or right");
        }
      }
    }
  }
}

template <typename Label>
void ValidateLabels(const RecordingIndex& index, const std::vector<Label>& labels) {
  for (const Label& label : labels) {
    if (label.person_code.empty() || label.attribute.empty() ||
        (label.value != 0 && label.value != 1)) {
      throw InputError(index.root, "label '" + label.attribute + "' of person '" +
                                       label.person_code +
                                       "' needs a person, an attribute and the value 0 or 1");
    }
  }
}

}  // namespace

void ValidateIndex(const RecordingIndex& index) {
  if (!index.root.is_absolute()) {
    throw std::invalid_argument("recording root " + index.root.string() + " is not absolute");
  }
  if (!(index.depth_scale > 0.0) || !std::isfinite(index.depth_scale)) {
    throw InputError(index.root, "the depth scale must be a positive number");
  }
  for (const RecordingPerson& person : index.persons) {
    if (person.code.empty()) throw InputError(index.root, "a person has no code");
  }
  ValidateFrames(index);
  ValidateLabels(index, index.reference_labels);
  ValidateLabels(index, index.true_attributes);
}

RecordingWriter::RecordingWriter(sqlite3* db, const RecordingIndex& index,
                                 const RecordingImport& import)
    : db_(db),
      index_(index),
      import_(import),
      camera_to_world_(import.camera_to_world ? import.camera_to_world : index.camera_to_world),
      insert_frame_(db, R"sql(
        INSERT INTO frames (recording_id, frame_index, timestamp, sequence, rgb_path, depth_path,
                            mask_path, cloud_path)
        VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8))sql"),
      insert_detection_(db, R"sql(
        INSERT INTO detections (frame_id, source, person_id, track_id, coordinates,
                                box_x0, box_y0, box_x1, box_y1, head_x, head_y, head_z,
                                centroid_x, centroid_y, centroid_z, visible_fraction, distance,
                                bearing_deg, orientation_deg, score, mask_value, posture,
                                head_visible_fraction)
        VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18,
                ?19, ?20, ?21, ?22, ?23))sql"),
      insert_hand_(db,
                   "INSERT INTO hands (detection_id, side, x, y, z, u, v, visible) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)") {}

int64_t RecordingWriter::Store() {
  RefuseReimport();
  recording_id_ = InsertRecording();
  ResolveDeclaredPersons();
  for (const FrameEntry& entry : index_.frames) InsertFrame(entry);
  InsertSceneObjects();
  InsertLabels();
  InsertTrueAttributes();
  return recording_id_;
}

void RecordingWriter::RefuseReimport() {
  if (import_.fingerprint.empty()) return;
  sqlite::Statement find(db_, "SELECT id FROM recordings WHERE fingerprint = ?1");
  find.Bind(1, import_.fingerprint);
  if (find.Step()) {
    throw InputError(index_.root,
                     "is already in the project as recording " + std::to_string(find.Int(0)));
  }
}

int64_t RecordingWriter::InsertRecording() {
  sqlite::Statement insert(db_, R"sql(
    INSERT INTO recordings (format, root, name, dataset, sensor, width, height, fx, fy, cx, cy,
                            camera_to_world, extrinsics_source, sequence_kind, frames_are_crops,
                            depth_scale, fingerprint, imported_at)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17,
            strftime('%Y-%m-%dT%H:%M:%SZ', 'now')))sql");
  insert.Bind(1, ToString(index_.format))
      .Bind(2, index_.root.lexically_normal().string())
      .Bind(3, index_.name)
      .Bind(4, index_.dataset)
      .Bind(5, index_.sensor);
  if (const auto& k = index_.intrinsics) {
    insert.Bind(6, k->width)
        .Bind(7, k->height)
        .Bind(8, k->fx)
        .Bind(9, k->fy)
        .Bind(10, k->cx)
        .Bind(11, k->cy);
  }
  if (camera_to_world_) {
    // Extrinsics that came with the index are the recording's own unless the import says otherwise.
    const std::string source = !import_.extrinsics_source.empty() ? import_.extrinsics_source
                               : import_.camera_to_world          ? "import"
                                                                  : "recording";
    insert.Bind(12, ExtrinsicsToJson(*camera_to_world_)).Bind(13, source);
  } else {
    insert.Bind(13, "");
  }
  insert.Bind(14, index_.sequence_kind)
      .Bind(15, index_.frames_are_crops ? 1 : 0)
      .Bind(16, index_.depth_scale);
  if (!import_.fingerprint.empty()) insert.Bind(17, import_.fingerprint);
  insert.Run();
  return sqlite::LastInsertId(db_);
}

void RecordingWriter::ResolveDeclaredPersons() {
  for (const RecordingPerson& person : index_.persons) {
    ResolvePerson(person.code, person.subject.empty() ? std::nullopt
                                                      : std::optional<std::string>(person.subject));
  }
}

int64_t RecordingWriter::ResolvePerson(const std::string& raw_code,
                                       const std::optional<std::string>& raw_subject) {
  if (const auto known = persons_.find(raw_code); known != persons_.end()) return known->second;
  const std::string code = import_.person_prefix + raw_code;
  const std::string subject = import_.person_prefix + raw_subject.value_or(raw_code);
  sqlite::Statement find(db_, R"sql(
    SELECT p.id, p.dataset, s.code FROM persons p JOIN subjects s ON s.id = p.subject_id
    WHERE p.code = ?1)sql");
  find.Bind(1, code);
  int64_t id = 0;
  if (find.Step()) {
    if (find.Text(1) != index_.dataset) {
      throw InputError(index_.root,
                       "person code '" + code + "' is already in the project from dataset '" +
                           find.Text(1) + "'; import with --prefix to keep the two apart");
    }
    if (raw_subject && find.Text(2) != subject) {
      throw InputError(index_.root, "person '" + code + "' belongs to subject '" + find.Text(2) +
                                        "' in the project but to '" + subject + "' here");
    }
    id = find.Int(0);
  } else {
    const int64_t subject_id = ResolveSubject(subject);
    sqlite::Statement insert(db_, R"sql(
      INSERT INTO persons (code, subject_id, dataset, first_recording_id) VALUES (?1, ?2, ?3, ?4))sql");
    insert.Bind(1, code).Bind(2, subject_id).Bind(3, index_.dataset).Bind(4, recording_id_).Run();
    id = sqlite::LastInsertId(db_);
  }
  persons_.emplace(raw_code, id);
  return id;
}

int64_t RecordingWriter::ResolveSubject(const std::string& code) {
  sqlite::Statement find(db_, "SELECT id, dataset FROM subjects WHERE code = ?1");
  find.Bind(1, code);
  if (find.Step()) {
    if (find.Text(1) != index_.dataset) {
      throw InputError(index_.root,
                       "subject code '" + code + "' is already in the project from dataset '" +
                           find.Text(1) + "'; import with --prefix to keep the two apart");
    }
    return find.Int(0);
  }
  sqlite::Statement insert(db_, "INSERT INTO subjects (code, dataset) VALUES (?1, ?2)");
  insert.Bind(1, code).Bind(2, index_.dataset).Run();
  return sqlite::LastInsertId(db_);
}

std::optional<int64_t> RecordingWriter::TrackFor(const PersonObservation& observation,
                                                 std::optional<int64_t> person_id) {
  // Without a track name each person is one track of the recording, named by its code.
  const std::string name = !observation.track.empty() ? observation.track
                           : person_id ? import_.person_prefix + observation.person_code
                                       : std::string();
  if (name.empty()) return std::nullopt;
  if (const auto known = tracks_.find(name); known != tracks_.end()) {
    if (known->second.person_id != person_id) {
      throw InputError(index_.root, "track '" + name + "' holds more than one person");
    }
    return known->second.id;
  }
  sqlite::Statement insert(db_, R"sql(
    INSERT INTO tracks (recording_id, name, person_id, source) VALUES (?1, ?2, ?3, 'ground_truth'))sql");
  insert.Bind(1, recording_id_).Bind(2, name).Bind(3, person_id).Run();
  const int64_t id = sqlite::LastInsertId(db_);
  tracks_.emplace(name, Track{id, person_id});
  return id;
}

void RecordingWriter::InsertFrame(const FrameEntry& entry) {
  insert_frame_.Bind(1, recording_id_)
      .Bind(2, static_cast<int64_t>(entry.index))
      .Bind(3, entry.timestamp)
      .Bind(4, entry.sequence)
      .Bind(5, entry.rgb.generic_string())
      .Bind(6, entry.depth.generic_string())
      .Bind(7, entry.mask.generic_string())
      .Bind(8, entry.cloud.generic_string())
      .Run();
  const int64_t frame_id = sqlite::LastInsertId(db_);
  if (!entry.crop_pose) {
    for (const PersonObservation& observation : entry.persons)
      InsertDetection(frame_id, observation, !entry.mask.empty());
    return;
  }
  // A crop's pose describes its one person: the frame's observation, or else the recording's
  // only person when it has one.
  PersonObservation observation;
  if (entry.persons.size() == 1) {
    observation = entry.persons.front();
  } else {
    for (const PersonObservation& other : entry.persons) InsertDetection(frame_id, other, false);
    if (entry.persons.empty() && index_.persons.size() == 1)
      observation.person_code = index_.persons[0].code;
  }
  MergeCropPose(observation, *entry.crop_pose);
  InsertDetection(frame_id, observation, false);
}

// A mask holds the 1-based position of the person in the recording's person list.
std::optional<int> RecordingWriter::MaskValue(const std::string& raw_code) const {
  for (size_t i = 0; i < index_.persons.size(); ++i) {
    if (index_.persons[i].code == raw_code) return static_cast<int>(i + 1);
  }
  return std::nullopt;
}

void RecordingWriter::InsertDetection(int64_t frame_id, const PersonObservation& given,
                                      bool frame_has_mask) {
  PersonObservation converted;
  if (given.camera_frame && camera_to_world_) converted = ToWorld(given, *camera_to_world_);
  const PersonObservation& observation = given.camera_frame && camera_to_world_ ? converted : given;
  std::optional<int64_t> person_id;
  if (!observation.person_code.empty())
    person_id = ResolvePerson(observation.person_code, std::nullopt);
  const std::optional<int64_t> track_id = TrackFor(observation, person_id);
  const auto xy = HorizontalCentroid(observation);
  std::optional<double> distance = Finite(observation.distance);
  std::optional<double> bearing;
  if (xy) {
    if (!distance) distance = xy->norm();
    bearing = std::atan2(xy->y(), xy->x()) * kDegreesPerRadian;
  }
  auto& insert = insert_detection_;
  insert.Bind(1, frame_id)
      .Bind(2, ToString(DetectionSource::kGroundTruth))
      .Bind(3, person_id)
      .Bind(4, track_id);
  insert.Bind(5, observation.camera_frame ? "camera" : "world");
  if (const auto& box = observation.box) {
    insert.Bind(6, box->x0).Bind(7, box->y0).Bind(8, box->x1).Bind(9, box->y1);
  }
  BindPoint(insert, 10, observation.head_top_world);
  BindPoint(insert, 13, observation.centroid_world);
  insert.Bind(16, Finite(observation.visible_fraction))
      .Bind(17, distance)
      .Bind(18, bearing)
      .Bind(19, Finite(observation.orientation_deg))
      .Bind(20, std::nullopt)
      .Bind(21, frame_has_mask ? MaskValue(observation.person_code) : std::nullopt)
      .Bind(22, observation.posture.empty() ? std::nullopt
                                            : std::optional<std::string>(observation.posture))
      .Bind(23, Finite(observation.head_visible_fraction))
      .Run();
  InsertHands(sqlite::LastInsertId(db_), observation.hands);
}

void RecordingWriter::InsertHands(int64_t detection_id, const std::vector<Hand>& hands) {
  for (const Hand& hand : hands) {
    insert_hand_.Bind(1, detection_id).Bind(2, hand.side);
    BindPoint(insert_hand_, 3, hand.world);
    if (hand.pixel) insert_hand_.Bind(6, hand.pixel->x()).Bind(7, hand.pixel->y());
    if (hand.visible) insert_hand_.Bind(8, *hand.visible ? 1 : 0);
    insert_hand_.Run();
  }
}

void RecordingWriter::InsertSceneObjects() {
  sqlite::Statement insert(db_, R"sql(
    INSERT INTO scene_objects (recording_id, kind, x, y, half_x, half_y, yaw_deg, height)
    VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8))sql");
  for (const SceneObject& o : index_.objects) {
    insert.Bind(1, recording_id_)
        .Bind(2, o.kind)
        .Bind(3, o.position.x())
        .Bind(4, o.position.y())
        .Bind(5, o.half_extent.x())
        .Bind(6, o.half_extent.y())
        .Bind(7, o.yaw_deg)
        .Bind(8, o.height)
        .Run();
  }
}

int64_t RecordingWriter::AttributeId(const std::string& name) {
  if (const auto known = attributes_.find(name); known != attributes_.end()) return known->second;
  std::optional<int64_t> id = FindAttributeId(db_, name);
  if (!id) {
    // Datasets bring attributes of their own (SRL: glasses, hat); they join the project's list.
    sqlite::Statement insert(db_, "INSERT INTO attributes (name, description) VALUES (?1, ?2)");
    insert.Bind(1, name).Bind(2, "came with dataset " + index_.dataset).Run();
    id = sqlite::LastInsertId(db_);
  }
  attributes_.emplace(name, *id);
  return *id;
}

void RecordingWriter::InsertUniqueLabel(sqlite::Statement& insert, sqlite::Statement& existing,
                                        const std::string& raw_code, const std::string& attribute,
                                        int value, const std::optional<std::string>& source) {
  const int64_t person_id = ResolvePerson(raw_code, std::nullopt);
  const int64_t attribute_id = AttributeId(attribute);
  const int value_index = source ? 4 : 3;
  for (sqlite::Statement* statement : {&existing, &insert}) {
    statement->Bind(1, person_id).Bind(2, attribute_id);
    if (source) statement->Bind(3, *source);
  }
  const bool found = existing.Step();
  const int64_t stored = found ? existing.Int(0) : 0;
  existing.Reset();
  if (!found) {
    insert.Bind(value_index, value).Run();
    return;
  }
  insert.Reset();
  // Replacing it would overwrite a label silently; the user has to resolve the disagreement.
  if (stored != value) {
    throw InputError(index_.root, (source ? "reference label '" : "true attribute '") + attribute +
                                      "' of person '" + import_.person_prefix + raw_code + "' is " +
                                      std::to_string(value) + " here but " +
                                      std::to_string(stored) + " in the project");
  }
}

void RecordingWriter::InsertLabels() {
  if (index_.reference_labels.empty()) return;
  const std::string source = !index_.reference_source.empty() ? index_.reference_source
                             : !index_.dataset.empty()        ? index_.dataset
                                                              : "reference";
  sqlite::Statement insert(db_, R"sql(
    INSERT INTO reference_labels (person_id, attribute_id, source, value) VALUES (?1, ?2, ?3, ?4))sql");
  sqlite::Statement existing(db_, R"sql(
    SELECT value FROM reference_labels WHERE person_id = ?1 AND attribute_id = ?2 AND source = ?3)sql");
  for (const ReferenceLabel& label : index_.reference_labels) {
    InsertUniqueLabel(insert, existing, label.person_code, label.attribute, label.value, source);
  }
}

void RecordingWriter::InsertTrueAttributes() {
  if (index_.true_attributes.empty()) return;
  sqlite::Statement insert(db_, R"sql(
    INSERT INTO ground_truth_attributes (person_id, attribute_id, value) VALUES (?1, ?2, ?3))sql");
  sqlite::Statement existing(db_, R"sql(
    SELECT value FROM ground_truth_attributes WHERE person_id = ?1 AND attribute_id = ?2)sql");
  for (const TrueAttribute& truth : index_.true_attributes) {
    InsertUniqueLabel(insert, existing, truth.person_code, truth.attribute, truth.value,
                      std::nullopt);
  }
}

}  // namespace tessera::db
