#include "app/jobs/import_job.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>

#include "app/jobs/check_frames.h"
#include "core/geometry/backprojection.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/files/recording_fingerprint.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

struct PreparedRecording {
  RecordingIndex index;
  RecordingImport import;
  std::optional<int64_t> existing_id;
};

// Frames spread over the recording, so one frame with a person filling the view does not decide.
std::vector<size_t> FloorFitCandidates(size_t frames, int wanted) {
  std::vector<size_t> picks;
  const auto n = static_cast<size_t>(std::max(1, wanted));
  for (size_t k = 0; k < n && k < frames; ++k) picks.push_back(k * frames / std::min(n, frames));
  return picks;
}

std::optional<FloorFit> FitFloorOfRecording(const RecordingIndex& index,
                                            const ImportOptions& options, ProgressSink& progress,
                                            const std::stop_token& stop, std::string* why_not) {
  const FrameSource source = SourceOf(index);
  std::optional<FloorFit> best;
  const auto picks = FloorFitCandidates(index.frames.size(), options.floor_fit_frames);
  for (size_t k = 0; k < picks.size(); ++k) {
    ThrowIfStopped(stop);
    progress.Report("fitting the floor of " + index.name, static_cast<int64_t>(k),
                    static_cast<int64_t>(picks.size()));
    const size_t i = picks[k];
    const Frame frame = LoadFrame(source, index.frames[i]);
    const PointCloud cloud = BackProject(frame.depth, cv::Mat(), frame.intrinsics);
    auto fit = FitFloor(cloud, options.floor_fit, why_not);
    if (fit && (!best || fit->inlier_fraction > best->inlier_fraction)) best = fit;
  }
  return best;
}

void ResolveExtrinsics(PreparedRecording& r, const ImportOptions& options, ProgressSink& progress,
                       const std::stop_token& stop) {
  if (r.index.frames_are_crops) return;  // crops come in the crop frame already
  if (r.index.camera_to_world) {
    r.import.extrinsics_source = "recording";
    return;
  }
  std::string why_not;
  const auto fit = FitFloorOfRecording(r.index, options, progress, stop, &why_not);
  if (!fit) {
    throw InputError(r.index.root, "no plausible floor is visible to derive the sensor pose (" +
                                       why_not + "); the recording cannot be placed in the world");
  }
  r.import.camera_to_world = fit->camera_to_world;
  r.import.extrinsics_source = "floor_fit";
}

PreparedRecording Prepare(const fs::path& path, const ImportOptions& options,
                          const ProjectDatabase& db, ProgressSink& progress,
                          const std::stop_token& stop) {
  PreparedRecording r;
  const RecordingFormat format = options.format ? *options.format : DetectRecordingFormat(path);
  progress.Report("indexing " + path.filename().string(), 0, 0);
  r.index = IndexRecording(path, format, options.reader);
  ThrowIfStopped(stop);
  if (r.index.frames.empty()) throw InputError(path, "the recording holds no frames");
  r.import.person_prefix = options.person_prefix;
  r.import.fingerprint = FingerprintRecording(r.index, options.person_prefix);
  r.existing_id = db.FindRecordingByFingerprint(r.import.fingerprint);
  if (r.existing_id) return r;
  if (options.check_files) {
    CheckFramesInParallel(SourceOf(r.index), r.index.frames, options.check_threads,
                          "checking " + r.index.name, progress, stop);
  }
  ResolveExtrinsics(r, options, progress, stop);
  return r;
}

ImportedRecording Summarise(const fs::path& path, const PreparedRecording& r) {
  ImportedRecording out;
  out.path = path;
  out.format = r.index.format;
  out.already_imported = r.existing_id.has_value();
  out.recording_id = r.existing_id.value_or(0);
  out.frames = static_cast<int64_t>(r.index.frames.size());
  out.persons = static_cast<int64_t>(r.index.persons.size());
  out.extrinsics_source = r.import.extrinsics_source;
  out.warnings = r.index.warnings;
  return out;
}

// A folder that holds recordings rather than being one stands for them (RecordingsIn); with
// --format the user has said what each path is, so paths are taken as given.
std::vector<fs::path> RecordingPaths(const ImportOptions& options) {
  if (options.format) return options.paths;
  std::vector<fs::path> paths;
  for (const auto& path : options.paths) {
    for (auto& found : RecordingsIn(path)) paths.push_back(std::move(found));
  }
  return paths;
}

}  // namespace

void ImportOptions::Check() const {
  if (paths.empty()) throw InputError("import", "give at least one recording folder or file");
  for (const auto& p : paths) {
    std::error_code ec;
    if (!fs::exists(p, ec)) throw InputError(p, "no such file or folder");
  }
  if (floor_fit_frames < 1) throw InputError("--floor-fit-frames", "must be at least 1");
  if (check_threads < 1) throw InputError("--check-threads", "must be at least 1");
  if (!person_prefix.empty() &&
      !std::all_of(person_prefix.begin(), person_prefix.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      })) {
    throw InputError("--prefix", "may hold letters, digits, '_' and '-' only");
  }
}

ImportResult RunImport(const ImportOptions& options, ProgressSink& progress, std::stop_token stop) {
  options.Check();
  ProjectDatabase db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kWrite);
  const std::vector<fs::path> paths = RecordingPaths(options);
  std::vector<PreparedRecording> prepared;
  for (const auto& path : paths) prepared.push_back(Prepare(path, options, db, progress, stop));
  // One transaction for the whole command: a conflict found while writing the second recording
  // (a person code taken by another dataset) leaves the first unwritten too.
  ImportResult result;
  std::vector<std::pair<const RecordingIndex*, RecordingImport>> to_write;
  std::vector<size_t> rows_written;
  std::map<std::string, size_t> row_of;  // fingerprint -> the row that writes it
  for (size_t i = 0; i < prepared.size(); ++i) {
    result.recordings.push_back(Summarise(paths[i], prepared[i]));
    if (prepared[i].existing_id) continue;
    // The same content named twice in one call is imported once.
    if (!row_of.emplace(prepared[i].import.fingerprint, i).second) {
      result.recordings.back().already_imported = true;
      continue;
    }
    to_write.emplace_back(&prepared[i].index, prepared[i].import);
    rows_written.push_back(i);
  }
  ThrowIfStopped(stop);
  if (to_write.empty()) return result;
  progress.Report("writing the project", 0, 0);
  const std::vector<int64_t> ids = db.AddRecordings(to_write);
  for (size_t k = 0; k < ids.size(); ++k) result.recordings[rows_written[k]].recording_id = ids[k];
  for (size_t i = 0; i < result.recordings.size(); ++i) {
    auto& r = result.recordings[i];
    if (r.recording_id == 0)
      r.recording_id = result.recordings[row_of[prepared[i].import.fingerprint]].recording_id;
  }
  return result;
}

}  // namespace tessera

namespace tessera {
namespace {

Intrinsics ParseIntrinsics(const std::string& text) {
  std::istringstream in(text);
  Intrinsics k;
  char c1 = 0, c2 = 0, c3 = 0, c4 = 0, c5 = 0;
  in >> k.width >> c1 >> k.height >> c2 >> k.fx >> c3 >> k.fy >> c4 >> k.cx >> c5 >> k.cy;
  // Trailing blanks are fine; `in >> std::ws` on a stream already at its end would fail it.
  const bool read = !in.fail();
  if (read && !in.eof()) in >> std::ws;
  if (!read || !in.eof() || c1 != ',' || c2 != ',' || c3 != ',' || c4 != ',' || c5 != ',' ||
      !k.IsValid()) {
    throw InputError("--intrinsics", "expected W,H,FX,FY,CX,CY (e.g. 640,480,525,525,319.5,239.5)");
  }
  return k;
}

std::string IntrinsicsText(const std::optional<Intrinsics>& k) {
  if (!k) return {};
  std::ostringstream out;
  out << k->width << ',' << k->height << ',' << k->fx << ',' << k->fy << ',' << k->cx << ','
      << k->cy;
  return out.str();
}

std::string Count(int64_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace

void DescribeImportOptions(ImportOptions& o, JobOptions& out) {
  out.Paths("PATH", o.paths, "recording folders or files", true);
  out.Add({"--format",
           OptionKind::kText,
           "tum, cad60, srl, pcd, grabber or tessera (default: detect)",
           {},
           false,
           [&o] { return o.format ? std::string(ToString(*o.format)) : std::string(); },
           [&o](const std::string& text) {
             o.format = text.empty() ? std::nullopt
                                     : std::optional<RecordingFormat>(ParseRecordingFormat(text));
           }});
  out.Text("--prefix", o.person_prefix, "prefix for the recording's person codes");
  out.Add({"--intrinsics",
           OptionKind::kText,
           "W,H,FX,FY,CX,CY of the depth camera",
           {},
           false,
           [&o] { return IntrinsicsText(o.reader.intrinsics); },
           [&o](const std::string& text) {
             o.reader.intrinsics =
                 text.empty() ? std::nullopt : std::optional<Intrinsics>(ParseIntrinsics(text));
           }});
  out.Text("--tum-camera", o.reader.tum_camera, "freiburg1, freiburg2 or freiburg3 (TUM)");
  out.Add({"--no-check",
           OptionKind::kFlag,
           "skip reading every image header before import",
           {},
           false,
           [&o] { return std::string(o.check_files ? "false" : "true"); },
           [&o](const std::string& text) { o.check_files = text != "true"; }});
}

std::vector<std::string> ImportSummary(const ImportResult& result) {
  std::vector<std::string> lines;
  for (const auto& r : result.recordings) {
    for (const auto& w : r.warnings) lines.push_back("warning: " + r.path.string() + ": " + w);
    if (r.already_imported) {
      lines.push_back(r.path.string() + ": already imported as recording " +
                      std::to_string(r.recording_id) + "; nothing to do");
      continue;
    }
    lines.push_back(
        "imported " + r.path.string() + " (" + ToString(r.format) + ") as recording " +
        std::to_string(r.recording_id) + ": " + Count(r.frames, "frame") + ", " +
        Count(r.persons, "person") +
        (r.extrinsics_source.empty() ? "" : ", sensor pose from " + r.extrinsics_source));
  }
  return lines;
}

JobRun MakeImportJob(const std::filesystem::path& project) {
  ImportOptions options;
  options.project = project;
  return MakeJobRun("Import", std::move(options), &DescribeImportOptions,
                    [](const ImportOptions& o, ProgressSink& progress, std::stop_token stop) {
                      return ImportSummary(RunImport(o, progress, stop));
                    });
}

}  // namespace tessera
