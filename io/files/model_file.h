#pragma once

#include <filesystem>

#include "core/classifier/attribute_model.h"

namespace tessera {

// Model files (schemas/model.schema.json). Reading validates everything and throws InputError
// naming the file and what is wrong; writing goes through a temporary name (WriteAtomically).
AttributeModel ReadModelFile(const std::filesystem::path& path);
void WriteModelFile(const std::filesystem::path& path, const AttributeModel& model);

}  // namespace tessera
