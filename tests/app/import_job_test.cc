#include "app/jobs/import_job.h"

#include <gtest/gtest.h>

#include "core/render/fixture_scene.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/fixtures/fixture_recordings.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ReadFileBytes;
using testing::TempDir;

class ImportJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    project_ = dir_ / "p.db";
    ProjectDatabase::Create(project_);
  }
  ImportOptions Options(std::vector<fs::path> paths) {
    ImportOptions o;
    o.project = project_;
    o.paths = std::move(paths);
    return o;
  }
  TempDir dir_;
  fs::path project_;
  NullProgress progress_;
};

// Counts the stages it hears of, to check the job reports progress at all.
class CountingProgress final : public ProgressSink {
 public:
  void Report(std::string_view, int64_t, int64_t) override { ++reports; }
  int reports = 0;
};

TEST_F(ImportJobTest, FloorFitRecoversTheFixtureCamera) {
  WriteTumFixture(dir_ / "tum", 3);
  CountingProgress progress;
  const ImportResult result = RunImport(Options({dir_ / "tum"}), progress);
  ASSERT_EQ(result.recordings.size(), 1u);
  EXPECT_EQ(result.recordings[0].extrinsics_source, "floor_fit");
  EXPECT_GT(progress.reports, 0);
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  const RecordingRow rec = db.Recording(result.recordings[0].recording_id);
  ASSERT_TRUE(rec.camera_to_world.has_value());
  FixtureCamera truth;
  truth.height = 1.1;
  truth.pitch_deg = 8.0;
  const CameraToWorld expected = truth.Pose();
  EXPECT_NEAR((*rec.camera_to_world)(2, 3), 1.1, 0.01);
  // The camera's forward axis in the world: the pitch shows in its z component.
  EXPECT_NEAR(rec.camera_to_world->col(2).head<3>().dot(expected.col(2).head<3>()), 1.0, 1e-4);
}

TEST_F(ImportJobTest, TesseraGroundTruthIsStored) {
  WriteTesseraFixture(dir_ / "tess", 2);
  const ImportResult result = RunImport(Options({dir_ / "tess"}), progress_);
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  const RecordingRow rec = db.Recording(result.recordings[0].recording_id);
  EXPECT_EQ(rec.extrinsics_source, "recording");
  const FrameRow frame = db.FrameAt(rec.id, 0);
  const auto detections = db.Detections(frame.id);
  ASSERT_EQ(detections.size(), 2u);
  for (const auto& d : detections) {
    EXPECT_EQ(d.source, DetectionSource::kGroundTruth);
    ASSERT_TRUE(d.observation.box.has_value());
    EXPECT_FALSE(d.observation.box->IsEmpty());
    ASSERT_TRUE(d.observation.head_top_world.has_value());
    EXPECT_GT(d.observation.head_top_world->z(), 1.4);
  }
  EXPECT_EQ(db.Summary().persons, 2);
}

TEST_F(ImportJobTest, StopRequestWritesNothing) {
  WriteTumFixture(dir_ / "tum", 3);
  const std::string before = ReadFileBytes(project_);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(RunImport(Options({dir_ / "tum"}), progress_, stop.get_token()), Cancelled);
  EXPECT_EQ(ReadFileBytes(project_), before);
}

TEST_F(ImportJobTest, OneBadPathWritesNoneOfThem) {
  WriteTumFixture(dir_ / "good", 2);
  fs::create_directories(dir_ / "bad");
  testing::WriteFileBytes(dir_ / "bad/rgb.txt", "1.0 rgb/missing.png\n");
  testing::WriteFileBytes(dir_ / "bad/depth.txt", "1.0 depth/missing.png\n");
  EXPECT_THROW(RunImport(Options({dir_ / "good", dir_ / "bad"}), progress_), InputError);
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  EXPECT_EQ(db.Summary().recordings, 0);
}

// A folder that holds recordings stands for them; other subfolders are passed over.
TEST_F(ImportJobTest, AFolderOfRecordingsImportsEachOfThem) {
  WriteTumFixture(dir_ / "lab/b_tum", 3);
  WriteTumFixture(dir_ / "lab/a_tum", 2);
  fs::create_directories(dir_ / "lab/notes");
  testing::WriteFileBytes(dir_ / "lab/notes/readme.md", "nothing to import\n");
  const ImportResult result = RunImport(Options({dir_ / "lab"}), progress_);
  ASSERT_EQ(result.recordings.size(), 2u);
  EXPECT_EQ(result.recordings[0].path.filename(), "a_tum");
  EXPECT_EQ(result.recordings[1].path.filename(), "b_tum");
  EXPECT_EQ(result.recordings[1].frames, 3);
}

TEST_F(ImportJobTest, AFolderOfRecordingsIsAllOrNothing) {
  WriteTumFixture(dir_ / "lab/good", 2);
  fs::create_directories(dir_ / "lab/bad");
  testing::WriteFileBytes(dir_ / "lab/bad/rgb.txt", "1.0 rgb/missing.png\n");
  testing::WriteFileBytes(dir_ / "lab/bad/depth.txt", "1.0 depth/missing.png\n");
  EXPECT_THROW(RunImport(Options({dir_ / "lab"}), progress_), InputError);
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  EXPECT_EQ(db.Summary().recordings, 0);
}

// A synth output holds the same persons twice, as recordings/ and as an SRL layout in srl/: only
// recordings/ is imported.
TEST_F(ImportJobTest, ASynthOutputImportsItsRecordingsNotItsSrlLayout) {
  const fs::path out = dir_ / "synth_out";
  WriteTumFixture(out / "recordings/one", 2);
  WriteTumFixture(out / "recordings/two", 3);
  fs::create_directories(out / "srl");
  testing::WriteFileBytes(out / "srl/groundtruth.txt", "1 male 30 0 0 0 0 0 0 1 0 1\n");
  testing::WriteFileBytes(out / "synth.json", "{}\n");
  const ImportResult result = RunImport(Options({out}), progress_);
  ASSERT_EQ(result.recordings.size(), 2u);
  EXPECT_EQ(result.recordings[0].path, out / "recordings/one");
  EXPECT_EQ(result.recordings[1].path, out / "recordings/two");
}

TEST_F(ImportJobTest, AFolderWithoutRecordingsIsOneError) {
  fs::create_directories(dir_ / "lab/empty");
  fs::create_directories(dir_ / "lab/notes");
  testing::WriteFileBytes(dir_ / "lab/notes/readme.md", "nothing\n");
  try {
    RunImport(Options({dir_ / "lab"}), progress_);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot tell the recording format"), std::string::npos)
        << e.what();
  }
}

TEST_F(ImportJobTest, AClashWhileWritingLeavesEveryRecordingUnwritten) {
  WriteTesseraFixture(dir_ / "ours", 2);
  WriteTesseraFixture(dir_ / "theirs", 2);
  // The same person codes from another lab's dataset: refused while the second is written.
  const fs::path json = dir_ / "theirs/recording.json";
  std::string text = ReadFileBytes(json);
  text.replace(text.find("\"tessera_fixture\""), 17, "\"another_lab\"");
  testing::WriteFileBytes(json, text);
  const std::string before = ReadFileBytes(project_);
  try {
    RunImport(Options({dir_ / "ours", dir_ / "theirs"}), progress_);
    FAIL() << "expected the clash to be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--prefix"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFileBytes(project_), before);
  RunImport(Options({dir_ / "ours"}), progress_);
  ImportOptions prefixed = Options({dir_ / "theirs"});
  prefixed.person_prefix = "lab2_";
  RunImport(prefixed, progress_);
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  EXPECT_EQ(db.Summary().recordings, 2);
  EXPECT_EQ(db.Summary().persons, 4);
}

TEST_F(ImportJobTest, OtherIntrinsicsMakeANewImportNotANoOp) {
  WriteTumFixture(dir_ / "tum", 2);
  RunImport(Options({dir_ / "tum"}), progress_);
  EXPECT_TRUE(RunImport(Options({dir_ / "tum"}), progress_).recordings[0].already_imported);
  ImportOptions other = Options({dir_ / "tum"});
  other.reader.intrinsics = Intrinsics{640, 480, 520.0, 520.0, 320.0, 240.0};
  EXPECT_FALSE(RunImport(other, progress_).recordings[0].already_imported);
}

TEST_F(ImportJobTest, SameContentTwiceInOneCallIsImportedOnce) {
  WriteTumFixture(dir_ / "tum", 2);
  const ImportResult r = RunImport(Options({dir_ / "tum", dir_ / "tum"}), progress_);
  ASSERT_EQ(r.recordings.size(), 2u);
  EXPECT_FALSE(r.recordings[0].already_imported);
  EXPECT_TRUE(r.recordings[1].already_imported);
  EXPECT_EQ(r.recordings[1].recording_id, r.recordings[0].recording_id);
}

TEST_F(ImportJobTest, NoFloorIsRefusedWithAReason) {
  WriteTumFixture(dir_ / "tum", 2);
  ImportOptions o = Options({dir_ / "tum"});
  o.floor_fit.max_height_m = 0.5;  // the fixture's sensor is at 1.1 m: no plausible floor
  try {
    RunImport(o, progress_);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("floor"), std::string::npos) << e.what();
  }
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  EXPECT_EQ(db.Summary().recordings, 0);
}

TEST_F(ImportJobTest, RealGrabberFrameImportsAsOneFrameOnTheCarpet) {
  TESSERA_REQUIRE_REALDATA(folder, "pcl-grabber");
  const ImportResult r = RunImport(Options({folder}), progress_);
  ASSERT_EQ(r.recordings.size(), 1u);
  EXPECT_EQ(r.recordings[0].format, RecordingFormat::kGrabber);
  EXPECT_EQ(r.recordings[0].frames, 1);  // its PCD and TIFF pair are one frame
  EXPECT_EQ(r.recordings[0].extrinsics_source, "floor_fit");
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  EXPECT_NEAR((*db.Recording(r.recordings[0].recording_id).camera_to_world)(2, 3), 0.71, 0.03);
}

TEST(ImportOptionsTest, CheckNamesTheWrongOption) {
  ImportOptions o;
  EXPECT_THROW(o.Check(), InputError);
  o.paths = {"/"};
  o.person_prefix = "bad prefix!";
  try {
    o.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--prefix");
  }
}

}  // namespace
}  // namespace tessera
