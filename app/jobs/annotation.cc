#include "app/jobs/annotation.h"

#include <algorithm>
#include <map>
#include <set>

#include "app/jobs/labels_job.h"
#include "app/jobs/render_frame_job.h"
#include "core/util/error.h"
#include "io/readers/recording.h"

namespace tessera {
namespace {

const std::string& ControlAttribute() {
  static const std::string name = LabelInputs{}.control_attribute;
  return name;
}

std::vector<std::string> Names(const std::vector<AttributeRow>& attributes) {
  std::vector<std::string> names;
  for (const AttributeRow& a : attributes) names.push_back(a.name);
  return names;
}

// Persons with a detection in the recording.
std::set<std::string> PersonsOfRecording(const ProjectDatabase& db, int64_t recording_id) {
  std::set<std::string> persons;
  for (const auto& [index, d] : db.RecordingDetections(recording_id, std::nullopt))
    if (!d.person_code.empty()) persons.insert(d.person_code);
  return persons;
}

// `count` indexes spread over [0, n): the first and the last among them.
std::vector<size_t> Spread(size_t n, size_t count) {
  std::vector<size_t> out;
  if (n == 0 || count == 0) return out;
  if (count >= n) {
    for (size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  if (count == 1) return {0};
  for (size_t k = 0; k < count; ++k) out.push_back(k * (n - 1) / (count - 1));
  return out;
}

// The person's view in one frame: the RGB frame cut to their box, or a pre-segmented crop's cloud
// seen from the sensor's side. Empty when the frame has no box of them or no colour image.
cv::Mat CropOfFrame(const ProjectDatabase& db, const RecordingRow& recording, const FrameRow& frame,
                    const std::string& person) {
  if (recording.frames_are_crops) return CropView(recording, frame);
  std::optional<PixelBox> box;
  for (const DetectionRow& d : db.Detections(frame.id))
    if (d.person_code == person && d.observation.box) box = d.observation.box;
  if (!box) return {};
  const cv::Mat rgb = frame.entry.rgb.empty() ? LoadFrame(recording.Source(), frame.entry).rgb
                                              : LoadRgb(recording.Source(), frame.entry);
  const cv::Rect r =
      cv::Rect(box->x0, box->y0, box->Width(), box->Height()) & cv::Rect(0, 0, rgb.cols, rgb.rows);
  return rgb.empty() || r.area() == 0 ? cv::Mat() : rgb(r).clone();
}

}  // namespace

std::vector<AttributeRow> VotedAttributes(const ProjectDatabase& db) {
  std::vector<AttributeRow> out;
  for (const AttributeRow& a : db.Attributes())
    if (a.name != ControlAttribute()) out.push_back(a);
  return out;
}

std::vector<QueueEntry> AnnotationQueue(const ProjectDatabase& db, const QueueOptions& options) {
  const std::vector<AttributeRow> attributes = VotedAttributes(db);
  std::map<std::string, int> mine;
  for (const VoteRow& v : db.Votes())
    if (v.annotator == options.annotator) ++mine[v.person_code];
  std::map<std::string, int> conflicts;
  // Disagreements only: the labels' queue also holds attributes with too few votes.
  for (const Conflict& c : ConflictQueue(ComputeProjectLabels(db, Names(attributes))))
    if (c.counts.yes > 0 && c.counts.no > 0) ++conflicts[c.person];
  std::optional<std::set<std::string>> seen;
  if (options.recording_id) seen = PersonsOfRecording(db, *options.recording_id);
  std::vector<QueueEntry> out;
  for (const PersonRow& p : db.Persons()) {
    if (seen && seen->count(p.code) == 0) continue;
    QueueEntry e{p.code, mine[p.code], conflicts[p.code]};
    if (options.filter == QueueFilter::kNotVotedByMe &&
        e.my_votes >= static_cast<int>(attributes.size()))
      continue;
    if (options.filter == QueueFilter::kInConflict && e.conflicts == 0) continue;
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(),
            [](const QueueEntry& a, const QueueEntry& b) { return a.person < b.person; });
  return out;
}

std::vector<AttributeVotes> PersonVotes(const ProjectDatabase& db, const std::string& person,
                                        const std::string& annotator) {
  const std::vector<PersonRow> persons = db.Persons();
  if (std::none_of(persons.begin(), persons.end(),
                   [&](const PersonRow& p) { return p.code == person; }))
    throw InputError(person, "no such person in the project");
  const std::vector<AttributeRow> attributes = VotedAttributes(db);
  std::vector<AttributeVotes> out;
  for (const AttributeRow& a : attributes) out.push_back({a, std::nullopt, {}, -1, false});
  for (const VoteRow& v : db.Votes()) {
    if (v.person_code != person || v.annotator != annotator) continue;
    for (AttributeVotes& a : out)
      if (a.attribute.name == v.attribute) a.mine = v.value;
  }
  const std::vector<AttributeLabels> labels = ComputeProjectLabels(db, Names(attributes));
  for (size_t k = 0; k < labels.size(); ++k) {
    for (const PersonLabel& l : labels[k].persons) {
      if (l.person != person) continue;
      out[k].all = l.counts;
      out[k].label = l.label;
      out[k].conflict = l.conflict || l.tie;
    }
  }
  return out;
}

std::vector<PersonCrop> PersonGallery(const ProjectDatabase& db, const std::string& person,
                                      int max_crops) {
  FrameFilter filter;
  filter.person_code = person;
  const std::vector<FrameRow> frames = db.Frames(filter);
  std::map<int64_t, std::vector<const FrameRow*>> by_recording;
  for (const FrameRow& f : frames) by_recording[f.recording_id].push_back(&f);
  std::vector<PersonCrop> out;
  if (by_recording.empty() || max_crops <= 0) return out;
  // An equal share per recording, the remainder to the first ones.
  const size_t share = static_cast<size_t>(max_crops) / by_recording.size();
  size_t extra = static_cast<size_t>(max_crops) % by_recording.size();
  for (const auto& [recording_id, rows] : by_recording) {
    const RecordingRow recording = db.Recording(recording_id);
    const size_t count = share + (extra > 0 ? 1 : 0);
    if (extra > 0) --extra;
    for (const size_t k : Spread(rows.size(), count)) {
      const FrameRow& frame = *rows[k];
      cv::Mat image = CropOfFrame(db, recording, frame, person);
      if (image.empty()) continue;
      out.push_back({recording_id, frame.entry.index, image});
    }
  }
  return out;
}

}  // namespace tessera
