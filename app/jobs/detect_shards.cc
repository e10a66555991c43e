// Detection as shards and their merge (docs/scaling.md, detect): each shard detects in its
// recordings and writes what it found per frame; the merge links tracks and stores recording
// after recording, as the unsharded run does, so the project ends up the same.
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "app/jobs/detect_recordings.h"
#include "app/jobs/detector_data.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "io/features/feature_cache.h"
#include "io/files/output_file.h"
#include "io/files/shard_files.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kDetectPrefix = "detect";
constexpr const char* kDetectSuffix = ".json";
constexpr const char* kDetectFormat = "tessera detect shard";
constexpr int kDetectVersion = 1;

json DetectNumber(double v) { return std::isnan(v) ? json(nullptr) : json(v); }
double DetectNumberOf(const json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }
json DetectVector(const auto& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(DetectNumber(v[i]));
  return out;
}
template <typename V>
V DetectVectorOf(const json& j) {
  V v;
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = DetectNumberOf(j.at(static_cast<size_t>(i)));
  return v;
}
json DetectOptional(const auto& v) { return v ? DetectVector(*v) : json(nullptr); }

std::string SilhouetteHex(const std::vector<uint8_t>& bytes) {
  static const char* kDigits = "0123456789abcdef";
  std::string text;
  for (const uint8_t b : bytes) {
    text += kDigits[b >> 4];
    text += kDigits[b & 15];
  }
  return text;
}
std::vector<uint8_t> SilhouetteOf(const std::string& hex) {
  std::vector<uint8_t> bytes;
  for (size_t i = 0; i + 1 < hex.size(); i += 2)
    bytes.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return bytes;
}

json DetectionJson(const FoundDetection& d) {
  json hands = json::array();
  for (const Hand& h : d.hands) {
    hands.push_back({h.side, DetectOptional(h.world), DetectOptional(h.pixel),
                     h.confidence ? DetectNumber(*h.confidence) : json(nullptr)});
  }
  return {DetectVector(d.head_top),
          DetectVector(d.centroid),
          json{d.box.x0, d.box.y0, d.box.x1, d.box.y1},
          DetectNumber(d.score),
          hands,
          SilhouetteHex(d.silhouette)};
}

FoundDetection DetectionOf(const json& j) {
  FoundDetection d;
  d.head_top = DetectVectorOf<Eigen::Vector3d>(j.at(0));
  d.centroid = DetectVectorOf<Eigen::Vector3d>(j.at(1));
  d.box = {j.at(2).at(0).get<int>(), j.at(2).at(1).get<int>(), j.at(2).at(2).get<int>(),
           j.at(2).at(3).get<int>()};
  d.score = DetectNumberOf(j.at(3));
  for (const json& h : j.at(4)) {
    Hand hand;
    hand.side = h.at(0).get<std::string>();
    if (!h.at(1).is_null()) hand.world = DetectVectorOf<Eigen::Vector3d>(h.at(1));
    if (!h.at(2).is_null()) hand.pixel = DetectVectorOf<Eigen::Vector2d>(h.at(2));
    if (!h.at(3).is_null()) hand.confidence = DetectNumberOf(h.at(3));
    d.hands.push_back(std::move(hand));
  }
  d.silhouette = SilhouetteOf(j.at(5).get<std::string>());
  return d;
}

// The options the detections follow from, as their texts (job_options.h), the model's path
// absolute for the merge.
json DetectResultOptions(const DetectOptions& options) {
  DetectOptions copy = options;
  if (!copy.model.empty()) copy.model = fs::absolute(options.model).lexically_normal();
  JobOptions described;
  DescribeDetectOptions(copy, described);
  return described.Texts({"--shard", "--shard-dir"});
}

// The recordings shard K of N takes: K, K + N, ...
bool IsShardRecording(size_t recording, Shard shard) {
  return recording % shard.count == shard.index;
}

}  // namespace

DetectResult RunDetectShard(const DetectOptions& options, ProgressSink& progress,
                            const std::stop_token& stop) {
  const Shard shard = ParseShard("--shard", options.shard);
  const auto start = std::chrono::steady_clock::now();
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kSnapshot);
  const std::vector<RecordingRow> all = DetectorRecordings(db, options.recordings, false);
  std::vector<RecordingRow> mine;
  for (size_t r = 0; r < all.size(); ++r)
    if (IsShardRecording(r, shard)) mine.push_back(all[r]);
  DetectResult result;
  json recordings = json::array();
  DetectRecordings(db, mine, options, progress, stop,
                   [&](size_t r, const std::vector<FrameRow>& frames,
                       std::vector<std::vector<FoundDetection>>&& found) {
                     json per_frame = json::array();
                     DetectedRecording summary;
                     summary.recording_id = mine[r].id;
                     summary.frames = static_cast<int64_t>(frames.size());
                     for (const auto& f : found) {
                       json list = json::array();
                       for (const FoundDetection& d : f) {
                         list.push_back(DetectionJson(d));
                         summary.hands += static_cast<int64_t>(d.hands.size());
                       }
                       summary.detections += static_cast<int64_t>(f.size());
                       per_frame.push_back(std::move(list));
                     }
                     recordings.push_back({{"id", mine[r].id}, {"frames", per_frame}});
                     result.recordings.push_back(summary);
                     result.frames += summary.frames;
                   });
  const json options_json = DetectResultOptions(options);
  const std::string project_hash = FileContentHash(options.project);
  const std::string model_hash = options.model.empty() ? "" : FileContentHash(options.model);
  const std::string run = RunNameOf(json{
      {"options", options_json},
      {"project", project_hash},
      {"model", model_hash},
      {"recordings", all.size()}}.dump());
  const json file = {{"format", kDetectFormat},
                     {"version", kDetectVersion},
                     {"run", run},
                     {"shard", shard.index},
                     {"of", shard.count},
                     {"total", all.size()},
                     {"options", options_json},
                     {"project_hash", project_hash},
                     {"model_hash", model_hash},
                     {"recordings", recordings}};
  MakeFolders(options.shard_dir);
  result.shard_file = options.shard_dir / ShardFileName(kDetectPrefix, run, shard, kDetectSuffix);
  WriteAtomically(result.shard_file,
                  [&](const fs::path& temp) { WriteTextFile(temp, file.dump()); });
  result.seconds = SecondsSince(start);
  return result;
}

void DescribeMergeDetectOptions(MergeDetectOptions& o, JobOptions& out) {
  out.Path("--shard-dir", o.shard_dir, "the folder the shards were written into",
           OptionKind::kInputPath, true);
}

DetectResult RunMergeDetect(const MergeDetectOptions& merge, ProgressSink& progress) {
  if (merge.shard_dir.empty()) throw InputError("--shard-dir", "is required");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<json> shards =
      ReadJsonShards(merge.shard_dir, kDetectPrefix, kDetectSuffix, "", kDetectFormat,
                     kDetectVersion, {"options", "total", "project_hash", "model_hash"});
  const size_t n = shards.size();
  DetectOptions options;
  JobOptions described;
  DescribeDetectOptions(options, described);
  described.Assign(shards[0]["options"], merge.shard_dir);
  options.project = merge.project;
  if (FileContentHash(merge.project) != shards[0]["project_hash"].get<std::string>()) {
    throw InputError(merge.project, "has changed since the shards in " + merge.shard_dir.string() +
                                        " read it; run them again");
  }
  auto db = ProjectDatabase::Open(merge.project, ProjectDatabase::Access::kWrite);
  const std::vector<RecordingRow> recordings = DetectorRecordings(db, options.recordings, false);
  const size_t total = shards[0]["total"].get<size_t>();
  // Every shard checked complete before anything is stored.
  std::vector<std::vector<FrameRow>> frames(recordings.size());
  for (size_t k = 0; k < n; ++k) {
    size_t expected = 0;
    for (size_t r = k; r < total; r += n) ++expected;
    if (shards[k].value("recordings", json::array()).size() != expected ||
        recordings.size() != total) {
      throw InputError(merge.shard_dir / ShardFileName(kDetectPrefix, shards[k]["run"],
                                                       {uint32_t(k), uint32_t(n)}, kDetectSuffix),
                       "is incomplete: it does not hold recordings " + std::to_string(k) + ", " +
                           std::to_string(k + n) + ", ... of the run");
    }
  }
  for (size_t r = 0; r < recordings.size(); ++r) {
    FrameFilter filter;
    filter.recording_id = recordings[r].id;
    frames[r] = db.Frames(filter);
    const json& got = shards[r % n]["recordings"][r / n];
    if (got.value("id", int64_t{-1}) != recordings[r].id ||
        got.value("frames", json::array()).size() != frames[r].size()) {
      throw InputError(merge.project, "does not hold the recordings the shards read (recording " +
                                          std::to_string(recordings[r].id) + ")");
    }
  }
  DetectResult result;
  for (size_t r = 0; r < recordings.size(); ++r) {
    progress.Report("storing", static_cast<int64_t>(r), static_cast<int64_t>(recordings.size()));
    std::vector<std::vector<FoundDetection>> found;
    for (const json& list : shards[r % n]["recordings"][r / n]["frames"]) {
      found.emplace_back();
      for (const json& d : list) found.back().push_back(DetectionOf(d));
    }
    result.recordings.push_back(StoreRecording(db, recordings[r], frames[r], found, options, {}));
    result.frames += result.recordings.back().frames;
  }
  result.seconds = SecondsSince(start);
  return result;
}

}  // namespace tessera
