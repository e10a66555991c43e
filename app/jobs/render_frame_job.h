#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "core/render/cloud_scene.h"
#include "core/render/frame_views.h"
#include "io/db/project_database.h"

namespace tessera {

enum class FrameView { kRgb, kDepth, kCloud };
FrameView ParseFrameView(const std::string& name);  // rgb | depth | cloud; InputError otherwise

struct RenderFrameOptions {
  std::filesystem::path project;
  int64_t recording_id = 0;
  long frame_index = 0;
  FrameView view = FrameView::kRgb;
  std::filesystem::path out;                 // .png
  std::optional<BirdsEyeOptions> birds_eye;  // default: fitted to the cloud

  void Check() const;
};

// Draws one frame of a recording (RGB, colour-mapped depth, or the world-frame cloud from above)
// with its ground-truth detections, and writes it to `out` atomically.
void RunRenderFrame(const RenderFrameOptions& options);

// A pre-segmented crop's cloud (SRL) drawn from the sensor's side.
cv::Mat CropView(const RecordingRow& recording, const FrameRow& frame);

// The frame's cloud as the Studio's 3D view draws it (docs/studio.md, The 3D view): its finite
// points in the world frame (a pre-segmented crop's in its crop frame), and for each point the
// detection whose cut-out (the export's, CutOutPerson) holds it.
struct FrameCloud {
  PointCloud points;                // finite points, unorganized
  std::vector<int16_t> person;      // per point: an index into FramePictures::detections, or -1
  std::vector<cv::Scalar> colours;  // per detection: its track's colour, as in the pictures
  // Per detection when asked (DrawFrameOptions::with_crops): the person's cut-out in the crop
  // frame, with colours, as the export writes it (what the live classification scores).
  std::vector<PointCloud> crops;
  bool crop_frame = false;  // a pre-segmented crop: one person around the origin
};

// A frame as the Studio's recording browser shows it (docs/studio.md): the RGB image and the
// colour-mapped depth with the frame's detections, each box labelled with its person (or else its
// track) in its track's colour, hands as rings. A recording of pre-segmented crops gives the crop's
// cloud seen from the sensor's side as `rgb`, and no depth. With `source`, only the detections
// of that source (ground truth, the detector's, manual) are drawn and listed. With `with_cloud`,
// also the cloud, when the recording has a sensor pose or holds crops.
struct FramePictures {
  cv::Mat rgb, depth;  // CV_8UC3, R, G, B; empty when the recording has no such image
  std::vector<DetectionRow> detections;
  std::optional<FrameCloud> cloud;
};
struct DrawFrameOptions {
  std::optional<DetectionSource> source;
  bool with_cloud = false;
  bool with_crops =
      false;  // with the cloud, also each person's coloured cut-out (FrameCloud::crops)
};
FramePictures DrawFrame(const ProjectDatabase& db, const RecordingRow& recording,
                        const FrameRow& frame, const DrawFrameOptions& options = {});

// One person's cut-out of one frame, in the crop frame, as the export cuts it (Annotate's 3D view
// of a crop; docs/studio.md). Empty when the frame has no detection of the person or, outside a
// crop recording, the recording has no sensor pose.
std::optional<FrameCloud> PersonCropCloud(const ProjectDatabase& db, int64_t recording_id,
                                          long frame_index, const std::string& person);

// The edges of the parent volume B (TessellationOptions' default sides) around a detection in its
// frame's cloud: on the person's vertical axis, turned to the line of sight, from the floor to the
// head top. Without a centroid (nothing to place it by) there is none, except in a crop's frame,
// where B stands on the origin up to the cloud's top.
std::optional<LineSet> ParentVolumeOf(const DetectionRow& detection, const FrameCloud& cloud,
                                      const cv::Scalar& colour);

}  // namespace tessera
