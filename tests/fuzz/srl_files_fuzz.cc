// The SRL layout's text files: a cloud's pose file, groundtruth.txt and a split list
// (docs/RELIABILITY.md, Fuzzing).
#include "io/pcl/srl_files.h"
#include "io/pcl/srl_splits.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("srl.txt", data, size);
  fuzz::Refusable([&] { srl::ReadPose(path); });
  fuzz::Refusable([&] { srl::ReadGroundtruth(path); });
  fuzz::Refusable([&] { ReadSrlSplitList(path); });
  return 0;
}
