#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"
#include "core/detection/detector_model.h"
#include "core/detection/person_detector.h"
#include "core/tracking/track_linker.h"
#include "core/util/progress.h"
#include "io/pcl/pcl_people_detector.h"

namespace tessera {

enum class DetectorKind { kOwn, kPcl };
const char* DetectorKindName(DetectorKind kind);          // "own", "pcl"
DetectorKind ParseDetectorKind(const std::string& name);  // InputError naming --detector

// One person found in a frame, as the detect jobs report and store it (world frame).
struct FoundDetection {
  Eigen::Vector3d head_top = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  PixelBox box;
  double score = 0.0;
  std::vector<Hand> hands;          // with side, world, pixel and confidence
  std::vector<uint8_t> silhouette;  // run-length encoded M (own detector, when asked for)
};

// Either detector on a decoded frame. One instance per thread (PCL's keeps state).
class FrameDetector {
 public:
  // kOwn needs the model; kPcl ignores it.
  FrameDetector(DetectorKind kind, const detection::DetectorModel* model);
  std::vector<FoundDetection> Detect(const detection::DetectorFrame& frame, bool silhouettes);

 private:
  DetectorKind kind_;
  const detection::DetectorModel* model_;
  std::optional<PclPeopleDetector> pcl_;
};

// `tessera detect --project P`: every frame of the recordings, detections linked into tracks,
// stored with source `detector` in one transaction per recording (docs/detection.md).
struct DetectOptions {
  std::filesystem::path project;
  std::filesystem::path model;  // required for the own detector
  DetectorKind detector = DetectorKind::kOwn;
  std::vector<int64_t> recordings;  // empty: all recordings with frames
  int threads = 0;                  // 0: one per core
  bool force = false;  // detect again even if a curator's person assignment would be lost
  tracking::TrackerOptions tracker;
  // Shard K of N (docs/scaling.md, detect): recordings K, K + N, ... detected into a file of
  // `shard_dir`, the project read as an immutable snapshot and not written;
  // `tessera merge detect` tracks and stores the N in recording order.
  std::string shard;  // "K/N"; empty: the whole run, stored in the project
  std::filesystem::path shard_dir;
};

struct DetectedRecording {
  int64_t recording_id = 0;
  int64_t frames = 0, detections = 0, tracks = 0, hands = 0;
  int64_t replaced_detections = 0, replaced_tracks = 0;
  std::vector<std::pair<std::string, std::string>> inherited;  // (track, person)
  std::vector<std::string> dropped_persons;
};

struct DetectResult {
  std::vector<DetectedRecording> recordings;  // a shard's: not tracked yet, so no tracks
  std::filesystem::path shard_file;           // what a shard wrote
  double seconds = 0.0;
  int64_t frames = 0;
};

DetectResult RunDetect(const DetectOptions& options, ProgressSink& progress,
                       const std::stop_token& stop = {});

// `tessera merge detect`: the shard files of one run tracked and stored into the project as the
// unsharded run stores them. A missing, foreign, duplicated or incomplete shard, or a project
// changed since the shards read it, is refused with InputError and nothing is stored.
struct MergeDetectOptions {
  std::filesystem::path project;
  std::filesystem::path shard_dir;
};
void DescribeMergeDetectOptions(MergeDetectOptions& options, JobOptions& out);
DetectResult RunMergeDetect(const MergeDetectOptions& options, ProgressSink& progress);

// Detection in a project's recordings as the CLI and the Studio's dialog offer it
// (job_options.h); the project comes from the caller.
void DescribeDetectOptions(DetectOptions& options, JobOptions& out);
// What a detection run did, per recording, as the CLI prints it and the Studio shows it.
std::vector<std::string> DetectSummary(const DetectResult& result);
// Detection as a Studio dialog runs it, over a new DetectOptions of `project`.
JobRun MakeDetectJob(const std::filesystem::path& project);

// `tessera detect --model D.json FILE.pcd|FOLDER...`: organized PCD files as a PCL grabber
// writes them (camera frame), the floor fitted per file as the import does, nothing stored.
struct DetectFilesOptions {
  std::filesystem::path model;
  DetectorKind detector = DetectorKind::kOwn;
  std::vector<std::filesystem::path> inputs;
  int threads = 0;
};

struct DetectedCloud {
  std::filesystem::path source;
  std::vector<FoundDetection> detections;
};

std::vector<DetectedCloud> RunDetectFiles(const DetectFilesOptions& options, ProgressSink& progress,
                                          const std::stop_token& stop = {});

}  // namespace tessera
