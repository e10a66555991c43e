#pragma once

#include <string>
#include <string_view>

#include "core/detection/detector_options.h"
#include "core/detection/rbf_svm.h"

namespace tessera::detection {

inline constexpr const char* kDetectorModelFormat = "tessera-person-detector";
inline constexpr int kDetectorModelVersion = 1;

// A trained person detector: every option it was trained with (the candidates and features
// must be computed as in training) and its SVM. The model file is this as JSON
// (schemas/detector_model.schema.json); `training_json` and `provenance_json` are JSON objects
// kept as they were written.
struct DetectorModel {
  DetectorOptions options;
  RbfSvm svm;
  std::string training_json = "{}";
  std::string provenance_json = "{}";
};

std::string DetectorModelToJson(const DetectorModel& model);
// Validates everything: std::invalid_argument naming the JSON path of what is wrong.
DetectorModel DetectorModelFromJson(std::string_view text);

const char* FeatureKindName(FeatureKind kind);          // "frontal", "width", "both"
FeatureKind ParseFeatureKind(const std::string& name);  // std::invalid_argument
const char* CoefficientFormName(CoefficientForm form);  // "complex", "magnitude"

}  // namespace tessera::detection
