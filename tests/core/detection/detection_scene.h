#pragma once

// Fixture scenes for the detector's tests: people and furniture at known places, rendered by the
// generator's ray caster and Kinect v1 sensor model, and a small SVM trained on generated home
// scenes (the same way train-detector does).

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/detection/person_detector.h"
#include "core/synth/body.h"
#include "core/synth/scene.h"

namespace tessera::testing {

synth::PersonSpec TestPerson(const std::string& code, bool male, double stature);

struct ScenePerson {
  synth::PersonSpec spec;
  synth::BodyPose pose;
};

struct SceneFrame {
  detection::DetectorFrame frame;
  std::vector<synth::BodyModel> bodies;  // their head_top, centroid and hands are the truth
};

// A room (floor, back wall at 6 m, side walls at +-3 m) seen by a Kinect v1 1.2 m above the
// floor, pitched 5 degrees down; `noisy` applies the sensor model, else the depth is exact.
SceneFrame RenderScene(const std::vector<ScenePerson>& persons,
                       const std::vector<synth::Prop>& props, bool noisy = true);

// A person standing at world (x, y) facing the sensor.
ScenePerson StandingAt(double x, double y, bool male = true, double stature = 1.75);

// Trained once per test binary on generated Kinect v1 home scenes (frontal features).
const detection::RbfSvm& TestSvm();

}  // namespace tessera::testing
