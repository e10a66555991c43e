#include "app/jobs/person_region.h"

#include <stdexcept>
#include <string>

#include "core/detection/run_length.h"
#include "core/util/error.h"

namespace tessera {

PersonRegion RegionOf(const DetectionRow& d) {
  cv::Mat silhouette;
  if (!d.silhouette.empty()) {
    try {
      silhouette = detection::DecodeRunLength(d.silhouette);
    } catch (const std::invalid_argument& e) {
      throw InputError("detection " + std::to_string(d.id), std::string("silhouette: ") + e.what());
    }
  }
  return {silhouette, d.mask_value, d.observation.box, d.observation.centroid_world,
          d.observation.head_top_world};
}

}  // namespace tessera
