#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "core/synth/primitives.h"
#include "core/synth/raycast.h"
#include "core/synth/sensor.h"
#include "core/util/random.h"

namespace tessera::synth {

// Light and colour-camera state of one recording (drawn once per recording; gain may flicker).
struct Lighting {
  Eigen::Vector3d direction_world{-0.3, 0.2, 1.0};  // towards the main light (ceiling lamp)
  double ambient = 0.45;
  double diffuse = 0.55;
  double gain = 1.0;                             // exposure / illumination level
  Eigen::Vector3d white_balance{1.0, 1.0, 1.0};  // per-channel gain, R G B
};

struct SensorFrame {
  cv::Mat rgb;    // CV_8UC3, R G B, registered to the depth image
  cv::Mat depth;  // CV_32FC1, metres, NaN = no measurement
};

// What the sensor reports for an ideal image: axial and lateral noise, quantisation, range limits,
// missing depth on dark or shiny materials and at grazing angles, flying pixels at depth edges,
// near-plane clipping; shaded, textured colour with the lighting's gain and white balance and
// sensor noise. Deterministic for the Rng's state.
SensorFrame ApplySensorModel(const IdealImage& ideal, const PrimitiveList& primitives,
                             const SensorSpec& sensor, const Lighting& lighting, Rng& rng);

}  // namespace tessera::synth
