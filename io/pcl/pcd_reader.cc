// `pcd`: a single PCD file or a folder of them, one frame per file in name order.
//
// Organized clouds (HEIGHT > 1) are camera-frame depth frames; their intrinsics come from a
// grabber-style XML beside the first file, else from the first cloud's own points, else the Kinect
// default (cloud_formats.h). Unorganized clouds are taken as person crops, as the SRL layout has
// them (frames_are_crops); nothing says who is in them, so their entries carry no persons. A folder
// mixing both is refused.

#include <algorithm>

#include "core/util/error.h"
#include "io/pcd/pcd_file.h"
#include "io/pcl/cloud_formats.h"
#include "io/readers/format_readers.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

// Unknown frame times are spaced at the Kinect's 30 Hz so that they stay ordered.
constexpr double kNominalFramePeriod = 1.0 / 30.0;

bool IsPcdFile(const fs::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  return entry.is_regular_file() && name.size() > 4 && name[0] != '.' &&
         entry.path().extension() == ".pcd";
}

std::vector<fs::path> ListPcdFiles(const fs::path& file_or_folder) {
  std::error_code ec;
  if (fs::is_regular_file(file_or_folder, ec)) return {file_or_folder};
  if (!fs::is_directory(file_or_folder, ec)) throw InputError(file_or_folder, "does not exist");
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(file_or_folder)) {
    if (IsPcdFile(entry)) files.push_back(entry.path());
  }
  if (files.empty()) throw InputError(file_or_folder, "holds no .pcd files");
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return files;
}

// Organized frames must all be images of one sensor; unorganized ones are crops. Returns whether
// the files are organized.
bool CheckConsistent(const std::vector<fs::path>& files, const std::vector<PcdHeader>& headers) {
  const PcdHeader& first = headers.front();
  for (size_t i = 1; i < files.size(); ++i) {
    const PcdHeader& h = headers[i];
    if (h.IsOrganized() != first.IsOrganized()) {
      throw InputError(files[i], std::string("is ") + (h.IsOrganized() ? "" : "un") +
                                     "organized, unlike " + files[0].filename().string());
    }
    if (h.IsOrganized() && (h.width != first.width || h.height != first.height)) {
      throw InputError(files[i], "is " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                                     ", unlike " + files[0].filename().string());
    }
  }
  return first.IsOrganized();
}

fs::path SiblingXml(const fs::path& cloud) {
  fs::path xml = cloud;
  xml.replace_extension(".xml");
  std::error_code ec;
  return fs::is_regular_file(xml, ec) ? xml : fs::path();
}

FrameEntry EntryOf(const fs::path& file, const fs::path& root, long index) {
  FrameEntry entry;
  entry.index = index;
  entry.cloud = file.lexically_relative(root);
  const std::string stamp = cloud_formats::StampOfFileName(file.filename().string());
  const auto time = cloud_formats::ParseGrabberStamp(stamp);
  entry.timestamp = time ? *time : static_cast<double>(index) * kNominalFramePeriod;
  return entry;
}

}  // namespace

RecordingIndex IndexPcd(const fs::path& file_or_folder, const ReaderOptions& options) {
  const std::vector<fs::path> files = ListPcdFiles(file_or_folder);
  std::vector<PcdHeader> headers;
  headers.reserve(files.size());
  for (const fs::path& file : files) headers.push_back(ReadPcdHeader(file));
  const bool organized = CheckConsistent(files, headers);

  RecordingIndex index;
  index.format = RecordingFormat::kPcd;
  const bool single = files.size() == 1 && files[0] == file_or_folder;
  index.root = single ? file_or_folder.parent_path() : file_or_folder;
  index.name = single ? file_or_folder.stem().string() : file_or_folder.filename().string();
  index.sensor = "unknown";
  index.frames_are_crops = !organized;
  if (organized) {
    cloud_formats::IntrinsicsSources sources;
    sources.options = &options;
    sources.xml = SiblingXml(files[0]);
    sources.first_cloud = files[0];
    sources.width = headers[0].width;
    sources.height = headers[0].height;
    index.intrinsics = cloud_formats::ResolveIntrinsics(sources, index.warnings);
  }
  for (size_t i = 0; i < files.size(); ++i) {
    index.frames.push_back(EntryOf(files[i], index.root, static_cast<long>(i)));
  }
  return index;
}

}  // namespace tessera
