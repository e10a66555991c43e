#include "app/jobs/detect_job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>

#include "app/jobs/detect_recordings.h"
#include "app/jobs/detector_data.h"
#include "core/detection/run_length.h"
#include "core/geometry/backprojection.h"
#include "core/geometry/floor_fit.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "core/util/worker_pool.h"
#include "io/db/project_database.h"
#include "io/files/detector_model_file.h"
#include "io/files/shard_files.h"
#include "io/pcd/pcd_file.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

Hand ToHand(const detection::DetectedHand& h) {
  Hand hand;
  hand.side = h.side;
  hand.world = h.world;
  hand.pixel = h.pixel;
  hand.confidence = h.confidence;
  return hand;
}

// Detectors for the worker threads: each item borrows one and gives it back.
class DetectorPool {
 public:
  DetectorPool(DetectorKind kind, const detection::DetectorModel* model)
      : kind_(kind), model_(model) {}

  template <typename F>
  auto With(F&& f) {
    std::unique_ptr<FrameDetector> detector;
    {
      std::lock_guard lock(mutex_);
      if (!free_.empty()) {
        detector = std::move(free_.back());
        free_.pop_back();
      }
    }
    if (!detector) detector = std::make_unique<FrameDetector>(kind_, model_);
    auto result = f(*detector);
    std::lock_guard lock(mutex_);
    free_.push_back(std::move(detector));
    return result;
  }

 private:
  DetectorKind kind_;
  const detection::DetectorModel* model_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<FrameDetector>> free_;
};

std::optional<detection::DetectorModel> ModelFor(DetectorKind kind, const fs::path& path) {
  if (kind == DetectorKind::kPcl && path.empty()) return std::nullopt;
  if (path.empty())
    throw InputError("--model", "the own detector needs a model file (train-detector)");
  return ReadDetectorModelFile(path);
}

DetectorRun RunOf(const RecordingRow& recording, const std::vector<FrameRow>& frames,
                  const std::vector<std::vector<FoundDetection>>& found,
                  const tracking::TrackingResult& tracks, const DetectOptions& options) {
  DetectorRun run;
  run.recording_id = recording.id;
  run.detector = DetectorKindName(options.detector);
  run.model_file = options.model.empty() ? "" : fs::absolute(options.model).string();
  run.options_json = nlohmann::json{{"threads", options.threads}}.dump();
  run.tracks = tracks.tracks;
  for (size_t f = 0; f < frames.size(); ++f) {
    for (size_t k = 0; k < found[f].size(); ++k) {
      const FoundDetection& d = found[f][k];
      DetectorDetectionRow row;
      row.frame_id = frames[f].id;
      row.track = tracks.track_of[f][k];
      row.observation.box = d.box;
      row.observation.head_top_world = d.head_top;
      row.observation.centroid_world = d.centroid;
      row.observation.hands = d.hands;
      row.score = d.score;
      row.silhouette = d.silhouette;
      run.detections.push_back(std::move(row));
    }
  }
  return run;
}

}  // namespace

// One recording's detections, tracked and stored in one transaction.
DetectedRecording StoreRecording(ProjectDatabase& db, const RecordingRow& recording,
                                 const std::vector<FrameRow>& frames,
                                 const std::vector<std::vector<FoundDetection>>& found,
                                 const DetectOptions& options, const std::stop_token& stop) {
  std::vector<tracking::FrameDetections> positions(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    positions[i].timestamp = frames[i].entry.timestamp;
    for (const FoundDetection& d : found[i]) positions[i].positions.push_back(d.head_top.head<2>());
  }
  ThrowIfStopped(stop);
  const tracking::TrackingResult tracks = tracking::LinkTracks(positions, options.tracker);
  const DetectorRun run = RunOf(recording, frames, found, tracks, options);
  const DetectorRunStored stored = db.StoreDetectorRun(run, options.force);
  DetectedRecording out;
  out.recording_id = recording.id;
  out.frames = static_cast<int64_t>(frames.size());
  out.detections = stored.detections;
  out.tracks = stored.tracks;
  for (const DetectorDetectionRow& d : run.detections)
    out.hands += static_cast<int64_t>(d.observation.hands.size());
  out.replaced_detections = stored.replaced_detections;
  out.replaced_tracks = stored.replaced_tracks;
  out.inherited = stored.inherited;
  out.dropped_persons = stored.dropped_persons;
  return out;
}

namespace {

std::vector<fs::path> PcdInputs(const std::vector<fs::path>& inputs) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const fs::path& input : inputs) {
    if (fs::is_regular_file(input, error)) {
      files.push_back(input);
      continue;
    }
    if (!fs::is_directory(input, error)) throw InputError(input, "no such file or folder");
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(input))
      if (entry.is_regular_file() && entry.path().extension() == ".pcd")
        found.push_back(entry.path());
    if (found.empty()) throw InputError(input, "holds no .pcd files");
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

// A grabber frame as the detector takes it: depth from the cloud's z, intrinsics estimated from
// the cloud, the floor fitted as the import fits it.
detection::DetectorFrame FrameOfPcd(const fs::path& file) {
  const PointCloud cloud = ReadPcd(file);
  if (!cloud.IsOrganized())
    throw InputError(file, "is not an organized cloud (a PCL grabber frame is)");
  const std::optional<Intrinsics> intrinsics = EstimateIntrinsics(cloud);
  if (!intrinsics) throw InputError(file, "its points are not a pinhole camera's image");
  std::string why_not;
  const std::optional<FloorFit> floor = FitFloor(cloud, FloorFitOptions{}, &why_not);
  if (!floor) throw InputError(file, "no plausible floor is visible (" + why_not + ")");
  return {DepthOfOrganizedCloud(cloud), RgbOfOrganizedCloud(cloud), *intrinsics,
          floor->camera_to_world};
}

}  // namespace

const char* DetectorKindName(DetectorKind kind) {
  return kind == DetectorKind::kOwn ? "own" : "pcl";
}

DetectorKind ParseDetectorKind(const std::string& name) {
  if (name == "own") return DetectorKind::kOwn;
  if (name == "pcl") return DetectorKind::kPcl;
  throw InputError("--detector", "'" + name + "' is not own or pcl");
}

FrameDetector::FrameDetector(DetectorKind kind, const detection::DetectorModel* model)
    : kind_(kind), model_(model) {
  if (kind == DetectorKind::kPcl) pcl_.emplace(PclPeopleOptions{});
}

std::vector<FoundDetection> FrameDetector::Detect(const detection::DetectorFrame& frame,
                                                  bool silhouettes) {
  std::vector<FoundDetection> out;
  if (kind_ == DetectorKind::kPcl) {
    for (const PclPersonDetection& p :
         pcl_->Detect(frame.depth, frame.rgb, frame.intrinsics, frame.camera_to_world))
      out.push_back({p.head_top, p.centroid, p.box, p.confidence, {}, {}});
    return out;
  }
  const detection::DetectorOptions& o = model_->options;
  const detection::FrameCandidates candidates = detection::ExtractCandidates(frame, o);
  for (const detection::PersonDetection& d :
       detection::ClassifyCandidates(candidates, frame.rgb, model_->svm, o)) {
    FoundDetection f{d.head_top(), d.centroid(), d.box(), d.score, {}, {}};
    for (const detection::DetectedHand& h : d.hands.hands) f.hands.push_back(ToHand(h));
    if (silhouettes) {
      const PixelBox& b = d.box();
      f.silhouette = detection::EncodeRunLength(
          detection::FullResolutionMask(candidates.grid, d.silhouette, frame.depth, o.silhouette),
          frame.depth.size(), cv::Point(b.x0, b.y0));
    }
    out.push_back(std::move(f));
  }
  return out;
}

void DetectRecordings(const ProjectDatabase& db, const std::vector<RecordingRow>& recordings,
                      const DetectOptions& options, ProgressSink& progress,
                      const std::stop_token& stop, const TakeRecording& take) {
  const std::optional<detection::DetectorModel> model = ModelFor(options.detector, options.model);
  // One queue over the frames of all recordings: the workers go on with the next recording's
  // frames while this thread tracks and stores the one before (docs/PERFORMANCE.md).
  std::vector<std::vector<FrameRow>> frames(recordings.size());
  struct Item {
    size_t recording, frame;
  };
  std::vector<Item> items;
  for (size_t r = 0; r < recordings.size(); ++r) {
    FrameFilter filter;
    filter.recording_id = recordings[r].id;
    frames[r] = db.Frames(filter);
    for (size_t f = 0; f < frames[r].size(); ++f) items.push_back({r, f});
  }
  const auto total = static_cast<int64_t>(items.size());
  DetectorPool pool(options.detector, model ? &*model : nullptr);
  // A frame's detections are small: 64 of them waiting (two recordings of the demo) cost little.
  OrderedWork<std::vector<FoundDetection>> work(
      items.size(), WorkerThreads(options.threads, items.size()),
      [&](size_t k) {
        const Item& item = items[k];
        const detection::DetectorFrame frame =
            DecodeForDetector(recordings[item.recording], frames[item.recording][item.frame]);
        return pool.With([&](FrameDetector& d) { return d.Detect(frame, true); });
      },
      stop, 64);
  size_t next = 0;
  for (size_t r = 0; r < recordings.size(); ++r) {
    std::vector<std::vector<FoundDetection>> found(frames[r].size());
    for (auto& f : found) {
      f = work.Take(next++);
      progress.Report("detecting", static_cast<int64_t>(next), total);
    }
    take(r, frames[r], std::move(found));
  }
}

DetectResult RunDetect(const DetectOptions& options, ProgressSink& progress,
                       const std::stop_token& stop) {
  if (options.threads < 0) throw InputError("--threads", "must be 0 (one per core) or more");
  CheckShardOptions(options.shard, options.shard_dir);
  if (!options.shard.empty()) return RunDetectShard(options, progress, stop);
  auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kWrite);
  const std::vector<RecordingRow> recordings = DetectorRecordings(db, options.recordings, false);
  const auto start = std::chrono::steady_clock::now();
  DetectResult result;
  DetectRecordings(db, recordings, options, progress, stop,
                   [&](size_t r, const std::vector<FrameRow>& frames,
                       std::vector<std::vector<FoundDetection>>&& found) {
                     result.recordings.push_back(
                         StoreRecording(db, recordings[r], frames, found, options, stop));
                     result.frames += result.recordings.back().frames;
                   });
  result.seconds = SecondsSince(start);
  return result;
}

std::vector<DetectedCloud> RunDetectFiles(const DetectFilesOptions& options, ProgressSink& progress,
                                          const std::stop_token& stop) {
  if (options.threads < 0) throw InputError("--threads", "must be 0 (one per core) or more");
  const std::optional<detection::DetectorModel> model = ModelFor(options.detector, options.model);
  const std::vector<fs::path> files = PcdInputs(options.inputs);
  DetectorPool pool(options.detector, model ? &*model : nullptr);
  OrderedWork<std::vector<FoundDetection>> work(
      files.size(), WorkerThreads(options.threads, files.size()),
      [&](size_t i) {
        const detection::DetectorFrame frame = FrameOfPcd(files[i]);
        return pool.With([&](FrameDetector& d) { return d.Detect(frame, false); });
      },
      stop);
  std::vector<DetectedCloud> out;
  for (size_t i = 0; i < files.size(); ++i) {
    out.push_back({files[i], work.Take(i)});
    progress.Report("detecting", static_cast<int64_t>(i + 1), static_cast<int64_t>(files.size()));
  }
  return out;
}

}  // namespace tessera

namespace tessera {

void DescribeDetectOptions(DetectOptions& o, JobOptions& out) {
  out.Path("--model", o.model, "the detector model file (train-detector)");
  out.Add({"--detector",
           OptionKind::kChoice,
           "own or pcl (PCL's people detector)",
           {"own", "pcl"},
           false,
           [&o] { return std::string(DetectorKindName(o.detector)); },
           [&o](const std::string& text) { o.detector = ParseDetectorKind(text); }});
  out.Integers("--recording", o.recordings,
               "recording ids, repeated or comma-separated (default: all)");
  out.Integer("--threads", o.threads, "threads (0: one per core)");
  out.Flag("--force", o.force,
           "detect again even where a track's person would be lost (docs/detection.md)");
  out.Text("--shard", o.shard,
           "detect only in shard K of N (0-based K) of the recordings, into --shard-dir, reading "
           "the project as an immutable snapshot; `tessera merge detect` stores them");
  out.Path("--shard-dir", o.shard_dir, "where shards are written (shared by all of them)",
           OptionKind::kOutputPath);
}

std::vector<std::string> DetectSummary(const DetectResult& r) {
  std::vector<std::string> lines;
  char line[512];
  for (const DetectedRecording& d : r.recordings) {
    std::string text;
    std::snprintf(line, sizeof line,
                  "recording %lld: %lld detections in %lld frames, %lld tracks, %lld hands",
                  static_cast<long long>(d.recording_id), static_cast<long long>(d.detections),
                  static_cast<long long>(d.frames), static_cast<long long>(d.tracks),
                  static_cast<long long>(d.hands));
    text = line;
    if (d.replaced_detections > 0) {
      std::snprintf(line, sizeof line, " (replacing %lld detections, %lld tracks)",
                    static_cast<long long>(d.replaced_detections),
                    static_cast<long long>(d.replaced_tracks));
      text += line;
    }
    lines.push_back(text);
    for (const auto& [track, person] : d.inherited)
      lines.push_back("  " + track + " keeps person " + person);
    for (const std::string& person : d.dropped_persons)
      lines.push_back("  person " + person + " lost its track (--force)");
  }
  if (!r.shard_file.empty()) lines.push_back("wrote " + r.shard_file.string());
  std::snprintf(line, sizeof line, "%lld frames in %.1f s (%.1f frames/s)",
                static_cast<long long>(r.frames), r.seconds,
                r.seconds > 0 ? static_cast<double>(r.frames) / r.seconds : 0.0);
  lines.emplace_back(line);
  return lines;
}

JobRun MakeDetectJob(const std::filesystem::path& project) {
  DetectOptions options;
  options.project = project;
  return MakeJobRun("Detect", std::move(options), &DescribeDetectOptions,
                    [](const DetectOptions& o, ProgressSink& progress, std::stop_token stop) {
                      return DetectSummary(RunDetect(o, progress, stop));
                    });
}

}  // namespace tessera
