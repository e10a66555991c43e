// Model files: Tessera's attribute model, the detector model, and the SRL authors' OpenCV 2
// CvBoost YAML (docs/model_file.md, docs/srl_models.md; docs/RELIABILITY.md, Fuzzing).
#include "io/files/detector_model_file.h"
#include "io/files/model_file.h"
#include "io/files/srl_yaml_model.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto json = fuzz::WriteInput("model.json", data, size);
  fuzz::Refusable([&] { ReadModelFile(json); });
  fuzz::Refusable([&] { ReadDetectorModelFile(json); });
  const auto yaml = fuzz::WriteInput("model.yaml", data, size);
  fuzz::Refusable([&] { ReadSrlYamlModel(yaml); });
  return 0;
}
