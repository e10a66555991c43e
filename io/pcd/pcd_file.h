#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types/point_cloud.h"

namespace tessera {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<std::string> fields;  // e.g. x y z rgb
  int width = 0;
  int height = 0;
  int64_t points = 0;
  PcdEncoding encoding = PcdEncoding::kBinary;
  bool HasColour() const;
  bool IsOrganized() const { return height > 1; }
};

// Reads only the header; InputError naming the file when it is not a PCD file or inconsistent.
PcdHeader ReadPcdHeader(const std::filesystem::path& path);
// Reads x, y, z and (when present) rgb/rgba into a PointCloud in the file's own frame. NaN points
// are kept in organized clouds (as NaN) and dropped from unorganized ones. A file longer than its
// declared data is accepted (the SRL clouds are); a truncated or malformed one is an InputError.
PointCloud ReadPcd(const std::filesystem::path& path);
// Writes x y z rgb (rgb float-packed as PCL does) in the given encoding; for fixtures and exports.
void WritePcd(const std::filesystem::path& path, const PointCloud& cloud, PcdEncoding encoding);

}  // namespace tessera
