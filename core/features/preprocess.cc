#include "core/features/preprocess.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tessera {
namespace {

bool IsFinite(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace

PointCloud ScaleToHeight(const PointCloud& crop, double height) {
  if (!(height > 0.0)) throw std::invalid_argument("ScaleToHeight: the height must be positive");
  float top = 0.0f;
  for (size_t i = 0; i < crop.size(); ++i) {
    if (IsFinite(&crop.xyz[3 * i])) top = std::max(top, crop.xyz[3 * i + 2]);
  }
  PointCloud scaled = crop;
  if (!(top > 0.0f)) return scaled;
  const double factor = height / static_cast<double>(top);
  for (size_t i = 0; i < scaled.size(); ++i) {
    float& z = scaled.xyz[3 * i + 2];
    z = static_cast<float>(static_cast<double>(z) * factor);
  }
  return scaled;
}

float FloatAtMost(double bound) {
  const auto f = static_cast<float>(bound);
  return static_cast<double>(f) > bound ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                        : f;
}

PointCloud CropToBox(const PointCloud& crop, const TessellationOptions& options) {
  const float half_depth = FloatAtMost(options.box_depth / 2.0);
  const float half_width = FloatAtMost(options.box_width / 2.0);
  const float top = FloatAtMost(options.box_height);
  PointCloud kept;
  for (size_t i = 0; i < crop.size(); ++i) {
    const float* p = &crop.xyz[3 * i];
    if (!IsFinite(p)) continue;
    if (std::abs(p[0]) > half_depth || std::abs(p[1]) > half_width || p[2] < 0.0f || p[2] > top)
      continue;
    kept.xyz.insert(kept.xyz.end(), p, p + 3);
    if (crop.HasColour()) kept.rgb.insert(kept.rgb.end(), &crop.rgb[3 * i], &crop.rgb[3 * i] + 3);
  }
  kept.width = static_cast<int>(kept.size());
  kept.height = 1;
  return kept;
}

std::vector<bool> InformativeVoxels(const std::vector<int64_t>& sparse, int64_t training_samples,
                                    double fraction) {
  if (training_samples <= 0) throw std::invalid_argument("InformativeVoxels: no training samples");
  std::vector<bool> keep(sparse.size());
  for (size_t v = 0; v < sparse.size(); ++v) {
    // "in at least 30% of the cases": a voxel sparse in exactly 30% of them goes.
    keep[v] = static_cast<double>(sparse[v]) < fraction * static_cast<double>(training_samples);
  }
  return keep;
}

}  // namespace tessera
