#pragma once

#include <opencv2/core/mat.hpp>

#include "core/synth/primitives.h"
#include "core/types/camera.h"

namespace tessera::synth {

// The noiseless image of a scene: what each depth pixel's ray (through the pixel centre) hits
// first. Sizes are those of the intrinsics.
struct IdealImage {
  Intrinsics intrinsics;
  CameraToWorld camera_to_world = CameraToWorld::Identity();
  cv::Mat depth;      // CV_32FC1, camera z in metres, NaN where nothing is hit
  cv::Mat normal;     // CV_32FC3, unit surface normal in the camera frame, facing the camera
  cv::Mat primitive;  // CV_32SC1, index into the primitive list, -1 = nothing
  cv::Mat instance;   // CV_16UC1, the hit primitive's instance (0 = not a person)
};

// Ray casts the primitives. Culling: each primitive is intersected only with the rays of its
// projected screen rectangle (from its bounding box), so cost grows with covered pixels, not with
// pixels x primitives.
IdealImage RenderIdeal(const Intrinsics& intrinsics, const CameraToWorld& camera_to_world,
                       const PrimitiveList& primitives);

// How many pixels `instance` would cover if nothing occluded it and the image extended `margin`
// times its width and height beyond each border: the denominator of the visible fraction.
// Same pixel pitch as the image.
int64_t UnoccludedPixelCount(const Intrinsics& intrinsics, const CameraToWorld& camera_to_world,
                             const PrimitiveList& primitives, uint16_t instance,
                             double margin = 0.5);

// The same count, and of it the pixels of the head (head, hair and accessories).
struct UnoccludedCoverage {
  int64_t pixels = 0;
  int64_t head_pixels = 0;
};
UnoccludedCoverage UnoccludedCoverageOf(const Intrinsics& intrinsics,
                                        const CameraToWorld& camera_to_world,
                                        const PrimitiveList& primitives, uint16_t instance,
                                        double margin = 0.5);

// Head parts, as UnoccludedCoverage counts them.
bool IsHeadPart(Part part);

}  // namespace tessera::synth
