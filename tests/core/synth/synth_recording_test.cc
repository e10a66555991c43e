#include "core/synth/synth_recording.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/core.hpp>

#include "core/geometry/person_crop.h"
#include "core/synth/raycast.h"

namespace tessera::synth {
namespace {

// The real SRL test cloud: one standing person at about 2.5 m seen by a Kinect v2.
constexpr double kRealSrlCloudPoints = 13571.0;

Material Colour(float r, float g, float b, float ir = 0.5f) {
  Material m;
  m.albedo = {r, g, b};
  m.ir_reflectance = ir;
  return m;
}

PersonSpec Person(const std::string& code, Sex sex, double stature) {
  PersonSpec p;
  p.code = code;
  p.subject = code;
  p.sex = sex;
  // The means of sample_data's anthropometry (ANSUR II).
  p.shape = sex == Sex::kMale ? BodyShape{stature, 0.416, 0.345, 0.255, 1.03, 0.94}
                              : BodyShape{stature, 0.366, 0.357, 0.24, 0.922, 0.83};
  Appearance& a = p.appearance;
  a.skin = Colour(0.55f, 0.38f, 0.30f);
  a.hair = Colour(0.12f, 0.07f, 0.04f, 0.3f);
  a.top = Colour(0.2f, 0.3f, 0.6f);
  a.bottom = Colour(0.1f, 0.12f, 0.25f);
  a.outer = Colour(0.3f, 0.3f, 0.3f);
  a.shoes = Colour(0.05f, 0.05f, 0.05f, 0.2f);
  p.attributes = {{"gender", sex == Sex::kMale ? 1 : 0}, {"long_hair", 0}};
  return p;
}

SynthConfig SequenceConfig() {
  SynthConfig config;
  config.dataset = "test";
  config.srl_sequences[0].frames = 8;
  for (size_t s = 1; s < 4; ++s) config.srl_sequences[s] = {true, 12, 15.0, 5};
  config.home = {1, 2, 12, 15.0, 5, 2};
  return config;
}

std::vector<PersonSpec> TwoPersons() {
  return {Person("p_001", Sex::kFemale, 1.65), Person("p_002", Sex::kMale, 1.78)};
}

Eigen::Vector2d Project(const Eigen::Vector3d& world, const RecordingScene& scene) {
  const CameraToWorld& pose = scene.CameraPose();
  const Eigen::Vector3d c =
      pose.topLeftCorner<3, 3>().transpose() * (world - pose.topRightCorner<3, 1>());
  const Intrinsics& k = scene.Sensor().intrinsics;
  return {k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy};
}

TEST(PlanRecordingsTest, OneRecordingPerPersonAndSequenceThenHomeScenes) {
  const auto persons = TwoPersons();
  const auto plans = PlanRecordings(SequenceConfig(), persons, 7);
  ASSERT_EQ(plans.size(), 9u);
  EXPECT_EQ(plans[0].name, "p_001_seq1");
  EXPECT_EQ(plans[0].sequence_kind, "srl_1");
  EXPECT_EQ(plans[7].name, "p_002_seq4");
  EXPECT_EQ(plans[8].name, "home_001");
  EXPECT_EQ(plans[8].persons, (std::vector<int>{0, 1}));
  EXPECT_NEAR(plans[1].timing.interval_s, 5.0 / 15.0, 1e-12);
  EXPECT_NE(plans[0].seed, plans[1].seed);
}

TEST(RecordingSceneTest, GroundTruthAgreesWithTheMaskAndTheBody) {
  const auto persons = TwoPersons();
  const SynthConfig config = SequenceConfig();
  int checked = 0;
  for (const RecordingPlan& plan : PlanRecordings(config, persons, 11)) {
    const RecordingScene scene(plan, persons, config);
    for (int i = 0; i < scene.Frames(); i += 3) {
      const SynthFrame frame = scene.Render(i);
      ASSERT_EQ(frame.mask.type(), CV_16UC1);
      for (const PersonObservation& seen : frame.persons) {
        ASSERT_TRUE(seen.box && seen.visible_fraction && seen.head_top_world);
        EXPECT_GT(*seen.visible_fraction, 0.0);
        EXPECT_LE(*seen.visible_fraction, 1.0);
        const PixelBox& box = *seen.box;
        if (*seen.visible_fraction > 0.98) {
          // Fully visible: the head top is at the top of the box, the centroid inside it.
          const Eigen::Vector2d head = Project(*seen.head_top_world, scene);
          EXPECT_NEAR(head.y(), box.y0, 6.0) << plan.name << " frame " << i;
          EXPECT_GT(head.x(), box.x0 - 2);
          EXPECT_LT(head.x(), box.x1 + 2);
          const Eigen::Vector2d centre = Project(*seen.centroid_world, scene);
          EXPECT_GT(centre.x(), box.x0);
          EXPECT_LT(centre.x(), box.x1);
          EXPECT_GT(centre.y(), box.y0);
          EXPECT_LT(centre.y(), box.y1);
          ++checked;
        }
      }
    }
  }
  // Sequences 2 and 3 come near enough to be cut off, as the real walks do (docs/accuracy.md,
  // Walking distances), so not every frame is fully visible.
  EXPECT_GT(checked, 12);
}

// Where the real subjects stood: 2.04-2.63 m from the SRL authors' origin, 0.4 m ahead of the
// sensor (docs/accuracy.md, The origin of the authors' positions); the visible points' centroid
// lies about 0.1 m nearer than the body's centre.
TEST(RecordingSceneTest, SequenceOneTurnsClockwiseWhereTheRealSubjectsStood) {
  const auto persons = TwoPersons();
  const SynthConfig config = SequenceConfig();
  const RecordingScene scene(PlanRecordings(config, persons, 3)[0], persons, config);
  std::optional<double> previous;
  for (int i = 0; i < scene.Frames(); ++i) {
    const SynthFrame frame = scene.Render(i);
    ASSERT_EQ(frame.persons.size(), 1u);
    EXPECT_GT(*frame.persons[0].distance, 2.25);
    EXPECT_LT(*frame.persons[0].distance, 3.05);
    if (previous) {
      double step = *frame.persons[0].orientation_deg - *previous;
      step = std::remainder(step, 360.0);
      EXPECT_NEAR(step, -45.0, 3.0);  // clockwise seen from above
    }
    previous = frame.persons[0].orientation_deg;
  }
}

// The realism check: a standing person at 2.5 m seen by the Kinect v2 preset gives about
// as many points as the real SRL test cloud, a person seen from the front (its widths: 0.54 m at
// the arms, 0.18 m at the head). Sequence 1 stands at 2.4-3.0 m: counts are scaled to 2.5 m by the
// square of the distance. (The real cloud's points per height slab suggest it was nearer, about
// 2.2 m, which is why the synthetic count is some 20% lower.)
TEST(RecordingSceneTest, StandingPersonPointCountMatchesTheRealSrlCloud) {
  const std::vector<PersonSpec> persons = {Person("p_001", Sex::kFemale, 1.63),
                                           Person("p_002", Sex::kMale, 1.76)};
  const SynthConfig config = SequenceConfig();
  double total = 0.0;
  int n = 0;
  for (size_t p = 0; p < persons.size(); ++p) {
    const RecordingScene scene(PlanRecordings(config, persons, 5)[4 * p], persons, config);
    for (int i = 0; i < scene.Frames(); ++i) {
      const SynthFrame frame = scene.Render(i);
      ASSERT_FALSE(frame.persons.empty()) << "frame " << i;
      const double orientation = std::abs(*frame.persons[0].orientation_deg);
      if (orientation > 30.0 && orientation < 150.0) continue;  // as the real cloud: front or back
      const double points =
          static_cast<double>(PersonPointsWorld(frame.depth, frame.rgb, frame.mask, 1,
                                                scene.Sensor().intrinsics, scene.CameraPose())
                                  .size());
      total += points * std::pow(*frame.persons[0].distance / 2.5, 2.0);
      ++n;
    }
  }
  ASSERT_GE(n, 4);
  const double mean = total / n;
  std::printf("a person seen from the front at 2.5 m: %.0f points (the real SRL cloud: %.0f)\n",
              mean, kRealSrlCloudPoints);
  EXPECT_GT(mean, 0.7 * kRealSrlCloudPoints);
  EXPECT_LT(mean, 1.3 * kRealSrlCloudPoints);
}

// Mean linear luminance of the person's pixels in the sequence-1 frames that show the front.
double FrontLuminance(SynthConfig config, SynthConfig::SrlLighting lighting) {
  config.srl_lighting = lighting;
  const std::vector<PersonSpec> persons = {Person("p_001", Sex::kMale, 1.76)};
  double sum = 0.0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const RecordingScene scene(PlanRecordings(config, persons, seed)[0], persons, config);
    for (int i = 0; i < scene.Frames(); ++i) {
      const SynthFrame frame = scene.Render(i);
      if (frame.persons.empty() || std::abs(*frame.persons[0].orientation_deg) > 30.0) continue;
      for (int v = 0; v < frame.mask.rows; ++v) {
        for (int u = 0; u < frame.mask.cols; ++u) {
          if (frame.mask.at<uint16_t>(v, u) != 1) continue;
          const cv::Vec3b c = frame.rgb.at<cv::Vec3b>(v, u);
          sum += std::pow((0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]) / 255.0, 2.2);
          ++n;
        }
      }
    }
  }
  EXPECT_GT(n, 1000);
  return sum / n;
}

// A lab lights its subjects from the sensor's side (schemas/synth_config.md, Lighting): the front
// of a person receives about 0.9 of the light instead of a ceiling lamp's half or so.
TEST(RecordingSceneTest, ControlledLightingLightsThePersonFromTheSensorSide) {
  const SynthConfig config = SequenceConfig();
  const double room = FrontLuminance(config, SynthConfig::SrlLighting::kRoom);
  const double controlled = FrontLuminance(config, SynthConfig::SrlLighting::kControlled);
  std::printf("front of the person, linear luminance: room %.3f, controlled %.3f\n", room,
              controlled);
  EXPECT_GT(controlled, 1.3 * room);
  EXPECT_LT(controlled, 2.2 * room);
}

// Real sensors lose black hair in depth (the first seed paper, Fig. 6): so must the generator.
double MissingHairShare(float hair_ir) {
  PersonSpec person = Person("p", Sex::kFemale, 1.68);
  person.appearance.hair_style = HairStyle::kLong;
  person.appearance.hair_length = 0.40;
  person.appearance.hair.ir_reflectance = hair_ir;
  BodyPose pose;
  pose.position = {2.2, 0.0};
  pose.heading_rad = 0.0;  // facing away from the sensor: the back of the head is seen
  const SensorSpec sensor = KinectV2();
  const CameraToWorld camera = MountPose({1.3, 5.0, 0.0});
  PrimitiveList primitives = BuildBody(person, pose, 1).primitives;
  Primitive wall;
  wall.shape = Shape::kBox;
  wall.centre = {5.0, 0.0, 1.5};
  wall.radii = {0.05, 4.0, 1.5};
  primitives.push_back(wall);
  const IdealImage ideal = RenderIdeal(sensor.intrinsics, camera, primitives);
  Rng rng(9);
  const SensorFrame sensed = ApplySensorModel(ideal, primitives, sensor, Lighting{}, rng);
  int hair = 0, missing = 0;
  for (int v = 0; v < ideal.primitive.rows; ++v) {
    for (int u = 0; u < ideal.primitive.cols; ++u) {
      const int index = ideal.primitive.at<int>(v, u);
      if (index < 0 || primitives[static_cast<size_t>(index)].part != Part::kHair) continue;
      ++hair;
      if (std::isnan(sensed.depth.at<float>(v, u))) ++missing;
    }
  }
  EXPECT_GT(hair, 500);
  return hair > 0 ? static_cast<double>(missing) / hair : 0.0;
}

TEST(RecordingSceneTest, BlackHairLosesMuchOfItsDepth) {
  const double black = MissingHairShare(0.04f);
  const double brown = MissingHairShare(0.35f);
  std::printf("hair pixels without depth: black %.0f%%, brown %.0f%%\n", 100.0 * black,
              100.0 * brown);
  EXPECT_GT(black, 0.4);
  EXPECT_LT(brown, 0.15);
}

TEST(RecordingSceneTest, FramesAreDeterministic) {
  const auto persons = TwoPersons();
  const SynthConfig config = SequenceConfig();
  const auto plans = PlanRecordings(config, persons, 21);
  const RecordingScene a(plans.back(), persons, config);
  const RecordingScene b(plans.back(), persons, config);
  // Frames do not depend on what was rendered before them (threads render in any order).
  for (int i = 0; i < 5; ++i) b.Render(i);
  const SynthFrame fa = a.Render(5);
  const SynthFrame fb = b.Render(5);
  EXPECT_EQ(cv::norm(fa.rgb, fb.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.mask, fb.mask, cv::NORM_INF), 0.0);
  cv::Mat da = fa.depth.clone(), db = fb.depth.clone();
  cv::patchNaNs(da, -1.0);
  cv::patchNaNs(db, -1.0);
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace tessera::synth
