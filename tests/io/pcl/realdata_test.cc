// Tests on the real files of ../shared/realdata (skipped when the folder is absent).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/geometry/backprojection.h"
#include "core/geometry/floor_fit.h"
#include "io/pcd/pcd_file.h"
#include "io/pcl/srl_files.h"
#include "io/pcl/srl_splits.h"
#include "io/readers/format_readers.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

double Median(std::vector<float> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                   values.end());
  return static_cast<double>(values[values.size() / 2]);
}

TEST(RealSrl, TestCloudHasItsPointsColoursAndCentre) {
  TESSERA_REQUIRE_REALDATA(path, "srl/test_cloud.pcd");
  const PcdHeader header = ReadPcdHeader(path);
  EXPECT_EQ(header.encoding, PcdEncoding::kBinary);
  EXPECT_FALSE(header.IsOrganized());
  const PointCloud cloud = ReadPcd(path);
  ASSERT_EQ(cloud.size(), 13571u);
  ASSERT_TRUE(cloud.HasColour());
  std::vector<float> x, y, z;
  for (size_t i = 0; i < cloud.size(); ++i) {
    x.push_back(cloud.xyz[3 * i]);
    y.push_back(cloud.xyz[3 * i + 1]);
    z.push_back(cloud.xyz[3 * i + 2]);
  }
  EXPECT_NEAR(Median(x), 0.010, 0.002);
  EXPECT_NEAR(Median(y), 0.019, 0.002);
  EXPECT_NEAR(*std::min_element(z.begin(), z.end()), 0.0, 0.1);  // feet at z = 0
  double mean[3] = {0, 0, 0};
  std::set<uint32_t> colours;
  for (size_t i = 0; i < cloud.size(); ++i) {
    for (int c = 0; c < 3; ++c) mean[c] += cloud.rgb[3 * i + static_cast<size_t>(c)];
    colours.insert(uint32_t{cloud.rgb[3 * i]} << 16 | uint32_t{cloud.rgb[3 * i + 1]} << 8 |
                   cloud.rgb[3 * i + 2]);
  }
  for (double& m : mean) m /= static_cast<double>(cloud.size());
  std::cout << "SRL test cloud: median x " << Median(x) << ", y " << Median(y) << ", height "
            << *std::max_element(z.begin(), z.end()) << " m, mean R G B " << mean[0] << " "
            << mean[1] << " " << mean[2] << ", " << colours.size() << " distinct colours\n";
  EXPECT_GT(colours.size(), 1000u);
}

TEST(RealSrl, GroundtruthHasTheDatasetsCounts) {
  TESSERA_REQUIRE_REALDATA(path, "srl/groundtruth.txt");
  const std::vector<srl::GroundtruthRow> rows = srl::ReadGroundtruth(path);
  ASSERT_EQ(rows.size(), 137u);
  std::map<std::string, int> positives;
  std::vector<double> male, long_hair;
  for (const srl::GroundtruthRow& row : rows) {
    for (const auto& [attribute, value] : row.attributes) {
      positives[attribute] += value;
      if (attribute == "gender") male.push_back(value);
      if (attribute == "long_hair") long_hair.push_back(value);
    }
  }
  EXPECT_EQ(positives["gender"], 68);
  EXPECT_EQ(positives["jacket"], 20);
  EXPECT_EQ(positives["long_sleeves"], 60);
  EXPECT_EQ(positives["long_hair"], 70);
  EXPECT_EQ(positives["long_trousers"], 111);
  // Pearson correlation of male and long hair, as the README states it.
  const double n = static_cast<double>(male.size());
  const double mm = std::accumulate(male.begin(), male.end(), 0.0) / n;
  const double mh = std::accumulate(long_hair.begin(), long_hair.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < male.size(); ++i) {
    sxy += (male[i] - mm) * (long_hair[i] - mh);
    sxx += (male[i] - mm) * (male[i] - mm);
    syy += (long_hair[i] - mh) * (long_hair[i] - mh);
  }
  EXPECT_NEAR(sxy / std::sqrt(sxx * syy), -0.90, 0.005);
}

TEST(RealSrl, SplitListParses) {
  TESSERA_REQUIRE_REALDATA(path, "srl/example_long_hair_fold2000_train.txt");
  EXPECT_TRUE(IsSrlSplitList(path));
  const SplitList list = ReadSrlSplitList(path);
  EXPECT_EQ(list.category, "long_hair");
  EXPECT_EQ(list.seed, 2000);
  EXPECT_EQ(list.header.size(), 2u);
  ASSERT_EQ(list.entries.size(), 514u);
  EXPECT_EQ(std::count_if(list.entries.begin(), list.entries.end(),
                          [](const SplitEntry& e) { return e.label == 1; }),
            257);
  EXPECT_EQ(list.entries[0].file_name, "person_093_1_2_cloud.pcd");
  EXPECT_EQ(list.entries[0].person_code, "person_093");
  EXPECT_EQ(list.entries[0].sequence, 1);
  EXPECT_EQ(list.entries[0].frame, 2);
}

TEST(RealSrl, IndexOfALayoutBuiltFromTheRealFiles) {
  TESSERA_REQUIRE_REALDATA(cloud, "srl/test_cloud.pcd");
  TESSERA_REQUIRE_REALDATA(groundtruth, "srl/groundtruth.txt");
  TESSERA_REQUIRE_REALDATA(split, "srl/example_long_hair_fold2000_train.txt");
  testing::TempDir dir;
  fs::create_directories(dir / "person_006");
  fs::copy_file(cloud, dir / "person_006" / "person_006_1_0_cloud.pcd");
  fs::copy_file(groundtruth, dir / "groundtruth.txt");
  fs::copy_file(split, dir / split.filename());
  const RecordingIndex index = IndexSrl(dir.path(), {});
  ASSERT_EQ(index.frames.size(), 1u);
  EXPECT_EQ(ReadPcd(dir.path() / index.frames[0].cloud).size(), 13571u);
  ASSERT_EQ(index.reference_labels.size(), 7u);
  EXPECT_EQ(index.reference_labels[0].attribute, "gender");
  EXPECT_EQ(index.reference_labels[0].value, 0);  // person 6 is female
  ASSERT_EQ(index.split_lists.size(), 1u);
  EXPECT_EQ(index.split_lists[0].entries.size(), 514u);
}

// The grabber frame's depth TIFF back-projected with its XML must give its own PCD.
TEST(RealGrabber, DepthAndXmlBackProjectToThePcd) {
  TESSERA_REQUIRE_REALDATA(folder, "pcl-grabber");
  const RecordingIndex index = IndexGrabber(folder, {});
  ASSERT_EQ(index.frames.size(), 1u);
  const FrameEntry& frame = index.frames[0];
  ASSERT_FALSE(frame.cloud.empty());
  ASSERT_FALSE(frame.depth.empty());
  ASSERT_FALSE(frame.rgb.empty());
  ASSERT_TRUE(index.intrinsics.has_value());
  EXPECT_EQ(index.intrinsics->fx, 525.0);
  EXPECT_EQ(index.intrinsics->cx, 320.0);
  EXPECT_EQ(index.intrinsics->cy, 240.0);
  EXPECT_EQ(index.intrinsics->width, 640);
  EXPECT_DOUBLE_EQ(index.depth_scale, 0.001);

  const cv::Mat raw = cv::imread((folder / frame.depth).string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  cv::Mat depth;
  raw.convertTo(depth, CV_32FC1, index.depth_scale);
  cv::Mat rgb = cv::imread((folder / frame.rgb).string(), cv::IMREAD_COLOR);
  cv::cvtColor(rgb, rgb, cv::COLOR_BGR2RGB);  // OpenCV decodes to B, G, R
  const PointCloud ours = BackProject(depth, rgb, *index.intrinsics);
  const PointCloud theirs = ReadPcd(folder / frame.cloud);
  ASSERT_EQ(theirs.width, 640);
  ASSERT_EQ(theirs.height, 480);
  ASSERT_EQ(ours.size(), theirs.size());
  double worst = 0.0;
  size_t both = 0, only_one = 0, colour_differs = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    const bool a = std::isfinite(ours.xyz[3 * i + 2]);
    const bool b = std::isfinite(theirs.xyz[3 * i + 2]);
    if (a != b) ++only_one;
    for (int c = 0; c < 3; ++c) {
      const size_t k = 3 * i + static_cast<size_t>(c);
      if (ours.rgb[k] != theirs.rgb[k]) ++colour_differs;
      if (a && b) {
        worst = std::max(
            worst, std::abs(static_cast<double>(ours.xyz[k]) - static_cast<double>(theirs.xyz[k])));
      }
    }
    both += a && b;
  }
  std::cout << "grabber frame: " << both << " points finite in both, " << only_one
            << " finite in one only, largest coordinate difference " << worst * 1000.0 << " mm, "
            << colour_differs << " colour channels differ\n";
  EXPECT_GT(both, 200000u);
  EXPECT_EQ(only_one, 0u);
  EXPECT_LT(worst, 0.001);
  EXPECT_EQ(colour_differs, 0u);

  const auto estimated = EstimateIntrinsics(theirs);
  ASSERT_TRUE(estimated.has_value());
  std::cout << "intrinsics fitted to the PCD: fx " << estimated->fx << " fy " << estimated->fy
            << " cx " << estimated->cx << " cy " << estimated->cy << "\n";
  EXPECT_NEAR(estimated->fx, 525.0, 0.5);
  EXPECT_NEAR(estimated->cx, 320.0, 0.5);
  EXPECT_NEAR(estimated->cy, 240.0, 0.5);
}

// The frame looks steeply down (46 degrees) at a carpet: the default tilt limit of 60 degrees
// finds it; a limit of 30 refuses it, naming the tilt.
TEST(RealGrabber, FloorFit) {
  TESSERA_REQUIRE_REALDATA(folder, "pcl-grabber");
  const RecordingIndex index = IndexGrabber(folder, {});
  const PointCloud cloud = ReadPcd(folder / index.frames[0].cloud);
  std::string why;
  const auto fit = FitFloor(cloud, FloorFitOptions{}, &why);
  ASSERT_TRUE(fit.has_value()) << why;
  std::cout << "floor fit of the grabber frame: height " << fit->height_m << " m, pitch "
            << fit->pitch_deg << " deg, roll " << fit->roll_deg << " deg, inliers "
            << 100.0 * fit->inlier_fraction << "%\n";
  EXPECT_NEAR(fit->height_m, 0.71, 0.03);
  EXPECT_GT(fit->pitch_deg, 40.0);
  EXPECT_GT(fit->inlier_fraction, 0.5);
  FloorFitOptions level;
  level.max_tilt_deg = 30.0;
  EXPECT_FALSE(FitFloor(cloud, level, &why).has_value());
  EXPECT_NE(why.find("tilted"), std::string::npos) << why;
}

}  // namespace
}  // namespace tessera
