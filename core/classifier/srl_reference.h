#pragma once

// The classifiers the SRL authors published, with the semantics of their reference
// implementation (docs/srl_models.md): its 19 features and their quirks, closed volumes, z scaling
// by the highest point in float32, no centring, per-volume active features, float32 thresholds, a
// missing value following the child that saw more training samples, and label = (float) sum >= 0.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "core/types/point_cloud.h"

namespace tessera {

inline constexpr int kSrlFeatureCount = 19;

// The reference's feature names in its id order (the YAML's `feature_names` must be this list).
std::span<const std::string_view> SrlFeatureNames();

struct SrlVolume {
  float x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;  // closed on all six faces
  uint32_t active = 0;  // bit f: feature id f is computed for this volume
};

// A depth-1 tree: value <= threshold (both float32) goes left.
struct SrlTree {
  uint32_t volume = 0;
  int feature = 0;
  float threshold = 0;
  double left = 0, right = 0;
  bool missing_goes_left = false;  // the left leaf had strictly more training samples
  // The training samples that reached each leaf: how the real training set's values lay around
  // the threshold (docs/accuracy.md, Realism).
  int64_t left_samples = 0, right_samples = 0;
};

struct SrlModel {
  float scale_z_to = 0;  // 0: no scaling
  float crop_z_min = -std::numeric_limits<float>::infinity();
  float crop_z_max = std::numeric_limits<float>::infinity();
  int min_points = 4;
  std::vector<SrlVolume> volumes;
  std::vector<SrlTree> trees;
};

// Throws std::invalid_argument with one line naming what is wrong (indices, bounds, a tree on a
// feature its volume does not compute, non-finite values).
void CheckSrlModel(const SrlModel& model);

// The cloud as the reference classifies it: z scaled and cropped, nothing else (no centring, NaN
// points kept).
PointCloud SrlPreprocess(const SrlModel& model, const PointCloud& cloud);

// The active features of volume `v` of a preprocessed cloud, computed as the reference does
// (double, in point order); NaN for inactive features, +-inf or NaN where the reference's value
// is not finite (a missing value).
std::array<double, kSrlFeatureCount> SrlVolumeFeatures(const SrlModel& model,
                                                       const PointCloud& preprocessed, size_t v);

// The reference's sum of the trees' outputs, in double, computed the direct way (every volume's
// points by the box test): the definition SrlScorer is tested against.
double SrlReferenceSum(const SrlModel& model, const PointCloud& cloud);

// Each tree's feature value on the cloud (non-finite: missing), by the direct definition.
std::vector<double> SrlTreeValues(const SrlModel& model, const PointCloud& cloud);

// The sum fast: points binned once into the volumes' lists, moments per list. Falls back to
// SrlReferenceSum where the shortcut does not apply (docs/srl_models.md, Speed). Not thread-safe.
class SrlScorer {
 public:
  explicit SrlScorer(SrlModel model);
  ~SrlScorer();
  SrlScorer(SrlScorer&&) noexcept;
  SrlScorer& operator=(SrlScorer&&) noexcept;

  double Sum(const PointCloud& cloud);
  const SrlModel& model() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The reference's label of a sum: the sum rounded to float32, >= 0.
inline int SrlLabel(double sum) { return static_cast<float>(sum) >= 0.0f ? 1 : 0; }

}  // namespace tessera
