#include "core/synth/raycast_shapes.h"

#include <array>

namespace tessera::synth::detail {
namespace {

void Bound(CamPrim& c, const Eigen::Vector3d& centre, const Eigen::Vector3d& extent) {
  c.lo = c.lo.cwiseMin(centre - extent);
  c.hi = c.hi.cwiseMax(centre + extent);
}

void StartBounds(CamPrim& c) {
  c.lo = Eigen::Vector3d::Constant(kNoHit);
  c.hi = Eigen::Vector3d::Constant(-kNoHit);
}

// A disc of radius r with unit normal n reaches r sqrt(1 - n_i^2) along axis i.
Eigen::Vector3d DiscExtent(const Eigen::Vector3d& n, double r) {
  return (Eigen::Vector3d::Ones() - n.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt() * r;
}

void SetupEllipsoid(CamPrim& c, const Eigen::Matrix3d& axes, const Eigen::Vector3d& radii) {
  c.m = radii.cwiseInverse().asDiagonal() * axes.transpose();
  c.origin = c.m * (-c.centre);
  // Axis i of the bounds reaches |row i of (axes * diag(radii))|.
  Bound(c, c.centre, (axes * radii.asDiagonal()).rowwise().norm());
}

void SetupBox(CamPrim& c, const Eigen::Matrix3d& axes, const Eigen::Vector3d& half) {
  c.m = axes.transpose();
  c.origin = c.m * (-c.centre);
  c.half = half;
  Bound(c, c.centre, axes.cwiseAbs() * half);
}

void SetupAxis(CamPrim& c, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  c.p0 = p0;
  const Eigen::Vector3d ba = p1 - p0;
  c.length = ba.norm();
  c.axis = c.length > 1e-12 ? Eigen::Vector3d(ba / c.length) : Eigen::Vector3d::UnitZ();
}

void SetupRoundCone(CamPrim& c, const Eigen::Vector3d& p1) {
  const Eigen::Vector3d end = p1;
  Bound(c, c.p0, Eigen::Vector3d::Constant(c.r0));
  Bound(c, end, Eigen::Vector3d::Constant(c.r1));
  if (c.length <= std::abs(c.r0 - c.r1) + 1e-9) {
    c.sphere = true;
    c.centre = c.r0 >= c.r1 ? c.p0 : end;
    c.sphere_r = std::max(c.r0, c.r1);
    return;
  }
  c.sin_a = (c.r0 - c.r1) / c.length;
  c.cos2_a = 1.0 - c.sin_a * c.sin_a;
}

void SetupCone(CamPrim& c, const Eigen::Vector3d& p1) {
  c.slope = c.length > 1e-12 ? (c.r1 - c.r0) / c.length : 0.0;
  Bound(c, c.p0, DiscExtent(c.axis, c.r0));
  Bound(c, p1, DiscExtent(c.axis, c.r1));
}

Eigen::Vector3d RoundConeNormal(const CamPrim& c, const Eigen::Vector3d& point) {
  if (c.sphere) return (point - c.centre).normalized();
  const Eigen::Vector3d w = point - c.p0;
  const double s = w.dot(c.axis);
  if (s < c.r0 * c.sin_a) return w.normalized();
  if (s > c.length + c.r1 * c.sin_a) return (w - c.length * c.axis).normalized();
  const Eigen::Vector3d radial = (w - s * c.axis).normalized();
  return (radial * std::sqrt(c.cos2_a) + c.axis * c.sin_a).normalized();
}

// Whichever of the caps and the lateral surface the point is nearest to.
Eigen::Vector3d ConeNormal(const CamPrim& c, const Eigen::Vector3d& point) {
  const Eigen::Vector3d w = point - c.p0;
  const double s = w.dot(c.axis);
  const Eigen::Vector3d q = w - s * c.axis;
  const double rho = q.norm();
  const double lateral = std::abs(rho - (c.r0 + c.slope * s)) / std::sqrt(1.0 + c.slope * c.slope);
  if (std::abs(s) < lateral) return -c.axis;
  if (std::abs(c.length - s) < lateral) return c.axis;
  const Eigen::Vector3d radial = rho > 1e-12 ? Eigen::Vector3d(q / rho) : Eigen::Vector3d::Zero();
  return (radial - c.slope * c.axis).normalized();
}

Eigen::Vector3d BoxNormal(const CamPrim& c, const Eigen::Vector3d& point) {
  const Eigen::Vector3d local = c.m * (point - c.centre);
  int best = 0;
  double best_ratio = -1.0;
  for (int i = 0; i < 3; ++i) {
    const double ratio = std::abs(local[i]) / std::max(c.half[i], 1e-12);
    if (ratio > best_ratio) {
      best_ratio = ratio;
      best = i;
    }
  }
  const double sign = local[best] >= 0.0 ? 1.0 : -1.0;
  return sign * c.m.row(best).transpose();
}

Eigen::Vector3d FaceNormal(const CamPrim& c, int face) {
  return ((face & 1) != 0 ? 1.0 : -1.0) * c.m.row(face / 2).transpose();
}

}  // namespace

CameraFrame WorldToCamera(const CameraToWorld& camera_to_world) {
  const Eigen::Matrix3d r = camera_to_world.topLeftCorner<3, 3>();
  return {r.transpose(), -r.transpose() * camera_to_world.topRightCorner<3, 1>()};
}

CamPrim ToCamera(const Primitive& primitive, const Eigen::Matrix3d& rotation,
                 const Eigen::Vector3d& translation) {
  CamPrim c;
  c.shape = primitive.shape;
  StartBounds(c);
  c.centre = rotation * primitive.centre + translation;
  const Eigen::Matrix3d axes = rotation * primitive.rotation;
  c.r0 = primitive.r0;
  c.r1 = primitive.r1;
  const Eigen::Vector3d p0 = rotation * primitive.p0 + translation;
  const Eigen::Vector3d p1 = rotation * primitive.p1 + translation;
  switch (primitive.shape) {
    case Shape::kEllipsoid:
      SetupEllipsoid(c, axes, primitive.radii);
      break;
    case Shape::kBox:
      SetupBox(c, axes, primitive.radii);
      break;
    case Shape::kRoundCone:
      SetupAxis(c, p0, p1);
      SetupRoundCone(c, p1);
      break;
    case Shape::kCone:
      SetupAxis(c, p0, p1);
      SetupCone(c, p1);
      break;
  }
  const Eigen::Vector3d n = primitive.clip.head<3>();
  c.has_clip = n.squaredNorm() > 0.0 || primitive.clip.w() != 0.0;
  // n.(R^T (p_c - t)) + w = (R n).p_c + w - (R n).t for the world-to-camera map p_c = R p + t.
  c.clip_n = rotation * n;
  c.clip_w = primitive.clip.w() - c.clip_n.dot(translation);
  return c;
}

std::vector<CamPrim> ToCamera(const PrimitiveList& primitives, const CameraFrame& frame) {
  std::vector<CamPrim> cam;
  cam.reserve(primitives.size());
  for (const Primitive& p : primitives)
    cam.push_back(ToCamera(p, frame.rotation, frame.translation));
  return cam;
}

Eigen::Vector3d NormalAt(const CamPrim& p, const Eigen::Vector3d& point) {
  switch (p.shape) {
    case Shape::kEllipsoid:
      return (p.m.transpose() * (p.m * (point - p.centre))).normalized();
    case Shape::kRoundCone:
      return RoundConeNormal(p, point);
    case Shape::kCone:
      return ConeNormal(p, point);
    case Shape::kBox:
      return BoxNormal(p, point);
  }
  return Eigen::Vector3d::UnitZ();
}

namespace {

// Normal of every rasterised box face, indexed by pixel code ((index << 3) | face): front faces
// already face the camera.
std::vector<cv::Vec3f> FaceNormals(const std::vector<CamPrim>& cam) {
  std::vector<cv::Vec3f> normals(cam.size() * 8, cv::Vec3f(0.0f, 0.0f, 0.0f));
  for (size_t i = 0; i < cam.size(); ++i) {
    if (cam[i].shape != Shape::kBox) continue;
    for (int face = 0; face < 6; ++face) {
      const Eigen::Vector3f n = FaceNormal(cam[i], face).cast<float>();
      normals[i * 8 + static_cast<size_t>(face)] = cv::Vec3f(n.x(), n.y(), n.z());
    }
  }
  return normals;
}

cv::Vec3f CurvedNormal(const CamPrim& c, const Eigen::Vector3d& ray, double z) {
  Eigen::Vector3d n = NormalAt(c, ray * z);
  if (n.dot(ray) > 0.0) n = -n;
  return cv::Vec3f(static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()));
}

}  // namespace

IdealImage MakeIdealImage(const Intrinsics& k, const CameraToWorld& camera_to_world,
                          const PrimitiveList& primitives, const std::vector<CamPrim>& cam,
                          const DepthBuffer& buffer) {
  IdealImage image;
  image.intrinsics = k;
  image.camera_to_world = camera_to_world;
  image.depth.create(k.height, k.width, CV_32FC1);
  image.normal.create(k.height, k.width, CV_32FC3);
  image.primitive.create(k.height, k.width, CV_32SC1);
  image.instance.create(k.height, k.width, CV_16UC1);
  const std::vector<cv::Vec3f> face_normals = FaceNormals(cam);
  std::vector<uint16_t> instances;
  instances.reserve(primitives.size());
  for (const Primitive& p : primitives) instances.push_back(p.instance);
  std::vector<double> xs(static_cast<size_t>(k.width));
  for (int u = 0; u < k.width; ++u) xs[static_cast<size_t>(u)] = (u - k.cx) / k.fx;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < k.height; ++v) {
    auto* depth = image.depth.ptr<float>(v);
    auto* normal = image.normal.ptr<cv::Vec3f>(v);
    auto* index = image.primitive.ptr<int32_t>(v);
    auto* instance = image.instance.ptr<uint16_t>(v);
    const size_t row = DepthBuffer::Size(k.width, v);
    const double y = (v - k.cy) / k.fy;
    for (int u = 0; u < k.width; ++u) {
      const size_t at = row + static_cast<size_t>(u);
      const int32_t code = buffer.code[at];
      if (code == kNoCode) {
        depth[u] = nan;
        normal[u] = cv::Vec3f(0.0f, 0.0f, 0.0f);
        index[u] = -1;
        instance[u] = 0;
        continue;
      }
      const size_t i = static_cast<size_t>(code >> 3);
      depth[u] = buffer.z[at];
      normal[u] = (code & 7) != kFaceFromPoint
                      ? face_normals[static_cast<size_t>(code)]
                      : CurvedNormal(cam[i], {xs[static_cast<size_t>(u)], y, 1.0},
                                     static_cast<double>(buffer.z[at]));
      index[u] = code >> 3;
      instance[u] = instances[i];
    }
  }
  return image;
}

IdealImage RenderIdealBruteForce(const Intrinsics& k, const CameraToWorld& camera_to_world,
                                 const PrimitiveList& primitives) {
  const std::vector<CamPrim> cam = ToCamera(primitives, WorldToCamera(camera_to_world));
  DepthBuffer buffer(k.width, k.height);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const size_t at = DepthBuffer::Size(k.width, v) + static_cast<size_t>(u);
      for (size_t i = 0; i < cam.size(); ++i) {
        const double t = VisibleHit(cam[i], ray);
        if (t < static_cast<double>(buffer.z[at])) {
          buffer.z[at] = static_cast<float>(t);
          buffer.code[at] = static_cast<int32_t>(i << 3) | kFaceFromPoint;
        }
      }
    }
  }
  return MakeIdealImage(k, camera_to_world, primitives, cam, buffer);
}

}  // namespace tessera::synth::detail
