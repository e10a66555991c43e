#pragma once

#include <string>

#include "core/types/camera.h"

namespace tessera::synth {

// A depth sensor as the generator models it (sensor_model.h applies it).
struct SensorSpec {
  std::string name;        // "kinect_v1", "kinect_v2": recording.json's `sensor`
  Intrinsics intrinsics;   // of the depth image; colour is registered to it
  double min_range = 0.5;  // metres (camera z); nearer is clipped (no depth)
  double max_range = 4.5;
  // Axial noise sigma(z) = axial_a + axial_b (z - axial_z0)^2 metres (Nguyen et al. 2012).
  double axial_a = 0.0012;
  double axial_b = 0.0019;
  double axial_z0 = 0.4;
  double lateral_sigma_px = 0.8;  // lateral (edge) noise, pixels
  // Quantisation: structured-light sensors (v1) quantise disparity, step_z = z^2 * disparity_q;
  // time-of-flight sensors (v2) quantise depth to 1 mm (the PNG's unit).
  bool disparity_quantisation = false;
  double disparity_q = 0.0;          // metres^-1 per disparity step
  double grazing_cutoff_deg = 78.0;  // incidence angle beyond which depth drops out
  double dark_ir_threshold = 0.12;   // ir_reflectance below it loses most depth
  double flying_pixel_rate = 0.5;    // share of depth-edge pixels given a mixed depth
  double colour_noise = 2.0;         // sigma of colour noise, 0..255 units
};

// Kinect v2 (time of flight): 512x424, fx ~ 365, depth reported 0.5-8 m (specified to 4.5 m).
SensorSpec KinectV2();
// Kinect v1 (structured light): 640x480, f = 525, depth reported 0.5-8 m, disparity quantisation.
SensorSpec KinectV1();

// Where the sensor is: height above the floor, pitch (positive = looking down) and roll. Its
// heading defines the world x axis, so there is no yaw (docs/design.md, World frame).
struct SensorMount {
  double height = 1.2;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

CameraToWorld MountPose(const SensorMount& mount);

}  // namespace tessera::synth
