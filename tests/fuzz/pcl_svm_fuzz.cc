// PCL's people detector SVM file, read by PCL itself (docs/RELIABILITY.md, Fuzzing).
#include "io/pcl/pcl_people_detector.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("svm.yaml", data, size);
  fuzz::Refusable([&] { PclPeopleDetector detector(PclPeopleOptions{}, path); });
  return 0;
}
