#include "app/jobs/render_frame_job.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "app/jobs/import_job.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/fixtures/fixture_recordings.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

// A project p.db in `dir` with the one-frame Tessera fixture recording imported.
void ImportFixture(const std::filesystem::path& dir) {
  ProjectDatabase::Create(dir / "p.db");
  WriteTesseraFixture(dir / "tess", 1);
  ImportOptions import;
  import.project = dir / "p.db";
  import.paths = {dir / "tess"};
  NullProgress progress;
  RunImport(import, progress);
}

TEST(RenderFrameJobTest, BoxesAreDrawnOnTheRgbView) {
  testing::TempDir dir;
  ImportFixture(dir.path());

  RenderFrameOptions options;
  options.project = dir / "p.db";
  options.recording_id = 1;
  options.out = dir / "rgb.png";
  RunRenderFrame(options);
  const cv::Mat bgr = cv::imread(options.out.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  const auto detections = db.Detections(db.FrameAt(1, 0).id);
  ASSERT_FALSE(detections.empty());
  const PixelBox box = *detections[0].observation.box;
  // The box edge is drawn in yellow (R 255, G 230, B 0): OpenCV reads it back as B, G, R.
  const cv::Vec3b edge = bgr.at<cv::Vec3b>((box.y0 + box.y1) / 2, box.x0);
  EXPECT_EQ(edge, cv::Vec3b(0, 230, 255));
}

// The 3D view's cloud (docs/studio.md, The 3D view): the frame's finite points in the world
// frame, each person's points those of the export's cut-out, B around a person, and one crop.
TEST(RenderFrameJobTest, TheFramesCloudKnowsItsPersons) {
  testing::TempDir dir;
  ImportFixture(dir.path());
  const auto db = ProjectDatabase::Open(dir / "p.db", ProjectDatabase::Access::kRead);
  const RecordingRow recording = db.Recording(1);
  const FrameRow frame = db.FrameAt(1, 0);
  EXPECT_FALSE(DrawFrame(db, recording, frame).cloud.has_value());  // only when asked
  DrawFrameOptions options;
  options.with_cloud = true;
  const FramePictures pictures = DrawFrame(db, recording, frame, options);
  ASSERT_TRUE(pictures.cloud.has_value());
  const FrameCloud& cloud = *pictures.cloud;
  ASSERT_EQ(pictures.detections.size(), 2u);
  ASSERT_EQ(cloud.person.size(), cloud.points.size());
  ASSERT_EQ(cloud.colours.size(), 2u);
  EXPECT_GT(cloud.points.size(), 100000u);  // 512 x 424, the background included
  for (size_t k = 0; k < 2; ++k) {
    const Eigen::Vector3d centroid = *pictures.detections[k].observation.centroid_world;
    size_t mine = 0;
    for (size_t i = 0; i < cloud.points.size(); ++i) {
      if (cloud.person[i] != static_cast<int16_t>(k)) continue;
      ++mine;
      const float* p = &cloud.points.xyz[3 * i];
      // A person's points are around their axis and above the floor.
      EXPECT_LT(std::hypot(double{p[0]} - centroid.x(), double{p[1]} - centroid.y()), 0.9);
      EXPECT_GT(p[2], 0.0f);
    }
    EXPECT_GT(mine, 500u) << "person " << k;
    const auto b = ParentVolumeOf(pictures.detections[k], cloud, cloud.colours[k]);
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(b->segments(), 12u);
  }

  const std::string person = pictures.detections[0].person_code;
  const auto crop = PersonCropCloud(db, 1, 0, person);
  ASSERT_TRUE(crop.has_value());
  EXPECT_TRUE(crop->crop_frame);
  EXPECT_GT(crop->points.size(), 500u);
  float min_z = 1e9f, max_z = 0.0f;
  for (size_t i = 2; i < crop->points.xyz.size(); i += 3) {
    min_z = std::min(min_z, crop->points.xyz[i]);
    max_z = std::max(max_z, crop->points.xyz[i]);
  }
  EXPECT_NEAR(min_z, 0.0f, 0.1f);  // the crop frame: feet at z = 0
  EXPECT_NEAR(max_z, 1.8f, 0.1f);  // the fixture's first person is 1.80 m tall
  EXPECT_FALSE(PersonCropCloud(db, 1, 0, "nobody").has_value());
}

TEST(RenderFrameJobTest, OptionsAreChecked) {
  RenderFrameOptions options;
  options.out = "frame.jpg";
  EXPECT_THROW(options.Check(), InputError);
  EXPECT_THROW(ParseFrameView("top"), InputError);
}

}  // namespace
}  // namespace tessera
