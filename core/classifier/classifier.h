#pragma once

// Tessera's public classifier header: what a robot links (find_package(Tessera), see
// examples/classify_pcd). Load a model file's text with ModelFromJson, build a Classifier, and
// classify raw person crops in the crop frame (docs/design.md, Person crop).

#include <memory>
#include <string_view>

#include "core/classifier/attribute_model.h"
#include "core/types/point_cloud.h"

namespace tessera {

struct Classification {
  double score = 0.0;  // Σ weight · output; > 0 means yes (a reference model's: >= 0)
  int label = 0;       // 1 yes, 0 no
};

// Classifies clouds with one model, computing only the features its stumps use, on only the
// voxels they use. Not thread-safe (it keeps scratch buffers): use one per thread.
class Classifier {
 public:
  explicit Classifier(AttributeModel model);
  ~Classifier();
  Classifier(Classifier&&) noexcept;
  Classifier& operator=(Classifier&&) noexcept;

  // `crop` is raw: the model's preprocessing (z scaling, crop to B) runs here.
  Classification Classify(const PointCloud& crop);
  const AttributeModel& model() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera
