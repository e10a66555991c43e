// PCD header and body, ascii, binary and binary_compressed: whatever the header declares
// (docs/RELIABILITY.md, Fuzzing).
#include "io/pcd/pcd_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("input.pcd", data, size);
  fuzz::Refusable([&] { ReadPcdHeader(path); });
  fuzz::Refusable([&] { ReadPcd(path); });
  return 0;
}
