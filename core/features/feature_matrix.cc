#include "core/features/feature_matrix.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/features/voxel_features_detail.h"

namespace tessera {
namespace {

constexpr uint32_t kNoVoxel = std::numeric_limits<uint32_t>::max();

// The cells of a tessellation along one axis, in order, none overlapping.
struct AxisCells {
  std::vector<double> lo, hi;
  std::vector<bool> closed;
  double origin = 0.0;    // where cut plane 0 would be if every cell had the full size
  double inv_step = 0.0;  // 1 / the full cell size

  bool operator==(const AxisCells& o) const {
    return lo == o.lo && hi == o.hi && closed == o.closed;
  }

  // The cell holding v, or -1. The arithmetic guess is right for a regular or offset grid up to
  // rounding; the comparisons then find the only cell that can hold v (the last whose lower face
  // is <= v) and apply Voxel::Contains' face rule on this axis exactly.
  int Cell(double v) const {
    if (!(v >= lo[0])) return -1;  // NaN too
    const int last = static_cast<int>(lo.size()) - 1;
    const double guess = std::floor((v - origin) * inv_step);
    int k = guess <= 0.0 ? 0 : guess >= last ? last : static_cast<int>(guess);
    while (k > 0 && v < lo[static_cast<size_t>(k)]) --k;
    while (k < last && v >= lo[static_cast<size_t>(k + 1)]) ++k;
    const auto u = static_cast<size_t>(k);
    return v < hi[u] || (closed[u] && v <= hi[u]) ? k : -1;
  }
};

// A tessellation whose voxels are the product of three axes' cells, x fastest (as
// GenerateTessellations lays them out). Then a point is in a voxel exactly when each coordinate
// is in the voxel's cell of that axis, which is Voxel::Contains taken axis by axis.
struct Grid {
  std::array<size_t, 3> axis{};  // into Layout::axes
  size_t nx = 0, ny = 0;
};

struct Layout {
  std::array<std::vector<AxisCells>, 3> axes;  // the distinct cell lists of each axis
  std::vector<std::optional<Grid>> grids;      // per tessellation; none for a hand-made set
};

double Lo(const VoxelBounds& v, int axis) { return axis == 0 ? v.x0 : axis == 1 ? v.y0 : v.z0; }
double Hi(const VoxelBounds& v, int axis) { return axis == 0 ? v.x1 : axis == 1 ? v.y1 : v.z1; }
bool Closed(const VoxelBounds& v, int axis) {
  return axis == 0 ? v.closed_x1 : axis == 1 ? v.closed_y1 : v.closed_z1;
}

// The cells along `axis` of voxels first, first + stride, ...; nullopt when two overlap (a point
// could then be in both, and a lookup would find one).
std::optional<AxisCells> ReadAxis(const std::vector<Voxel>& voxels, size_t first, size_t stride,
                                  size_t count, int axis) {
  AxisCells cells;
  double step = 0.0;
  for (size_t k = 0; k < count; ++k) {
    const VoxelBounds& v = voxels[first + k * stride];
    if (!(Lo(v, axis) < Hi(v, axis))) return std::nullopt;
    cells.lo.push_back(Lo(v, axis));
    cells.hi.push_back(Hi(v, axis));
    cells.closed.push_back(Closed(v, axis));
    step = std::max(step, Hi(v, axis) - Lo(v, axis));
  }
  for (size_t k = 0; k + 1 < count; ++k) {
    const bool apart =
        cells.hi[k] < cells.lo[k + 1] || (cells.hi[k] == cells.lo[k + 1] && !cells.closed[k]);
    if (!apart) return std::nullopt;
  }
  cells.inv_step = 1.0 / step;
  // An offset grid starts with a half cell: its cut planes continue the second cell's.
  cells.origin = count > 1 ? cells.lo[1] - step : cells.lo[0];
  return cells;
}

// How many voxels from `first`, by `stride`, share the lower faces of voxels[first] on the axes
// from `axis` up.
size_t RunLength(const std::vector<Voxel>& voxels, size_t first, size_t end, size_t stride,
                 int axis) {
  const auto same = [&](size_t i) {
    for (int a = axis; a < 3; ++a) {
      if (Lo(voxels[i], a) != Lo(voxels[first], a)) return false;
    }
    return true;
  };
  size_t n = 0;
  for (size_t i = first; i < end && same(i); i += stride) ++n;
  return n;
}

bool IsProduct(const std::vector<Voxel>& voxels, const Tessellation& t,
               const std::array<AxisCells, 3>& cells, size_t nx, size_t ny) {
  for (size_t local = 0; local < t.voxel_count; ++local) {
    const Voxel& v = voxels[t.first_voxel + local];
    const std::array<size_t, 3> k = {local % nx, local / nx % ny, local / (nx * ny)};
    for (int a = 0; a < 3; ++a) {
      const AxisCells& c = cells[static_cast<size_t>(a)];
      const size_t i = k[static_cast<size_t>(a)];
      if (Lo(v, a) != c.lo[i] || Hi(v, a) != c.hi[i] || Closed(v, a) != c.closed[i]) return false;
    }
  }
  return true;
}

// The three axes' cells of `t`, or nullopt when its voxels are not their product.
std::optional<std::array<AxisCells, 3>> CellsOf(const std::vector<Voxel>& voxels,
                                                const Tessellation& t, size_t& nx, size_t& ny) {
  const size_t first = t.first_voxel, end = t.first_voxel + t.voxel_count;
  if (t.voxel_count == 0 || end > voxels.size()) return std::nullopt;
  nx = RunLength(voxels, first, end, 1, 1);   // y and z stay the same along a row
  ny = RunLength(voxels, first, end, nx, 2);  // z stays the same in a layer
  if (t.voxel_count % (nx * ny) != 0) return std::nullopt;
  const std::optional<AxisCells> x = ReadAxis(voxels, first, 1, nx, 0);
  const std::optional<AxisCells> y = ReadAxis(voxels, first, nx, ny, 1);
  const std::optional<AxisCells> z = ReadAxis(voxels, first, nx * ny, t.voxel_count / (nx * ny), 2);
  if (!x || !y || !z) return std::nullopt;
  std::array<AxisCells, 3> cells = {*x, *y, *z};
  if (!IsProduct(voxels, t, cells, nx, ny)) return std::nullopt;
  return cells;
}

size_t Intern(std::vector<AxisCells>& distinct, AxisCells cells) {
  const auto it = std::find(distinct.begin(), distinct.end(), cells);
  if (it != distinct.end()) return static_cast<size_t>(it - distinct.begin());
  distinct.push_back(std::move(cells));
  return distinct.size() - 1;
}

// Tessellations of different sizes share many axes (e.g. every 0.2 m wide one along y): each
// distinct axis is looked up once per point.
Layout LayoutOf(const TessellationSet& set) {
  Layout layout;
  for (const Tessellation& t : set.tessellations) {
    Grid grid;
    std::optional<std::array<AxisCells, 3>> cells = CellsOf(set.voxels, t, grid.nx, grid.ny);
    if (!cells) {
      layout.grids.emplace_back();
      continue;
    }
    for (size_t a = 0; a < 3; ++a) grid.axis[a] = Intern(layout.axes[a], std::move((*cells)[a]));
    layout.grids.emplace_back(grid);
  }
  return layout;
}

// Per distinct axis, the cell of each point (-1: none).
using AxisCellsOfPoints = std::array<std::vector<std::vector<int32_t>>, 3>;
void LocatePoints(const PointCloud& cloud, const Layout& layout, AxisCellsOfPoints& located) {
  for (size_t a = 0; a < 3; ++a) {
    located[a].resize(layout.axes[a].size());
    for (size_t d = 0; d < layout.axes[a].size(); ++d) {
      std::vector<int32_t>& cell = located[a][d];
      cell.resize(cloud.size());
      for (size_t i = 0; i < cloud.size(); ++i) {
        cell[i] = layout.axes[a][d].Cell(static_cast<double>(cloud.xyz[3 * i + a]));
      }
    }
  }
}

// The key of coordinate `a` of point i: the float's bits turned into an unsigned key of the same
// order, then the index.
uint64_t CoordinateKey(const float* xyz, size_t i, size_t a) {
  uint32_t bits;
  std::memcpy(&bits, &xyz[3 * i + a], sizeof bits);
  bits = (bits & 0x80000000u) != 0 ? ~bits : bits | 0x80000000u;
  return uint64_t{bits} << 32 | i;
}

bool IsFinitePoint(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// Into `out`, the finite points of `cloud` from the lowest to the highest. Every feature is made
// of integer sums and order statistics, the same in any order of the points; in this one the
// points of a voxel lie close together in memory, and a tessellation's voxels, taken layer by
// layer from the floor up, read one stretch of the points after another instead of all of them
// at random (docs/PERFORMANCE.md).
void FinitePointsByHeight(const PointCloud& cloud, std::vector<uint64_t>& keys, PointCloud& out) {
  keys.clear();
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (IsFinitePoint(&cloud.xyz[3 * i])) keys.push_back(CoordinateKey(cloud.xyz.data(), i, 2));
  }
  std::sort(keys.begin(), keys.end());
  out.xyz.resize(3 * keys.size());
  out.rgb.resize(cloud.HasColour() ? 3 * keys.size() : 0);
  for (size_t k = 0; k < keys.size(); ++k) {
    const auto i = static_cast<uint32_t>(keys[k]);
    for (size_t a = 0; a < 3; ++a) {
      out.xyz[3 * k + a] = cloud.xyz[3 * size_t{i} + a];
      if (cloud.HasColour()) out.rgb[3 * k + a] = cloud.rgb[3 * size_t{i} + a];
    }
  }
  out.width = static_cast<int>(keys.size());
  out.height = 1;
}

// The points' indices in ascending order of each coordinate, for a cloud of finite points in
// ascending order of z (FinitePointsByHeight).
void SortByCoordinates(const PointCloud& cloud, std::vector<uint64_t>& keys,
                       std::array<std::vector<uint32_t>, 3>& sorted) {
  sorted[2].resize(cloud.size());
  std::iota(sorted[2].begin(), sorted[2].end(), 0u);
  for (size_t a = 0; a < 2; ++a) {
    keys.clear();
    for (size_t i = 0; i < cloud.size(); ++i) {
      if (IsFinitePoint(&cloud.xyz[3 * i])) keys.push_back(CoordinateKey(cloud.xyz.data(), i, a));
    }
    std::sort(keys.begin(), keys.end());
    sorted[a].clear();
    for (const uint64_t key : keys) sorted[a].push_back(static_cast<uint32_t>(key));
  }
}

// Everything about the cloud that every tessellation uses.
struct CloudIndex {
  std::vector<detail::ColourCode> codes;
  std::vector<detail::GridPoint> grid;
  int64_t finite_points = 0;
  AxisCellsOfPoints cells;
  std::array<std::vector<uint32_t>, 3> sorted;
  std::vector<uint64_t> keys;

  void Build(const PointCloud& cloud, const Layout& layout) {
    detail::EncodeColours(cloud, codes);
    detail::GridCoordinates(cloud, grid);
    finite_points = CountFinitePoints(cloud);
    LocatePoints(cloud, layout, cells);
    SortByCoordinates(cloud, keys, sorted);
  }
};

const detail::ColourCode* CodesOf(const CloudIndex& index) {
  return index.codes.empty() ? nullptr : index.codes.data();
}

// Point indices grouped by voxel, ascending within each (as PointsInVoxel lists them, so sums
// run in the same order), and each voxel's coordinates in ascending order, for the medians.
struct Groups {
  std::vector<uint32_t> voxel_of, start, order;
  std::array<std::vector<float>, 3> sorted;

  void Build(const PointCloud& cloud, const CloudIndex& index, const Grid& grid, size_t voxels) {
    voxel_of.assign(cloud.size(), kNoVoxel);
    const std::vector<int32_t>& cx = index.cells[0][grid.axis[0]];
    const std::vector<int32_t>& cy = index.cells[1][grid.axis[1]];
    const std::vector<int32_t>& cz = index.cells[2][grid.axis[2]];
    start.assign(voxels + 1, 0);
    for (size_t i = 0; i < cloud.size(); ++i) {
      if (cx[i] < 0 || cy[i] < 0 || cz[i] < 0) continue;
      const size_t v =
          static_cast<size_t>(cx[i]) +
          grid.nx * (static_cast<size_t>(cy[i]) + grid.ny * static_cast<size_t>(cz[i]));
      voxel_of[i] = static_cast<uint32_t>(v);
      ++start[v + 1];
    }
    for (size_t v = 0; v < voxels; ++v) start[v + 1] += start[v];
    order.resize(start[voxels]);
    std::vector<uint32_t>& next = next_[0];
    next.assign(start.begin(), start.end() - 1);
    for (size_t i = 0; i < cloud.size(); ++i) {
      if (voxel_of[i] != kNoVoxel) order[next[voxel_of[i]]++] = static_cast<uint32_t>(i);
    }
    ScatterSorted(cloud, index);
  }

  // Each axis' coordinates, in ascending order, at their voxels' next places. The three axes go
  // in one pass: a point's voxel is mostly the one the point before went to, so each axis'
  // placing waits for its last, and three such chains side by side overlap.
  void ScatterSorted(const PointCloud& cloud, const CloudIndex& index) {
    std::array<uint32_t*, 3> next;
    std::array<float*, 3> out;
    std::array<const uint32_t*, 3> in;
    for (size_t a = 0; a < 3; ++a) {
      next_[a].assign(start.begin(), start.end() - 1);
      sorted[a].resize(order.size());
      next[a] = next_[a].data();
      out[a] = sorted[a].data();
      in[a] = index.sorted[a].data();
    }
    const uint32_t* voxel = voxel_of.data();
    const float* xyz = cloud.xyz.data();
    const size_t n = index.sorted[0].size();  // the finite points, on every axis
    for (size_t k = 0; k < n; ++k) {
      for (size_t a = 0; a < 3; ++a) {
        const uint32_t i = in[a][k];
        const uint32_t v = voxel[i];
        if (v != kNoVoxel) out[a][next[a][v]++] = xyz[3 * size_t{i} + a];
      }
    }
  }

  detail::VoxelPoints Of(size_t v, const CloudIndex& index) const {
    const size_t b = start[v], n = start[v + 1] - start[v];
    return {std::span<const uint32_t>(order.data() + b, n),
            CodesOf(index),
            index.grid.data(),
            {std::span<const float>(sorted[0].data() + b, n),
             std::span<const float>(sorted[1].data() + b, n),
             std::span<const float>(sorted[2].data() + b, n)}};
  }

 private:
  std::array<std::vector<uint32_t>, 3> next_;  // each axis' next place per voxel
};

struct RowWriter {
  const PointCloud& cloud;
  const CloudIndex& index;
  std::span<float> row;
  detail::VoxelScratch& scratch;

  void Write(size_t voxel, const VoxelBounds& bounds, const detail::VoxelPoints& points) {
    if (points.indices.size() < size_t{kMinVoxelPoints}) return;  // the row is NaN already
    FeatureVector features;
    detail::FeaturesOfPoints(cloud, points, index.finite_points, bounds, scratch, features);
    for (int f = 0; f < kFeatureCount; ++f) {
      row[FeatureColumn(voxel, f)] = static_cast<float>(features[static_cast<size_t>(f)]);
    }
  }
};

// The buffers of one thread's rows: a row of 10,000 points touches some MB, which would otherwise
// be fresh pages for every cloud.
struct Workspace {
  PointCloud by_height;
  CloudIndex index;
  Groups groups;
  detail::VoxelScratch scratch;
};

// A tessellation whose voxels are no grid: each voxel scans the cloud.
void WriteScanned(const TessellationSet& set, const Tessellation& t, RowWriter& writer) {
  for (size_t v = t.first_voxel; v < t.first_voxel + t.voxel_count; ++v) {
    const std::vector<uint32_t> indices = PointsInVoxel(writer.cloud, set.voxels[v]);
    writer.Write(
        v, set.voxels[v],
        {.indices = indices, .codes = CodesOf(writer.index), .grid = writer.index.grid.data()});
  }
}

}  // namespace

PointCloud Preprocess(const PointCloud& crop, const PreprocessOptions& options,
                      const TessellationOptions& box) {
  if (!options.scale) return CropToBox(crop, box);
  return CropToBox(ScaleToHeight(crop, options.scale_height), box);
}

void ComputeFeatureRow(const PointCloud& cloud_in_box, const TessellationSet& set,
                       std::span<float> row) {
  if (row.size() != FeatureColumnCount(set)) {
    throw std::invalid_argument("ComputeFeatureRow: the row has " + std::to_string(row.size()) +
                                " columns, the tessellations " +
                                std::to_string(FeatureColumnCount(set)));
  }
  if (cloud_in_box.size() >= kNoVoxel) {
    throw std::invalid_argument("ComputeFeatureRow: too many points");
  }
  std::fill(row.begin(), row.end(), std::numeric_limits<float>::quiet_NaN());
  const Layout layout = LayoutOf(set);
  thread_local Workspace work;
  FinitePointsByHeight(cloud_in_box, work.index.keys, work.by_height);
  const PointCloud& cloud = work.by_height;
  const CloudIndex& index = work.index;
  work.index.Build(cloud, layout);
  RowWriter writer{cloud, index, row, work.scratch};
  Groups& groups = work.groups;
  for (size_t k = 0; k < set.tessellations.size(); ++k) {
    const Tessellation& t = set.tessellations[k];
    const std::optional<Grid>& grid = layout.grids[k];
    if (!grid) {
      WriteScanned(set, t, writer);
      continue;
    }
    groups.Build(cloud, index, *grid, t.voxel_count);
    for (size_t v = 0; v < t.voxel_count; ++v) {
      const size_t voxel = t.first_voxel + v;
      writer.Write(voxel, set.voxels[voxel], groups.Of(v, index));
    }
  }
}

}  // namespace tessera
