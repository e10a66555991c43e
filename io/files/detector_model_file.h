#pragma once

#include <filesystem>

#include "core/detection/detector_model.h"

namespace tessera {

// Person detector model files (schemas/detector_model.schema.json). Reading validates everything
// and throws InputError naming the file and what is wrong; writing goes through a temporary name.
detection::DetectorModel ReadDetectorModelFile(const std::filesystem::path& path);
void WriteDetectorModelFile(const std::filesystem::path& path,
                            const detection::DetectorModel& model);

}  // namespace tessera
