// A generator config (schemas/synth_config.md; docs/RELIABILITY.md, Fuzzing).
#include "io/synth/synth_config_json.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("config.json", data, size);
  fuzz::Refusable([&] { ReadSynthConfig(path); });
  return 0;
}
