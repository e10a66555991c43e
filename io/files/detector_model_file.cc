#include "io/files/detector_model_file.h"

#include <stdexcept>

#include "core/util/error.h"
#include "io/files/output_file.h"

namespace tessera {

detection::DetectorModel ReadDetectorModelFile(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  try {
    return detection::DetectorModelFromJson(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, std::string("not a valid Tessera detector model: ") + e.what());
  }
}

void WriteDetectorModelFile(const std::filesystem::path& path,
                            const detection::DetectorModel& model) {
  const std::string text = detection::DetectorModelToJson(model);
  WriteAtomically(path,
                  [&](const std::filesystem::path& temporary) { WriteTextFile(temporary, text); });
}

}  // namespace tessera
