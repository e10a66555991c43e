// Judging detections: matching by head top, what counts against precision, hands, the split.
#include "core/evaluation/detection_metrics.h"

#include <gtest/gtest.h>

#include "core/evaluation/recording_split.h"

namespace tessera::evaluation {
namespace {

TruthPerson Standing(const std::string& code, double x, double y) {
  TruthPerson p;
  p.person = code;
  p.head_top = {x, y, 1.75};
  p.centroid = Eigen::Vector3d(x, y, 0.95);
  p.distance = std::hypot(x, y);
  p.posture = "standing";
  p.orientation_deg = 0.0;
  return p;
}

TEST(MatchHeads, PairsClosestFirstOneToOne) {
  const std::vector<TruthPerson> truth = {Standing("a", 3.0, 0.0), Standing("b", 3.0, 0.35)};
  // The first detection lies between both; the second is right on b.
  const std::vector<FoundPerson> found = {{{3.0, 0.2, 1.75}, {}}, {{3.0, 0.35, 1.75}, {}}};
  EXPECT_EQ(MatchHeads(truth, found, 0.3), (std::vector<int>{0, 1}));
  EXPECT_EQ(MatchHeads(truth, {{{5.0, 0.0, 1.7}, {}}}, 0.3), (std::vector<int>{-1}));
}

TEST(DetectionTally, CountsMannequinsApartAndJudgesHands) {
  FrameTruth frame;
  frame.recording = "home_001";
  TruthPerson p = Standing("a", 3.0, 0.0);
  Hand raised;
  raised.world = Eigen::Vector3d(3.0, -0.4, 1.9);
  raised.visible = true;
  Hand hidden;
  hidden.world = Eigen::Vector3d(3.0, 0.4, 0.8);
  hidden.visible = false;
  p.hands = {raised, hidden};
  frame.persons = {p, Standing("b", 6.0, 0.0)};  // b is beyond 5 m
  SceneObject mannequin;
  mannequin.kind = "mannequin";
  mannequin.position = {4.0, 1.0};
  mannequin.height = 1.8;
  frame.objects = {mannequin};
  const std::vector<FoundPerson> found = {
      {{3.05, 0.0, 1.74}, {Eigen::Vector3d(3.0, -0.38, 1.85), Eigen::Vector3d(3.0, 0.3, 1.2)}},
      {{4.0, 1.0, 1.78}, {}},   // the mannequin
      {{2.0, -1.5, 1.1}, {}}};  // nothing there
  DetectionTally t;
  t.Add(frame, found, {});
  EXPECT_EQ(t.recall_main.hits, 1);
  EXPECT_EQ(t.recall_main.total, 1);  // b is outside 1-5 m
  EXPECT_EQ(t.recall_all.total, 2);
  EXPECT_EQ(t.precision_main.total, 2);  // the mannequin is not counted
  EXPECT_EQ(t.precision_main.hits, 1);
  EXPECT_EQ(t.mannequin_detections, 1);
  EXPECT_EQ(t.hand_recall.total, 1);  // the hidden hand is not counted
  EXPECT_EQ(t.hand_recall.hits, 1);
  EXPECT_EQ(t.hand_precision.total, 2);
  EXPECT_EQ(t.hand_precision.hits, 1);
  EXPECT_EQ(t.recall_by_person.at("a").hits, 1);
  EXPECT_NEAR(t.F1Main(), 2.0 * 0.5 * 1.0 / 1.5, 1e-12);
}

TEST(CategoryOf, OccludedBeforePosture) {
  TruthPerson p = Standing("a", 3.0, 0.0);
  DetectionCriteria c;
  EXPECT_EQ(CategoryOf(p, c), PersonCategory::kStandingWalking);
  p.posture = "sitting";
  EXPECT_EQ(CategoryOf(p, c), PersonCategory::kSitting);
  p.head_visible_fraction = 0.5;
  EXPECT_EQ(CategoryOf(p, c), PersonCategory::kOccluded);
}

TEST(SplitRecordingsByPerson, KeepsEveryPersonOnTheTrainingSide) {
  std::vector<std::vector<std::string>> persons;
  for (int r = 0; r < 20; ++r)
    persons.push_back({"p" + std::to_string(r % 6), "p" + std::to_string((r + 2) % 6)});
  const std::vector<bool> test = SplitRecordingsByPerson(persons, 0.4, 1);
  EXPECT_EQ(test, SplitRecordingsByPerson(persons, 0.4, 1));  // seeded
  EXPECT_NE(test, SplitRecordingsByPerson(persons, 0.4, 2));
  int tested = 0;
  std::map<std::string, std::pair<int, int>> sides;  // train, test
  for (size_t r = 0; r < persons.size(); ++r) {
    tested += test[r];
    for (const std::string& p : persons[r]) (test[r] ? sides[p].second : sides[p].first)++;
  }
  EXPECT_GE(tested, 6);
  EXPECT_LE(tested, 8);
  for (const auto& [p, n] : sides) {
    EXPECT_GT(n.first, 0) << p;
    EXPECT_GT(n.second, 0) << p;
  }
}

}  // namespace
}  // namespace tessera::evaluation
