#include "core/detection/head_candidates.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace tessera::detection {
namespace {

struct Rect {
  int u0, v0, u1, v1;  // inclusive
  int64_t Area() const {
    return u1 < u0 || v1 < v0 ? 0 : int64_t{u1 - u0 + 1} * int64_t{v1 - v0 + 1};
  }
};

class HeadModel {
 public:
  HeadModel(const DepthGrid& grid, const DepthSlices& slices, const CandidateOptions& options)
      : grid_(grid), slices_(slices), o_(options) {}

  // The topmost pixel of every column in every slice: top_[s * width + u], -1 = none.
  void FindTops() {
    const int w = grid_.width;
    top_.assign(static_cast<size_t>(slices_.count) * static_cast<size_t>(w), -1);
    for (int v = grid_.height - 1; v >= 0; --v) {
      const uint8_t* row = &slices_.label[grid_.Index(0, v)];
      for (int u = 0; u < w; ++u) {
        if (row[u] != 0)
          top_[static_cast<size_t>(row[u] - 1) * static_cast<size_t>(w) + static_cast<size_t>(u)] =
              v;
      }
    }
  }

  void Search(std::vector<HeadCandidate>& out, CandidateCounts& counts,
              std::vector<HeadHypothesis>* trace) const {
    for (int s = 0; s < slices_.count; ++s) {
      for (int u = 0; u < grid_.width; ++u) {
        if (!IsMaximum(s, u)) continue;
        ++counts.maxima;
        HeadHypothesis h;
        h.rejection = Validate(s, u, h.candidate);
        switch (h.rejection) {
          case Rejection::kNone:
            ++counts.kept;
            out.push_back(h.candidate);
            break;
          case Rejection::kNoMiddle:
            ++counts.no_middle;
            break;
          case Rejection::kWidth:
            ++counts.bad_width;
            break;
          default:
            ++counts.regions;
        }
        if (trace != nullptr) trace->push_back(h);
      }
    }
  }

 private:
  int Top(int s, int u) const {
    return top_[static_cast<size_t>(s) * static_cast<size_t>(grid_.width) + static_cast<size_t>(u)];
  }
  double TopZ(int s, int u) const { return grid_.Z(grid_.Index(u, Top(s, u))); }
  bool InSlice(int s, int u, int v) const {
    return grid_.Inside(u, v) && slices_.label[grid_.Index(u, v)] == s + 1;
  }

  // Higher than the columns within maximum_half_width on the left, at least as high as those on
  // the right (a plateau yields its leftmost column once).
  bool IsMaximum(int s, int u) const {
    if (Top(s, u) < 0) return false;
    const double z = TopZ(s, u);
    const double x = grid_.X(grid_.Index(u, Top(s, u)));
    const double depth = grid_.Range(grid_.Index(u, Top(s, u)));
    const int r = std::max(
        1, static_cast<int>(std::lround(o_.maximum_half_width * grid_.PixelsPerMetreU(depth))));
    for (int k = std::max(0, u - r); k <= std::min(grid_.width - 1, u + r); ++k) {
      if (k == u || Top(s, k) < 0) continue;
      if (std::abs(grid_.X(grid_.Index(k, Top(s, k))) - x) > o_.maximum_depth_window) continue;
      const double zk = TopZ(s, k);
      if (k < u ? zk >= z : zk > z) return false;
    }
    return true;
  }

  // A pixel of the slice at or next to (u, v): the middle point may fall into a depth hole.
  std::optional<Eigen::Vector2i> SlicePixelNear(int s, const Eigen::Vector2d& p) const {
    const int u = static_cast<int>(std::lround(p.x()));
    const int v = static_cast<int>(std::lround(p.y()));
    if (InSlice(s, u, v)) return Eigen::Vector2i(u, v);
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du)
        if (InSlice(s, u + du, v + dv)) return Eigen::Vector2i(u + du, v + dv);
    return std::nullopt;
  }

  // Walks along the row from u in direction `dir` while the slice continues (gaps of up to
  // border_gap pixels bridged, no step in depth); returns the last pixel of the head's row.
  int Border(int s, int u, int v, int dir, int limit_px, int max_gap) const {
    int last = u;
    int gap = 0;
    for (int k = u + dir; k >= 0 && k < grid_.width && std::abs(k - u) <= limit_px; k += dir) {
      if (!InSlice(s, k, v)) {
        if (++gap > max_gap) break;
        continue;
      }
      if (std::abs(grid_.Range(grid_.Index(k, v)) - grid_.Range(grid_.Index(last, v))) >
          o_.border_depth_step)
        break;
      last = k;
      gap = 0;
    }
    return last;
  }

  double Fill(int s, const Rect& r, bool count_front, bool outside_counts) const {
    int64_t filled = 0, area = 0;
    for (int v = r.v0; v <= r.v1; ++v) {
      for (int u = r.u0; u <= r.u1; ++u) {
        if (!grid_.Inside(u, v)) {
          if (outside_counts) ++area;
          continue;
        }
        ++area;
        const uint8_t l = slices_.label[grid_.Index(u, v)];
        if (l == s + 1 || (count_front && l != 0 && l < s + 1)) ++filled;
      }
    }
    return area > 0 ? static_cast<double>(filled) / static_cast<double>(area) : 0.0;
  }

  Rejection Validate(int s, int u, HeadCandidate& c) const {
    c.slice = s;
    c.top_u = u;
    c.top_v = Top(s, u);
    const size_t ti = grid_.Index(u, c.top_v);
    c.head_top = grid_.Point(ti);
    c.depth = grid_.Range(ti);
    const auto middle_px = grid_.Project(c.head_top - Eigen::Vector3d(0, 0, o_.head_height / 2));
    const auto middle = middle_px ? SlicePixelNear(s, *middle_px) : std::nullopt;
    if (!middle) return Rejection::kNoMiddle;
    c.middle_v = middle->y();
    const double ppm_u = grid_.PixelsPerMetreU(c.depth);
    const int limit = static_cast<int>(std::ceil(o_.head_width_max * ppm_u)) + 1;
    const int gap = std::max(1, static_cast<int>(o_.border_gap * ppm_u));
    c.left_u = Border(s, middle->x(), c.middle_v, -1, limit, gap);
    c.right_u = Border(s, middle->x(), c.middle_v, +1, limit, gap);
    c.head_width = (grid_.Point(grid_.Index(c.left_u, c.middle_v)) -
                    grid_.Point(grid_.Index(c.right_u, c.middle_v)))
                       .norm();
    if (!(c.head_width > o_.head_width_min && c.head_width < o_.head_width_max))
      return Rejection::kWidth;
    return TestRegions(c);
  }

  Rejection TestRegions(HeadCandidate& c) const {
    const double ppm_v = grid_.PixelsPerMetreV(c.depth);
    const int w = c.right_u - c.left_u + 1;
    const int head_rows = std::max(2, static_cast<int>(std::lround(o_.head_height * ppm_v)));
    const int half_rows = std::max(1, head_rows / 2);
    const int side_rows = std::max(1, static_cast<int>(std::lround(o_.side_height * head_rows)));
    const Rect above{c.left_u, c.top_v - half_rows, c.right_u, c.top_v - 1};
    const Rect left{c.left_u - w, c.top_v, c.left_u - 1, c.top_v + side_rows};
    const Rect right{c.right_u + 1, c.top_v, c.right_u + w, c.top_v + side_rows};
    int floor_v = grid_.height - 1;
    const Eigen::Vector3d foot(c.head_top.x(), c.head_top.y(), 0.0);
    if (const auto f = grid_.Project(foot)) floor_v = static_cast<int>(std::floor(f->y()));
    const Rect below{c.left_u, c.top_v + head_rows, c.right_u, floor_v};
    const int s = c.slice;
    c.fill_above = Fill(s, above, false, true);
    c.fill_left = Fill(s, left, false, true);
    c.fill_right = Fill(s, right, false, true);
    c.fill_below = Fill(s, below, true, false);
    if (c.fill_above > o_.above_max_fill) return Rejection::kAbove;
    const double lower = std::min(c.fill_left, c.fill_right);
    const double higher = std::max(c.fill_left, c.fill_right);
    const bool sides_empty = higher <= o_.side_max_fill;
    const bool one_arm_raised =
        lower <= 0.5 * o_.side_max_fill && higher <= o_.side_max_fill_raised;
    if (!sides_empty && !one_arm_raised) return Rejection::kSide;
    if (c.fill_below < o_.below_min_fill) return Rejection::kBelow;
    return Rejection::kNone;
  }

  const DepthGrid& grid_;
  const DepthSlices& slices_;
  const CandidateOptions& o_;
  std::vector<int> top_;
};

}  // namespace

std::vector<HeadCandidate> FindHeadCandidates(const DepthGrid& grid, const DepthSlices& slices,
                                              const CandidateOptions& options,
                                              CandidateCounts* counts,
                                              std::vector<HeadHypothesis>* trace) {
  CandidateCounts local;
  HeadModel model(grid, slices, options);
  model.FindTops();
  std::vector<HeadCandidate> out;
  model.Search(out, counts != nullptr ? *counts : local, trace);
  return out;
}

}  // namespace tessera::detection
