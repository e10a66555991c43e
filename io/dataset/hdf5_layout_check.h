#pragma once

#include <hdf5.h>

#include <filesystem>
#include <string>

namespace tessera::hdf5 {

// Checks the chunk dimensions a dataset's layout message declares, read from the file's bytes,
// before libhdf5 opens the dataset: libhdf5 1.10 divides by them unchecked, so a layout of fewer
// dimensions than the dataspace has, or a dimension of 0, kills the process with SIGFPE (found by
// the dataset fuzz target; docs/RELIABILITY.md, Fuzzing).
// Only what Tessera's writer produces is read (object header version 1, layout message version
// 1 to 3); anything else is refused with InputError naming `path` and the dataset.
void CheckChunkDimensions(hid_t parent, const std::string& name, const std::filesystem::path& path);

}  // namespace tessera::hdf5
