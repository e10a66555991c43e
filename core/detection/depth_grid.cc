#include "core/detection/depth_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tessera::detection {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

void SetPoint(DepthGrid& g, size_t i, double u, double v, double depth, double floor_margin,
              double max_height) {
  const Intrinsics& k = g.intrinsics;
  const Eigen::Vector3d camera((u - k.cx) * depth / k.fx, (v - k.cy) * depth / k.fy, depth);
  const Eigen::Vector3d p =
      g.camera_to_world.topLeftCorner<3, 3>() * camera + g.camera_to_world.topRightCorner<3, 1>();
  g.x[i] = p.x();
  g.y[i] = p.y();
  g.z[i] = p.z();
  g.range[i] = depth;
  g.usable[i] = p.z() > floor_margin && p.z() < max_height ? 1 : 0;
}

// Counts of measured pixels over rectangles in O(1): a summed-area table.
class Integral {
 public:
  explicit Integral(const DepthGrid& g)
      : w_(g.width + 1), sum_(static_cast<size_t>(w_) * static_cast<size_t>(g.height + 1), 0) {
    for (int v = 0; v < g.height; ++v) {
      for (int u = 0; u < g.width; ++u) {
        const int measured = std::isfinite(g.range[g.Index(u, v)]) ? 1 : 0;
        At(u + 1, v + 1) = measured + At(u, v + 1) + At(u + 1, v) - At(u, v);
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
  const double floor_margin = options.floor_margin, max_height = options.max_height;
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
  grid.x.assign(n, kNan);
  grid.y.assign(n, kNan);
  grid.z.assign(n, kNan);
  grid.range.assign(n, kNan);
  grid.usable.assign(n, 0);
  grid.filled.assign(n, 0);
  for (int gv = 0; gv < grid.height; ++gv) {
    for (int gu = 0; gu < grid.width; ++gu) {
      // The nearest point of the block: a person in front of the background keeps its outline.
      float best = std::numeric_limits<float>::infinity();
      int bu = 0, bv = 0;
      for (int v = gv * step; v < std::min((gv + 1) * step, depth.rows); ++v) {
        const float* row = depth.ptr<float>(v);
        for (int u = gu * step; u < std::min((gu + 1) * step, depth.cols); ++u) {
          if (row[u] > 0.0f && row[u] < best) {
            best = row[u];
            bu = u;
            bv = v;
          }
        }
      }
      if (std::isfinite(best))
        SetPoint(grid, grid.Index(gu, gv), bu, bv, best, floor_margin, max_height);
    }
  }
  if (options.min_neighbours > 0) RemoveFlyingPixels(grid, options.min_neighbours);
  if (options.fill_radius > 0) FillHoles(grid, options.fill_radius, 0.1, floor_margin, max_height);
  return grid;
}

void RemoveFlyingPixels(DepthGrid& g, int min_neighbours) {
  std::vector<size_t> drop;
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      const double r = g.range[g.Index(u, v)];
      if (!std::isfinite(r)) continue;
      const double tolerance = 0.03 + 0.01 * r * r;
      int close = 0;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          if ((du == 0 && dv == 0) || !g.Inside(u + du, v + dv)) continue;
          close += std::abs(g.range[g.Index(u + du, v + dv)] - r) <= tolerance;
        }
      }
      if (close < min_neighbours) drop.push_back(g.Index(u, v));
    }
  }
  for (const size_t i : drop) {
    g.x[i] = g.y[i] = g.z[i] = g.range[i] = kNan;
    g.usable[i] = 0;
  }
}

void FillHoles(DepthGrid& g, int radius, double spread, double floor_margin, double max_height) {
  const Integral measured(g);
  std::vector<size_t> todo;
  std::vector<double> fill;
  std::vector<double> around;
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      if (std::isfinite(g.range[g.Index(u, v)])) continue;
      const int u0 = std::max(0, u - radius), u1 = std::min(g.width - 1, u + radius);
      const int v0 = std::max(0, v - radius), v1 = std::min(g.height - 1, v + radius);
      if (measured.Count(u0, v0, u - 1, v1) == 0 || measured.Count(u + 1, v0, u1, v1) == 0 ||
          measured.Count(u0, v0, u1, v - 1) == 0 || measured.Count(u0, v + 1, u1, v1) == 0)
        continue;
      around.clear();
      for (int b = v0; b <= v1; ++b)
        for (int a = u0; a <= u1; ++a)
          if (const double r = g.range[g.Index(a, b)]; std::isfinite(r)) around.push_back(r);
      const auto mid = around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2);
      std::nth_element(around.begin(), mid, around.end());
      const double median = *mid;
      const auto close = std::count_if(around.begin(), around.end(),
                                       [&](double r) { return std::abs(r - median) <= spread; });
      if (2 * static_cast<size_t>(close) < around.size()) continue;
      todo.push_back(g.Index(u, v));
      fill.push_back(median);
    }
  }
  for (size_t k = 0; k < todo.size(); ++k) {
    const size_t i = todo[k];
    const double u = static_cast<double>(i % static_cast<size_t>(g.width)) * g.step;
    const double v = static_cast<double>(i / static_cast<size_t>(g.width)) * g.step;
    SetPoint(g, i, u, v, fill[k], floor_margin, max_height);
    g.filled[i] = 1;
  }
}

}  // namespace tessera::detection
