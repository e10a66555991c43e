#pragma once

// Private to io/pcl/: the PCD header exactly as the file declares it. Parsed without PCL so that a
// file can be checked against its header before PCL maps it: PCL trusts the header and reads past
// the end of a truncated binary file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/pcd/pcd_file.h"

namespace tessera::pcd_detail {

struct PcdField {
  std::string name;
  int size = 4;     // bytes per element: 1, 2, 4 or 8
  char type = 'F';  // I, U or F
  int count = 1;
};

struct PcdLayout {
  PcdHeader header;
  std::vector<PcdField> fields;
  std::uintmax_t data_offset = 0;  // first byte after the DATA line
  std::uintmax_t file_size = 0;

  std::uintmax_t PointBytes() const;
};

// Parses the header and checks that the file holds the data it declares (binary and
// binary_compressed; ASCII is counted by PCL when it reads the points). Throws InputError naming
// the file.
PcdLayout ReadPcdLayout(const std::filesystem::path& path);

}  // namespace tessera::pcd_detail
