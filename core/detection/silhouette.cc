#include "core/detection/silhouette.h"

#include <algorithm>
#include <cmath>

namespace tessera::detection {
namespace {

double NeighbourLimit(const SilhouetteOptions& o, double depth) {
  return o.neighbour_distance + o.neighbour_distance_per_m2 * depth * depth;
}

double Distance2(const DepthGrid& g, size_t a, size_t b) {
  const double dx = g.X(a) - g.X(b), dy = g.Y(a) - g.Y(b), dz = g.Z(a) - g.Z(b);
  return dx * dx + dy * dy + dz * dz;
}

// Centroid (Eq. 9) and box of the grown pixels.
void Summarise(const DepthGrid& grid, Silhouette& s) {
  if (s.pixels.empty()) return;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto w = static_cast<uint32_t>(grid.width);
  int u_min = grid.width, u_max = -1, v_min = grid.height, v_max = -1;
  for (const uint32_t i : s.pixels) {
    sum += grid.Point(i);
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    u_min = std::min(u_min, u), u_max = std::max(u_max, u);
    v_min = std::min(v_min, v), v_max = std::max(v_max, v);
  }
  s.centroid = sum / static_cast<double>(s.pixels.size());
  const int step = grid.step;
  s.box = {u_min * step, v_min * step, std::min((u_max + 1) * step, grid.intrinsics.width),
           std::min((v_max + 1) * step, grid.intrinsics.height)};
}

}  // namespace

std::vector<Silhouette> GrowSilhouettes(const DepthGrid& grid,
                                        const std::vector<SilhouetteSeed>& seeds,
                                        const SilhouetteOptions& options,
                                        const std::vector<uint8_t>* slice_labels) {
  std::vector<Silhouette> out(seeds.size());
  thread_local std::vector<int32_t> owner;
  owner.assign(grid.usable.size(), -1);
  // (pixel, region) in the order reached: breadth first over all regions at once.
  std::vector<std::pair<uint32_t, int32_t>> queue;
  std::vector<size_t> seed_index(seeds.size());
  auto start = [&](int u, int v, int32_t r) {
    if (!grid.Inside(u, v)) return;
    const size_t i = grid.Index(u, v);
    if (!grid.usable[i] || owner[i] >= 0) return;
    const size_t top = seed_index[static_cast<size_t>(r)];
    if (slice_labels != nullptr && (*slice_labels)[i] > (*slice_labels)[top]) return;
    owner[i] = r;
    queue.emplace_back(static_cast<uint32_t>(i), r);
  };
  for (size_t r = 0; r < seeds.size(); ++r) {
    const SilhouetteSeed& s = seeds[r];
    if (grid.Inside(s.u, s.v)) seed_index[r] = grid.Index(s.u, s.v);
    start(s.u, s.v, static_cast<int32_t>(r));
    if (s.middle_v >= 0) start(s.u, s.middle_v, static_cast<int32_t>(r));
  }
  const double c2 = options.head_distance * options.head_distance;
  std::vector<AcrossSight> across;
  for (const size_t i : seed_index) across.emplace_back(grid.Point(i));
  const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
  for (size_t next = 0; next < queue.size(); ++next) {
    const auto [a, r] = queue[next];
    const size_t seed = seed_index[static_cast<size_t>(r)];
    out[static_cast<size_t>(r)].pixels.push_back(a);
    const int u = static_cast<int>(a % static_cast<uint32_t>(grid.width));
    const int v = static_cast<int>(a / static_cast<uint32_t>(grid.width));
    const double limit = NeighbourLimit(options, grid.Range(a));
    const double c1 = limit * limit;
    for (int k = 0; k < 4; ++k) {
      const int nu = u + du[k], nv = v + dv[k];
      if (!grid.Inside(nu, nv)) continue;
      const size_t b = grid.Index(nu, nv);
      if (owner[b] >= 0 || !grid.usable[b]) continue;
      if (slice_labels != nullptr && (*slice_labels)[b] > (*slice_labels)[seed]) continue;
      if (Distance2(grid, a, b) >= c1 || Distance2(grid, seed, b) >= c2) continue;
      const double behind = grid.X(b) - grid.X(seed);
      if (behind > options.depth_behind || -behind > options.depth_in_front) continue;
      if (grid.Z(b) > grid.Z(seed) + options.above_head) continue;
      const AcrossSight& side = across[static_cast<size_t>(r)];
      if (std::abs(side.Lateral(grid.X(b) - grid.X(seed), grid.Y(b) - grid.Y(seed))) >
          options.lateral_extent)
        continue;
      owner[b] = r;
      queue.emplace_back(static_cast<uint32_t>(b), r);
    }
  }
  for (Silhouette& s : out) Summarise(grid, s);
  return out;
}

cv::Mat FullResolutionMask(const DepthGrid& grid, const Silhouette& silhouette,
                           const cv::Mat& depth, const SilhouetteOptions& options) {
  const PixelBox& box = silhouette.box;
  cv::Mat mask(box.Height(), box.Width(), CV_8UC1, cv::Scalar(0));
  const int step = grid.step;
  // The grid pixels are in the order the region reached them: marked on a grid of the box first,
  // then visited row by row, the image is read in order (docs/PERFORMANCE.md).
  const int gu0 = box.x0 / step, gv0 = box.y0 / step;
  const int gw = (box.x1 + step - 1) / step - gu0, gh = (box.y1 + step - 1) / step - gv0;
  std::vector<uint8_t> member(static_cast<size_t>(gw) * static_cast<size_t>(gh), 0);
  const auto w = static_cast<uint32_t>(grid.width);
  for (const uint32_t i : silhouette.pixels) {
    const auto gu = static_cast<int>(i % w) - gu0, gv = static_cast<int>(i / w) - gv0;
    member[static_cast<size_t>(gv) * static_cast<size_t>(gw) + static_cast<size_t>(gu)] = 1;
  }
  for (int gv = 0; gv < gh; ++gv) {
    for (int gu = 0; gu < gw; ++gu) {
      if (!member[static_cast<size_t>(gv) * static_cast<size_t>(gw) + static_cast<size_t>(gu)])
        continue;
      const size_t i = grid.Index(gu0 + gu, gv0 + gv);
      // The block's pixels are a step apart on the image: along the ray their points differ
      // from the grid point's by their depth, across it by a few millimetres.
      const float centre = grid.range[i];
      const auto limit = static_cast<float>(NeighbourLimit(options, grid.Range(i)));
      const int u0 = (gu0 + gu) * step, u1 = std::min(u0 + step, depth.cols);
      const int v0 = (gv0 + gv) * step, v1 = std::min(v0 + step, depth.rows);
      for (int v = v0; v < v1; ++v) {
        const float* row = depth.ptr<float>(v);
        uint8_t* out = mask.ptr<uint8_t>(v - box.y0) - box.x0;
        for (int u = u0; u < u1; ++u)
          out[u] = std::abs(row[u] - centre) < limit ? 255 : 0;  // NaN: false
      }
    }
  }
  return mask;
}

}  // namespace tessera::detection
