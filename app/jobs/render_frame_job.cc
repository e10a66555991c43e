#include "app/jobs/render_frame_job.h"

#include "core/geometry/backprojection.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/files/output_file.h"
#include "io/pcl/pcd_file.h"

namespace tessera {
namespace {

// Boxes in one colour, as `render-frame` has always drawn them; the browser colours them by track
// and draws the hands.
std::vector<ViewAnnotation> Annotations(const std::vector<DetectionRow>& detections,
                                        bool browser = false) {
  std::vector<ViewAnnotation> out;
  for (const auto& d : detections) {
    ViewAnnotation a;
    a.label = d.person_code.empty() ? d.track : d.person_code;
    a.box = d.observation.box;
    a.centroid_world = d.observation.centroid_world;
    if (browser) {
      a.colour = TrackColour(d.track.empty() ? d.person_code : d.track);
      for (const Hand& h : d.observation.hands)
        if (h.pixel)
          a.hands.emplace_back(static_cast<int>(h.pixel->x()), static_cast<int>(h.pixel->y()));
    }
    out.push_back(std::move(a));
  }
  return out;
}

cv::Mat FrameViewImage(const RecordingRow& rec, const FrameRow& row,
                       const std::vector<ViewAnnotation>& annotations,
                       const RenderFrameOptions& options) {
  const Frame frame = LoadFrame(rec.Source(), row.entry);
  switch (options.view) {
    case FrameView::kRgb:
      if (frame.rgb.empty()) {
        throw InputError("--view", "recording " + std::to_string(rec.id) + " has no colour images");
      }
      return RgbView(frame.rgb, annotations);
    case FrameView::kDepth:
      return DepthView(frame.depth, annotations);
    case FrameView::kCloud:
      break;
  }
  if (!rec.camera_to_world) {
    throw InputError("--view", "recording " + std::to_string(rec.id) + " has no sensor pose");
  }
  const PointCloud camera = BackProject(frame.depth, frame.rgb, frame.intrinsics);
  const PointCloud world = Transform(camera, *rec.camera_to_world);
  return BirdsEyeView(world, annotations, options.birds_eye.value_or(FitBirdsEye(world)));
}

}  // namespace

// A pre-segmented crop sits in the crop frame (median x/y at the origin), so it is moved forward
// to be seen from the sensor's side.
cv::Mat CropView(const RecordingRow& rec, const FrameRow& row) {
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift(0, 3) = 1.0;
  const PointCloud cloud = Transform(ReadPcd(rec.root / row.entry.cloud), shift);
  return BirdsEyeView(cloud, {}, FitBirdsEye(cloud));
}

FrameView ParseFrameView(const std::string& name) {
  if (name == "rgb") return FrameView::kRgb;
  if (name == "depth") return FrameView::kDepth;
  if (name == "cloud") return FrameView::kCloud;
  throw InputError("--view", "'" + name + "' is not a view (rgb, depth, cloud)");
}

void RenderFrameOptions::Check() const {
  if (out.extension() != ".png") throw InputError(out, "the output must be a .png file");
  CheckOutputPath(out);
  if (frame_index < 0) throw InputError("--frame", "must be 0 or more");
}

void RunRenderFrame(const RenderFrameOptions& options) {
  options.Check();
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  const RecordingRow rec = db.Recording(options.recording_id);
  const FrameRow row = db.FrameAt(rec.id, options.frame_index);
  const auto annotations = Annotations(db.Detections(row.id));
  cv::Mat image;
  if (rec.frames_are_crops) {
    if (options.view != FrameView::kCloud) {
      throw InputError("--view", "recording " + std::to_string(rec.id) +
                                     " holds pre-segmented person crops without images; use "
                                     "--view cloud");
    }
    image = CropView(rec, row);
  } else {
    image = FrameViewImage(rec, row, annotations, options);
  }
  WriteAtomically(options.out, [&](const std::filesystem::path& temp) { WriteImage(temp, image); });
}

FramePictures DrawFrame(const ProjectDatabase& db, const RecordingRow& recording,
                        const FrameRow& frame, std::optional<DetectionSource> source) {
  FramePictures out;
  for (DetectionRow& d : db.Detections(frame.id))
    if (!source || d.source == *source) out.detections.push_back(std::move(d));
  if (recording.frames_are_crops) {
    out.rgb = CropView(recording, frame);
    return out;
  }
  const auto annotations = Annotations(out.detections, true);
  FrameEntry entry = frame.entry;
  entry.mask.clear();
  const Frame decoded = LoadFrame(recording.Source(), entry);
  if (!decoded.rgb.empty()) out.rgb = RgbView(decoded.rgb, annotations);
  out.depth = DepthView(decoded.depth, annotations);
  return out;
}

}  // namespace tessera
