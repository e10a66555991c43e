// The curator's edits of tracks (merge, split, rename) and the review of detections (schema 6).
#include <gtest/gtest.h>

#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;

class Tracks : public ::testing::Test {
 protected:
  // Six frames; detector_001 on frames 0-2, detector_002 on frames 3-5, detector_003 on all.
  void SetUp() override {
    ProjectDatabase::Create(path_);
    auto db = Open();
    recording_ = db.AddRecording(testing::MakeIndex(dir_ / "rec", "lab", 6, {"p1"}), {});
    FrameFilter filter;
    filter.recording_id = recording_;
    DetectorRun run;
    run.recording_id = recording_;
    run.detector = "own";
    run.model_file = "/models/d.json";
    run.tracks = 3;
    long index = 0;
    for (const FrameRow& f : db.Frames(filter)) {
      for (const int track : {index < 3 ? 0 : 1, 2}) {
        DetectorDetectionRow d;
        d.frame_id = f.id;
        d.track = track;
        d.observation.centroid_world = Eigen::Vector3d(3.0, track, 0.9);
        d.observation.head_top_world = Eigen::Vector3d(3.0, track, 1.7);
        d.observation.box = PixelBox{10, 20, 30, 90};
        d.score = 1.0;
        run.detections.push_back(d);
      }
      ++index;
    }
    db.StoreDetectorRun(run, false);
  }
  ProjectDatabase Open() { return ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite); }

  std::map<std::string, TrackRow> TracksByName() {
    std::map<std::string, TrackRow> out;
    for (TrackRow& t : Open().Tracks(recording_))
      if (t.source == DetectionSource::kDetector) out[t.name] = t;
    return out;
  }

  std::vector<std::pair<long, DetectionRow>> OfTrack(const std::string& track) {
    std::vector<std::pair<long, DetectionRow>> out;
    for (auto& [frame, d] : Open().RecordingDetections(recording_, DetectionSource::kDetector))
      if (d.track == track) out.emplace_back(frame, d);
    return out;
  }

  TempDir dir_;
  std::filesystem::path path_ = dir_ / "project.db";
  int64_t recording_ = 0;
};

TEST_F(Tracks, MergeJoinsOnePersonsTracksAndKeepsThePerson) {
  Open().AssignTrack(recording_, "detector_002", "alice");
  Open().MergeTracks(recording_, "detector_001", "detector_002");
  const auto tracks = TracksByName();
  EXPECT_EQ(tracks.count("detector_002"), 0u);
  EXPECT_EQ(tracks.at("detector_001").detections, 6);
  EXPECT_EQ(tracks.at("detector_001").person_code, "alice");  // taken from the absorbed track
  for (const auto& [frame, d] : OfTrack("detector_001")) EXPECT_EQ(d.person_code, "alice");
}

TEST_F(Tracks, MergeRefusesTwoPeopleAndChangesNothing) {
  const auto before = TracksByName();
  // detector_003 is seen in the same frames as detector_001: two humans.
  try {
    Open().MergeTracks(recording_, "detector_001", "detector_003");
    FAIL() << "merged two tracks of one frame";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("both are seen in frame 0"), std::string::npos)
        << e.what();
  }
  Open().AssignTrack(recording_, "detector_001", "alice");
  Open().AssignTrack(recording_, "detector_002", "bob");
  try {
    Open().MergeTracks(recording_, "detector_001", "detector_002");
    FAIL() << "merged the tracks of two persons";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'alice' and 'bob'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Open().MergeTracks(recording_, "detector_001", "detector_001"), InputError);
  EXPECT_THROW(Open().MergeTracks(recording_, "detector_001", "nobody"), InputError);
  EXPECT_THROW(Open().MergeTracks(recording_ + 7, "detector_001", "detector_002"), InputError);
  EXPECT_EQ(TracksByName().size(), before.size());
  EXPECT_EQ(TracksByName().at("detector_002").detections, 3);
}

TEST_F(Tracks, SplitGivesTheLaterFramesANewTrackWithoutAPerson) {
  Open().AssignTrack(recording_, "detector_003", "alice");
  Open().SplitTrack(recording_, "detector_003", 4, "door");
  const auto tracks = TracksByName();
  EXPECT_EQ(tracks.at("detector_003").detections, 4);
  EXPECT_EQ(tracks.at("door").detections, 2);
  EXPECT_EQ(tracks.at("door").person_code, "");
  for (const auto& [frame, d] : OfTrack("door")) {
    EXPECT_GE(frame, 4);
    EXPECT_EQ(d.person_code, "");
  }
  for (const auto& [frame, d] : OfTrack("detector_003")) EXPECT_EQ(d.person_code, "alice");
  // Nothing to split: every detection, or none, from that frame on; a taken or bad name.
  EXPECT_THROW(Open().SplitTrack(recording_, "door", 0, "x"), InputError);
  EXPECT_THROW(Open().SplitTrack(recording_, "door", 99, "x"), InputError);
  EXPECT_THROW(Open().SplitTrack(recording_, "detector_003", 2, "door"), InputError);
  EXPECT_THROW(Open().SplitTrack(recording_, "detector_003", 2, "a b"), InputError);
  EXPECT_EQ(TracksByName().size(), 4u);
}

TEST_F(Tracks, RenameKeepsTheDetections) {
  Open().RenameTrack(recording_, "detector_001", "left_door");
  EXPECT_EQ(OfTrack("left_door").size(), 3u);
  EXPECT_THROW(Open().RenameTrack(recording_, "left_door", "detector_002"), InputError);
  EXPECT_THROW(Open().RenameTrack(recording_, "detector_001", "x"), InputError);  // gone
}

TEST_F(Tracks, ReviewsAreSetClearedAndAllOrNothing) {
  const auto ids = OfTrack("detector_001");
  auto db = Open();
  EXPECT_EQ(
      db.ReviewDetections({ids[0].second.id, ids[1].second.id}, DetectionReview::kRejected, "ana"),
      2);
  EXPECT_EQ(db.ReviewDetections({ids[0].second.id}, DetectionReview::kRejected, "ana"), 0);
  EXPECT_EQ(db.ReviewDetections({ids[0].second.id}, DetectionReview::kAccepted, "ana"), 1);
  auto after = OfTrack("detector_001");
  EXPECT_EQ(after[0].second.review, DetectionReview::kAccepted);
  EXPECT_EQ(after[1].second.review, DetectionReview::kRejected);
  EXPECT_FALSE(after[2].second.review.has_value());
  sqlite::Statement who(db.handle(),
                        "SELECT reviewed_by, reviewed_at FROM detections WHERE id = ?1");
  who.Bind(1, ids[0].second.id).Step();
  EXPECT_EQ(who.Text(0), "ana");
  EXPECT_FALSE(who.IsNull(1));

  // An unknown id refuses the whole list.
  EXPECT_THROW(db.ReviewDetections({ids[2].second.id, 999999}, DetectionReview::kAccepted, "ana"),
               InputError);
  EXPECT_FALSE(OfTrack("detector_001")[2].second.review.has_value());
  EXPECT_THROW(db.ReviewDetections({ids[2].second.id}, DetectionReview::kAccepted, ""), InputError);

  EXPECT_EQ(db.ReviewDetections({ids[0].second.id, ids[1].second.id}, std::nullopt, ""), 2);
  EXPECT_FALSE(OfTrack("detector_001")[0].second.review.has_value());
  EXPECT_EQ(ParseDetectionReview("reject"), DetectionReview::kRejected);
  EXPECT_THROW(ParseDetectionReview("maybe"), InputError);
}

}  // namespace
}  // namespace tessera
