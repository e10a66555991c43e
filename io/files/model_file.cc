#include "io/files/model_file.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/util/error.h"
#include "io/files/output_file.h"

namespace tessera {

AttributeModel ReadModelFile(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(path, std::filesystem::exists(path, error) ? "is not a file" : "no such file");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw InputError(path, "cannot be read");
  try {
    return ModelFromJson(text.str());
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
