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
#include <utility>
#include <vector>

#include "core/features/grouped_sums.h"
#include "core/features/voxel_features_detail.h"

namespace tessera {
namespace {

constexpr uint32_t kNoVoxel = std::numeric_limits<uint32_t>::max();

// The cells of a tessellation along one axis, in order, none overlapping.
struct AxisCells {
  std::vector<double> lo, hi;
  std::vector<bool> closed;

  bool operator==(const AxisCells& o) const {
    return lo == o.lo && hi == o.hi && closed == o.closed;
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
  for (size_t k = 0; k < count; ++k) {
    const VoxelBounds& v = voxels[first + k * stride];
    if (!(Lo(v, axis) < Hi(v, axis))) return std::nullopt;
    cells.lo.push_back(Lo(v, axis));
    cells.hi.push_back(Hi(v, axis));
    cells.closed.push_back(Closed(v, axis));
  }
  for (size_t k = 0; k + 1 < count; ++k) {
    const bool apart =
        cells.hi[k] < cells.lo[k + 1] || (cells.hi[k] == cells.lo[k + 1] && !cells.closed[k]);
    if (!apart) return std::nullopt;
  }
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

// Into cell[i], the cell of `cells` holding coordinate `a` of point i, taking the points in the
// ascending order `ascending` of that coordinate: the cell then only moves up, one face at a time,
// to the last whose lower face is <= v, and Voxel::Contains' face rule is applied on this axis
// exactly.
void LocateAlong(const AxisCells& cells, const PointCloud& cloud, size_t a,
                 std::span<const uint32_t> ascending, std::vector<int32_t>& cell) {
  cell.resize(cloud.size());
  const size_t last = cells.lo.size() - 1;
  size_t k = 0;
  for (const uint32_t i : ascending) {
    const auto v = static_cast<double>(cloud.xyz[3 * size_t{i} + a]);
    if (!(v >= cells.lo[0])) {
      cell[i] = -1;
      continue;
    }
    while (k < last && v >= cells.lo[k + 1]) ++k;
    cell[i] =
        v < cells.hi[k] || (cells.closed[k] && v <= cells.hi[k]) ? static_cast<int32_t>(k) : -1;
  }
}

void LocatePoints(const PointCloud& cloud, const Layout& layout,
                  const std::array<std::vector<uint32_t>, 3>& ascending,
                  AxisCellsOfPoints& located) {
  for (size_t a = 0; a < 3; ++a) {
    located[a].resize(layout.axes[a].size());
    for (size_t d = 0; d < layout.axes[a].size(); ++d) {
      LocateAlong(layout.axes[a][d], cloud, a, ascending[a], located[a][d]);
    }
  }
}

// Sorts keys whose lower 32 bits ascend as they stand (a point's index): by the upper 32 bits,
// keeping the order of equal ones, which is the order of the whole keys. Four passes of a
// counting sort by 8 bits, each stable, instead of std::sort's comparisons, which mispredict on
// every other key (docs/PERFORMANCE.md, Feature rows).
void SortKeys(std::vector<uint64_t>& keys, std::vector<uint64_t>& buffer) {
  buffer.resize(keys.size());
  for (int shift = 32; shift < 64; shift += 8) {
    std::array<uint32_t, 256> place{};
    for (const uint64_t key : keys) ++place[(key >> shift) & 255];
    uint32_t at = 0;
    for (uint32_t& p : place) at += std::exchange(p, at);
    for (const uint64_t key : keys) buffer[place[(key >> shift) & 255]++] = key;
    keys.swap(buffer);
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
void FinitePointsByHeight(const PointCloud& cloud, std::vector<uint64_t>& keys,
                          std::vector<uint64_t>& buffer, PointCloud& out) {
  keys.clear();
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (IsFinitePoint(&cloud.xyz[3 * i])) keys.push_back(CoordinateKey(cloud.xyz.data(), i, 2));
  }
  SortKeys(keys, buffer);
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

// The points' indices in ascending order of each coordinate, and their grid coordinates in that
// order, for a cloud of finite points in ascending order of z (FinitePointsByHeight).
void SortByCoordinates(const PointCloud& cloud, const std::vector<detail::GridPoint>& grid,
                       std::vector<uint64_t>& keys, std::vector<uint64_t>& buffer,
                       std::array<std::vector<uint32_t>, 3>& sorted,
                       std::array<std::vector<int64_t>, 2>& sorted_grid) {
  sorted[2].resize(cloud.size());
  std::iota(sorted[2].begin(), sorted[2].end(), 0u);
  for (size_t a = 0; a < 2; ++a) {
    keys.clear();
    for (size_t i = 0; i < cloud.size(); ++i) keys.push_back(CoordinateKey(cloud.xyz.data(), i, a));
    SortKeys(keys, buffer);
    sorted[a].clear();
    sorted_grid[a].clear();
    for (const uint64_t key : keys) {
      const auto i = static_cast<uint32_t>(key);
      sorted[a].push_back(i);
      sorted_grid[a].push_back(grid[i][a]);
    }
  }
}

// A point's colour as grouped_sums.h takes it: R | G << 8 | B << 16, and its H and S codes.
void ColourColumns(const PointCloud& cloud, std::vector<int32_t>& rgb, std::vector<int32_t>& hue,
                   std::vector<int32_t>& saturation) {
  const size_t n = cloud.HasColour() ? cloud.size() : 0;
  rgb.resize(n);
  hue.resize(n);
  saturation.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* c = &cloud.rgb[3 * i];
    rgb[i] = c[0] | c[1] << 8 | c[2] << 16;
    hue[i] = detail::HueCode(c[0], c[1], c[2]);
    saturation[i] = detail::SaturationCode(c[0], c[1], c[2]);
  }
}

// Everything about the cloud that every tessellation uses.
struct CloudIndex {
  std::vector<detail::GridPoint> grid;
  std::vector<int32_t> rgb, hue, saturation;  // ColourColumns, empty without colour
  int64_t finite_points = 0;
  AxisCellsOfPoints cells;
  std::array<std::vector<uint32_t>, 3> sorted;      // SortByCoordinates
  std::array<std::vector<int64_t>, 2> sorted_grid;  // x and y in that order
  std::vector<uint64_t> keys, buffer;

  void Build(const PointCloud& cloud, const Layout& layout) {
    detail::GridCoordinates(cloud, grid);
    ColourColumns(cloud, rgb, hue, saturation);
    finite_points = CountFinitePoints(cloud);
    SortByCoordinates(cloud, grid, keys, buffer, sorted, sorted_grid);
    LocatePoints(cloud, layout, sorted, cells);
  }
};

// The points of one grid tessellation grouped by voxel: each voxel's a run of columns, its
// coordinates relative to its centre on the grid (what the features are computed from,
// docs/features.md), in ascending z (the cloud's order), and its x and y coordinates once more,
// each ascending, for the medians of f8.
struct Groups {
  std::vector<uint32_t> voxel_of, start, filled;  // filled: voxels of kMinVoxelPoints or more
  std::vector<detail::GridPoint> centre;          // per voxel
  std::vector<int32_t> x, y, z, rgb, hue, saturation;
  std::array<std::vector<int32_t>, 2> sorted;
  std::vector<ListSums> sums;  // per voxel, of those filled
  int64_t bound = 0;           // of every coordinate in the columns (detail::GridBound)

  void Build(const CloudIndex& index, const Grid& grid, const TessellationSet& set,
             const Tessellation& t) {
    const size_t voxels = t.voxel_count;
    centre.resize(voxels);
    bound = 0;
    for (size_t v = 0; v < voxels; ++v) {
      const VoxelBounds& b = set.voxels[t.first_voxel + v];
      centre[v] = detail::GridCentre(b);
      bound = std::max(bound, detail::GridBound(b));
    }
    Count(index, grid, voxels);
    Scatter(index);
    ScatterSorted(index);
  }

  // Into sums, each filled voxel's sums of `groups`; false when the voxels are so large that no
  // exact chunk exists (then each voxel is left to the definition, WriteScanned).
  bool Sum(uint32_t groups) {
    const size_t chunk = ExactChunk(bound);
    if (chunk == 0) return false;
    sums.resize(centre.size());
    SumLists({x.data(), y.data(), z.data(), rgb.data(), hue.data(), saturation.data()}, groups,
             start.data(), filled, chunk, sums.data());
    return true;
  }

  std::array<double, 3> Medians(size_t v) const {
    const size_t b = start[v], n = start[v + 1] - b, mid = n / 2;
    const std::array<const int32_t*, 3> ascending = {sorted[0].data() + b, sorted[1].data() + b,
                                                     z.data() + b};
    std::array<double, 3> median;
    for (size_t a = 0; a < 3; ++a) {
      const int32_t* s = ascending[a];
      median[a] = n % 2 == 1
                      ? static_cast<double>(s[mid])
                      : 0.5 * (static_cast<double>(s[mid - 1]) + static_cast<double>(s[mid]));
    }
    return median;
  }

 private:
  // Restrict: the stores of unsigned counts could otherwise alias the signed cells.
  void Count(const CloudIndex& index, const Grid& grid, size_t voxels) {
    const size_t points = index.grid.size();
    voxel_of.resize(points);
    start.assign(voxels + 1, 0);
    const int32_t* __restrict cx = index.cells[0][grid.axis[0]].data();
    const int32_t* __restrict cy = index.cells[1][grid.axis[1]].data();
    const int32_t* __restrict cz = index.cells[2][grid.axis[2]].data();
    uint32_t* __restrict voxel = voxel_of.data(), * __restrict count = start.data() + 1;
    for (size_t i = 0; i < points; ++i) {
      if (cx[i] < 0 || cy[i] < 0 || cz[i] < 0) {
        voxel[i] = kNoVoxel;
        continue;
      }
      const size_t v =
          static_cast<size_t>(cx[i]) +
          grid.nx * (static_cast<size_t>(cy[i]) + grid.ny * static_cast<size_t>(cz[i]));
      voxel[i] = static_cast<uint32_t>(v);
      ++count[v];
    }
    filled.clear();
    for (size_t v = 0; v < voxels; ++v) {
      if (start[v + 1] >= uint32_t{kMinVoxelPoints}) filled.push_back(static_cast<uint32_t>(v));
      start[v + 1] += start[v];
    }
  }

  // Restrict: the int32 stores could otherwise alias the places and be read again after each.
  void Scatter(const CloudIndex& index) {
    const size_t n = start.back();
    for (auto* column : {&x, &y, &z}) column->resize(n);
    const bool colour = !index.rgb.empty();
    for (auto* column : {&rgb, &hue, &saturation}) column->resize(colour ? n : 0);
    next_[0].assign(start.begin(), start.end() - 1);
    uint32_t* __restrict next = next_[0].data();
    int32_t* __restrict px = x.data(), * __restrict py = y.data(), * __restrict pz = z.data();
    const uint32_t* __restrict voxel = voxel_of.data();
    const detail::GridPoint* __restrict q = index.grid.data();
    const detail::GridPoint* __restrict c = centre.data();
    int32_t *__restrict prgb = rgb.data(), *__restrict phue = hue.data(),
            *__restrict psat = saturation.data();
    const int32_t *__restrict rgb_in = index.rgb.data(), *__restrict hue_in = index.hue.data(),
                  *__restrict saturation_in = index.saturation.data();
    for (size_t i = 0; i < index.grid.size(); ++i) {
      const uint32_t v = voxel[i];
      if (v == kNoVoxel) continue;
      const uint32_t p = next[v]++;
      px[p] = static_cast<int32_t>(q[i][0] - c[v][0]);
      py[p] = static_cast<int32_t>(q[i][1] - c[v][1]);
      pz[p] = static_cast<int32_t>(q[i][2] - c[v][2]);
      if (colour) {
        prgb[p] = rgb_in[i];
        phue[p] = hue_in[i];
        psat[p] = saturation_in[i];
      }
    }
  }

  // The x and y coordinates in ascending order, at their voxels' next places. The two axes go
  // in one pass: a point's voxel is mostly the one the point before went to, so each axis'
  // placing waits for its last, and two such chains side by side overlap. Restrict: the int32
  // stores could otherwise alias the places.
  void ScatterSorted(const CloudIndex& index) {
    for (size_t a = 0; a < 2; ++a) {
      next_[a].assign(start.begin(), start.end() - 1);
      sorted[a].resize(start.back());
    }
    const uint32_t* __restrict voxel = voxel_of.data();
    const uint32_t* __restrict ix = index.sorted[0].data(), * __restrict iy =
                                                                index.sorted[1].data();
    const int64_t* __restrict gx = index.sorted_grid[0].data(), * __restrict gy =
                                                                    index.sorted_grid[1].data();
    uint32_t* __restrict nx = next_[0].data(), * __restrict ny = next_[1].data();
    int32_t* __restrict ox = sorted[0].data(), * __restrict oy = sorted[1].data();
    const detail::GridPoint* __restrict c = centre.data();
    for (size_t k = 0; k < index.sorted[0].size(); ++k) {
      const uint32_t u = voxel[ix[k]], w = voxel[iy[k]];
      if (u != kNoVoxel) ox[nx[u]++] = static_cast<int32_t>(gx[k] - c[u][0]);
      if (w != kNoVoxel) oy[ny[w]++] = static_cast<int32_t>(gy[k] - c[w][1]);
    }
  }

  std::array<std::vector<uint32_t>, 2> next_;  // each column's next place per voxel
};

void WriteFeatures(const FeatureVector& features, size_t voxel, std::span<float> row) {
  for (int f = 0; f < kFeatureCount; ++f) {
    row[FeatureColumn(voxel, f)] = static_cast<float>(features[static_cast<size_t>(f)]);
  }
}

// The buffers of one thread's rows: a row of 10,000 points touches some MB, which would otherwise
// be fresh pages for every cloud.
struct Workspace {
  PointCloud by_height;
  CloudIndex index;
  Groups groups;
  detail::VoxelScratch scratch;
};

// A tessellation whose voxels are no grid: each voxel scans the cloud and is computed as
// defined (ComputeFeaturesOfPoints).
void WriteScanned(const TessellationSet& set, const Tessellation& t, const PointCloud& cloud,
                  Workspace& work, std::span<float> row) {
  for (size_t v = t.first_voxel; v < t.first_voxel + t.voxel_count; ++v) {
    const std::vector<uint32_t> indices = PointsInVoxel(cloud, set.voxels[v]);
    if (indices.size() < size_t{kMinVoxelPoints}) continue;  // the row is NaN already
    FeatureVector features;
    detail::FeaturesOfPoints(cloud, {.indices = indices, .grid = work.index.grid.data()},
                             work.index.finite_points, set.voxels[v], work.scratch, features);
    WriteFeatures(features, v, row);
  }
}

// A grid tessellation from its voxels' sums (Groups): the very arithmetic of FeaturesOfPoints
// on the same integers, so the same bits (docs/PERFORMANCE.md, Feature rows).
void WriteGrouped(const Tessellation& t, const Groups& groups, uint32_t sum_groups, bool colour,
                  int64_t finite_points, std::span<float> row) {
  for (const uint32_t v : groups.filled) {
    detail::VoxelMoments m;
    AddListSums(groups.sums[v], sum_groups, m);
    FeatureVector features;
    features.fill(std::numeric_limits<double>::quiet_NaN());
    detail::FeaturesFromMoments(m, finite_points, colour, kAllFeatures, features.data());
    const size_t b = groups.start[v], n = groups.start[v + 1] - b;
    detail::PointFeatures(detail::PointColumns{groups.x.data() + b, groups.y.data() + b,
                                               groups.z.data() + b, n, groups.bound},
                          detail::CentredMean(m, detail::GridPoint{}), groups.Medians(v),
                          kAllFeatures, features.data());
    WriteFeatures(features, t.first_voxel + v, row);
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
  FinitePointsByHeight(cloud_in_box, work.index.keys, work.index.buffer, work.by_height);
  const PointCloud& cloud = work.by_height;
  const CloudIndex& index = work.index;
  work.index.Build(cloud, layout);
  const bool colour = cloud.HasColour();
  const uint32_t sum_groups = colour ? kAllSums : kGeometrySums | kExtentSums;
  Groups& groups = work.groups;
  for (size_t k = 0; k < set.tessellations.size(); ++k) {
    const Tessellation& t = set.tessellations[k];
    const std::optional<Grid>& grid = layout.grids[k];
    if (grid) {
      groups.Build(index, *grid, set, t);
      if (groups.Sum(sum_groups)) {
        WriteGrouped(t, groups, sum_groups, colour, index.finite_points, row);
        continue;
      }
    }
    WriteScanned(set, t, cloud, work, row);
  }
}

}  // namespace tessera
