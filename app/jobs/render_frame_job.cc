#include "app/jobs/render_frame_job.h"

#include <algorithm>
#include <cmath>

#include "app/jobs/person_region.h"
#include "core/geometry/backprojection.h"
#include "core/geometry/person_sample.h"
#include "core/tessellation/tessellation.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/files/output_file.h"
#include "io/pcd/pcd_file.h"

namespace tessera {
namespace {

std::string TrackKey(const DetectionRow& d) { return d.track.empty() ? d.person_code : d.track; }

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
      a.colour = TrackColour(TrackKey(d));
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

// A pre-segmented crop sits in the crop frame (median x/y at the origin), so it is moved forward
// to be seen from the sensor's side.
cv::Mat CropViewOf(const PointCloud& crop) {
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift(0, 3) = 1.0;
  const PointCloud cloud = Transform(crop, shift);
  return BirdsEyeView(cloud, {}, FitBirdsEye(cloud));
}

// A crop recording's frame is one person's cloud: all of it is the frame's detection's.
FrameCloud CropCloud(const PointCloud& crop, const std::vector<DetectionRow>& detections) {
  FrameCloud cloud;
  cloud.crop_frame = true;
  cloud.points = FinitePoints(crop);
  cloud.person.assign(cloud.points.size(), detections.empty() ? -1 : 0);
  for (const DetectionRow& d : detections) {
    cloud.colours.push_back(TrackColour(TrackKey(d)));
    cloud.crops.push_back(cloud.points);
  }
  return cloud;
}

// The world cloud with each point's person: the pixels each detection's cut-out keeps (where two
// overlap, the later detection's).
FrameCloud WorldCloud(const Frame& frame, const CameraToWorld& pose,
                      const std::vector<DetectionRow>& detections, bool with_crops) {
  FrameCloud cloud;
  std::vector<int32_t> kept;
  cloud.points =
      FinitePoints(Transform(BackProject(frame.depth, frame.rgb, frame.intrinsics), pose), &kept);
  cv::Mat owner(frame.depth.size(), CV_16SC1, cv::Scalar(-1));
  for (size_t k = 0; k < detections.size(); ++k) {
    // Colours are only needed for the crops: the cloud has its own.
    PersonCutOut cut = CutOutPerson(frame.depth, with_crops ? frame.rgb : cv::Mat(), frame.mask,
                                    RegionOf(detections[k]), frame.intrinsics, pose);
    owner.setTo(cv::Scalar(static_cast<double>(k)), cut.pixels);
    cloud.colours.push_back(TrackColour(TrackKey(detections[k])));
    if (with_crops) cloud.crops.push_back(std::move(cut.crop));
  }
  const auto* owners = owner.ptr<int16_t>();  // continuous: created here
  cloud.person.resize(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) cloud.person[i] = owners[kept[i]];
  return cloud;
}

}  // namespace

cv::Mat CropView(const RecordingRow& rec, const FrameRow& row) {
  return CropViewOf(ReadPcd(rec.root / row.entry.cloud));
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
                        const FrameRow& frame, const DrawFrameOptions& options) {
  FramePictures out;
  for (DetectionRow& d : db.Detections(frame.id))
    if (!options.source || d.source == *options.source) out.detections.push_back(std::move(d));
  if (recording.frames_are_crops) {
    const PointCloud crop = ReadPcd(recording.root / frame.entry.cloud);
    out.rgb = CropViewOf(crop);
    if (options.with_cloud) out.cloud = CropCloud(crop, out.detections);
    return out;
  }
  const auto annotations = Annotations(out.detections, true);
  const bool with_cloud = options.with_cloud && recording.camera_to_world.has_value();
  FrameEntry entry = frame.entry;
  if (!with_cloud) entry.mask.clear();  // only the cut-outs need the instance mask
  const Frame decoded = LoadFrame(recording.Source(), entry);
  if (!decoded.rgb.empty()) out.rgb = RgbView(decoded.rgb, annotations);
  out.depth = DepthView(decoded.depth, annotations);
  if (with_cloud)
    out.cloud = WorldCloud(decoded, *recording.camera_to_world, out.detections, options.with_crops);
  return out;
}

std::optional<FrameCloud> PersonCropCloud(const ProjectDatabase& db, int64_t recording_id,
                                          long frame_index, const std::string& person) {
  const RecordingRow recording = db.Recording(recording_id);
  const FrameRow row = db.FrameAt(recording_id, frame_index);
  std::vector<DetectionRow> mine;
  for (DetectionRow& d : db.Detections(row.id))
    if (d.person_code == person) mine.push_back(std::move(d));
  if (mine.empty()) return std::nullopt;
  mine.resize(1);
  if (recording.frames_are_crops) return CropCloud(ReadPcd(recording.root / row.entry.cloud), mine);
  if (!recording.camera_to_world) return std::nullopt;
  const Frame frame = LoadFrame(recording.Source(), row.entry);
  PersonCutOut cut = CutOutPerson(frame.depth, frame.rgb, frame.mask, RegionOf(mine[0]),
                                  frame.intrinsics, *recording.camera_to_world);
  return CropCloud(cut.crop, mine);
}

std::optional<LineSet> ParentVolumeOf(const DetectionRow& detection, const FrameCloud& cloud,
                                      const cv::Scalar& colour) {
  const TessellationOptions b;
  const auto depth = static_cast<float>(b.box_depth), width = static_cast<float>(b.box_width);
  if (cloud.crop_frame) {
    float top = 0.0f;
    for (size_t i = 2; i < cloud.points.xyz.size(); i += 3)
      top = std::max(top, cloud.points.xyz[i]);
    return ParentVolumeEdges({0.0f, 0.0f}, 0.0f, top, depth, width, colour);
  }
  const auto& centroid = detection.observation.centroid_world;
  if (!centroid) return std::nullopt;
  const auto& head = detection.observation.head_top_world;
  const auto top = static_cast<float>(head ? head->z() : b.box_height);
  const Eigen::Vector2f axis = centroid->head<2>().cast<float>();
  return ParentVolumeEdges(axis, std::atan2(axis.y(), axis.x()), top, depth, width, colour);
}

}  // namespace tessera
