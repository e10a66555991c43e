// The HDF5 dataset reader (docs/design.md, Dataset file; docs/RELIABILITY.md, Fuzzing): the
// input is opened as a dataset file, and every sample's cloud and crops are read from it.
// libhdf5 keeps caches until it closes at exit, which libFuzzer's per-input leak check would
// report, so scripts/fuzz.sh turns that check off here; what would leak, an HDF5 object left
// open on some path, is checked after every input instead.
#include <hdf5.h>

#include <algorithm>
#include <cstdlib>

#include "io/dataset/dataset_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("dataset.h5", data, size);
  fuzz::Refusable([&] {
    const DatasetReader reader = DatasetReader::Open(path);
    const size_t samples = std::min<size_t>(reader.size(), 16);
    for (size_t i = 0; i < samples; ++i) {
      fuzz::Refusable([&] { reader.Cloud(i); });
      fuzz::Refusable([&] { reader.WithCrops(i); });
    }
    if (samples > 0) fuzz::Refusable([&] { reader.Clouds(0, samples); });
  });
  if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0) std::abort();  // left open
  return 0;
}
