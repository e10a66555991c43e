#pragma once

#include <cstdint>
#include <vector>

namespace tessera {

// A plain struct of arrays (docs/design.md, How data flows). Organized when width * height ==
// size(); missing points of an organized cloud are NaN in all three coordinates.
struct PointCloud {
  std::vector<float> xyz;    // 3 per point
  std::vector<uint8_t> rgb;  // 3 per point (R, G, B), or empty
  int width = 0;             // organized width, or number of points with height 1
  int height = 0;

  size_t size() const { return xyz.size() / 3; }
  bool IsOrganized() const { return height > 1; }
  bool HasColour() const { return !rgb.empty(); }
};

}  // namespace tessera
