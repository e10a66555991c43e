#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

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

// A frame as the Studio's recording browser shows it (docs/studio.md): the RGB image and the
// colour-mapped depth with the frame's detections, each box labelled with its person (or else its
// track) in its track's colour, hands as rings. A recording of pre-segmented crops gives the crop's
// cloud seen from the sensor's side as `rgb`, and no depth. With `source`, only the detections
// of that source (ground truth, the detector's, manual) are drawn and listed.
struct FramePictures {
  cv::Mat rgb, depth;  // CV_8UC3, R, G, B; empty when the recording has no such image
  std::vector<DetectionRow> detections;
};
FramePictures DrawFrame(const ProjectDatabase& db, const RecordingRow& recording,
                        const FrameRow& frame,
                        std::optional<DetectionSource> source = std::nullopt);

}  // namespace tessera
