#pragma once

// Private to the detect job: the detection pass and the storing step that the whole run, its
// shards (detect_shards.cc) and their merge share.

#include <functional>
#include <stop_token>
#include <vector>

#include "app/jobs/detect_job.h"
#include "io/db/project_database.h"

namespace tessera {

using TakeRecording = std::function<void(size_t recording, const std::vector<FrameRow>& frames,
                                         std::vector<std::vector<FoundDetection>>&& found)>;

// Detects in every frame of `recordings` on the option's threads and hands each recording's
// detections, per frame, to `take` in recording order.
void DetectRecordings(const ProjectDatabase& db, const std::vector<RecordingRow>& recordings,
                      const DetectOptions& options, ProgressSink& progress,
                      const std::stop_token& stop, const TakeRecording& take);

// One recording's detections, linked into tracks and stored in one transaction.
DetectedRecording StoreRecording(ProjectDatabase& db, const RecordingRow& recording,
                                 const std::vector<FrameRow>& frames,
                                 const std::vector<std::vector<FoundDetection>>& found,
                                 const DetectOptions& options, const std::stop_token& stop);

// --shard K/N (detect_shards.cc).
DetectResult RunDetectShard(const DetectOptions& options, ProgressSink& progress,
                            const std::stop_token& stop);

}  // namespace tessera
