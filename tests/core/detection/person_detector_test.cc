// The detector on fixture scenes with known heads (issue 13's checks): one person, a person beside
// a cupboard, two persons at different depths, an empty room; the features of one silhouette at
// 2 m and at 4 m; hands where the generator put them; the same output for the same input.
#include "core/detection/person_detector.h"

#include <gtest/gtest.h>

#include "core/detection/silhouette.h"
#include "tests/core/detection/detection_scene.h"

namespace tessera::testing {
namespace {

using detection::DetectorOptions;
using detection::PersonDetection;

const PersonDetection* Near(const std::vector<PersonDetection>& found,
                            const Eigen::Vector3d& head) {
  for (const PersonDetection& d : found)
    if ((d.head_top() - head).norm() < 0.3) return &d;
  return nullptr;
}

std::vector<PersonDetection> Detect(const SceneFrame& scene) {
  return detection::DetectPersons(scene.frame, TestSvm(), DetectorOptions{});
}

synth::Prop Cupboard(double x, double y) {
  synth::Prop p;
  p.kind = synth::PropKind::kShelf;
  p.position = {x, y};
  p.yaw_rad = 0.5 * 3.14159265;
  return p;
}

TEST(PersonDetector, FindsOnePersonWhereHeIs) {
  const SceneFrame scene = RenderScene({StandingAt(3.0, 0.2)}, {});
  const auto found = Detect(scene);
  ASSERT_EQ(found.size(), 1u);
  const PersonDetection& d = found.front();
  EXPECT_LT((d.head_top() - scene.bodies[0].head_top).norm(), 0.1);
  EXPECT_LT((d.centroid().head<2>() - scene.bodies[0].centroid.head<2>()).norm(), 0.25);
  EXPECT_GT(d.score, 0.0);
  EXPECT_FALSE(d.box().IsEmpty());
  EXPECT_GT(d.silhouette.pixels.size(), 500u);
}

TEST(PersonDetector, FindsTwoPersonsAtDifferentDepths) {
  const SceneFrame scene =
      RenderScene({StandingAt(2.0, 0.6), StandingAt(4.0, -0.5, false, 1.62)}, {});
  const auto found = Detect(scene);
  EXPECT_EQ(found.size(), 2u);
  EXPECT_NE(Near(found, scene.bodies[0].head_top), nullptr);
  EXPECT_NE(Near(found, scene.bodies[1].head_top), nullptr);
}

TEST(PersonDetector, FindsAPersonBesideACupboard) {
  const SceneFrame scene = RenderScene({StandingAt(3.0, 0.0)}, {Cupboard(3.0, 0.75)});
  const auto found = Detect(scene);
  EXPECT_NE(Near(found, scene.bodies[0].head_top), nullptr);
  for (const PersonDetection& d : found)
    EXPECT_LT((d.head_top() - scene.bodies[0].head_top).norm(), 0.3)
        << "a detection on the cupboard";
}

TEST(PersonDetector, FindsNobodyInAnEmptyRoom) {
  synth::Prop chair;
  chair.kind = synth::PropKind::kChair;
  chair.position = {2.5, -0.8};
  EXPECT_TRUE(Detect(RenderScene({}, {Cupboard(4.0, 1.2), chair})).empty());
}

TEST(PersonDetector, TheSameFrameGivesTheSameDetections) {
  const SceneFrame scene = RenderScene({StandingAt(2.5, 0.3), StandingAt(3.5, -0.8)}, {});
  const auto a = Detect(scene), b = Detect(scene);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].head_top(), b[i].head_top());
    EXPECT_EQ(a[i].score, b[i].score);
    EXPECT_EQ(a[i].silhouette.pixels, b[i].silhouette.pixels);
  }
}

// At 3-5 m the head top is often a mixed pixel of the head's outline, between the head and the
// wall, from which no neighbour is within c1: grown from it alone the silhouette is that pixel;
// grown from the head's middle point too, it is the person (docs/detection.md).
TEST(Silhouette, GrowsPastAMixedPixelAtTheHeadTop) {
  const DetectorOptions options;
  const SceneFrame scene = RenderScene({StandingAt(3.8, 0.0)}, {}, /*noisy=*/false);
  detection::FrameCandidates c = detection::ExtractCandidates(scene.frame, options);
  const detection::Candidate* head = nullptr;
  for (const detection::Candidate& k : c.candidates)
    if ((k.head.head_top - scene.bodies[0].head_top).norm() < 0.1) head = &k;
  ASSERT_NE(head, nullptr);
  detection::DepthGrid& g = c.grid;
  const size_t top = g.Index(head->head.top_u, head->head.top_v);
  const Eigen::Vector3d camera = g.camera_to_world.topRightCorner<3, 1>();
  const Eigen::Vector3d p = g.Point(top);
  const double behind = 0.25;  // along the ray, as the Kinect's mixed pixels lie
  const Eigen::Vector3d mixed = p + behind * (p - camera).normalized();
  g.x[top] = static_cast<float>(mixed.x());
  g.y[top] = static_cast<float>(mixed.y());
  g.z[top] = static_cast<float>(mixed.z());
  g.range[top] = static_cast<float>(g.Range(top) * (1.0 + behind / (p - camera).norm()));
  auto grown = [&](int middle_v) {
    const detection::SilhouetteSeed seed{head->head.top_u, head->head.top_v, middle_v};
    return detection::GrowSilhouettes(g, {seed}, options.silhouette, &c.slices.label)
        .front()
        .pixels.size();
  };
  EXPECT_LT(grown(-1), 5u);
  EXPECT_GT(grown(head->head.middle_v), 500u);
}

// Sec. 3.3: without the constant coefficient the features do not depend on the distance. On the
// exact depth of one person at 2 m and at 4 m the frontal coefficients differ by at most 15% of
// their norm and the width ones by at most 20% (the grid samples the person twice as coarsely at
// 4 m; docs/detection.md).
TEST(FourierFeatures, OneSilhouetteAtTwoAndFourMetresAgree) {
  DetectorOptions options;
  std::vector<std::vector<double>> frontal, width;
  for (const double x : {2.0, 4.0}) {
    const SceneFrame scene = RenderScene({StandingAt(x, 0.0)}, {}, /*noisy=*/false);
    const detection::FrameCandidates c = detection::ExtractCandidates(scene.frame, options);
    const detection::Candidate* head = nullptr;
    for (const detection::Candidate& k : c.candidates)
      if ((k.head.head_top - scene.bodies[0].head_top).norm() < 0.1) head = &k;
    ASSERT_NE(head, nullptr) << "no candidate at " << x << " m";
    frontal.push_back(detection::FourierCoefficients(head->profiles.frontal, 6,
                                                     detection::CoefficientForm::kComplex));
    width.push_back(detection::FourierCoefficients(head->profiles.width, 6,
                                                   detection::CoefficientForm::kComplex));
  }
  auto relative = [](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0, n = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
      d += (a[i] - b[i]) * (a[i] - b[i]);
      n += a[i] * a[i];
    }
    return std::sqrt(d / n);
  };
  const double f = relative(frontal[0], frontal[1]), w = relative(width[0], width[1]);
  std::printf("frontal coefficients differ by %.1f%%, width by %.1f%% between 2 and 4 m\n",
              100.0 * f, 100.0 * w);
  EXPECT_LT(f, 0.15);
  EXPECT_LT(w, 0.20);
}

TEST(HandDetection, FindsARaisedAndAHangingHandWhereTheyAre) {
  ScenePerson person = StandingAt(2.5, 0.0);
  person.pose.gesture = synth::Gesture::kRaiseHand;
  person.pose.gesture_right = true;
  const SceneFrame scene = RenderScene({person}, {});
  const auto found = Detect(scene);
  ASSERT_EQ(found.size(), 1u);
  const detection::HandResult& hands = found.front().hands;
  EXPECT_TRUE(hands.frontal) << "width ratio " << hands.width_ratio;
  ASSERT_FALSE(hands.hands.empty());
  const synth::BodyHand& raised = scene.bodies[0].hands[1];  // right
  EXPECT_EQ(raised.side, "right");
  const detection::DetectedHand& first = hands.hands.front();
  EXPECT_LT((first.world - raised.world).norm(), 0.15);
  EXPECT_EQ(first.side, "right");
  EXPECT_GT(first.confidence, DetectorOptions{}.hands.min_confidence);
}

// Bare dark arms hanging beside trousers of the skin's hue, at 3.8 m: M is flat from the elbow to
// the fingers, and both hands are still found where they are (docs/detection.md).
TEST(HandDetection, FindsBothHangingHandsOfBareArms) {
  ScenePerson person = StandingAt(3.8, 0.3, false, 1.68);
  person.spec.appearance.skin.albedo = {0.22f, 0.14f, 0.1f};
  person.spec.appearance.bottom.albedo = {0.72f, 0.62f, 0.48f};
  person.spec.appearance.sleeve_length = 0.1;
  const SceneFrame scene = RenderScene({person}, {});
  const auto found = Detect(scene);
  ASSERT_EQ(found.size(), 1u);
  const detection::HandResult& hands = found.front().hands;
  ASSERT_EQ(hands.hands.size(), 2u) << "width ratio " << hands.width_ratio;
  for (const synth::BodyHand& truth : scene.bodies[0].hands) {
    double nearest = 1e9;
    for (const detection::DetectedHand& h : hands.hands)
      nearest = std::min(nearest, (h.world - truth.world).norm());
    EXPECT_LT(nearest, 0.15) << truth.side << " hand at z " << truth.world.z();
  }
}

TEST(HandDetection, NoHandsForAPersonSeenFromTheSide) {
  ScenePerson person = StandingAt(2.5, 0.0);
  person.pose.heading_rad = 0.5 * 3.14159265;  // facing +y: the sensor sees the side
  const auto found = Detect(RenderScene({person}, {}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_FALSE(found.front().hands.frontal) << "width ratio " << found.front().hands.width_ratio;
  EXPECT_TRUE(found.front().hands.hands.empty());
}

}  // namespace
}  // namespace tessera::testing
