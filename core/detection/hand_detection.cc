#include "core/detection/hand_detection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tessera::detection {
namespace {

struct Frame2d {  // horizontal axis across the line of sight to the person
  double c, s;
  explicit Frame2d(const Eigen::Vector3d& p) {
    const double bearing = std::atan2(p.y(), p.x());
    c = std::cos(bearing);
    s = std::sin(bearing);
  }
  double Lateral(double x, double y) const { return -s * x + c * y; }
};

// Shoulder width across the line of sight: the extent of the silhouette's points in a band
// around shoulder height.
double ShoulderWidth(const DepthGrid& g, const Silhouette& sil, const Eigen::Vector3d& top,
                     const Frame2d& f, double depth_below) {
  const double z0 = top.z() - depth_below - 0.05, z1 = top.z() - depth_below + 0.05;
  double lo = 1e9, hi = -1e9;
  for (const uint32_t i : sil.pixels) {
    if (g.z[i] < z0 || g.z[i] > z1) continue;
    const double l = f.Lateral(g.x[i], g.y[i]);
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
  return weight;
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
  const Frame2d frame(sil.centroid);
  const double shoulders = ShoulderWidth(g, sil, head.head_top, frame, o.shoulder_depth);
  result.width_ratio = head.head_width > 0.0 ? shoulders / head.head_width : 0.0;
  result.frontal = result.width_ratio >= o.frontal_width_ratio;
  if (!result.frontal) return result;
  const double head_lateral = frame.Lateral(head.head_top.x(), head.head_top.y());
  const double face_bottom = head.head_top.z() - head_height;
  auto is_face = [&](uint32_t i) {
    return g.z[i] >= face_bottom &&
           std::abs(frame.Lateral(g.x[i], g.y[i]) - head_lateral) <= 0.5 * head.head_width;
  };
  const bool colour = !rgb.empty();
  std::vector<int> classes(sil.pixels.size(), -1), face_classes;
  if (colour) {
    for (size_t k = 0; k < sil.pixels.size(); ++k) {
      const cv::Vec3b c = ColourAt(rgb, g, sil.pixels[k]);
      classes[k] = HsvClass(c[0], c[1], c[2], o);
      if (is_face(sil.pixels[k])) face_classes.push_back(classes[k]);
    }
  }
  const std::vector<double> skin = SkinWeights(face_classes, o);
  std::vector<double> m(sil.pixels.size(), -1.0);
  for (size_t k = 0; k < sil.pixels.size(); ++k) {
    const uint32_t i = sil.pixels[k];
    if (is_face(i)) continue;
    const double d = std::hypot(g.x[i] - sil.centroid.x(), g.y[i] - sil.centroid.y());
    const double s = skin.empty() || classes[k] < 0 ? 0.0 : skin[static_cast<size_t>(classes[k])];
    m[k] = o.alpha * d + o.beta * s;
  }
  for (int hand = 0; hand < 2; ++hand) {
    const auto best = std::max_element(m.begin(), m.end());
    if (best == m.end() || *best < o.min_confidence) break;
    const size_t k = static_cast<size_t>(best - m.begin());
    const uint32_t i = sil.pixels[k];
    DetectedHand h;
    h.world = g.Point(i);
    const auto width = static_cast<uint32_t>(g.width);
    h.pixel = {static_cast<double>(i % width) * g.step, static_cast<double>(i / width) * g.step};
    h.confidence = *best;
    // Facing the sensor, a person's left is the sensor's right: lower lateral coordinate.
    h.side =
        frame.Lateral(h.world.x(), h.world.y()) < frame.Lateral(sil.centroid.x(), sil.centroid.y())
            ? "left"
            : "right";
    result.hands.push_back(h);
    const double r2 = o.suppression_radius * o.suppression_radius;
    for (size_t j = 0; j < m.size(); ++j) {
      if ((g.Point(sil.pixels[j]) - h.world).squaredNorm() < r2) m[j] = -1.0;
    }
  }
  return result;
}

}  // namespace tessera::detection
