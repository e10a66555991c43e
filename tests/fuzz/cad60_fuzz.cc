// CAD-60 skeleton files, <id>.txt (docs/RELIABILITY.md, Fuzzing).
#include "core/types/camera.h"
#include "io/readers/cad60_skeleton.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("0512164529.txt", data, size);
  fuzz::Refusable(
      [&] { cad60::ReadSkeletons(path, "cad60_person", KinectV1Intrinsics(640, 480)); });
  return 0;
}
