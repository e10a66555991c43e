// `grabber`: a folder written by PCL's grabbers. A frame is frame_<stamp>.pcd (organized XYZRGB(A))
// and/or frame_<stamp>_depth.tiff (+ frame_<stamp>_rgb.tiff), with frame_<stamp>.xml holding the
// depth camera's intrinsics. Files of one stamp are one frame, whichever of them exist: LoadFrame
// decodes the images when there are any and the cloud otherwise. The first XML's intrinsics stand
// for the whole recording (one sensor); frames are ordered by the time in their names.

#include <algorithm>
#include <map>

#include "core/util/error.h"
#include "io/image/image_header.h"
#include "io/pcd/pcd_file.h"
#include "io/pcl/cloud_formats.h"
#include "io/readers/format_readers.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

struct StampFiles {
  double time = 0.0;
  fs::path pcd, depth, rgb, xml;
};

// Files of one stamp by their role; names that are not grabber names are left alone.
void Classify(const fs::path& path, std::map<std::string, StampFiles>& stamps) {
  const std::string name = path.filename().string();
  const std::string stamp = cloud_formats::StampOfFileName(name);
  if (stamp.empty()) return;
  StampFiles& files = stamps[stamp];
  files.time = *cloud_formats::ParseGrabberStamp(stamp);
  const std::string stem = "frame_" + stamp;
  if (name == stem + ".pcd") files.pcd = path;
  if (name == stem + ".xml") files.xml = path;
  if (name == stem + "_depth.tiff" || name == stem + "_depth.tif") files.depth = path;
  if (name == stem + "_rgb.tiff" || name == stem + "_rgb.tif") files.rgb = path;
}

std::vector<StampFiles> ListStamps(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder, "is not a folder");
  std::map<std::string, StampFiles> by_stamp;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file()) Classify(entry.path(), by_stamp);
  }
  std::vector<StampFiles> stamps;
  for (auto& [stamp, files] : by_stamp) stamps.push_back(files);
  // Map order is the stamp text; times decide (equal for equal text, so the sort is stable).
  std::stable_sort(stamps.begin(), stamps.end(),
                   [](const StampFiles& a, const StampFiles& b) { return a.time < b.time; });
  return stamps;
}

FrameEntry EntryOf(const StampFiles& files, const fs::path& root, long index) {
  FrameEntry entry;
  entry.index = index;
  entry.timestamp = files.time;
  if (!files.pcd.empty()) entry.cloud = files.pcd.lexically_relative(root);
  if (!files.depth.empty()) entry.depth = files.depth.lexically_relative(root);
  if (!files.rgb.empty()) entry.rgb = files.rgb.lexically_relative(root);
  return entry;
}

// The frame size from the first frame's header: the depth image's, else the cloud's.
std::pair<int, int> FrameSize(const StampFiles& first) {
  if (!first.depth.empty()) {
    const ImageHeader header = ReadTiffHeader(first.depth);
    return {header.width, header.height};
  }
  const PcdHeader header = ReadPcdHeader(first.pcd);
  if (!header.IsOrganized()) throw InputError(first.pcd, "is not an organized cloud");
  return {header.width, header.height};
}

fs::path FirstXml(const std::vector<StampFiles>& stamps) {
  for (const StampFiles& files : stamps) {
    if (!files.xml.empty()) return files.xml;
  }
  return {};
}

}  // namespace

bool IsGrabberFileName(const std::string& file_name) {
  return !cloud_formats::StampOfFileName(file_name).empty();
}

RecordingIndex IndexGrabber(const fs::path& folder, const ReaderOptions& options) {
  RecordingIndex index;
  index.format = RecordingFormat::kGrabber;
  index.root = folder;
  index.name = folder.filename().string();
  index.sensor = "openni";
  const std::vector<StampFiles> stamps = ListStamps(folder);
  std::vector<StampFiles> frames;
  size_t rgb_only = 0;
  for (const StampFiles& files : stamps) {
    if (!files.pcd.empty() || !files.depth.empty()) {
      frames.push_back(files);
    } else if (!files.rgb.empty()) {
      ++rgb_only;
    }
  }
  if (frames.empty()) {
    throw InputError(folder,
                     "holds no grabber frames (frame_<time>.pcd or frame_<time>_depth.tiff)");
  }
  if (rgb_only > 0) {
    index.warnings.push_back(std::to_string(rgb_only) +
                             " RGB images without depth or cloud skipped");
  }
  const auto [width, height] = FrameSize(frames.front());
  cloud_formats::IntrinsicsSources sources;
  sources.options = &options;
  sources.xml = FirstXml(stamps);
  sources.first_cloud = frames.front().pcd;
  sources.width = width;
  sources.height = height;
  index.intrinsics = cloud_formats::ResolveIntrinsics(sources, index.warnings);
  if (!sources.xml.empty())
    index.depth_scale = cloud_formats::ReadGrabberXml(sources.xml).depth_scale;
  for (size_t i = 0; i < frames.size(); ++i) {
    index.frames.push_back(EntryOf(frames[i], folder, static_cast<long>(i)));
  }
  return index;
}

}  // namespace tessera
