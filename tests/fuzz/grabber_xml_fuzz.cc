// A PCL grabber folder's intrinsics XML (docs/RELIABILITY.md, Fuzzing).
#include "io/pcl/cloud_formats.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("frame_0.xml", data, size);
  fuzz::Refusable([&] { cloud_formats::ReadGrabberXml(path); });
  return 0;
}
