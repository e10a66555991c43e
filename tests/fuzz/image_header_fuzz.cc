// PNG and TIFF headers, read before an image is decoded (docs/RELIABILITY.md, Fuzzing).
#include "io/image/image_header.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto png = fuzz::WriteInput("image.png", data, size);
  fuzz::Refusable([&] { ReadPngHeader(png); });
  const auto tiff = fuzz::WriteInput("image.tiff", data, size);
  fuzz::Refusable([&] { ReadTiffHeader(tiff); });
  return 0;
}
