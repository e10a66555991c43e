#include "core/render/cloud_scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/render/frame_views.h"

namespace tessera {
namespace {

constexpr float kDegree = 3.14159265358979f / 180.0f;
constexpr float kNear = 0.05f, kFar = 200.0f;
const cv::Scalar kGrey(150, 150, 150);

float Median(std::vector<float> values) {
  if (values.empty()) return 0.0f;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

bool IsFinite(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

void Put(std::vector<uint8_t>& rgb, size_t i, const cv::Scalar& c) {
  rgb[3 * i] = static_cast<uint8_t>(c[0]);
  rgb[3 * i + 1] = static_cast<uint8_t>(c[1]);
  rgb[3 * i + 2] = static_cast<uint8_t>(c[2]);
}

}  // namespace

Eigen::Vector3f OrbitCamera::Eye() const {
  const float yaw = yaw_deg * kDegree, pitch = pitch_deg * kDegree;
  const Eigen::Vector3f direction(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                                  std::sin(pitch));
  return target + distance_m * direction;
}

Eigen::Matrix4f OrbitCamera::View() const {
  const Eigen::Vector3f eye = Eye();
  const Eigen::Vector3f forward = (target - eye).normalized();
  // Pitch stays within ±89°, so forward is never parallel to z and the side vector is defined.
  const Eigen::Vector3f side = forward.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f up = side.cross(forward);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = side.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view(0, 3) = -side.dot(eye);
  view(1, 3) = -up.dot(eye);
  view(2, 3) = forward.dot(eye);
  return view;
}

Eigen::Matrix4f OrbitCamera::Projection(float aspect) const {
  const float f = 1.0f / std::tan(0.5f * fov_deg * kDegree);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = f / std::max(aspect, 1e-3f);
  p(1, 1) = f;
  p(2, 2) = (kFar + kNear) / (kNear - kFar);
  p(2, 3) = 2.0f * kFar * kNear / (kNear - kFar);
  p(3, 2) = -1.0f;
  return p;
}

void OrbitCamera::Orbit(float dx_px, float dy_px) {
  constexpr float kDegreesPerPixel = 0.4f;
  yaw_deg = std::fmod(yaw_deg - kDegreesPerPixel * dx_px, 360.0f);
  pitch_deg = std::clamp(pitch_deg + kDegreesPerPixel * dy_px, -89.0f, 89.0f);
}

void OrbitCamera::Pan(float dx_px, float dy_px, int viewport_height_px) {
  const Eigen::Matrix4f view = View();
  const Eigen::Vector3f side = view.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = view.block<1, 3>(1, 0).transpose();
  // Metres per pixel at the target's depth, so the point under the pointer stays under it.
  const float metres_per_pixel = 2.0f * distance_m * std::tan(0.5f * fov_deg * kDegree) /
                                 static_cast<float>(std::max(1, viewport_height_px));
  target += metres_per_pixel * (-dx_px * side + dy_px * up);
}

void OrbitCamera::Zoom(float steps) {
  distance_m = std::clamp(distance_m * std::pow(0.9f, steps), 0.2f, 100.0f);
}

OrbitCamera FitCamera(const PointCloud& world) {
  std::vector<float> x, y;
  for (size_t i = 0; i < world.size(); ++i) {
    const float* p = &world.xyz[3 * i];
    if (!IsFinite(p)) continue;
    x.push_back(p[0]);
    y.push_back(p[1]);
  }
  OrbitCamera camera;
  if (x.empty()) return camera;
  camera.target = {Median(x), Median(y), 0.9f};
  // From behind the sensor (the world's origin) when the points are ahead of it; a cloud around
  // the origin (a person crop) is seen from -x, as the sensor saw it.
  const float ahead = std::hypot(camera.target.x(), camera.target.y());
  camera.yaw_deg =
      ahead > 0.5f ? std::atan2(-camera.target.y(), -camera.target.x()) / kDegree : 180.0f;
  camera.distance_m = std::max(2.5f, ahead + 1.5f);
  return camera;
}

PointCloud FinitePoints(const PointCloud& cloud, std::vector<int32_t>* kept) {
  PointCloud out;
  out.xyz.reserve(cloud.xyz.size());
  if (cloud.HasColour()) out.rgb.reserve(cloud.rgb.size());
  if (kept) kept->clear();
  for (size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (!IsFinite(p)) continue;
    out.xyz.insert(out.xyz.end(), p, p + 3);
    if (cloud.HasColour()) out.rgb.insert(out.rgb.end(), &cloud.rgb[3 * i], &cloud.rgb[3 * i + 3]);
    if (kept) kept->push_back(static_cast<int32_t>(i));
  }
  out.width = static_cast<int>(out.size());
  out.height = 1;
  return out;
}

std::vector<uint8_t> PointColours(const PointCloud& cloud, CloudColouring colouring,
                                  const std::vector<int16_t>& person,
                                  const std::vector<cv::Scalar>& person_colours) {
  std::vector<uint8_t> rgb(3 * cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    switch (colouring) {
      case CloudColouring::kRgb:
        if (cloud.HasColour()) {
          std::copy_n(&cloud.rgb[3 * i], 3, &rgb[3 * i]);
        } else {
          Put(rgb, i, kGrey);
        }
        break;
      case CloudColouring::kHeight: {
        const cv::Vec3b c = HeightColour(cloud.xyz[3 * i + 2]);
        std::copy_n(c.val, 3, &rgb[3 * i]);
        break;
      }
      case CloudColouring::kPerson: {
        const int p = i < person.size() ? person[i] : -1;
        const bool known = p >= 0 && static_cast<size_t>(p) < person_colours.size();
        // Everything that is no person's stays in the picture, dimmed, as the scene's context.
        Put(rgb, i, known ? person_colours[static_cast<size_t>(p)] : cv::Scalar(70, 70, 70));
        break;
      }
    }
  }
  return rgb;
}

void LineSet::Add(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const cv::Scalar& colour) {
  xyz.insert(xyz.end(), {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()});
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < 3; ++k) rgb.push_back(static_cast<uint8_t>(colour[k]));
}

void LineSet::Append(const LineSet& other) {
  xyz.insert(xyz.end(), other.xyz.begin(), other.xyz.end());
  rgb.insert(rgb.end(), other.rgb.begin(), other.rgb.end());
}

LineSet FloorGrid(float x0, float x1, float y0, float y1, float step_m) {
  LineSet grid;
  const cv::Scalar line(85, 85, 85);
  const int nx = static_cast<int>(std::floor((x1 - x0) / step_m + 1e-4f));
  const int ny = static_cast<int>(std::floor((y1 - y0) / step_m + 1e-4f));
  for (int i = 0; i <= nx; ++i) {
    const float x = x0 + static_cast<float>(i) * step_m;
    grid.Add({x, y0, 0.0f}, {x, y1, 0.0f}, line);
  }
  for (int j = 0; j <= ny; ++j) {
    const float y = y0 + static_cast<float>(j) * step_m;
    grid.Add({x0, y, 0.0f}, {x1, y, 0.0f}, line);
  }
  // Raised a millimetre so the axes are drawn over the grid's own lines.
  grid.Add({0.0f, 0.0f, 0.001f}, {1.0f, 0.0f, 0.001f}, cv::Scalar(230, 60, 60));
  grid.Add({0.0f, 0.0f, 0.001f}, {0.0f, 1.0f, 0.001f}, cv::Scalar(60, 210, 60));
  return grid;
}

LineSet FloorGridFor(const PointCloud& world) {
  const BirdsEyeOptions fit = FitBirdsEye(world);
  const auto forward = static_cast<float>(fit.forward_m), side = static_cast<float>(fit.side_m);
  // A crop (points around the origin) gets a grid around it rather than only ahead of the sensor.
  float min_x = 0.0f;
  for (size_t i = 0; i < world.size(); ++i)
    if (std::isfinite(world.xyz[3 * i])) min_x = std::min(min_x, world.xyz[3 * i]);
  return FloorGrid(std::floor(std::max(min_x, -forward)), forward, -side, side);
}

namespace {

// The edges of a box turned about z: centred on `axis` with half extents `half` along `along`
// and across it, from z0 to z1.
LineSet TurnedBoxEdges(const Eigen::Vector2f& axis, const Eigen::Vector2f& along,
                       const Eigen::Vector2f& half, float z0, float z1, const cv::Scalar& colour) {
  const Eigen::Vector2f across(-along.y(), along.x());
  Eigen::Vector3f corner[8];
  for (int k = 0; k < 8; ++k) {
    const float a = (k & 1) ? half.x() : -half.x();
    const float b = (k & 2) ? half.y() : -half.y();
    const Eigen::Vector2f xy = axis + a * along + b * across;
    corner[k] = {xy.x(), xy.y(), (k & 4) ? z1 : z0};
  }
  LineSet edges;
  for (int k = 0; k < 8; ++k)
    for (const int bit : {1, 2, 4})
      if (!(k & bit)) edges.Add(corner[k], corner[k | bit], colour);
  return edges;
}

}  // namespace

LineSet BoxEdges(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const cv::Scalar& colour) {
  const Eigen::Vector2f centre = 0.5f * (lo.head<2>() + hi.head<2>());
  const Eigen::Vector2f half = 0.5f * (hi.head<2>() - lo.head<2>());
  return TurnedBoxEdges(centre, Eigen::Vector2f::UnitX(), half, lo.z(), hi.z(), colour);
}

LineSet ParentVolumeEdges(const Eigen::Vector2f& axis, float bearing_rad, float top_m,
                          float depth_m, float width_m, const cv::Scalar& colour) {
  const Eigen::Vector2f along(std::cos(bearing_rad), std::sin(bearing_rad));
  return TurnedBoxEdges(axis, along, {0.5f * depth_m, 0.5f * width_m}, 0.0f, top_m, colour);
}

}  // namespace tessera
