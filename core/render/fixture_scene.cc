#include "core/render/fixture_scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "core/synth/sensor.h"

namespace tessera {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();
constexpr double kHeadRadiusFraction = 0.065;  // of the stature, roughly an adult head

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // not normalised: t is the camera-frame depth
};

// Smallest positive t where the ray meets the infinite vertical cylinder, within [z0, z1].
double HitCylinder(const Ray& ray, const Eigen::Vector2d& centre, double radius, double z0,
                   double z1) {
  const Eigen::Vector2d o = ray.origin.head<2>() - centre;
  const Eigen::Vector2d d = ray.direction.head<2>();
  const double a = d.squaredNorm();
  const double b = 2.0 * o.dot(d);
  const double c = o.squaredNorm() - radius * radius;
  const double disc = b * b - 4.0 * a * c;
  if (a <= 0.0 || disc < 0.0) return kNoHit;
  for (double sign : {-1.0, 1.0}) {
    const double t = (-b + sign * std::sqrt(disc)) / (2.0 * a);
    const double z = ray.origin.z() + t * ray.direction.z();
    if (t > 0.0 && z >= z0 && z <= z1) return t;
  }
  return kNoHit;
}

double HitSphere(const Ray& ray, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d o = ray.origin - centre;
  const double a = ray.direction.squaredNorm();
  const double b = 2.0 * o.dot(ray.direction);
  const double c = o.squaredNorm() - radius * radius;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  return t > 0.0 ? t : kNoHit;
}

double HitPlane(const Ray& ray, int axis, double value) {
  const double d = ray.direction[axis];
  if (std::abs(d) < 1e-12) return kNoHit;
  const double t = (value - ray.origin[axis]) / d;
  return t > 0.0 ? t : kNoHit;
}

struct Hit {
  double t = kNoHit;
  int person = 0;  // 1-based, 0 = background
  cv::Vec3b colour;
};

Hit HitPerson(const Ray& ray, const FixturePerson& p, int index) {
  const double head_r = kHeadRadiusFraction * p.height;
  const double body_top = p.height - 2.0 * head_r;
  Hit hit;
  const double tb = HitCylinder(ray, p.position, p.radius, 0.0, body_top);
  const double th = HitSphere(ray, {p.position.x(), p.position.y(), p.height - head_r}, head_r);
  hit.t = std::min(tb, th);
  if (hit.t == kNoHit) return hit;
  hit.person = index;
  const double z = ray.origin.z() + hit.t * ray.direction.z();
  if (th <= tb) {
    hit.colour = {224, 172, 140};
  } else {
    hit.colour = z > 0.47 * p.height ? p.shirt : p.trousers;
  }
  return hit;
}

Hit HitBackground(const Ray& ray, const FixtureCamera& camera) {
  Hit hit;
  const double tf = HitPlane(ray, 2, 0.0);
  const double tw = HitPlane(ray, 0, camera.wall_distance);
  hit.t = std::min(tf, tw);
  if (hit.t == kNoHit) return hit;
  const Eigen::Vector3d p = ray.origin + hit.t * ray.direction;
  if (tf <= tw) {
    const bool dark =
        (static_cast<int>(std::floor(p.x() * 2.0)) + static_cast<int>(std::floor(p.y() * 2.0))) %
            2 !=
        0;
    hit.colour = dark ? cv::Vec3b{110, 100, 90} : cv::Vec3b{160, 150, 135};
  } else {
    hit.colour = {205, 195, 170};
  }
  return hit;
}

PersonObservation Observe(const FixturePerson& p) {
  PersonObservation o;
  o.person_code = p.code;
  o.head_top_world = Eigen::Vector3d(p.position.x(), p.position.y(), p.height);
  o.centroid_world = Eigen::Vector3d(p.position.x(), p.position.y(), 0.55 * p.height);
  o.distance = p.position.norm();
  o.orientation_deg = p.orientation_deg;
  return o;
}

}  // namespace

CameraToWorld FixtureCamera::Pose() const {
  return synth::MountPose({height, pitch_deg, roll_deg});
}

FixtureFrame RenderFixtureFrame(const FixtureCamera& camera,
                                const std::vector<FixturePerson>& persons) {
  const Intrinsics& k = camera.intrinsics;
  const CameraToWorld pose = camera.Pose();
  const Eigen::Matrix3d rotation = pose.topLeftCorner<3, 3>();
  FixtureFrame frame;
  frame.rgb.create(k.height, k.width, CV_8UC3);
  frame.depth.create(k.height, k.width, CV_32FC1);
  frame.mask = cv::Mat::zeros(k.height, k.width, CV_16UC1);
  std::vector<PixelBox> boxes(persons.size(), PixelBox{k.width, k.height, 0, 0});
  std::vector<int> pixels(persons.size(), 0);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d d_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Ray ray{pose.topRightCorner<3, 1>(), rotation * d_cam};
      Hit best = HitBackground(ray, camera);
      for (size_t i = 0; i < persons.size(); ++i) {
        const Hit h = HitPerson(ray, persons[i], static_cast<int>(i) + 1);
        if (h.t < best.t) best = h;
      }
      frame.depth.at<float>(v, u) =
          best.t == kNoHit ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(best.t);
      frame.rgb.at<cv::Vec3b>(v, u) = best.colour;
      if (best.person == 0) continue;
      frame.mask.at<uint16_t>(v, u) = static_cast<uint16_t>(best.person);
      const size_t i = static_cast<size_t>(best.person - 1);
      PixelBox& b = boxes[i];
      b = {std::min(b.x0, u), std::min(b.y0, v), std::max(b.x1, u + 1), std::max(b.y1, v + 1)};
      ++pixels[i];
    }
  }
  for (size_t i = 0; i < persons.size(); ++i) {
    if (pixels[i] == 0) continue;
    PersonObservation o = Observe(persons[i]);
    o.box = boxes[i];
    // visible_fraction stays unknown: fixtures do not model occlusion (the generator does).
    frame.persons.push_back(std::move(o));
  }
  return frame;
}

}  // namespace tessera
