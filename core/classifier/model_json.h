#pragma once

// Shared by the model file writer and reader (attribute_model.cc, model_from_json.cc); not part
// of the public interface.

#include "core/boost/boost.h"

namespace tessera {

inline constexpr const char* kModelFormat = "tessera-attribute-model";

// "real" or "discrete", the model file's spelling (BoostKindName lives with the learner).
const char* ModelBoostName(BoostKind kind);

}  // namespace tessera
