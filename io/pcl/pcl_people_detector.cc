// The only file that includes PCL's people module (docs/design.md, build pitfalls: heavy headers
// stay in few translation units).
#include "io/pcl/pcl_people_detector.h"

#include <pcl/console/print.h>
#include <pcl/people/ground_based_people_detection_app.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <thread>

#include "core/util/error.h"
#include "io/embedded_file.h"

namespace tessera::pcl_people_svm {
const std::vector<EmbeddedFile>& Files();
}

namespace tessera {

using Point = pcl::PointXYZRGBA;

struct PclPeopleDetector::Impl {
  PclPeopleOptions options;
  pcl::people::PersonClassifier<pcl::RGB> classifier;
};

namespace {

// PCL's loader reads files only: the compiled-in copy goes through a temporary one.
std::filesystem::path WriteBuiltInSvm() {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("tessera-pcl-svm-" + std::to_string(::getpid()) + "-" +
       std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())) + ".yaml");
  std::ofstream out(path, std::ios::binary);
  const std::string_view text = pcl_people_svm::Files().front().text;
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw InputError(path, "cannot write the temporary copy of PCL's SVM");
  return path;
}

}  // namespace

PclPeopleDetector::PclPeopleDetector(const PclPeopleOptions& options,
                                     const std::filesystem::path& svm_file)
    : impl_(std::make_unique<Impl>()) {
  // PCL prints "Cluster indices have not been set!" for every frame without a cluster; Tessera
  // reports what matters itself (pcd_file.cc silences PCL the same way).
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
  impl_->options = options;
  std::error_code error;
  if (svm_file.empty()) {
    const std::filesystem::path temporary = WriteBuiltInSvm();
    const bool loaded = impl_->classifier.loadSVMFromFile(temporary.string());
    std::filesystem::remove(temporary, error);
    if (!loaded) throw std::runtime_error("PCL did not load its own SVM file");
    return;
  }
  if (!std::filesystem::is_regular_file(svm_file, error))
    throw InputError(svm_file, "no such file (PCL's people detector SVM)");
  if (!impl_->classifier.loadSVMFromFile(svm_file.string()))
    throw InputError(svm_file, "is not PCL's people detector SVM file");
}

PclPeopleDetector::~PclPeopleDetector() = default;
PclPeopleDetector::PclPeopleDetector(PclPeopleDetector&&) noexcept = default;

namespace {

pcl::PointCloud<Point>::Ptr CameraCloud(const cv::Mat& depth, const cv::Mat& rgb,
                                        const Intrinsics& k) {
  pcl::PointCloud<Point>::Ptr cloud(new pcl::PointCloud<Point>(static_cast<uint32_t>(depth.cols),
                                                               static_cast<uint32_t>(depth.rows)));
  cloud->is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const cv::Vec3b* c = rgb.ptr<cv::Vec3b>(v);
    for (int u = 0; u < depth.cols; ++u) {
      Point& p = (*cloud)(static_cast<unsigned>(u), static_cast<unsigned>(v));
      p.r = c[u][0];
      p.g = c[u][1];
      p.b = c[u][2];
      p.a = 255;
      if (!(z[u] > 0.0f) || !std::isfinite(z[u])) {
        p.x = p.y = p.z = nan;
        continue;
      }
      p.x = static_cast<float>((u - k.cx) * static_cast<double>(z[u]) / k.fx);
      p.y = static_cast<float>((v - k.cy) * static_cast<double>(z[u]) / k.fy);
      p.z = z[u];
    }
  }
  return cloud;
}

// The world floor z = 0 in the camera frame: n_c . p + d = 0 with n_c = R^T (0, 0, 1), d = t_z.
Eigen::VectorXf GroundInCamera(const CameraToWorld& camera_to_world) {
  const Eigen::Vector3d normal = camera_to_world.topLeftCorner<3, 3>().transpose().col(2);
  Eigen::VectorXf ground(4);
  ground << static_cast<float>(normal.x()), static_cast<float>(normal.y()),
      static_cast<float>(normal.z()), static_cast<float>(camera_to_world(2, 3));
  return ground;
}

Eigen::Vector3d ToWorld(const CameraToWorld& pose, const Eigen::Vector3f& camera) {
  return pose.topLeftCorner<3, 3>() * camera.cast<double>() + pose.topRightCorner<3, 1>();
}

PixelBox WindowBox(const Eigen::Vector3f& top_f, const Eigen::Vector3f& bottom_f,
                   const Intrinsics& k) {
  const Eigen::Vector3d top = top_f.cast<double>(), bottom = bottom_f.cast<double>();
  const double vt = k.fy * top.y() / top.z() + k.cy;
  const double vb = k.fy * bottom.y() / bottom.z() + k.cy;
  const double uc = k.fx * 0.5 * (top.x() / top.z() + bottom.x() / bottom.z()) + k.cx;
  const double half_width = 0.25 * std::abs(vb - vt);  // PCL's window is twice as high as wide
  PixelBox box;
  box.x0 = std::clamp(static_cast<int>(std::floor(uc - half_width)), 0, k.width);
  box.x1 = std::clamp(static_cast<int>(std::ceil(uc + half_width)), 0, k.width);
  box.y0 = std::clamp(static_cast<int>(std::floor(std::min(vt, vb))), 0, k.height);
  box.y1 = std::clamp(static_cast<int>(std::ceil(std::max(vt, vb))), 0, k.height);
  return box;
}

}  // namespace

std::vector<PclPersonDetection> PclPeopleDetector::Detect(const cv::Mat& depth, const cv::Mat& rgb,
                                                          const Intrinsics& intrinsics,
                                                          const CameraToWorld& camera_to_world) {
  if (rgb.empty()) throw InputError("--detector pcl", "PCL's people detector needs colour");
  const PclPeopleOptions& o = impl_->options;
  pcl::people::GroundBasedPeopleDetectionApp<Point> app;
  pcl::PointCloud<Point>::Ptr cloud = CameraCloud(depth, rgb, intrinsics);
  app.setInputCloud(cloud);
  Eigen::VectorXf ground = GroundInCamera(camera_to_world);
  app.setGround(ground);
  Eigen::Matrix3f k;
  k << static_cast<float>(intrinsics.fx), 0.0f, static_cast<float>(intrinsics.cx), 0.0f,
      static_cast<float>(intrinsics.fy), static_cast<float>(intrinsics.cy), 0.0f, 0.0f, 1.0f;
  app.setIntrinsics(k);
  app.setClassifier(impl_->classifier);
  app.setVoxelSize(static_cast<float>(o.voxel_size));
  app.setPersonClusterLimits(static_cast<float>(o.min_height), static_cast<float>(o.max_height),
                             static_cast<float>(o.min_width), static_cast<float>(o.max_width));
  app.setMinimumDistanceBetweenHeads(static_cast<float>(o.heads_minimum_distance));
  app.setHeadCentroid(false);
  std::vector<pcl::people::PersonCluster<Point>> clusters;
  app.compute(clusters);
  std::vector<PclPersonDetection> out;
  for (pcl::people::PersonCluster<Point>& c : clusters) {
    if (static_cast<double>(c.getPersonConfidence()) < o.min_confidence) continue;
    PclPersonDetection d;
    d.head_top = ToWorld(camera_to_world, c.getTTop());
    d.centroid = ToWorld(camera_to_world, c.getTCenter());
    d.box = WindowBox(c.getTTop(), c.getTBottom(), intrinsics);
    d.confidence = static_cast<double>(c.getPersonConfidence());
    out.push_back(d);
  }
  return out;
}

}  // namespace tessera
