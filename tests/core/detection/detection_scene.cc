#include "tests/core/detection/detection_scene.h"

#include <cmath>
#include <numbers>

#include "core/synth/population.h"
#include "core/synth/raycast.h"
#include "core/synth/sensor.h"
#include "core/synth/sensor_model.h"
#include "core/synth/synth_recording.h"
#include "io/synth/synth_config_json.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

synth::Material Colour(float r, float g, float b, float ir = 0.5f) {
  synth::Material m;
  m.albedo = {r, g, b};
  m.ir_reflectance = ir;
  return m;
}

}  // namespace

synth::PersonSpec TestPerson(const std::string& code, bool male, double stature) {
  synth::PersonSpec p;
  p.code = p.subject = code;
  p.sex = male ? synth::Sex::kMale : synth::Sex::kFemale;
  p.shape = male ? synth::BodyShape{stature, 0.416, 0.345, 0.255, 1.03, 0.94}
                 : synth::BodyShape{stature, 0.366, 0.357, 0.24, 0.922, 0.83};
  synth::Appearance& a = p.appearance;
  a.skin = Colour(0.55f, 0.38f, 0.30f);
  a.hair = Colour(0.25f, 0.16f, 0.09f, 0.3f);
  a.top = Colour(0.2f, 0.3f, 0.6f);
  a.bottom = Colour(0.1f, 0.12f, 0.25f);
  a.shoes = Colour(0.05f, 0.05f, 0.05f, 0.2f);
  a.sleeve_length = 0.3;
  return p;
}

ScenePerson StandingAt(double x, double y, bool male, double stature) {
  ScenePerson p{TestPerson("p", male, stature), {}};
  p.pose.position = {x, y};
  p.pose.heading_rad = std::atan2(-y, -x);  // facing the sensor
  return p;
}

SceneFrame RenderScene(const std::vector<ScenePerson>& persons,
                       const std::vector<synth::Prop>& props, bool noisy) {
  synth::Room room;
  room.back_wall_x = 6.0;
  room.half_width = 3.0;
  room.floor = Colour(0.5f, 0.45f, 0.4f);
  room.walls = Colour(0.85f, 0.85f, 0.8f);
  room.props = props;
  synth::PrimitiveList primitives = synth::BuildRoom(room);
  SceneFrame out;
  for (size_t i = 0; i < persons.size(); ++i) {
    out.bodies.push_back(
        synth::BuildBody(persons[i].spec, persons[i].pose, static_cast<uint16_t>(i + 1)));
    primitives.insert(primitives.end(), out.bodies.back().primitives.begin(),
                      out.bodies.back().primitives.end());
  }
  const synth::SensorSpec sensor = synth::KinectV1();
  const CameraToWorld pose = synth::MountPose({1.2, 5.0, 0.0});
  const synth::IdealImage ideal = synth::RenderIdeal(sensor.intrinsics, pose, primitives);
  out.frame.intrinsics = sensor.intrinsics;
  out.frame.camera_to_world = pose;
  if (noisy) {
    Rng rng(5);
    synth::SensorFrame sensed = synth::ApplySensorModel(ideal, primitives, sensor, {}, rng);
    out.frame.depth = sensed.depth;
    out.frame.rgb = sensed.rgb;
  } else {
    out.frame.depth = ideal.depth.clone();
    Rng rng(5);
    out.frame.rgb = synth::ApplySensorModel(ideal, primitives, sensor, {}, rng).rgb;
  }
  return out;
}

const detection::RbfSvm& TestSvm() {
  static const detection::RbfSvm svm = [] {
    // The detector's sample config (Kinect v1 home scenes), made smaller.
    synth::SynthConfig config = ReadSynthConfig(SourcePath("sample_data/detect.json"));
    config.home.recordings = 10;
    config.home.frames = 8;
    config.home.step = 4;
    const auto population = synth::DrawPopulation(config.population, 3);
    detection::DetectorOptions options;
    std::vector<float> x;
    std::vector<int> y;
    std::vector<int64_t> groups;
    for (const synth::RecordingPlan& plan : synth::PlanRecordings(config, population, 9)) {
      const synth::RecordingScene scene(plan, population, config);
      for (int f = 0; f < scene.Frames(); ++f) {
        const synth::SynthFrame frame = scene.Render(f);
        const detection::DetectorFrame df{frame.depth, frame.rgb, scene.Sensor().intrinsics,
                                          scene.CameraPose()};
        for (const detection::Candidate& c : detection::ExtractCandidates(df, options).candidates) {
          bool person = false;
          for (const PersonObservation& o : frame.persons)
            person = person || (c.head.head_top - *o.head_top_world).norm() < 0.3;
          const std::vector<float> v = detection::FeatureVector(c.profiles, options.features);
          x.insert(x.end(), v.begin(), v.end());
          y.push_back(person ? 1 : 0);
          groups.push_back(static_cast<int64_t>(plan.seed % 1000));
        }
      }
    }
    detection::SvmTrainingOptions svm_options;
    svm_options.c_values = {2.0, 8.0};
    svm_options.gamma_factors = {0.5, 2.0};
    return detection::TrainRbfSvm(x, detection::FeatureDimension(options.features), y, groups,
                                  svm_options)
        .svm;
  }();
  return svm;
}

}  // namespace tessera::testing
