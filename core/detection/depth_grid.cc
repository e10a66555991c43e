#include "core/detection/depth_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tessera::detection {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// Grid pixels carry their depth and the image pixel it came from until the end; the world points
// are computed once, after the clean-ups (MakeDepthGrid).
struct RawGrid {
  std::vector<float> u, v;  // image pixel of the point
};

void ComputePoints(DepthGrid& g, const RawGrid& raw, double floor_margin, double max_height) {
  const Intrinsics& k = g.intrinsics;
  const Eigen::Matrix3d r = g.camera_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = g.camera_to_world.topRightCorner<3, 1>();
  // a = (u - cx) / fx and b = (v - cy) / fy of every image column and row, divided once.
  std::vector<double> column(static_cast<size_t>(k.width)), row(static_cast<size_t>(k.height));
  for (size_t u = 0; u < column.size(); ++u) column[u] = (static_cast<double>(u) - k.cx) / k.fx;
  for (size_t v = 0; v < row.size(); ++v) row[v] = (static_cast<double>(v) - k.cy) / k.fy;
  // Without branches: a missing depth (NaN) gives NaN coordinates and an unusable point, and the
  // holes are scattered, so a test per pixel would be mispredicted (docs/PERFORMANCE.md).
  for (size_t i = 0; i < g.range.size(); ++i) {
    const double d = g.Range(i);
    const double a = column[static_cast<size_t>(raw.u[i])], b = row[static_cast<size_t>(raw.v[i])];
    // World = d (r (a, b, 1)) + t.
    const double x = d * (r(0, 0) * a + r(0, 1) * b + r(0, 2)) + t.x();
    const double y = d * (r(1, 0) * a + r(1, 1) * b + r(1, 2)) + t.y();
    const double z = d * (r(2, 0) * a + r(2, 1) * b + r(2, 2)) + t.z();
    g.x[i] = static_cast<float>(x);
    g.y[i] = static_cast<float>(y);
    g.z[i] = static_cast<float>(z);
    g.usable[i] = z > floor_margin && z < max_height ? 1 : 0;
  }
}

// The nearest point of each step x step block: a person in front of the background keeps its
// outline.
void NearestOfBlocks(const cv::Mat& depth, DepthGrid& g, RawGrid& raw) {
  const int step = g.step;
  if (step == 2 && depth.cols % 2 == 0 && depth.rows % 2 == 0) {
    // The usual grid, without the inner loops: the nearest of four pixels.
    for (int gv = 0; gv < g.height; ++gv) {
      const float* r0 = depth.ptr<float>(2 * gv);
      const float* r1 = depth.ptr<float>(2 * gv + 1);
      float* out = &g.range[g.Index(0, gv)];
      float* out_u = &raw.u[g.Index(0, gv)];
      float* out_v = &raw.v[g.Index(0, gv)];
      constexpr float kInf = std::numeric_limits<float>::infinity();
      // Missing depth (NaN, 0) compares as infinitely far; written without branches.
      auto depth_or_inf = [](float x) { return x > 0.0f ? x : kInf; };
      for (int gu = 0; gu < g.width; ++gu) {
        const int u = 2 * gu;
        const float a = depth_or_inf(r0[u]), b = depth_or_inf(r0[u + 1]);
        const float c = depth_or_inf(r1[u]), d = depth_or_inf(r1[u + 1]);
        const float top = std::min(a, b), bottom = std::min(c, d);
        const float best = std::min(top, bottom);
        const bool lower = bottom < top;
        const bool right = lower ? d < c : b < a;
        out[gu] = best == kInf ? kNan : best;
        out_u[gu] = static_cast<float>(u + (right ? 1 : 0));
        out_v[gu] = static_cast<float>(2 * gv + (lower ? 1 : 0));
      }
    }
    return;
  }
  for (int gv = 0; gv < g.height; ++gv) {
    const int v_end = std::min((gv + 1) * step, depth.rows);
    for (int gu = 0; gu < g.width; ++gu) {
      float best = std::numeric_limits<float>::infinity();
      int bu = 0, bv = 0;
      const int u_end = std::min((gu + 1) * step, depth.cols);
      for (int v = gv * step; v < v_end; ++v) {
        const float* row = depth.ptr<float>(v);
        for (int u = gu * step; u < u_end; ++u) {
          if (row[u] > 0.0f && row[u] < best) {
            best = row[u];
            bu = u;
            bv = v;
          }
        }
      }
      if (!std::isfinite(best)) continue;
      const size_t i = g.Index(gu, gv);
      g.range[i] = best;
      raw.u[i] = static_cast<float>(bu);
      raw.v[i] = static_cast<float>(bv);
    }
  }
}

// Counts of measured pixels over rectangles in O(1): a summed-area table.
class Integral {
 public:
  explicit Integral(const DepthGrid& g)
      : w_(g.width + 1), sum_(static_cast<size_t>(w_) * static_cast<size_t>(g.height + 1), 0) {
    for (int v = 0; v < g.height; ++v) {
      const float* range = &g.range[g.Index(0, v)];
      const int* above = &sum_[static_cast<size_t>(v) * static_cast<size_t>(w_)];
      int* row = &sum_[static_cast<size_t>(v + 1) * static_cast<size_t>(w_)];
      int running = 0;  // measured pixels of this row up to u
      for (int u = 0; u < g.width; ++u) {
        running += range[u] > 0.0f ? 1 : 0;
        row[u + 1] = above[u + 1] + running;
      }
    }
  }
  // Measured pixels in [u0, u1] x [v0, v1] (inclusive, clipped by the caller).
  int Count(int u0, int v0, int u1, int v1) const {
    if (u1 < u0 || v1 < v0) return 0;
    return Get(u1 + 1, v1 + 1) - Get(u0, v1 + 1) - Get(u1 + 1, v0) + Get(u0, v0);
  }

 private:
  int& At(int u, int v) {
    return sum_[static_cast<size_t>(v) * static_cast<size_t>(w_) + static_cast<size_t>(u)];
  }
  int Get(int u, int v) const {
    return sum_[static_cast<size_t>(v) * static_cast<size_t>(w_) + static_cast<size_t>(u)];
  }
  int w_;
  std::vector<int> sum_;
};

}  // namespace

std::optional<Eigen::Vector2d> DepthGrid::Project(const Eigen::Vector3d& world) const {
  const Eigen::Matrix3d rotation = camera_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d camera =
      rotation.transpose() * (world - camera_to_world.topRightCorner<3, 1>());
  if (!(camera.z() > 1e-6)) return std::nullopt;
  const double u = intrinsics.fx * camera.x() / camera.z() + intrinsics.cx;
  const double v = intrinsics.fy * camera.y() / camera.z() + intrinsics.cy;
  return Eigen::Vector2d(u / step, v / step);
}

DepthGrid MakeDepthGrid(const cv::Mat& depth, const Intrinsics& intrinsics,
                        const CameraToWorld& camera_to_world, const GridOptions& options) {
  const int step = options.step;
  if (depth.type() != CV_32FC1) throw std::invalid_argument("MakeDepthGrid: depth is not CV_32FC1");
  if (depth.cols != intrinsics.width || depth.rows != intrinsics.height || !intrinsics.IsValid())
    throw std::invalid_argument("MakeDepthGrid: the depth image does not match the intrinsics");
  if (step < 1) throw std::invalid_argument("MakeDepthGrid: step must be at least 1");
  DepthGrid grid;
  grid.step = step;
  grid.width = (depth.cols + step - 1) / step;
  grid.height = (depth.rows + step - 1) / step;
  grid.intrinsics = intrinsics;
  grid.camera_to_world = camera_to_world;
  const size_t n = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  grid.x.resize(n);  // ComputePoints writes every point
  grid.y.resize(n);
  grid.z.resize(n);
  grid.range.assign(n, kNan);
  grid.usable.assign(n, 0);
  RawGrid raw{std::vector<float>(n), std::vector<float>(n)};
  NearestOfBlocks(depth, grid, raw);
  if (options.min_neighbours > 0) RemoveFlyingPixels(grid, options.min_neighbours);
  if (options.fill_radius > 0) {
    for (const size_t i : FillHoles(grid, options.fill_radius, 0.1)) {
      raw.u[i] = static_cast<float>(static_cast<int>(i % static_cast<size_t>(grid.width)) * step);
      raw.v[i] = static_cast<float>(static_cast<int>(i / static_cast<size_t>(grid.width)) * step);
    }
  }
  ComputePoints(grid, raw, options.floor_margin, options.max_height);
  return grid;
}

void RemoveFlyingPixels(DepthGrid& g, int min_neighbours) {
  // A copy with a border of NaN: every pixel has 8 neighbours to compare, none needs a test.
  const size_t w = static_cast<size_t>(g.width) + 2;
  std::vector<float> padded(w * (static_cast<size_t>(g.height) + 2), kNan);
  for (int v = 0; v < g.height; ++v)
    std::copy_n(&g.range[g.Index(0, v)], g.width, &padded[(static_cast<size_t>(v) + 1) * w + 1]);
  for (int v = 0; v < g.height; ++v) {
    const float* mid = &padded[(static_cast<size_t>(v) + 1) * w + 1];
    const float* up = mid - w;
    const float* down = mid + w;
    float* out = &g.range[g.Index(0, v)];
    for (int u = 0; u < g.width; ++u) {
      // Every pixel is written, without a branch: a missing one (NaN) stays missing.
      const float r = mid[u];
      const float tolerance = 0.03f + 0.01f * r * r;
      auto near = [&](float x) { return std::abs(x - r) <= tolerance ? 1 : 0; };
      const int close = near(up[u - 1]) + near(up[u]) + near(up[u + 1]) + near(mid[u - 1]) +
                        near(mid[u + 1]) + near(down[u - 1]) + near(down[u]) + near(down[u + 1]);
      out[u] = close < min_neighbours ? kNan : r;
    }
  }
}

std::vector<size_t> FillHoles(DepthGrid& g, int radius, double spread) {
  const Integral measured(g);
  std::vector<size_t> holes;
  std::vector<float> fill;
  std::vector<float> around(static_cast<size_t>((2 * radius + 1) * (2 * radius + 1)));
  for (int v = 0; v < g.height; ++v) {
    const int v0 = std::max(0, v - radius), v1 = std::min(g.height - 1, v + radius);
    for (int u = 0; u < g.width; ++u) {
      if (g.range[g.Index(u, v)] > 0.0f) continue;
      const int u0 = std::max(0, u - radius), u1 = std::min(g.width - 1, u + radius);
      // Most holes are wide (beyond the range, windows): nothing measured nearby.
      if (measured.Count(u0, v0, u1, v1) == 0) continue;
      if (measured.Count(u0, v0, u - 1, v1) == 0 || measured.Count(u + 1, v0, u1, v1) == 0 ||
          measured.Count(u0, v0, u1, v - 1) == 0 || measured.Count(u0, v + 1, u1, v1) == 0)
        continue;
      // The window's measured depths; only their median needs an order.
      size_t n = 0;
      for (int b = v0; b <= v1; ++b) {
        const float* row = &g.range[g.Index(0, b)];
        for (int a = u0; a <= u1; ++a)
          if (row[a] > 0.0f) around[n++] = row[a];
      }
      const auto middle = around.begin() + static_cast<std::ptrdiff_t>(n / 2);
      std::nth_element(around.begin(), middle, around.begin() + static_cast<std::ptrdiff_t>(n));
      const float median = *middle;
      const auto lo = static_cast<float>(static_cast<double>(median) - spread);
      const auto hi = static_cast<float>(static_cast<double>(median) + spread);
      const size_t near = static_cast<size_t>(
          std::count_if(around.begin(), around.begin() + static_cast<std::ptrdiff_t>(n),
                        [&](float d) { return d >= lo && d <= hi; }));
      if (2 * near < n) continue;
      holes.push_back(g.Index(u, v));
      fill.push_back(median);
    }
  }
  for (size_t k = 0; k < holes.size(); ++k) g.range[holes[k]] = fill[k];
  return holes;
}

}  // namespace tessera::detection
