#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/boost/boost.h"
#include "core/classifier/srl_reference.h"
#include "core/features/feature_matrix.h"
#include "core/tessellation/tessellation.h"
#include "core/types/voxel_bounds.h"

namespace tessera {

// A trained attribute classifier as stored in a model file (schemas/model.schema.json): the
// preprocessing, only the voxels its stumps use, and the stumps in (voxel, feature) terms.
inline constexpr int kModelSchemaVersion = 1;
// A model with the SRL reference implementation's semantics (docs/srl_models.md,
// docs/model_file.md).
inline constexpr int kReferenceModelSchemaVersion = 2;

struct ModelVoxel {
  VoxelBounds bounds;     // crop frame, metres, face semantics of core/types/voxel_bounds.h
  int tessellation = 0;   // index in the full tessellation set it came from
  int64_t set_index = 0;  // index in TessellationSet::voxels (provenance, for feature usage)
};

struct ModelStump {
  int voxel = 0;    // index into AttributeModel::voxels
  int feature = 0;  // 0-based (f1 is 0)
  double threshold = 0.0;
  double left = 0.0;
  double right = 0.0;
  double missing = 0.0;
  double weight = 1.0;
};

struct AttributeModel {
  std::string attribute;    // e.g. long_hair
  std::string feature_set;  // FeatureSetInfo::name
  BoostKind kind = BoostKind::kReal;
  PreprocessOptions preprocessing;
  TessellationOptions box;  // B and θ (scales and proportions are the paper's)
  int min_points = kMinVoxelPoints;
  std::vector<ModelVoxel> voxels;
  std::vector<ModelStump> stumps;
  // Set for a model of the SRL reference implementation (converted from its YAML): classified
  // with that implementation's semantics, which the fields above do not describe; they are then
  // empty.
  std::optional<SrlModel> reference;
  // Provenance, free-form JSON object text: dataset file and hash, options, tool version, date,
  // backend, training counts.
  std::string provenance_json = "{}";
};

// Keeps only the voxels the stumps of `boost` use (columns of the feature matrix of `set`).
AttributeModel MakeAttributeModel(const BoostModel& boost, const TessellationSet& set,
                                  std::string attribute, std::string feature_set,
                                  const PreprocessOptions& preprocessing);

std::string ModelToJson(const AttributeModel& model);
// Validates everything (schema version, types, ranges, indices, finite numbers) and throws
// std::invalid_argument with one line saying what is wrong.
AttributeModel ModelFromJson(std::string_view text);

}  // namespace tessera
