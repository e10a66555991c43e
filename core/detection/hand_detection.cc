#include "core/detection/hand_detection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace tessera::detection {
namespace {

// Shoulder width across the line of sight: the extent of the silhouette's points in a band
// around shoulder height.
double ShoulderWidth(const DepthGrid& g, const Silhouette& sil, const Eigen::Vector3d& top,
                     const AcrossSight& f, double depth_below) {
  const double z0 = top.z() - depth_below - 0.05, z1 = top.z() - depth_below + 0.05;
  double lo = 1e9, hi = -1e9;
  for (const uint32_t i : sil.pixels) {
    if (g.Z(i) < z0 || g.Z(i) > z1) continue;
    const double l = f.Lateral(g.X(i), g.Y(i));
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  return hi > lo ? hi - lo : 0.0;
}

cv::Vec3b ColourAt(const cv::Mat& rgb, const DepthGrid& g, uint32_t i) {
  const int u = static_cast<int>(i % static_cast<uint32_t>(g.width)) * g.step;
  const int v = static_cast<int>(i / static_cast<uint32_t>(g.width)) * g.step;  // NOLINT
  return rgb.at<cv::Vec3b>(std::min(v, rgb.rows - 1), std::min(u, rgb.cols - 1));
}

void AddCellColours(const cv::Mat& rgb, const DepthGrid& g, uint32_t i, const HandOptions& o,
                    std::vector<int>& classes) {
  const int u0 = static_cast<int>(i % static_cast<uint32_t>(g.width)) * g.step;
  const int v0 = static_cast<int>(i / static_cast<uint32_t>(g.width)) * g.step;
  for (int v = v0; v < std::min(v0 + g.step, rgb.rows); ++v) {
    for (int u = u0; u < std::min(u0 + g.step, rgb.cols); ++u) {
      const cv::Vec3b c = rgb.at<cv::Vec3b>(v, u);
      classes.push_back(HsvClass(c[0], c[1], c[2], o));
    }
  }
}

// A hand in the face's shadow (or the light's) falls into a class next to the face's: each class
// next to a skin class (one hue or saturation bin away, hue wrapping round) gets half its weight.
std::vector<double> Spread(const std::vector<double>& weight, const HandOptions& o) {
  std::vector<double> out = weight;
  for (int h = 0; h < o.hue_bins; ++h) {
    for (int s = 0; s < o.saturation_bins; ++s) {
      double best = 0.0;
      for (const auto& [dh, ds] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        const int nh = (h + dh + o.hue_bins) % o.hue_bins, ns = s + ds;
        if (ns < 0 || ns >= o.saturation_bins) continue;
        best = std::max(best, weight[static_cast<size_t>(nh * o.saturation_bins + ns)]);
      }
      double& w = out[static_cast<size_t>(h * o.saturation_bins + s)];
      w = std::max(w, 0.5 * best);
    }
  }
  return out;
}

// The face histogram's skin classes (fullest first until skin_share of the face's pixels) as a
// per-class weight S / max(S); empty when the face has no classified pixel.
std::vector<double> SkinWeights(const std::vector<int>& face_classes, const HandOptions& o) {
  const int classes = o.hue_bins * o.saturation_bins;
  std::vector<int> count(static_cast<size_t>(classes), 0);
  int total = 0;
  for (int c : face_classes) {
    if (c < 0) continue;
    ++count[static_cast<size_t>(c)];
    ++total;
  }
  if (total == 0) return {};
  std::vector<int> order(static_cast<size_t>(classes));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return count[static_cast<size_t>(a)] > count[static_cast<size_t>(b)];
  });
  const double max_count = count[static_cast<size_t>(order.front())];
  std::vector<double> weight(static_cast<size_t>(classes), 0.0);
  int taken = 0;
  for (int c : order) {
    if (taken >= o.skin_share * total) break;
    taken += count[static_cast<size_t>(c)];
    weight[static_cast<size_t>(c)] = count[static_cast<size_t>(c)] / max_count;
  }
  return Spread(weight, o);
}

// M_hand averaged over each pixel's 3 x 3 neighbours in the silhouette: the depth noise of a
// single outline pixel would otherwise make it the maximum of D.
std::vector<double> Smoothed(const DepthGrid& g, const Silhouette& sil,
                             const std::vector<double>& raw) {
  // The values on a grid of the silhouette's box with a border of one pixel, -1 where there is
  // none: neighbours are read without tests or lookups (docs/PERFORMANCE.md).
  const int step = g.step;
  const int u0 = sil.box.x0 / step - 1, v0 = sil.box.y0 / step - 1;
  const int w = (sil.box.x1 + step - 1) / step - u0 + 1;
  const int h = (sil.box.y1 + step - 1) / step - v0 + 1;
  std::vector<double> value(static_cast<size_t>(w) * static_cast<size_t>(h), -1.0);
  std::vector<size_t> at(sil.pixels.size());
  const auto width = static_cast<uint32_t>(g.width);
  for (size_t k = 0; k < sil.pixels.size(); ++k) {
    const int u = static_cast<int>(sil.pixels[k] % width) - u0;
    const int v = static_cast<int>(sil.pixels[k] / width) - v0;
    at[k] = static_cast<size_t>(v) * static_cast<size_t>(w) + static_cast<size_t>(u);
    value[at[k]] = raw[k];
  }
  std::vector<double> out(raw.size(), -1.0);
  const auto row = static_cast<size_t>(w);
  for (size_t k = 0; k < sil.pixels.size(); ++k) {
    if (raw[k] < 0.0) continue;
    double sum = 0.0;
    int n = 0;
    for (const size_t j : {at[k] - row - 1, at[k] - row, at[k] - row + 1, at[k] - 1, at[k],
                           at[k] + 1, at[k] + row - 1, at[k] + row, at[k] + row + 1}) {
      const bool some = value[j] >= 0.0;
      sum += some ? value[j] : 0.0;
      n += some ? 1 : 0;
    }
    out[k] = sum / n;
  }
  return out;
}

// Along a hanging or bare arm M_hand is nearly flat from the elbow to the fingers: of the points
// near the maximum that come close to it, the hand is the one farthest from the arm's shoulder
// (the arm's far end, hanging, raised or pointing; measured from the body's centroid instead, a
// hanging arm's elbow and hand lie equally far: docs/detection.md).
size_t Extremity(const DepthGrid& g, const Silhouette& sil, const std::vector<double>& m,
                 size_t best, double radius, const Eigen::Vector3d& shoulder) {
  const Eigen::Vector3d centre = g.Point(sil.pixels[best]);
  size_t out = best;
  double farthest = (centre - shoulder).squaredNorm();
  for (size_t k = 0; k < sil.pixels.size(); ++k) {
    if (m[k] < 0.9 * m[best]) continue;
    const Eigen::Vector3d p = g.Point(sil.pixels[k]);
    if ((p - centre).squaredNorm() > radius * radius) continue;
    if (const double d = (p - shoulder).squaredNorm(); d > farthest) {
      farthest = d;
      out = k;
    }
  }
  return out;
}

// The shoulder joint on the side of `p`: half the shoulder width from the body's axis across the
// line of sight, at the shoulders' height, as far along the line of sight as the centroid.
Eigen::Vector3d ShoulderOnSideOf(const Eigen::Vector3d& p, const Silhouette& sil,
                                 const AcrossSight& frame, double half_width, double height) {
  const double axis = frame.Lateral(sil.centroid.x(), sil.centroid.y());
  const double lateral = axis + (frame.Lateral(p.x(), p.y()) < axis ? -half_width : half_width);
  const double along = frame.c * sil.centroid.x() + frame.s * sil.centroid.y();
  return {along * frame.c - lateral * frame.s, along * frame.s + lateral * frame.c, height};
}

// The hand's position: the per-axis median of the silhouette points within `radius` of the
// maximum whose confidence is at least half of it. The maximum itself is the silhouette's
// outermost point, often a pixel of mixed depth at the hand's edge.
Eigen::Vector3d LocalMedian(const DepthGrid& g, const Silhouette& sil, const std::vector<double>& m,
                            size_t best, double radius) {
  const Eigen::Vector3d centre = g.Point(sil.pixels[best]);
  std::array<std::vector<double>, 3> axes;
  for (size_t k = 0; k < sil.pixels.size(); ++k) {
    if (m[k] < 0.5 * m[best]) continue;
    const Eigen::Vector3d p = g.Point(sil.pixels[k]);
    if ((p - centre).squaredNorm() > radius * radius) continue;
    for (int a = 0; a < 3; ++a) axes[static_cast<size_t>(a)].push_back(p[a]);
  }
  Eigen::Vector3d out;
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& v = axes[static_cast<size_t>(a)];
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    out[a] = v[v.size() / 2];
  }
  return out;
}

}  // namespace

int HsvClass(uint8_t r, uint8_t g, uint8_t b, const HandOptions& o) {
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx < o.min_value * 255.0) return -1;
  const int chroma = mx - mn;
  double h = 0.0;
  if (chroma > 0) {
    if (mx == r) {
      h = 60.0 * (g - b) / chroma;
      if (h < 0.0) h += 360.0;
    } else if (mx == g) {
      h = 60.0 * (b - r) / chroma + 120.0;
    } else {
      h = 60.0 * (r - g) / chroma + 240.0;
    }
  }
  const double s = static_cast<double>(chroma) / mx;
  const int hb = std::min(o.hue_bins - 1, static_cast<int>(h / 360.0 * o.hue_bins));
  const int sb = std::min(o.saturation_bins - 1, static_cast<int>(s * o.saturation_bins));
  return hb * o.saturation_bins + sb;
}

HandResult DetectHands(const DepthGrid& g, const HeadCandidate& head, const Silhouette& sil,
                       const cv::Mat& rgb, const HandOptions& o, double head_height) {
  HandResult result;
  if (sil.Empty()) return result;
  const AcrossSight frame(sil.centroid);
  const Eigen::Vector2d axis_xy = sil.centroid.head<2>();
  const double shoulders = ShoulderWidth(g, sil, head.head_top, frame, o.shoulder_depth);
  result.width_ratio = head.head_width > 0.0 ? shoulders / head.head_width : 0.0;
  result.frontal = result.width_ratio >= o.frontal_width_ratio;
  if (!result.frontal) return result;
  const double head_lateral = frame.Lateral(head.head_top.x(), head.head_top.y());
  const double face_bottom = head.head_top.z() - head_height;
  // The head with its hair, the chin and the neck are no hand: down to 1.5 theta_h below the top,
  // a head's width to either side of the head's centre (docs/detection.md).
  const double neck_bottom = head.head_top.z() - 1.5 * head_height;
  auto is_head = [&](uint32_t i) {
    return g.Z(i) >= neck_bottom &&
           std::abs(frame.Lateral(g.X(i), g.Y(i)) - head_lateral) <= head.head_width;
  };
  // The face proper: below the hairline, the middle half of the head's width.
  const double face_top = head.head_top.z() - o.hairline_depth;
  auto is_face = [&](uint32_t i) {
    return g.Z(i) >= face_bottom && g.Z(i) <= face_top &&
           std::abs(frame.Lateral(g.X(i), g.Y(i)) - head_lateral) <= 0.25 * head.head_width;
  };
  const bool colour = !rgb.empty();
  std::vector<int> classes(sil.pixels.size(), -1), face_classes;
  if (colour) {
    for (size_t k = 0; k < sil.pixels.size(); ++k) {
      const cv::Vec3b c = ColourAt(rgb, g, sil.pixels[k]);
      classes[k] = HsvClass(c[0], c[1], c[2], o);
      // The face is small at a distance: all image pixels of its grid cells go into the histogram.
      if (is_face(sil.pixels[k])) AddCellColours(rgb, g, sil.pixels[k], o, face_classes);
    }
  }
  const std::vector<double> skin = SkinWeights(face_classes, o);
  std::vector<double> raw(sil.pixels.size(), -1.0);
  for (size_t k = 0; k < sil.pixels.size(); ++k) {
    const uint32_t i = sil.pixels[k];
    if (is_head(i) || g.Z(i) < o.min_height) continue;
    const double dx = g.X(i) - axis_xy.x(), dy = g.Y(i) - axis_xy.y();
    const double d = std::sqrt(dx * dx + dy * dy);  // hypot's care for overflow costs here
    const double s = skin.empty() || classes[k] < 0 ? 0.0 : skin[static_cast<size_t>(classes[k])];
    raw[k] = o.alpha * d + o.beta * s;
  }
  std::vector<double> m = Smoothed(g, sil, raw);
  for (int hand = 0; hand < 2; ++hand) {
    const auto best = std::max_element(m.begin(), m.end());
    if (best == m.end() || *best < (hand == 0 ? o.min_confidence : o.second_min_confidence)) break;
    const auto top = static_cast<size_t>(best - m.begin());
    const Eigen::Vector3d shoulder =
        ShoulderOnSideOf(g.Point(sil.pixels[top]), sil, frame, 0.5 * shoulders,
                         head.head_top.z() - o.shoulder_depth);
    const size_t k = Extremity(g, sil, m, top, o.hand_search, shoulder);
    const uint32_t i = sil.pixels[k];
    DetectedHand h;
    h.world = LocalMedian(g, sil, m, k, o.hand_radius);
    const auto width = static_cast<uint32_t>(g.width);
    h.pixel = {static_cast<double>(i % width) * g.step, static_cast<double>(i / width) * g.step};
    h.confidence = m[k];
    // Facing the sensor, a person's left is the sensor's right: lower lateral coordinate.
    h.side =
        frame.Lateral(h.world.x(), h.world.y()) < frame.Lateral(sil.centroid.x(), sil.centroid.y())
            ? "left"
            : "right";
    result.hands.push_back(h);
    // The neighbourhood of the first maximum: within the suppression radius, and on its side of
    // the body's axis within an arm's length (else the second maximum is the first arm's elbow).
    const double r2 = o.suppression_radius * o.suppression_radius;
    const double arm2 = o.arm_length * o.arm_length;
    const double axis = frame.Lateral(sil.centroid.x(), sil.centroid.y());
    const bool left_of_axis = frame.Lateral(h.world.x(), h.world.y()) < axis;
    for (size_t j = 0; j < m.size(); ++j) {
      const uint32_t pj = sil.pixels[j];
      const double d2 = (g.Point(pj) - h.world).squaredNorm();
      const bool same_side = (frame.Lateral(g.X(pj), g.Y(pj)) < axis) == left_of_axis;
      if (d2 < r2 || (same_side && d2 < arm2)) m[j] = -1.0;
    }
  }
  return result;
}

}  // namespace tessera::detection
