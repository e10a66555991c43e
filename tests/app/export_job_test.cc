// The export job on the tiny synthetic project (made by the tiny_project CTest fixture).
#include "app/jobs/export_job.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "app/jobs/labels_job.h"
#include "core/util/error.h"
#include "io/dataset/dataset_file.h"
#include "io/readers/recording.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ReadFileBytes;
using testing::TempDir;

const fs::path kTiny = TESSERA_TINY_PROJECT_DIR;

class ExportJob : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kTiny / "complete")) GTEST_FAIL() << "the tiny_project fixture did not run";
    // A copy, so a test that changes the project leaves the fixture alone.
    fs::copy_file(kTiny / "project.db", project_);
  }
  ExportOptions Options(const std::string& name) const {
    ExportOptions options;
    options.project = project_;
    options.out = dir_ / name;
    return options;
  }
  ExportResult Export(const ExportOptions& options) {
    NullProgress progress;
    return RunExport(options, progress);
  }

  TempDir dir_;
  fs::path project_ = dir_ / "project.db";
};

double Median(std::vector<float> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                   values.end());
  return static_cast<double>(values[values.size() / 2]);
}

TEST_F(ExportJob, SamplesAreCentredCropsWithThePersonsLabels) {
  const ExportResult result = Export(Options("all.h5"));
  const DatasetReader reader = DatasetReader::Open(dir_ / "all.h5");
  const DatasetContents& c = reader.contents();
  ASSERT_EQ(static_cast<int64_t>(c.samples.size()), result.samples);
  EXPECT_EQ(result.samples + result.skipped_empty, result.plan.detections);
  EXPECT_GT(result.samples, 100);
  ASSERT_EQ(c.offsets.size(), c.samples.size() + 1);
  EXPECT_EQ(c.offsets.back(), static_cast<uint64_t>(result.points));

  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  const auto labels = ComputeProjectLabels(db, {});
  ASSERT_EQ(c.header.attributes.size(), labels.size());
  for (size_t a = 0; a < labels.size(); ++a) {
    for (size_t i = 0; i < c.samples.size(); ++i) {
      const auto& persons = labels[a].persons;
      const auto it = std::find_if(persons.begin(), persons.end(), [&](const PersonLabel& p) {
        return p.person == c.samples[i].person;
      });
      ASSERT_NE(it, persons.end());
      EXPECT_EQ(c.sample_labels[a][i], it->label) << labels[a].attribute << " sample " << i;
    }
  }
  int whole_bodies = 0;
  for (size_t i = 0; i < c.samples.size(); i += 7) {
    const PointCloud cloud = reader.Cloud(i);
    ASSERT_GT(cloud.size(), 100u);
    std::vector<float> x, y, z;
    for (size_t p = 0; p < cloud.size(); ++p) {
      x.push_back(cloud.xyz[3 * p]);
      y.push_back(cloud.xyz[3 * p + 1]);
      z.push_back(cloud.xyz[3 * p + 2]);
    }
    // The median is taken before the turn about z, which moves the medians of x and y a little.
    EXPECT_NEAR(Median(x), 0.0, 0.05) << i;
    EXPECT_NEAR(Median(y), 0.0, 0.05) << i;
    const float lowest = *std::min_element(z.begin(), z.end());
    EXPECT_GE(lowest, 0.0f);
    // Feet at z = 0 (less the floor margin) whenever the whole body is in view.
    if (c.samples[i].visible_fraction > 0.98) {
      EXPECT_LT(lowest, 0.08f) << i;
      ++whole_bodies;
    }
    EXPECT_TRUE(c.samples[i].from_mask);
  }
  EXPECT_GT(whole_bodies, 3);
  const DatasetSample with_crops = reader.WithCrops(0);
  EXPECT_EQ(with_crops.crop_rgb.rows, kCropHeight);
  EXPECT_EQ(with_crops.crop_rgb.cols, kCropWidth);
  EXPECT_GT(cv::countNonZero(with_crops.crop_mask), 500);
}

TEST_F(ExportJob, TheFileIsTheSameWhateverTheThreads) {
  ExportOptions one = Options("one.h5");
  one.sequence_kinds = {"home"};
  one.threads = 1;
  ExportOptions two = Options("two.h5");
  two.sequence_kinds = {"home"};
  two.threads = 2;
  Export(one);
  Export(two);
  EXPECT_EQ(ReadFileBytes(dir_ / "one.h5"), ReadFileBytes(dir_ / "two.h5"));
}

TEST_F(ExportJob, FrameStepsFiltersAndAttributesAreRecorded) {
  ExportOptions all = Options("all.h5");
  all.sequence_kinds = {"home"};
  const ExportResult full = Export(all);
  ExportOptions some = Options("some.h5");
  some.sequence_kinds = {"home"};
  some.frame_steps["home"] = 3;
  some.min_distance = 2.0;
  some.attributes = {"gender", "long_hair"};
  const ExportResult part = Export(some);
  EXPECT_LT(part.frames, full.frames / 2);
  EXPECT_GE(part.frames, 1);

  const DatasetReader reader = DatasetReader::Open(dir_ / "some.h5");
  const DatasetContents& c = reader.contents();
  EXPECT_EQ(c.header.attributes, (std::vector<std::string>{"gender", "long_hair"}));
  for (const DatasetSample& s : c.samples) {
    EXPECT_EQ(s.sequence_kind, "home");
    EXPECT_EQ(s.frame % 3, 0) << s.frame;  // the recording's frames are numbered from 0
    EXPECT_GE(s.distance, 2.0);
  }
  const auto options = nlohmann::json::parse(c.header.export_options_json);
  EXPECT_EQ(options["frame_steps"]["home"], 3);
  EXPECT_EQ(options["min_distance"], 2.0);
}

TEST_F(ExportJob, BlurredFacesChangeOnlyTheHeadsColours) {
  ExportOptions plain = Options("plain.h5");
  plain.sequence_kinds = {"srl_1"};
  ExportOptions blurred = Options("blurred.h5");
  blurred.sequence_kinds = {"srl_1"};
  blurred.blur_faces = true;
  Export(plain);
  Export(blurred);
  const DatasetReader a = DatasetReader::Open(dir_ / "plain.h5");
  const DatasetReader b = DatasetReader::Open(dir_ / "blurred.h5");
  ASSERT_EQ(a.size(), b.size());
  const PointCloud ca = a.Cloud(0), cb = b.Cloud(0);
  ASSERT_EQ(ca.xyz, cb.xyz);
  int head_changed = 0, body_changed = 0;
  for (size_t p = 0; p < ca.size(); ++p) {
    const bool changed = !std::equal(&ca.rgb[3 * p], &ca.rgb[3 * p] + 3, &cb.rgb[3 * p]);
    if (ca.xyz[3 * p + 2] > 1.55f) head_changed += changed;
    if (ca.xyz[3 * p + 2] < 1.0f) body_changed += changed;
  }
  EXPECT_GT(head_changed, 50);
  EXPECT_EQ(body_changed, 0);
}

TEST_F(ExportJob, AStoppedExportLeavesNothing) {
  std::stop_source stop;
  stop.request_stop();
  NullProgress progress;
  EXPECT_THROW(RunExport(Options("stopped.h5"), progress, stop.get_token()), Cancelled);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_.path()), fs::directory_iterator()), 1)
      << "only the project should be left";
}

TEST_F(ExportJob, WithoutMasksThePersonIsSegmentedAroundTheDetection) {
  ExportOptions masked = Options("masked.h5");
  masked.sequence_kinds = {"srl_1"};
  Export(masked);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(project_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE detections SET mask_value = NULL", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  ExportOptions region = Options("region.h5");
  region.sequence_kinds = {"srl_1"};
  Export(region);
  const DatasetReader a = DatasetReader::Open(dir_ / "masked.h5");
  const DatasetReader b = DatasetReader::Open(dir_ / "region.h5");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_FALSE(b.contents().samples[i].from_mask);
    const double na = static_cast<double>(a.Cloud(i).size());
    const double nb = static_cast<double>(b.Cloud(i).size());
    EXPECT_NEAR(nb / na, 1.0, 0.15) << "sample " << i;
  }
}

TEST_F(ExportJob, TheSrlLayoutReadsBackAsSrl) {
  ExportOptions options = Options("srl");
  options.layout = ExportLayout::kSrl;
  options.sequence_kinds = {"srl_1", "srl_2"};
  const ExportResult result = Export(options);
  const RecordingIndex index = IndexRecording(dir_ / "srl", RecordingFormat::kSrl);
  EXPECT_EQ(static_cast<int64_t>(index.frames.size()), result.samples);
  EXPECT_FALSE(index.reference_labels.empty());
  for (const FrameEntry& entry : index.frames) {
    ASSERT_TRUE(entry.sequence);
    EXPECT_TRUE(*entry.sequence == 1 || *entry.sequence == 2);
  }
  EXPECT_FALSE(fs::exists(dir_ / "srl.partial"));
}

// A killed SRL export leaves srl.partial: refused unasked, removed with --discard-partial.
TEST_F(ExportJob, AnInterruptedSrlExportIsRemovedOnlyWhenAsked) {
  ExportOptions options = Options("srl");
  options.layout = ExportLayout::kSrl;
  options.sequence_kinds = {"srl_1"};
  fs::create_directories(dir_ / "srl.partial" / "kinect2");
  testing::WriteFileBytes(dir_ / "srl.partial" / "kinect2" / "half.pcd", "half");
  try {
    Export(options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--discard-partial"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir_ / "srl.partial" / "kinect2" / "half.pcd"));
  options.discard_partial = true;
  const ExportResult result = Export(options);
  EXPECT_GT(result.samples, 0);
  EXPECT_FALSE(fs::exists(dir_ / "srl.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "srl" / ".writer"));
}

TEST_F(ExportJob, BadOptionsAreRefusedBeforeAnythingIsWritten) {
  ExportOptions options = Options("x.h5");
  options.attributes = {"no_such_attribute"};
  EXPECT_THROW(Export(options), InputError);
  options = Options("x.h5");
  options.recordings = {999};
  EXPECT_THROW(Export(options), InputError);
  options = Options("x.h5");
  options.frame_steps["home"] = 0;
  EXPECT_THROW(Export(options), InputError);
  options = Options("missing/x.h5");
  EXPECT_THROW(Export(options), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
}

}  // namespace
}  // namespace tessera
