#include "io/files/model_file.h"

#include <stdexcept>

#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/files/srl_yaml_model.h"

namespace tessera {

AttributeModel ReadModelFile(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  const std::string extension = path.extension().string();
  if (LooksLikeOpenCvYaml(text) || extension == ".yaml" || extension == ".yml")
    return ReadSrlYamlModel(path);
  try {
    return ModelFromJson(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, std::string("not a valid Tessera model: ") + e.what());
  }
}

void WriteModelFile(const std::filesystem::path& path, const AttributeModel& model) {
  const std::string text = ModelToJson(model);
  WriteAtomically(path,
                  [&](const std::filesystem::path& temporary) { WriteTextFile(temporary, text); });
}

}  // namespace tessera
