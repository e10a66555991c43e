#pragma once

#include <hdf5.h>

#include <filesystem>
#include <string>

namespace tessera::hdf5 {

// Guards in front of libhdf5 1.10, which trusts sizes and counts in an object header's messages
// (docs/RELIABILITY.md, Fuzzing). Each reads an object's header from the file's bytes and refuses,
// with InputError naming `path`, what would crash libhdf5 or what Tessera's writer never produces
// (object header version 1, layout message versions 1 to 3, attributes of fixed-point, floating
// point or fixed-length string type).

// Before libhdf5 opens dataset `name` of `parent`: its chunk dimensions, by which libhdf5 divides
// unchecked (SIGFPE on a layout of fewer dimensions than the dataspace has, or a dimension of 0).
void CheckChunkDimensions(hid_t parent, const std::string& name, const std::filesystem::path& path);

// Before libhdf5 looks up any attribute of `object`: every attribute message's parts must lie in
// the message. libhdf5 decodes every attribute message of the header on a lookup, copying names
// and values by the lengths the message claims (heap over-reads and a use after free under
// AddressSanitizer).
void CheckAttributeMessages(hid_t object, const std::filesystem::path& path);

}  // namespace tessera::hdf5
