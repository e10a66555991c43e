#include "core/classifier/classifier.h"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/classifier/model_features.h"

// Classify does what Preprocess + ComputeFeaturesOfPoints + BoostScore do on the training side:
// the features its stumps read (model_features.h), then the stumps.

namespace tessera {
namespace {

struct CompiledStump {
  uint32_t slot;  // into the feature values: voxel * 30 + feature
  double threshold;
  double left, right, missing;  // already times the weight, as Stump::Output gives them
};

void CheckModel(const AttributeModel& m) {
  CheckBox(m.box.box_width, m.box.box_depth, m.box.box_height);
  if (m.preprocessing.scale && !(m.preprocessing.scale_height > 0)) {
    throw std::invalid_argument("Classifier: the scale height must be positive");
  }
  if (m.min_points < kMinVoxelPoints) {
    throw std::invalid_argument("Classifier: min_points must be at least 4");
  }
  for (size_t i = 0; i < m.stumps.size(); ++i) {
    const ModelStump& s = m.stumps[i];
    if (s.voxel < 0 || static_cast<size_t>(s.voxel) >= m.voxels.size() || s.feature < 0 ||
        s.feature >= kFeatureCount) {
      throw std::invalid_argument("Classifier: stump " + std::to_string(i) +
                                  " names a voxel or feature the model does not have");
    }
  }
}

}  // namespace

class Classifier::Impl {
 public:
  explicit Impl(AttributeModel model) : model_(std::move(model)) {
    if (model_.reference) {
      reference_.emplace(*model_.reference);
      return;
    }
    CheckModel(model_);
    CompileStumps();
  }

  Classification Classify(const PointCloud& crop) {
    if (crop.HasColour() && crop.rgb.size() != 3 * crop.size()) {
      throw std::invalid_argument("Classify: the cloud has " + std::to_string(crop.size()) +
                                  " points but " + std::to_string(crop.rgb.size() / 3) +
                                  " colours");
    }
    if (crop.size() > std::numeric_limits<uint32_t>::max()) {
      throw std::invalid_argument("Classify: more than 2^32 points");
    }
    if (reference_) {
      // The reference returns its sum as a float and labels by it (docs/srl_models.md).
      const double sum = reference_->Sum(crop);
      return {static_cast<double>(static_cast<float>(sum)), SrlLabel(sum)};
    }
    const ScaledCloudView view{crop.xyz.data(), crop.HasColour() ? crop.rgb.data() : nullptr,
                               ScaleFactor(crop, model_.preprocessing)};
    features_.Compute(view, static_cast<uint32_t>(crop.size()), values_);
    Classification result;
    result.score = Score();
    result.label = result.score > 0 ? 1 : 0;
    return result;
  }

  const AttributeModel& model() const { return model_; }

 private:
  // Only the voxels a stump uses get a place in the look-up (a hand-written file may list more).
  void CompileStumps() {
    std::vector<int> used(model_.voxels.size(), -1);
    std::vector<VoxelBounds> bounds;
    std::vector<FeatureMask> masks;
    for (const ModelStump& s : model_.stumps) {
      auto& u = used[static_cast<size_t>(s.voxel)];
      if (u < 0) {
        u = static_cast<int>(bounds.size());
        bounds.push_back(model_.voxels[static_cast<size_t>(s.voxel)].bounds);
        masks.push_back(0);
      }
      masks[static_cast<size_t>(u)] |= FeatureBit(s.feature);
      stumps_.push_back({static_cast<uint32_t>(u * kFeatureCount + s.feature), s.threshold,
                         s.weight * s.left, s.weight * s.right, s.weight * s.missing});
    }
    values_.resize(bounds.size() * size_t{kFeatureCount});
    features_ = ModelFeatures(model_.box, bounds, std::move(masks), model_.min_points);
  }

  // The training matrix holds float32, so a value is rounded to float before the comparison,
  // in stump order as BoostScore sums.
  double Score() const {
    double score = 0.0;
    for (const CompiledStump& s : stumps_) {
      const auto x = static_cast<double>(static_cast<float>(values_[s.slot]));
      if (x != x) {
        score += s.missing;
      } else {
        score += x <= s.threshold ? s.left : s.right;
      }
    }
    return score;
  }

  AttributeModel model_;
  std::optional<SrlScorer> reference_;  // a model with the SRL reference's semantics
  std::vector<CompiledStump> stumps_;
  ModelFeatures features_;      // of the used voxels, with the features their stumps read
  std::vector<double> values_;  // kFeatureCount per used voxel
};

Classifier::Classifier(AttributeModel model) : impl_(std::make_unique<Impl>(std::move(model))) {}
Classifier::~Classifier() = default;
Classifier::Classifier(Classifier&&) noexcept = default;
Classifier& Classifier::operator=(Classifier&&) noexcept = default;

Classification Classifier::Classify(const PointCloud& crop) { return impl_->Classify(crop); }
const AttributeModel& Classifier::model() const { return impl_->model(); }

}  // namespace tessera
