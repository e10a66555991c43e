#include "io/readers/recording.h"

#include <algorithm>
#include <array>
#include <string_view>
#include <utility>

#include "core/util/error.h"
#include "io/readers/format_readers.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

constexpr std::array<std::pair<RecordingFormat, const char*>, 6> kFormatNames{{
    {RecordingFormat::kTum, "tum"},
    {RecordingFormat::kCad60, "cad60"},
    {RecordingFormat::kSrl, "srl"},
    {RecordingFormat::kPcd, "pcd"},
    {RecordingFormat::kGrabber, "grabber"},
    {RecordingFormat::kTessera, "tessera"},
}};

InputError UnknownFormat(const fs::path& path) {
  return InputError(path,
                    "cannot tell the recording format; give --format (tum, cad60, srl, pcd, "
                    "grabber, tessera)");
}

bool EndsWith(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

bool IsPcdName(const std::string& name) { return EndsWith(name, ".pcd"); }

// The SRL layout keeps clouds in person_XXX/ folders a few levels down (kinect2/clouds/person_XXX);
// the depth limit keeps an unrelated big tree from being walked in full.
bool HasSrlClouds(const fs::path& folder) {
  constexpr int kMaxDepth = 3;
  std::error_code ec;
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it.depth() >= kMaxDepth) it.disable_recursion_pending();
    const std::string name = it->path().filename().string();
    const std::string parent = it->path().parent_path().filename().string();
    if (name.starts_with("person_") && EndsWith(name, "_cloud.pcd") &&
        parent.starts_with("person_")) {
      return true;
    }
  }
  return false;
}

struct PcdFolderContents {
  int pcd_files = 0;
  bool grabber_names = false;  // frame_<stamp>.pcd, frame_<stamp>_depth.tiff, ...
};

PcdFolderContents ScanTopLevel(const fs::path& folder) {
  PcdFolderContents contents;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (IsPcdName(name)) ++contents.pcd_files;
    if (IsGrabberFileName(name)) contents.grabber_names = true;
  }
  return contents;
}

std::optional<RecordingFormat> FolderFormat(const fs::path& folder) {
  // Order matters: TUM folders carry a groundtruth.txt (the camera trajectory) too.
  if (fs::exists(folder / "recording.json")) return RecordingFormat::kTessera;
  if (fs::exists(folder / "rgb.txt") && fs::exists(folder / "depth.txt")) {
    return RecordingFormat::kTum;
  }
  if (fs::exists(folder / "activityLabel.txt")) return RecordingFormat::kCad60;
  if (fs::exists(folder / "groundtruth.txt") || HasSrlClouds(folder)) return RecordingFormat::kSrl;
  const PcdFolderContents contents = ScanTopLevel(folder);
  // A grabber folder may hold TIFF pairs only; a plain PCD folder may have an XML beside a cloud.
  if (contents.grabber_names) return RecordingFormat::kGrabber;
  if (contents.pcd_files > 0) return RecordingFormat::kPcd;
  return std::nullopt;
}

RecordingFormat DetectFolderFormat(const fs::path& folder) {
  if (fs::is_empty(folder)) throw InputError(folder, "the folder is empty");
  if (const auto format = FolderFormat(folder)) return *format;
  throw UnknownFormat(folder);
}

std::vector<fs::path> RecordingSubfolders(const fs::path& folder) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_directory() && !fs::is_empty(entry.path()) && FolderFormat(entry.path())) {
      found.push_back(entry.path());
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

const char* ToString(RecordingFormat format) {
  for (const auto& [value, name] : kFormatNames) {
    if (value == format) return name;
  }
  return "unknown";
}

RecordingFormat ParseRecordingFormat(const std::string& name, const std::string& where) {
  for (const auto& [value, known] : kFormatNames) {
    if (name == known) return value;
  }
  throw InputError(where, "unknown recording format '" + name +
                              "'; use one of tum, cad60, srl, pcd, grabber, tessera");
}

RecordingFormat DetectRecordingFormat(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path, "does not exist");
  if (fs::is_directory(status)) return DetectFolderFormat(path);
  if (fs::is_regular_file(status) && IsPcdName(path.filename().string())) {
    return RecordingFormat::kPcd;
  }
  throw UnknownFormat(path);
}

std::vector<fs::path> RecordingsIn(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec) || fs::is_empty(path, ec) || FolderFormat(path)) return {path};
  // A synth output: its recordings/, not its srl/ layout, which holds the same persons again.
  if (fs::exists(path / "synth.json") && fs::is_directory(path / "recordings", ec)) {
    std::vector<fs::path> found = RecordingSubfolders(path / "recordings");
    if (!found.empty()) return found;
  }
  std::vector<fs::path> found = RecordingSubfolders(path);
  if (found.empty()) return {path};  // DetectRecordingFormat names what is wrong with it
  return found;
}

RecordingIndex IndexRecording(const fs::path& path, RecordingFormat format,
                              const ReaderOptions& options) {
  if (!fs::exists(path)) throw InputError(path, "does not exist");
  fs::path absolute = fs::absolute(path).lexically_normal();
  // "folder/" normalises to a path with an empty file name, which would leave the name empty.
  if (!absolute.has_filename()) absolute = absolute.parent_path();
  RecordingIndex index;
  switch (format) {
    case RecordingFormat::kTum:
      index = IndexTum(absolute, options);
      break;
    case RecordingFormat::kCad60:
      index = IndexCad60(absolute, options);
      break;
    case RecordingFormat::kSrl:
      index = IndexSrl(absolute, options);
      break;
    case RecordingFormat::kPcd:
      index = IndexPcd(absolute, options);
      break;
    case RecordingFormat::kGrabber:
      index = IndexGrabber(absolute, options);
      break;
    case RecordingFormat::kTessera:
      index = IndexTessera(absolute, options);
      break;
  }
  index.format = format;
  if (index.root.empty()) index.root = absolute;
  return index;
}

FrameSource SourceOf(const RecordingIndex& index) {
  FrameSource source;
  source.format = index.format;
  source.root = index.root;
  source.intrinsics = index.intrinsics;
  source.depth_scale = index.depth_scale;
  source.frames_are_crops = index.frames_are_crops;
  return source;
}

}  // namespace tessera
