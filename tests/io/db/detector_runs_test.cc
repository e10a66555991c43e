// What `tessera detect` stores: detector rows beside the ground truth, replaced by the next run,
// tracks that keep the curator's persons, the refusal that protects them, and the ground truth
// of schema 5 (posture, head and hand visibility, scene objects).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;

int64_t Count(const ProjectDatabase& db, const std::string& sql) {
  sqlite::Statement count(db.handle(), sql);
  count.Step();
  return count.Int(0);
}

class DetectorRuns : public ::testing::Test {
 protected:
  void SetUp() override {
    ProjectDatabase::Create(path_);
    auto db = Open();
    RecordingIndex index = testing::MakeIndex(dir_ / "rec", "lab", 4, {"p1"});
    index.frames[0].persons[0].posture = "walking";
    index.frames[0].persons[0].head_visible_fraction = 0.8;
    index.frames[0].persons[0].hands[0].visible = true;
    SceneObject mannequin;
    mannequin.kind = "mannequin";
    mannequin.position = {4.0, 1.0};
    mannequin.half_extent = {0.2, 0.3};
    mannequin.height = 1.8;
    index.objects = {mannequin};
    recording_ = db.AddRecording(index, {});
    FrameFilter filter;
    filter.recording_id = recording_;
    for (const FrameRow& f : db.Frames(filter)) frames_.push_back(f.id);
  }
  ProjectDatabase Open() { return ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite); }

  // One detection per frame at y, all on track 0; a second track at y2 when given.
  DetectorRun Run(double y, std::optional<double> y2 = std::nullopt) const {
    DetectorRun run;
    run.recording_id = recording_;
    run.detector = "own";
    run.model_file = "/models/d.json";
    run.tracks = y2 ? 2 : 1;
    for (const int64_t frame : frames_) {
      for (int t = 0; t < run.tracks; ++t) {
        DetectorDetectionRow d;
        d.frame_id = frame;
        d.track = t;
        d.observation.head_top_world = Eigen::Vector3d(3.0, t == 0 ? y : *y2, 1.75);
        d.observation.centroid_world = Eigen::Vector3d(3.0, t == 0 ? y : *y2, 0.9);
        d.observation.box = PixelBox{10, 20, 30, 90};
        Hand hand;
        hand.side = "left";
        hand.world = Eigen::Vector3d(2.9, y - 0.3, 1.9);
        hand.confidence = 0.8;
        d.observation.hands.push_back(hand);
        d.score = 1.25;
        d.silhouette = {4, 2, 1, 3};  // 4 x 2 image: 0, then 3 set pixels
        run.detections.push_back(d);
      }
    }
    return run;
  }

  TempDir dir_;
  std::filesystem::path path_ = dir_ / "project.db";
  int64_t recording_ = 0;
  std::vector<int64_t> frames_;
};

TEST_F(DetectorRuns, StoresDetectionsBesideTheGroundTruth) {
  auto db = Open();
  const DetectorRunStored stored = db.StoreDetectorRun(Run(0.0), false);
  EXPECT_EQ(stored.detections, 4);
  EXPECT_EQ(stored.tracks, 1);
  EXPECT_EQ(Count(db, "SELECT count(*) FROM detections WHERE source = 'ground_truth'"), 4);
  EXPECT_EQ(Count(db, "SELECT count(*) FROM detector_runs"), 1);
  const std::vector<DetectionRow> rows = db.Detections(frames_[0]);
  ASSERT_EQ(rows.size(), 2u);
  const DetectionRow& truth = rows[0];
  EXPECT_EQ(truth.observation.posture, "walking");
  EXPECT_DOUBLE_EQ(*truth.observation.head_visible_fraction, 0.8);
  EXPECT_TRUE(*truth.observation.hands[0].visible);
  EXPECT_FALSE(truth.observation.hands[0].confidence);
  const DetectionRow& found = rows[1];
  EXPECT_EQ(found.source, DetectionSource::kDetector);
  EXPECT_EQ(found.track, "detector_001");
  EXPECT_DOUBLE_EQ(*found.score, 1.25);
  EXPECT_EQ(found.silhouette, (std::vector<uint8_t>{4, 2, 1, 3}));
  EXPECT_DOUBLE_EQ(*found.observation.hands[0].confidence, 0.8);
  EXPECT_NEAR(*found.observation.distance, 3.0, 1e-12);
  const auto objects = db.SceneObjects(recording_);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].kind, "mannequin");
  EXPECT_DOUBLE_EQ(objects[0].height, 1.8);
  EXPECT_EQ(db.RecordingDetections(recording_, DetectionSource::kDetector).size(), 4u);
}

TEST_F(DetectorRuns, ANewRunReplacesTheOldOneAndKeepsItsPersons) {
  auto db = Open();
  db.StoreDetectorRun(Run(0.0, 1.5), false);
  db.AssignTrack(recording_, "detector_001", "walker");
  // The new run finds the walker 5 cm away, and the other one no more.
  const DetectorRunStored stored = db.StoreDetectorRun(Run(0.05), /*force=*/true);
  EXPECT_EQ(stored.replaced_detections, 8);
  EXPECT_EQ(stored.replaced_tracks, 2);
  ASSERT_EQ(stored.inherited.size(), 1u);
  EXPECT_EQ(stored.inherited[0],
            std::make_pair(std::string("detector_001"), std::string("walker")));
  EXPECT_TRUE(stored.dropped_persons.empty());  // the lost track had no person
  EXPECT_EQ(Count(db,
                  "SELECT count(*) FROM detections d JOIN persons p ON p.id = d.person_id "
                  "WHERE p.code = 'walker' AND d.source = 'detector'"),
            4);
  EXPECT_EQ(Count(db, "SELECT count(*) FROM tracks WHERE source = 'detector'"), 1);
}

TEST_F(DetectorRuns, RefusesToDropACuratorsPersonUnlessForced) {
  auto db = Open();
  db.StoreDetectorRun(Run(0.0), false);
  db.AssignTrack(recording_, "detector_001", "walker");
  const std::string before = testing::ReadFileBytes(path_);
  try {
    db.StoreDetectorRun(Run(2.0), false);  // nowhere near the walker's track
    ADD_FAILURE() << "stored";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("detector_001 (walker)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos);
  }
  EXPECT_EQ(Count(db, "SELECT count(*) FROM detections WHERE source = 'detector'"), 4);
  EXPECT_EQ(Count(db, "SELECT count(*) FROM detector_runs"), 1);
  const DetectorRunStored forced = db.StoreDetectorRun(Run(2.0), true);
  EXPECT_EQ(forced.dropped_persons, (std::vector<std::string>{"walker"}));
  EXPECT_EQ(Count(db, "SELECT count(*) FROM persons WHERE code = 'walker'"), 1);  // kept
}

TEST_F(DetectorRuns, RefusesAnUnknownRecording) {
  auto db = Open();
  DetectorRun run = Run(0.0);
  run.recording_id = 99;
  EXPECT_THROW(db.StoreDetectorRun(run, false), InputError);
}

TEST(DetectorSchema, MigratesASchemaFourProject) {
  TempDir dir;
  const auto path = dir / "old.db";
  testing::CreateProjectAtVersion(path, 4);
  auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite);
  db.AddRecording(testing::MakeIndex(dir / "rec", "lab", 2, {"p1"}), {});
  EXPECT_EQ(db.Summary().schema_version, ProjectDatabase::LatestSchemaVersion());
  EXPECT_EQ(Count(db, "SELECT count(*) FROM detections WHERE posture IS NULL"), 2);
}

}  // namespace
}  // namespace tessera
