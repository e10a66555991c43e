// ProjectDatabase: frames and their detections.
#include <cmath>
#include <functional>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/util/error.h"
#include "io/db/db_util.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace {

constexpr const char* kSelectFrames = R"sql(
  SELECT f.id, f.recording_id, f.frame_index, f.timestamp, f.sequence, f.rgb_path, f.depth_path,
         f.mask_path, f.cloud_path,
         (SELECT count(*) FROM detections d WHERE d.frame_id = f.id)
  FROM frames f)sql";

// Column 26 is the frame's index (for RecordingDetections).
constexpr const char* kSelectDetections = R"sql(
  SELECT d.id, d.frame_id, d.source, p.code, t.name, d.coordinates, d.box_x0, d.box_y0,
         d.box_x1, d.box_y1, d.head_x, d.head_y, d.head_z, d.centroid_x, d.centroid_y,
         d.centroid_z, d.visible_fraction, d.distance, d.bearing_deg, d.orientation_deg, d.score,
         d.mask_value, d.posture, d.head_visible_fraction, d.silhouette, d.review, f.frame_index
  FROM detections d
  JOIN frames f ON f.id = d.frame_id
  LEFT JOIN persons p ON p.id = d.person_id
  LEFT JOIN tracks t ON t.id = d.track_id)sql";

FrameRow ReadFrame(const sqlite::Statement& row) {
  FrameRow frame;
  frame.id = row.Int(0);
  frame.recording_id = row.Int(1);
  frame.entry.index = static_cast<long>(row.Int(2));
  frame.entry.timestamp = row.Double(3);
  if (const auto sequence = row.OptInt(4)) frame.entry.sequence = static_cast<int>(*sequence);
  frame.entry.rgb = row.Text(5);
  frame.entry.depth = row.Text(6);
  frame.entry.mask = row.Text(7);
  frame.entry.cloud = row.Text(8);
  frame.persons = static_cast<int>(row.Int(9));
  return frame;
}

// The WHERE clause holds only the filter's conditions, so SQLite can use the indexes for them.
class FrameQuery {
 public:
  explicit FrameQuery(std::string sql) : sql_(std::move(sql)) {}

  void Where(const std::string& condition) {
    sql_ += conditions_++ == 0 ? " WHERE " : " AND ";
    sql_ += condition;
  }
  void Append(const std::string& text) { sql_ += text; }
  // Returns the placeholder ("?3") that `value` will be bound to.
  template <typename T>
  std::string Parameter(T value) {
    binds_.push_back(
        [value](sqlite::Statement& statement, int index) { statement.Bind(index, value); });
    return "?" + std::to_string(binds_.size());
  }

  sqlite::Statement Prepare(sqlite3* db) const {
    sqlite::Statement statement(db, sql_);
    for (size_t i = 0; i < binds_.size(); ++i) binds_[i](statement, static_cast<int>(i) + 1);
    return statement;
  }

 private:
  std::string sql_;
  int conditions_ = 0;
  std::vector<std::function<void(sqlite::Statement&, int)>> binds_;
};

FrameQuery BuildFrameQuery(const FrameFilter& filter) {
  FrameQuery query(kSelectFrames);
  if (filter.recording_id) query.Where("f.recording_id = " + query.Parameter(*filter.recording_id));
  if (filter.sequence) query.Where("f.sequence = " + query.Parameter(*filter.sequence));
  if (filter.first_index) {
    query.Where("f.frame_index >= " + query.Parameter(static_cast<int64_t>(*filter.first_index)));
  }
  if (filter.last_index) {
    query.Where("f.frame_index <= " + query.Parameter(static_cast<int64_t>(*filter.last_index)));
  }
  if (filter.person_code) {
    // From the person's detections (index detections_by_person), not a test of every frame.
    query.Where(
        "f.id IN (SELECT d.frame_id FROM detections d JOIN persons p ON p.id = d.person_id "
        "WHERE p.code = " +
        query.Parameter(*filter.person_code) + ")");
  }
  if (filter.with_persons_only)
    query.Where("EXISTS (SELECT 1 FROM detections d WHERE d.frame_id = f.id)");
  query.Append(" ORDER BY f.recording_id, f.frame_index");
  if (filter.limit) query.Append(" LIMIT " + query.Parameter(*filter.limit));
  return query;
}

std::optional<Eigen::Vector3d> ReadPoint(const sqlite::Statement& row, int first) {
  if (row.IsNull(first) || row.IsNull(first + 1)) return std::nullopt;
  // A position known only in x/y (SRL crop poses) keeps a NaN z rather than a made-up height.
  const double z =
      row.IsNull(first + 2) ? std::numeric_limits<double>::quiet_NaN() : row.Double(first + 2);
  return Eigen::Vector3d(row.Double(first), row.Double(first + 1), z);
}

DetectionRow ReadDetection(const sqlite::Statement& row) {
  DetectionRow detection;
  detection.id = row.Int(0);
  detection.frame_id = row.Int(1);
  detection.source = db::ParseSourceCode(row.Text(2));
  detection.person_code = row.Text(3);
  detection.track = row.Text(4);
  PersonObservation& observation = detection.observation;
  observation.person_code = detection.person_code;
  observation.track = detection.track;
  observation.camera_frame = row.Text(5) == "camera";
  if (!row.IsNull(6)) {
    observation.box = PixelBox{static_cast<int>(row.Int(6)), static_cast<int>(row.Int(7)),
                               static_cast<int>(row.Int(8)), static_cast<int>(row.Int(9))};
  }
  observation.head_top_world = ReadPoint(row, 10);
  observation.centroid_world = ReadPoint(row, 13);
  observation.visible_fraction = row.OptDouble(16);
  observation.distance = row.OptDouble(17);
  detection.bearing_deg = row.OptDouble(18);
  observation.orientation_deg = row.OptDouble(19);
  detection.score = row.OptDouble(20);
  if (const auto value = row.OptInt(21)) detection.mask_value = static_cast<int>(*value);
  observation.posture = row.Text(22);
  observation.head_visible_fraction = row.OptDouble(23);
  detection.silhouette = row.Blob(24);
  if (!row.IsNull(25)) detection.review = db::ParseReviewCode(row.Text(25));
  return detection;
}

// The hands of the detections of one frame (`by_recording` false) or of a whole recording.
void ReadHands(sqlite3* db, int64_t id, bool by_recording,
               const std::unordered_map<int64_t, DetectionRow*>& by_id) {
  sqlite::Statement select(db, std::string(R"sql(
    SELECT h.detection_id, h.side, h.x, h.y, h.z, h.u, h.v, h.visible, h.confidence FROM hands h
    JOIN detections d ON d.id = h.detection_id JOIN frames f ON f.id = d.frame_id WHERE )sql") +
                                   (by_recording ? "f.recording_id" : "d.frame_id") +
                                   " = ?1 ORDER BY h.id");
  select.Bind(1, id);
  while (select.Step()) {
    Hand hand;
    hand.side = select.Text(1);
    hand.world = ReadPoint(select, 2);
    if (!select.IsNull(5)) hand.pixel = Eigen::Vector2d(select.Double(5), select.Double(6));
    if (const auto visible = select.OptInt(7)) hand.visible = *visible != 0;
    hand.confidence = select.OptDouble(8);
    if (const auto it = by_id.find(select.Int(0)); it != by_id.end())
      it->second->observation.hands.push_back(std::move(hand));
  }
}

}  // namespace

std::vector<FrameRow> ProjectDatabase::Frames(const FrameFilter& filter) const {
  sqlite::Statement select = BuildFrameQuery(filter).Prepare(reader());
  std::vector<FrameRow> frames;
  while (select.Step()) frames.push_back(ReadFrame(select));
  return frames;
}

FrameRow ProjectDatabase::FrameAt(int64_t recording_id, long index) const {
  sqlite::Statement select(
      reader(), std::string(kSelectFrames) + " WHERE f.recording_id = ?1 AND f.frame_index = ?2");
  select.Bind(1, recording_id).Bind(2, static_cast<int64_t>(index));
  if (!select.Step()) {
    throw InputError(path_, "recording " + std::to_string(recording_id) + " has no frame " +
                                std::to_string(index));
  }
  return ReadFrame(select);
}

std::vector<DetectionRow> ProjectDatabase::Detections(int64_t frame_id) const {
  sqlite::Statement select(reader(),
                           std::string(kSelectDetections) + " WHERE d.frame_id = ?1 ORDER BY d.id");
  select.Bind(1, frame_id);
  std::vector<DetectionRow> detections;
  while (select.Step()) detections.push_back(ReadDetection(select));
  std::unordered_map<int64_t, DetectionRow*> by_id;
  for (DetectionRow& detection : detections) by_id.emplace(detection.id, &detection);
  if (!detections.empty()) ReadHands(reader(), frame_id, false, by_id);
  return detections;
}

std::vector<std::pair<long, DetectionRow>> ProjectDatabase::RecordingDetections(
    int64_t recording_id, std::optional<DetectionSource> source) const {
  sqlite::Statement select(reader(), std::string(kSelectDetections) +
                                         " WHERE f.recording_id = ?1 AND (?2 IS NULL OR d.source "
                                         "= ?2) ORDER BY f.frame_index, d.id");
  select.Bind(1, recording_id);
  if (source) select.Bind(2, ToString(*source));
  std::vector<std::pair<long, DetectionRow>> detections;
  while (select.Step())
    detections.emplace_back(static_cast<long>(select.Int(26)), ReadDetection(select));
  std::unordered_map<int64_t, DetectionRow*> by_id;
  for (auto& [frame, detection] : detections) by_id.emplace(detection.id, &detection);
  if (!detections.empty()) ReadHands(reader(), recording_id, true, by_id);
  return detections;
}

}  // namespace tessera
