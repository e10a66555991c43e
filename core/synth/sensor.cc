#include "core/synth/sensor.h"

#include <Eigen/Geometry>

#include "core/synth/body_internal.h"

namespace tessera::synth {
namespace {

// Principal point at the image centre in the pixel-centre convention (docs/design.md): the optical
// axis passes between the two middle columns of an even-width image, as for KinectV1Intrinsics.
Intrinsics CentredIntrinsics(int width, int height, double focal) {
  return {width, height, focal, focal, (width - 1) / 2.0, (height - 1) / 2.0};
}

}  // namespace

SensorSpec KinectV2() {
  SensorSpec s;
  s.name = "kinect_v2";
  s.intrinsics = CentredIntrinsics(512, 424, 365.0);
  s.min_range = 0.5;
  // The v2 is specified for 0.5-4.5 m, where the SRL recordings keep their people, but it reports
  // walls out to 8 m: a room's back wall belongs in the frame, noisy.
  s.max_range = 8.0;
  // The Nguyen et al. axial model was measured on the v1; it is kept for the v2 so that both
  // presets are on the same footing (the generator's consumers compare them), see sensor.h.
  s.lateral_sigma_px = 0.7;
  s.disparity_quantisation = false;  // time of flight: depth itself is quantised to 1 mm
  s.disparity_q = 0.0;
  return s;
}

SensorSpec KinectV1() {
  SensorSpec s;
  s.name = "kinect_v1";
  s.intrinsics = CentredIntrinsics(640, 480, 525.0);
  s.min_range = 0.5;
  // Specified for 0.8-4 m, but OpenNI reports depth out to 8-10 m, coarsely quantised (0.2 m steps
  // at 8 m): a room's back wall and the people before it are in the frame.
  s.max_range = 8.0;
  s.lateral_sigma_px = 0.8;
  // z = f b / d with disparity d measured in 1/8 pixel: dz = z^2 / (f b) * (1/8), so the step
  // per metre^2 is 1 / (8 * 525 * 0.075 m) = 3.17e-3 m^-1 (3.2 mm at 1 m, 5 cm at 4 m).
  s.disparity_quantisation = true;
  s.disparity_q = 1.0 / (8.0 * 525.0 * 0.075);
  return s;
}

CameraToWorld MountPose(const SensorMount& mount) {
  // Camera axes in the world when level: x right = -y, y down = -z, z forward = +x.
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  // A positive turn about the camera's x axis lifts z towards -y (up), so looking down is a
  // negative one; roll turns about the optical axis (same as FixtureCamera::Pose).
  const Eigen::Matrix3d tilt =
      (Eigen::AngleAxisd(-internal::Deg(mount.pitch_deg), Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(internal::Deg(mount.roll_deg), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  CameraToWorld pose = CameraToWorld::Identity();
  pose.topLeftCorner<3, 3>() = level * tilt;
  pose.topRightCorner<3, 1>() = Eigen::Vector3d(0.0, 0.0, mount.height);
  return pose;
}

}  // namespace tessera::synth
