#include "app/jobs/review_job.h"

#include <map>
#include <set>

namespace tessera {

void ApplyTrackEdit(const std::filesystem::path& project, const TrackEdit& edit) {
  auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kWrite);
  switch (edit.kind) {
    case TrackEditKind::kAssign:
      db.AssignTrack(edit.recording_id, edit.track, edit.other);
      return;
    case TrackEditKind::kMerge:
      db.MergeTracks(edit.recording_id, edit.track, edit.other);
      return;
    case TrackEditKind::kSplit:
      db.SplitTrack(edit.recording_id, edit.track, edit.from_frame, edit.other);
      return;
    case TrackEditKind::kRename:
      db.RenameTrack(edit.recording_id, edit.track, edit.other);
      return;
  }
}

int64_t ReviewDetections(const std::filesystem::path& project, const std::vector<int64_t>& ids,
                         std::optional<DetectionReview> review, const std::string& reviewer) {
  auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kWrite);
  return db.ReviewDetections(ids, review, reviewer);
}

bool AdjudicateLabel(const std::filesystem::path& project, const std::string& person,
                     const std::string& attribute, std::optional<int> value,
                     const std::string& adjudicator, const std::string& note) {
  auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kWrite);
  return db.Adjudicate(person, attribute, value, adjudicator, note);
}

std::vector<TrackReview> ReviewTracks(const ProjectDatabase& db, int64_t recording_id) {
  std::vector<TrackReview> out;
  std::map<std::string, size_t> by_name;
  for (TrackRow& t : db.Tracks(recording_id)) {
    by_name[t.name] = out.size();
    out.push_back({std::move(t), {}, 0, 0});
  }
  std::optional<size_t> untracked;
  for (const auto& [frame_index, d] : db.RecordingDetections(recording_id, std::nullopt)) {
    auto found = by_name.find(d.track);
    size_t k = 0;
    if (!d.track.empty() && found != by_name.end()) {
      k = found->second;
    } else {
      if (!untracked) {
        untracked = out.size();
        TrackRow none;
        none.recording_id = recording_id;
        none.source = d.source;
        out.push_back({none, {}, 0, 0});
      }
      k = *untracked;
    }
    TrackReview& t = out[k];
    t.detections.push_back({d.id, frame_index, d.score, d.review});
    if (d.review == DetectionReview::kAccepted) ++t.accepted;
    if (d.review == DetectionReview::kRejected) ++t.rejected;
  }
  if (untracked)
    out[*untracked].track.detections = static_cast<int64_t>(out[*untracked].detections.size());
  return out;
}

std::string SplitTrackName(const ProjectDatabase& db, int64_t recording_id,
                           const std::string& track, long from_frame) {
  std::set<std::string> taken;
  for (const TrackRow& t : db.Tracks(recording_id)) taken.insert(t.name);
  const std::string base = track + "." + std::to_string(from_frame);
  std::string name = base;
  for (int n = 2; taken.count(name) > 0; ++n) name = base + "-" + std::to_string(n);
  return name;
}

}  // namespace tessera
