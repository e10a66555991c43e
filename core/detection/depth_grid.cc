#include "core/detection/depth_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/util/target_clones.h"

namespace tessera::detection {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// The grid's passes run on vectors; each also has an AVX2 version, chosen when the program starts
// on a processor that has it (GCC's function multiversioning; no FMA, so both give the same
// numbers). docs/PERFORMANCE.md has the figures.

// Grid pixels carry their depth and where in their block it was measured until the end; the world
// points are computed once, after the clean-ups (MakeDepthGrid).
struct RawGrid {
  // Image pixel of the point: (gu step + du, gv step + dv). 16 bits: with bytes the loop of
  // ComputePoints mixes lane widths GCC 12 does not put on vectors.
  std::vector<uint16_t> du, dv;
};

TESSERA_TARGET_CLONES("avx2", "default")
void ComputePoints(DepthGrid& g, const RawGrid& raw, double floor_margin, double max_height) {
  const Intrinsics& k = g.intrinsics;
  // Single precision throughout (the grid stores floats) and nothing looked up per pixel, so the
  // compiler runs the loop on vectors; a missing depth (NaN) gives NaN coordinates and an
  // unusable point without a branch (docs/PERFORMANCE.md).
  const Eigen::Matrix4f m = g.camera_to_world.cast<float>();
  // Scalars, not the matrix's elements: the compiler keeps them in registers across the stores.
  const float r00 = m(0, 0), r01 = m(0, 1), r02 = m(0, 2), tx = m(0, 3);
  const float r10 = m(1, 0), r11 = m(1, 1), r12 = m(1, 2), ty = m(1, 3);
  const float r20 = m(2, 0), r21 = m(2, 1), r22 = m(2, 2), tz = m(2, 3);
  const auto inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const auto cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  const auto low = static_cast<float>(floor_margin), high = static_cast<float>(max_height);
  // Plain pointers and local sizes, so no store can be taken to change them.
  const int width = g.width, height = g.height, step = g.step;
  const float* range = g.range.data();
  const uint16_t* du = raw.du.data();
  const uint16_t* dv = raw.dv.data();
  float *x = g.x.data(), *y = g.y.data(), *z = g.z.data();
  uint8_t* usable = g.usable.data();
  for (int gv = 0; gv < height; ++gv) {
    const size_t row = static_cast<size_t>(gv) * static_cast<size_t>(width);
    const float* d = range + row;
    const uint16_t *row_du = du + row, *row_dv = dv + row;
    float *row_x = x + row, *row_y = y + row, *row_z = z + row;
    const auto v0 = static_cast<float>(gv * step);
    for (int gu = 0; gu < width; ++gu) {
      const float a = (static_cast<float>(gu * step + row_du[gu]) - cx) * inv_fx;
      const float b = (v0 + static_cast<float>(row_dv[gu]) - cy) * inv_fy;
      // World = d (r (a, b, 1)) + t.
      row_x[gu] = d[gu] * (r00 * a + r01 * b + r02) + tx;
      row_y[gu] = d[gu] * (r10 * a + r11 * b + r12) + ty;
      row_z[gu] = d[gu] * (r20 * a + r21 * b + r22) + tz;
    }
  }
  // Its own pass, for the same reason as the 16-bit offsets.
  const size_t n = g.z.size();
  for (size_t i = 0; i < n; ++i) usable[i] = (z[i] > low) & (z[i] < high);
}

// The nearest point of each step x step block: a person in front of the background keeps its
// outline. Missing depth (NaN, 0) compares as infinitely far.
TESSERA_TARGET_CLONES("avx2", "default")
void NearestOfBlocks(const cv::Mat& depth, DepthGrid& g, RawGrid& raw) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const int step = g.step;
  if (step == 2 && depth.cols % 2 == 0 && depth.rows % 2 == 0) {
    // The usual grid, without inner loops or branches, so it runs on vectors: the nearest of
    // four pixels.
    for (int gv = 0; gv < g.height; ++gv) {
      const float* r0 = depth.ptr<float>(2 * gv);
      const float* r1 = depth.ptr<float>(2 * gv + 1);
      float* out = &g.range[g.Index(0, gv)];
      uint16_t* out_u = &raw.du[g.Index(0, gv)];
      uint16_t* out_v = &raw.dv[g.Index(0, gv)];
      for (int gu = 0; gu < g.width; ++gu) {
        const float p = r0[2 * gu], q = r0[2 * gu + 1], s = r1[2 * gu], w = r1[2 * gu + 1];
        const float a = p > 0.0f ? p : kInf, b = q > 0.0f ? q : kInf;
        const float c = s > 0.0f ? s : kInf, d = w > 0.0f ? w : kInf;
        const float top = std::min(a, b), bottom = std::min(c, d);
        const float best = std::min(top, bottom);
        // 0/1 arithmetic, not a choice: a conditional here keeps the loop off vectors.
        const int lower = bottom < top ? 1 : 0;
        const int right = (lower & (d < c ? 1 : 0)) | ((1 - lower) & (b < a ? 1 : 0));
        out[gu] = best < kInf ? best : kNan;
        out_u[gu] = static_cast<uint16_t>(right);
        out_v[gu] = static_cast<uint16_t>(lower);
      }
    }
    return;
  }
  for (int gv = 0; gv < g.height; ++gv) {
    const int v_end = std::min((gv + 1) * step, depth.rows);
    for (int gu = 0; gu < g.width; ++gu) {
      float best = kInf;
      int bu = 0, bv = 0;
      const int u_end = std::min((gu + 1) * step, depth.cols);
      for (int v = gv * step; v < v_end; ++v) {
        const float* row = depth.ptr<float>(v);
        for (int u = gu * step; u < u_end; ++u) {
          if (row[u] > 0.0f && row[u] < best) {
            best = row[u];
            bu = u - gu * step;
            bv = v - gv * step;
          }
        }
      }
      if (!std::isfinite(best)) continue;
      const size_t i = g.Index(gu, gv);
      g.range[i] = best;
      raw.du[i] = static_cast<uint16_t>(bu);
      raw.dv[i] = static_cast<uint16_t>(bv);
    }
  }
}

constexpr size_t kSmall = 24;  // the default window (radius 2) without its missing centre
constexpr size_t kLanes = 8;   // windows sorted at once: one AVX2 register of floats

// Batcher's odd-even merge sort as a list of compare-exchanges for kSmall values; comparators
// that would touch positions past kSmall are left out (those would hold +inf and never move).
struct SortNetwork {
  std::vector<std::pair<uint8_t, uint8_t>> pairs;
  SortNetwork() {
    constexpr int n = static_cast<int>(kSmall);
    for (int p = 1; p < n; p *= 2)
      for (int k = p; k >= 1; k /= 2)
        for (int j = k % p; j + k < n; j += 2 * k)
          for (int i = 0; i < std::min(k, n - j - k); ++i)
            if ((i + j) / (2 * p) == (i + j + k) / (2 * p))
              pairs.emplace_back(static_cast<uint8_t>(i + j), static_cast<uint8_t>(i + j + k));
  }
};

// The medians of up to kLanes windows of at most kSmall values each, all sorted at once by one
// network across the lanes, so every compare-exchange is one vector min and max: five times fewer
// instructions a window than counting each value's rank (docs/PERFORMANCE.md). The value at
// position n / 2 of the sorted window is the one std::nth_element puts there.
class MedianBatch {
 public:
  bool Full() const { return used_ == kLanes; }
  // A window of n <= kSmall values, padded with +inf.
  void Add(size_t hole, const float* window, size_t n) {
    for (size_t i = 0; i < kSmall; ++i) values_[i][used_] = i < n ? window[i] : kInf;
    holes_[used_] = hole;
    counts_[used_++] = n;
  }
  // Sorts every lane; Value(l, i) is then lane l's i-th smallest value.
  [[gnu::always_inline]] inline void Sort(const SortNetwork& network) {
    for (const auto& [a, b] : network.pairs) {
      const Lanes x = values_[a], y = values_[b];
      values_[a] = x < y ? x : y;
      values_[b] = x < y ? y : x;
    }
  }
  size_t Used() const { return used_; }
  size_t Hole(size_t l) const { return holes_[l]; }
  size_t Count(size_t l) const { return counts_[l]; }
  float Value(size_t l, size_t i) const { return values_[i][l]; }
  void Clear() { used_ = 0; }

 private:
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  // GCC's vector type: a plain loop over the lanes stays scalar, as the compiler cannot rule out
  // that the two rows of a compare-exchange are one.
  using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));
  Lanes values_[kSmall] = {};
  size_t holes_[kLanes] = {};
  size_t counts_[kLanes] = {};
  size_t used_ = 0;
};

// The medians of a batch, kept where at least half the window lies within `spread` of it.
[[gnu::always_inline]] inline void FlushBatch(MedianBatch& batch, const SortNetwork& network,
                                              double spread, std::vector<size_t>& holes,
                                              std::vector<float>& fill) {
  batch.Sort(network);
  for (size_t l = 0; l < batch.Used(); ++l) {
    const size_t n = batch.Count(l);
    const float median = batch.Value(l, n / 2);
    const auto lo = static_cast<float>(static_cast<double>(median) - spread);
    const auto hi = static_cast<float>(static_cast<double>(median) + spread);
    size_t near = 0;
    for (size_t i = 0; i < n; ++i) near += batch.Value(l, i) >= lo && batch.Value(l, i) <= hi;
    if (2 * near < n) continue;
    holes.push_back(batch.Hole(l));
    fill.push_back(median);
  }
  batch.Clear();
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
  RawGrid raw{std::vector<uint16_t>(n, 0), std::vector<uint16_t>(n, 0)};
  NearestOfBlocks(depth, grid, raw);
  if (options.min_neighbours > 0) RemoveFlyingPixels(grid, options.min_neighbours);
  if (options.fill_radius > 0) {
    // A filled pixel stands for its block's first pixel.
    for (const size_t i : FillHoles(grid, options.fill_radius, 0.1)) raw.du[i] = raw.dv[i] = 0;
  }
  ComputePoints(grid, raw, options.floor_margin, options.max_height);
  return grid;
}

TESSERA_TARGET_CLONES("avx2", "default") void RemoveFlyingPixels(DepthGrid& g, int min_neighbours) {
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

TESSERA_TARGET_CLONES("avx2", "default")
std::vector<size_t> FillHoles(DepthGrid& g, int radius, double spread) {
  static const SortNetwork network;
  const Integral measured(g);
  std::vector<size_t> holes;
  std::vector<float> fill;
  // Windows of the default radius go through the network; wider ones through nth_element.
  const bool batched = (2 * radius + 1) * (2 * radius + 1) <= static_cast<int>(kSmall) + 1;
  MedianBatch batch;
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
      // The window's measured depths.
      size_t n = 0;
      for (int b = v0; b <= v1; ++b) {
        const float* row = &g.range[g.Index(0, b)];
        for (int a = u0; a <= u1; ++a) {  // without a branch: a missing depth is overwritten
          around[n] = row[a];
          n += row[a] > 0.0f ? 1 : 0;
        }
      }
      if (batched) {
        batch.Add(g.Index(u, v), around.data(), n);
        if (batch.Full()) FlushBatch(batch, network, spread, holes, fill);
        continue;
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
  FlushBatch(batch, network, spread, holes, fill);
  for (size_t k = 0; k < holes.size(); ++k) g.range[holes[k]] = fill[k];
  return holes;
}

}  // namespace tessera::detection
