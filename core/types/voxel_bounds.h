#pragma once

namespace tessera {

// An axis-parallel voxel in the crop frame (metres). Faces are half-open, [x0, x1) and so on,
// except a max face on B's outer face, which is closed (closed_x1 ...), so that every point of
// the closed parent volume lies in exactly one voxel of a tessellation.
struct VoxelBounds {
  double x0 = 0, y0 = 0, z0 = 0;
  double x1 = 0, y1 = 0, z1 = 0;
  bool closed_x1 = false, closed_y1 = false, closed_z1 = false;

  bool Contains(double x, double y, double z) const {
    return x >= x0 && (closed_x1 ? x <= x1 : x < x1) && y >= y0 && (closed_y1 ? y <= y1 : y < y1) &&
           z >= z0 && (closed_z1 ? z <= z1 : z < z1);
  }
};

}  // namespace tessera
