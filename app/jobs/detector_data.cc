#include "app/jobs/detector_data.h"

#include <algorithm>
#include <map>

#include "core/util/error.h"
#include "core/util/worker_pool.h"

namespace tessera {
namespace {

bool HasTruthHeads(const ProjectDatabase& db, int64_t recording_id) {
  for (const auto& [frame, d] : db.RecordingDetections(recording_id, DetectionSource::kGroundTruth))
    if (d.observation.head_top_world && !d.observation.camera_frame) return true;
  return false;
}

void CheckDetectable(const RecordingRow& r) {
  const std::string name = "recording " + std::to_string(r.id);
  if (r.frames_are_crops)
    throw InputError(name, "holds person crops (SRL), not frames to detect persons in");
  if (!r.camera_to_world)
    throw InputError(name, "has no extrinsics (no floor was found when it was imported)");
  if (!r.intrinsics) throw InputError(name, "has no intrinsics");
}

evaluation::TruthPerson TruthOf(const DetectionRow& d) {
  const PersonObservation& o = d.observation;
  evaluation::TruthPerson p;
  p.person = d.person_code;
  p.head_top = *o.head_top_world;
  if (o.centroid_world && o.centroid_world->allFinite()) p.centroid = o.centroid_world;
  p.distance = o.distance.value_or(p.head_top.head<2>().norm());
  p.visible_fraction = o.visible_fraction.value_or(1.0);
  p.head_visible_fraction = o.head_visible_fraction.value_or(1.0);
  p.posture = o.posture;
  p.orientation_deg = o.orientation_deg;
  p.hands = o.hands;
  return p;
}

// The ground-truth persons of each frame of a recording, by frame index.
std::map<long, std::vector<evaluation::TruthPerson>> RecordingTruth(const ProjectDatabase& db,
                                                                    int64_t recording_id) {
  std::map<long, std::vector<evaluation::TruthPerson>> truth;
  for (const auto& [frame, d] :
       db.RecordingDetections(recording_id, DetectionSource::kGroundTruth)) {
    if (!d.observation.head_top_world || d.observation.camera_frame) continue;
    truth[frame].push_back(TruthOf(d));
  }
  return truth;
}

}  // namespace

int64_t LabelledCandidates::positives() const {
  return std::count(labels.begin(), labels.end(), 1);
}

std::vector<RecordingRow> DetectorRecordings(const ProjectDatabase& db,
                                             const std::vector<int64_t>& ids, bool need_truth) {
  std::vector<RecordingRow> out;
  if (!ids.empty()) {
    for (const int64_t id : ids) {
      RecordingRow r = db.Recording(id);
      CheckDetectable(r);
      if (need_truth && !HasTruthHeads(db, id))
        throw InputError("recording " + std::to_string(id), "has no ground-truth head tops");
      out.push_back(std::move(r));
    }
    return out;
  }
  for (RecordingRow& r : db.Recordings()) {
    if (r.frames_are_crops || !r.camera_to_world || !r.intrinsics) continue;
    if (need_truth && !HasTruthHeads(db, r.id)) continue;
    out.push_back(std::move(r));
  }
  if (out.empty())
    throw InputError(db.path(), need_truth ? "has no recordings with ground-truth head tops"
                                           : "has no recordings with frames to detect in");
  return out;
}

detection::DetectorFrame DecodeForDetector(const RecordingRow& recording, const FrameRow& frame) {
  FrameEntry entry = frame.entry;
  entry.mask.clear();
  Frame decoded = LoadFrame(recording.Source(), entry);
  return {decoded.depth, decoded.rgb, decoded.intrinsics, *recording.camera_to_world};
}

std::vector<evaluation::FrameTruth> TruthOfFrames(const ProjectDatabase& db,
                                                  const std::vector<FrameSelection>& frames) {
  std::map<int64_t, std::map<long, std::vector<evaluation::TruthPerson>>> truth;
  std::map<int64_t, std::vector<SceneObject>> objects;
  std::vector<evaluation::FrameTruth> out;
  for (const FrameSelection& f : frames) {
    const int64_t id = f.recording->id;
    if (truth.count(id) == 0) {
      truth[id] = RecordingTruth(db, id);
      objects[id] = db.SceneObjects(id);
    }
    out.push_back({f.recording->name, truth[id][f.frame.entry.index], objects[id]});
  }
  return out;
}

std::vector<FrameSelection> SelectFrames(const ProjectDatabase& db,
                                         const std::vector<RecordingRow>& recordings, int step) {
  std::vector<FrameSelection> out;
  for (const RecordingRow& r : recordings) {
    FrameFilter filter;
    filter.recording_id = r.id;
    const std::vector<FrameRow> frames = db.Frames(filter);
    for (size_t i = 0; i < frames.size(); i += static_cast<size_t>(std::max(step, 1)))
      out.push_back({&r, frames[i]});
  }
  return out;
}

LabelledCandidates CollectCandidates(const std::vector<FrameSelection>& frames,
                                     const std::vector<evaluation::FrameTruth>& truth,
                                     const detection::DetectorOptions& options, double head_radius,
                                     int threads, ProgressSink& progress,
                                     const std::stop_token& stop) {
  OrderedWork<std::vector<detection::Candidate>> work(
      frames.size(), WorkerThreads(threads, frames.size()),
      [&](size_t i) {
        const FrameSelection& f = frames[i];
        return detection::ExtractCandidates(DecodeForDetector(*f.recording, f.frame), options)
            .candidates;
      },
      stop);
  LabelledCandidates out;
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameSelection& f = frames[i];
    const std::vector<evaluation::TruthPerson>& persons = truth[i].persons;
    for (detection::Candidate& c : work.Take(i)) {
      const bool person = std::any_of(persons.begin(), persons.end(), [&](const auto& p) {
        return (p.head_top - c.head.head_top).norm() < head_radius;
      });
      if (!person &&
          evaluation::OnObjectTop(c.head.head_top, truth[i].objects, "mannequin", head_radius)) {
        ++out.on_mannequins;
        continue;
      }
      out.profiles.push_back(std::move(c.profiles));
      out.labels.push_back(person ? 1 : 0);
      out.groups.push_back(f.recording->id);
    }
    ++out.frames;
    progress.Report("finding candidates", out.frames, static_cast<int64_t>(frames.size()));
  }
  return out;
}

detection::SvmTrainingResult TrainDetectorSvm(const LabelledCandidates& data,
                                              const detection::FeatureOptions& features,
                                              const detection::SvmTrainingOptions& svm,
                                              const std::stop_token& stop) {
  std::vector<float> x;
  for (const detection::CandidateProfiles& p : data.profiles) {
    const std::vector<float> f = detection::FeatureVector(p, features);
    x.insert(x.end(), f.begin(), f.end());
  }
  return detection::TrainRbfSvm(x, detection::FeatureDimension(features), data.labels, data.groups,
                                svm, stop);
}

}  // namespace tessera
