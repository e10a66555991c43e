#include "core/render/frame_views.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tessera {
namespace {

const cv::Scalar kBoxColour(255, 230, 0);  // R, G, B: yellow reads on both RGB and colour maps

void DrawLabel(cv::Mat& image, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline);
  const cv::Point origin(std::clamp(at.x, 0, std::max(0, image.cols - size.width)),
                         std::clamp(at.y, size.height + 2, std::max(size.height + 2, image.rows)));
  cv::rectangle(image, origin + cv::Point(-1, baseline),
                origin + cv::Point(size.width, -size.height - 2), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
}

void DrawBoxes(cv::Mat& image, const std::vector<ViewAnnotation>& annotations) {
  for (const auto& a : annotations) {
    const cv::Scalar colour = a.colour.value_or(kBoxColour);
    for (const cv::Point& hand : a.hands) cv::circle(image, hand, 7, colour, 2, cv::LINE_AA);
    if (!a.box || a.box->IsEmpty()) continue;
    // Half-open bounds: the last pixel inside is x1 - 1.
    cv::rectangle(image, cv::Point(a.box->x0, a.box->y0), cv::Point(a.box->x1 - 1, a.box->y1 - 1),
                  colour, 2);
    DrawLabel(image, a.label, cv::Point(a.box->x0, a.box->y0 - 3), colour);
  }
}

}  // namespace

cv::Vec3b HeightColour(float z, double max_height_m) {
  const double t = std::clamp(static_cast<double>(z) / max_height_m, 0.0, 1.0);
  return {static_cast<uint8_t>(60 + 195 * t), static_cast<uint8_t>(200 - 120 * t),
          static_cast<uint8_t>(255 - 200 * t)};
}

cv::Scalar TrackColour(const std::string& key) {
  // Bright and apart from each other on RGB images and on the depth colour map alike.
  static const cv::Scalar kPalette[] = {{255, 230, 0},   {0, 220, 255}, {255, 80, 200},
                                        {120, 255, 80},  {255, 140, 0}, {170, 120, 255},
                                        {255, 255, 255}, {0, 255, 170}};
  uint32_t hash = 2166136261u;  // FNV-1a: stable across runs, unlike std::hash
  for (const char c : key) hash = (hash ^ static_cast<uint8_t>(c)) * 16777619u;
  return kPalette[hash % std::size(kPalette)];
}

cv::Mat RgbView(const cv::Mat& rgb, const std::vector<ViewAnnotation>& annotations) {
  cv::Mat view = rgb.clone();
  DrawBoxes(view, annotations);
  return view;
}

cv::Mat DepthView(const cv::Mat& depth, const std::vector<ViewAnnotation>& annotations,
                  double near_m, double far_m) {
  cv::Mat scaled(depth.size(), CV_8UC1);
  cv::Mat missing(depth.size(), CV_8UC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      const bool valid = std::isfinite(z) && z > 0.0f;
      missing.at<uint8_t>(v, u) = valid ? 0 : 255;
      const double t =
          valid ? std::clamp((static_cast<double>(z) - near_m) / (far_m - near_m), 0.0, 1.0) : 0.0;
      scaled.at<uint8_t>(v, u) = static_cast<uint8_t>(std::lround(255.0 * t));
    }
  }
  cv::Mat bgr;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
  cv::Mat view;
  cv::cvtColor(bgr, view, cv::COLOR_BGR2RGB);
  view.setTo(cv::Scalar(0, 0, 0), missing);
  DrawBoxes(view, annotations);
  return view;
}

BirdsEyeOptions FitBirdsEye(const PointCloud& world_cloud) {
  std::vector<float> forward, side;
  for (size_t i = 0; i < world_cloud.size(); ++i) {
    const float x = world_cloud.xyz[3 * i], y = world_cloud.xyz[3 * i + 1];
    if (!std::isfinite(x) || x <= 0.0f) continue;
    forward.push_back(x);
    side.push_back(std::abs(y));
  }
  BirdsEyeOptions o;
  if (forward.empty()) return o;
  const auto percentile = [](std::vector<float>& v) {
    const auto at =
        v.begin() + static_cast<std::ptrdiff_t>(0.98 * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), at, v.end());
    return static_cast<double>(*at);
  };
  o.forward_m = std::clamp(std::ceil(percentile(forward) + 0.5), 2.0, 12.0);
  o.side_m = std::clamp(std::ceil(percentile(side) + 0.5), 1.0, 6.0);
  o.pixels_per_m = 640.0 / std::max(o.forward_m, 2.0 * o.side_m);
  return o;
}

cv::Mat BirdsEyeView(const PointCloud& world_cloud, const std::vector<ViewAnnotation>& annotations,
                     const BirdsEyeOptions& o) {
  const int width = static_cast<int>(std::lround(2.0 * o.side_m * o.pixels_per_m));
  const int height = static_cast<int>(std::lround(o.forward_m * o.pixels_per_m));
  cv::Mat view(height, width, CV_8UC3, cv::Scalar(24, 24, 28));
  const auto to_pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((o.side_m - y) * o.pixels_per_m)),
                     static_cast<int>(std::lround((o.forward_m - x) * o.pixels_per_m)));
  };
  for (int m = 1; m < static_cast<int>(o.forward_m); ++m) {
    cv::line(view, to_pixel(m, o.side_m), to_pixel(m, -o.side_m), cv::Scalar(55, 55, 60), 1);
  }
  for (int m = -static_cast<int>(o.side_m); m <= static_cast<int>(o.side_m); ++m) {
    cv::line(view, to_pixel(0, m), to_pixel(o.forward_m, m), cv::Scalar(55, 55, 60), 1);
  }
  const auto& xyz = world_cloud.xyz;
  for (size_t i = 0; i < world_cloud.size(); ++i) {
    const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    if (!std::isfinite(x) || static_cast<double>(z) > o.max_height_m) continue;
    const cv::Point p = to_pixel(static_cast<double>(x), static_cast<double>(y));
    if (p.x < 0 || p.y < 0 || p.x >= width || p.y >= height) continue;
    cv::Vec3b c = world_cloud.HasColour()
                      ? cv::Vec3b(world_cloud.rgb[3 * i], world_cloud.rgb[3 * i + 1],
                                  world_cloud.rgb[3 * i + 2])
                      : HeightColour(z, o.max_height_m);
    if (static_cast<double>(z) < o.floor_band_m) c = c / 3;  // the floor is context, not content
    view.at<cv::Vec3b>(p) = c;
  }
  const cv::Point sensor = to_pixel(0, 0);
  cv::circle(view, sensor, 5, cv::Scalar(255, 255, 255), cv::FILLED);
  for (const auto& a : annotations) {
    if (!a.centroid_world) continue;
    const cv::Point p = to_pixel(a.centroid_world->x(), a.centroid_world->y());
    cv::circle(view, p, static_cast<int>(0.3 * o.pixels_per_m), kBoxColour, 2);
    DrawLabel(view, a.label, p + cv::Point(8, -8), kBoxColour);
  }
  return view;
}

}  // namespace tessera
