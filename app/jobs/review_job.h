#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/db/project_database.h"

namespace tessera {

// The curator's work on tracks and detections (docs/studio.md, Review), shared by `tessera
// tracks`, `tessera detections` and the Studio's Review view. Each edit opens the project for
// writing and is one transaction; a refused one (InputError) changes nothing.

enum class TrackEditKind { kAssign, kMerge, kSplit, kRename };

struct TrackEdit {
  TrackEditKind kind = TrackEditKind::kAssign;
  int64_t recording_id = 0;
  std::string track;
  std::string other;    // assign: the person's code; merge: the absorbed track; split, rename: the
                        // new track's name
  long from_frame = 0;  // split: the first frame index of the new track
};

void ApplyTrackEdit(const std::filesystem::path& project, const TrackEdit& edit);

// Accepts, rejects or (nullopt) clears the review of detections; returns how many changed.
int64_t ReviewDetections(const std::filesystem::path& project, const std::vector<int64_t>& ids,
                         std::optional<DetectionReview> review, const std::string& reviewer);

// `tessera adjudicate`: decides a person's label of an attribute (1 or 0) over the votes, or
// withdraws the decision (nullopt; false when there was none).
bool AdjudicateLabel(const std::filesystem::path& project, const std::string& person,
                     const std::string& attribute, std::optional<int> value,
                     const std::string& adjudicator, const std::string& note = {});

struct TrackDetection {
  int64_t id = 0;
  long frame_index = 0;
  std::optional<double> score;
  std::optional<DetectionReview> review;
};

// A recording's track with its detections in frame order; detections that no track holds (a
// detector's unconfirmed ones) come last, under a track with an empty name.
struct TrackReview {
  TrackRow track;
  std::vector<TrackDetection> detections;
  int64_t accepted = 0, rejected = 0;

  long FirstFrame() const { return detections.empty() ? 0 : detections.front().frame_index; }
  long LastFrame() const { return detections.empty() ? 0 : detections.back().frame_index; }
};

std::vector<TrackReview> ReviewTracks(const ProjectDatabase& db, int64_t recording_id);

// A name for the part of `track` split off at `from_frame` that the recording does not have yet:
// "<track>.<from_frame>", with a counter when that is taken.
std::string SplitTrackName(const ProjectDatabase& db, int64_t recording_id,
                           const std::string& track, long from_frame);

}  // namespace tessera
