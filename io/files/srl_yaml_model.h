#pragma once

#include <filesystem>
#include <string_view>

#include "core/classifier/attribute_model.h"

namespace tessera {

// True when `text` begins as an OpenCV YAML file does (`%YAML`), the format of the SRL reference
// implementation's models.
bool LooksLikeOpenCvYaml(std::string_view text);

// An SRL reference implementation model (OpenCV 2 CvBoost YAML with its tessellation volumes,
// docs/srl_models.md) as a model with `reference` set. Throws InputError naming the file and the
// first thing that is not such a model (a CSV table, a tree deeper than a stump, a feature list
// other than the reference's, variables that do not match the volumes' features).
AttributeModel ReadSrlYamlModel(const std::filesystem::path& path);

}  // namespace tessera
