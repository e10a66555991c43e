#include "core/geometry/person_sample.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "core/geometry/person_crop.h"

namespace tessera {
namespace {

struct Candidate {
  int u = 0, v = 0;
  float depth = 0;
  Eigen::Vector3d world;
};

cv::Rect ImageRect(const cv::Mat& image) { return {0, 0, image.cols, image.rows}; }

cv::Rect ToRect(const PixelBox& box) { return {box.x0, box.y0, box.Width(), box.Height()}; }

// Which pixels could be the person's, and the test each must pass.
bool UsesMask(const cv::Mat& mask, const PersonRegion& region) {
  return !region.silhouette.empty() || (region.mask_value && !mask.empty());
}

std::vector<Candidate> Candidates(const cv::Mat& depth, const cv::Mat& mask,
                                  const PersonRegion& region, const Intrinsics& intrinsics,
                                  const CameraToWorld& camera_to_world,
                                  const CutOutParams& params) {
  std::vector<Candidate> candidates;
  const bool by_mask = UsesMask(mask, region);
  if (!by_mask && !(region.box && region.centroid_world)) return candidates;
  // A detection's box bounds the person (the generator's is the bounding box of the mask
  // pixels), so it narrows the search with a mask too.
  const cv::Rect area = region.box ? ToRect(*region.box) & ImageRect(depth) : ImageRect(depth);
  const Eigen::Matrix3d r = camera_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = camera_to_world.topRightCorner<3, 1>();
  const bool by_silhouette = !region.silhouette.empty();
  if (by_silhouette &&
      (region.silhouette.size() != depth.size() || region.silhouette.type() != CV_8UC1))
    throw std::invalid_argument("CutOutPerson: the silhouette is not a CV_8UC1 image of the frame");
  const uint16_t value = by_mask && !by_silhouette ? static_cast<uint16_t>(*region.mask_value) : 0;
  const double r2 = params.region_radius_m * params.region_radius_m;
  const double top = region.head_top_world ? region.head_top_world->z() + params.head_margin_m
                                           : std::numeric_limits<double>::infinity();
  for (int v = area.y; v < area.y + area.height; ++v) {
    const float* z_row = depth.ptr<float>(v);
    const uint16_t* m_row = by_mask && !by_silhouette ? mask.ptr<uint16_t>(v) : nullptr;
    const uint8_t* s_row = by_silhouette ? region.silhouette.ptr<uint8_t>(v) : nullptr;
    for (int u = area.x; u < area.x + area.width; ++u) {
      const float z = z_row[u];
      if (!(z > 0.0f) || (m_row != nullptr && m_row[u] != value)) continue;
      if (s_row != nullptr && s_row[u] == 0) continue;
      const double zd = static_cast<double>(z);
      const Eigen::Vector3d camera((u - intrinsics.cx) * zd / intrinsics.fx,
                                   (v - intrinsics.cy) * zd / intrinsics.fy, zd);
      const Eigen::Vector3d world = r * camera + t;
      if (world.z() < params.floor_margin_m) continue;
      if (!by_mask) {
        const Eigen::Vector2d d = world.head<2>() - region.centroid_world->head<2>();
        if (d.squaredNorm() > r2 || world.z() > top) continue;
      }
      candidates.push_back({u, v, z, world});
    }
  }
  return candidates;
}

// Drops the candidates whose depth lies beyond the sensor's noise of the median depth of the
// candidates in the 5 x 5 window around them (CutOutParams::drop_mixed_pixels). Mixed pixels come
// in runs along the silhouette's edge with similar depths, so they vouch for each other in a
// neighbour count; the window's median is the body's.
std::vector<Candidate> WithoutMixedPixels(std::vector<Candidate> candidates, bool drop) {
  if (!drop || candidates.empty()) return candidates;
  int u0 = candidates[0].u, v0 = candidates[0].v, u1 = u0, v1 = v0;
  for (const Candidate& c : candidates) {
    u0 = std::min(u0, c.u), v0 = std::min(v0, c.v), u1 = std::max(u1, c.u), v1 = std::max(v1, c.v);
  }
  constexpr int kRadius = 2;
  // A border of NaN: every candidate has its whole window to look at.
  cv::Mat depth(v1 - v0 + 1 + 2 * kRadius, u1 - u0 + 1 + 2 * kRadius, CV_32FC1,
                cv::Scalar(static_cast<double>(std::nanf(""))));
  for (const Candidate& c : candidates)
    depth.at<float>(c.v - v0 + kRadius, c.u - u0 + kRadius) = c.depth;
  std::vector<Candidate> kept;
  kept.reserve(candidates.size());
  std::vector<float> window;
  for (const Candidate& c : candidates) {
    window.clear();
    for (int dv = -kRadius; dv <= kRadius; ++dv) {
      const float* row = depth.ptr<float>(c.v - v0 + kRadius + dv);
      for (int du = -kRadius; du <= kRadius; ++du) {
        const float z = row[c.u - u0 + kRadius + du];
        if (z > 0.0f) window.push_back(z);
      }
    }
    const auto middle = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
    std::nth_element(window.begin(), middle, window.end());
    if (std::abs(c.depth - *middle) <= 0.03f + 0.01f * c.depth * c.depth) kept.push_back(c);
  }
  return kept;
}

PixelBox BoundingBox(const std::vector<Candidate>& kept) {
  if (kept.empty()) return {};
  PixelBox box{kept[0].u, kept[0].v, kept[0].u + 1, kept[0].v + 1};
  for (const Candidate& c : kept) {
    box.x0 = std::min(box.x0, c.u);
    box.y0 = std::min(box.y0, c.v);
    box.x1 = std::max(box.x1, c.u + 1);
    box.y1 = std::max(box.y1, c.v + 1);
  }
  return box;
}

}  // namespace

PersonCutOut CutOutPerson(const cv::Mat& depth, const cv::Mat& rgb, const cv::Mat& mask,
                          const PersonRegion& region, const Intrinsics& intrinsics,
                          const CameraToWorld& camera_to_world, const CutOutParams& params) {
  PersonCutOut out;
  out.from_mask = UsesMask(mask, region);
  out.pixels = cv::Mat::zeros(depth.size(), CV_8UC1);
  std::vector<Candidate> candidates =
      WithoutMixedPixels(Candidates(depth, mask, region, intrinsics, camera_to_world, params),
                         params.drop_mixed_pixels);

  PointCloud world;
  world.xyz.reserve(3 * candidates.size());
  for (const Candidate& c : candidates) {
    world.xyz.insert(world.xyz.end(),
                     {static_cast<float>(c.world.x()), static_cast<float>(c.world.y()),
                      static_cast<float>(c.world.z())});
  }
  const Eigen::Vector2d axis = MedianXY(world);
  out.axis = axis;
  const double keep2 = params.keep_radius_m * params.keep_radius_m;
  std::vector<Candidate> kept;
  kept.reserve(candidates.size());
  for (const Candidate& c : candidates) {
    if ((c.world.head<2>() - axis).squaredNorm() <= keep2) kept.push_back(c);
  }

  PointCloud kept_world;
  kept_world.xyz.reserve(3 * kept.size());
  if (!rgb.empty()) kept_world.rgb.reserve(3 * kept.size());
  for (const Candidate& c : kept) {
    kept_world.xyz.insert(kept_world.xyz.end(),
                          {static_cast<float>(c.world.x()), static_cast<float>(c.world.y()),
                           static_cast<float>(c.world.z())});
    if (!rgb.empty()) {
      const cv::Vec3b& colour = rgb.at<cv::Vec3b>(c.v, c.u);
      kept_world.rgb.insert(kept_world.rgb.end(), {colour[0], colour[1], colour[2]});
    }
    out.pixels.at<uint8_t>(c.v, c.u) = 255;
  }
  kept_world.width = static_cast<int>(kept_world.size());
  kept_world.height = 1;
  out.crop = ToCropFrame(kept_world);
  out.box = region.box ? *region.box : BoundingBox(kept);
  return out;
}

HogCrops MakeHogCrops(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& pixels,
                      const PixelBox& box, int width, int height) {
  HogCrops crops;
  crops.rgb = cv::Mat::zeros(height, width, CV_8UC3);
  crops.depth = cv::Mat::zeros(height, width, CV_16UC1);
  crops.mask = cv::Mat::zeros(height, width, CV_8UC1);
  if (box.IsEmpty()) return crops;
  const int window_h = std::max(2, (box.Height() * 4 + 2) / 3);
  const int window_w = std::max(1, window_h * width / height);
  const int cx2 = box.x0 + box.x1;  // twice the centre, to stay in integers
  const int cy2 = box.y0 + box.y1;
  const cv::Rect window((cx2 - window_w) / 2, (cy2 - window_h) / 2, window_w, window_h);
  const cv::Rect inside = window & ImageRect(depth);
  if (inside.empty()) return crops;
  const cv::Rect target(inside.x - window.x, inside.y - window.y, inside.width, inside.height);

  cv::Mat depth_mm(window.size(), CV_16UC1, cv::Scalar(0));
  cv::Mat depth_inside = depth_mm(target);
  for (int v = 0; v < inside.height; ++v) {
    const float* z = depth.ptr<float>(inside.y + v) + inside.x;
    uint16_t* out = depth_inside.ptr<uint16_t>(v);
    for (int u = 0; u < inside.width; ++u) {
      out[u] = z[u] > 0.0f ? static_cast<uint16_t>(std::min(65535.0f, std::round(z[u] * 1000.0f)))
                           : uint16_t{0};
    }
  }
  cv::Mat mask(window.size(), CV_8UC1, cv::Scalar(0));
  pixels(inside).copyTo(mask(target));
  // Depth and mask are resampled by nearest neighbour: averaging across a silhouette edge would
  // invent depths between the person and the wall.
  cv::resize(depth_mm, crops.depth, crops.depth.size(), 0, 0, cv::INTER_NEAREST);
  cv::resize(mask, crops.mask, crops.mask.size(), 0, 0, cv::INTER_NEAREST);
  if (!rgb.empty()) {
    cv::Mat colour(window.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    rgb(inside).copyTo(colour(target));
    cv::resize(colour, crops.rgb, crops.rgb.size(), 0, 0, cv::INTER_AREA);
  }
  return crops;
}

cv::Rect HeadRectangle(const PersonRegion& region, const Intrinsics& intrinsics,
                       const CameraToWorld& camera_to_world) {
  const cv::Rect image(0, 0, intrinsics.width, intrinsics.height);
  if (region.head_top_world) {
    const Eigen::Matrix4d world_to_camera = camera_to_world.inverse();
    const auto project = [&](const Eigen::Vector3d& world) {
      const Eigen::Vector3d c =
          world_to_camera.topLeftCorner<3, 3>() * world + world_to_camera.topRightCorner<3, 1>();
      return Eigen::Vector3d(intrinsics.fx * c.x() / c.z() + intrinsics.cx,
                             intrinsics.fy * c.y() / c.z() + intrinsics.cy, c.z());
    };
    const Eigen::Vector3d top = project(*region.head_top_world);
    const Eigen::Vector3d chin = project(*region.head_top_world - Eigen::Vector3d(0, 0, 0.3));
    if (top.z() > 0.0 && chin.z() > 0.0) {
      const double half = 0.15 * intrinsics.fx / top.z();
      const int x0 = static_cast<int>(std::floor(top.x() - half));
      const int x1 = static_cast<int>(std::ceil(top.x() + half));
      const int y0 = static_cast<int>(std::floor(std::min(top.y(), chin.y())));
      const int y1 = static_cast<int>(std::ceil(std::max(top.y(), chin.y())));
      return cv::Rect(x0, y0, x1 - x0, y1 - y0) & image;
    }
  }
  if (region.box && !region.box->IsEmpty()) {
    const PixelBox& b = *region.box;
    return cv::Rect(b.x0, b.y0, b.Width(), std::max(1, b.Height() / 5)) & image;
  }
  return {};
}

void BlurRectangle(cv::Mat& rgb, const cv::Rect& rect) {
  const cv::Rect inside = rect & ImageRect(rgb);
  if (inside.empty() || rgb.empty()) return;
  cv::Mat roi = rgb(inside);
  const double sigma = std::max(2.0, std::max(inside.width, inside.height) / 6.0);
  cv::GaussianBlur(roi, roi, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
}

}  // namespace tessera
