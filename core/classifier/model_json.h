#pragma once

// Shared by the model file writer and reader (attribute_model.cc, model_from_json.cc); not part
// of the public interface.

#include <string>

#include "core/boost/boost.h"
#include "core/classifier/attribute_model.h"
#include "core/util/json_checks.h"

namespace tessera {

inline constexpr const char* kModelFormat = "tessera-attribute-model";

// "real" or "discrete", the model file's spelling (BoostKindName lives with the learner).
const char* ModelBoostName(BoostKind kind);

// The model file of a model with `reference` set (reference_model_json.cc), and its reader for a
// document already checked to be of schema version 2.
std::string ReferenceModelText(const AttributeModel& model);
void ReadReferenceModel(const json_checks::Json& root, AttributeModel& model);

}  // namespace tessera
