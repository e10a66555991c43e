// `tessera features`: the 30 voxel features of a PCD cloud, checked against an independent numpy
// computation (tests/app/check_features.py), on bad input, and on the real SRL cloud.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "io/pcd/pcd_file.h"
#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;

class CliFeatures : public ::testing::Test {
 protected:
  // 300 random coloured points in the unit cube, as a binary PCD and as text for the check.
  void SetUp() override {
    std::mt19937 random(11);
    std::uniform_real_distribution<float> coordinate(0.0f, 1.0f);
    std::uniform_int_distribution<int> channel(0, 255);
    PointCloud cloud;
    std::ofstream text(points_);
    for (int i = 0; i < 300; ++i) {
      const float p[3] = {coordinate(random), coordinate(random), coordinate(random)};
      const uint8_t c[3] = {static_cast<uint8_t>(channel(random)),
                            static_cast<uint8_t>(channel(random)),
                            static_cast<uint8_t>(channel(random))};
      cloud.xyz.insert(cloud.xyz.end(), p, p + 3);
      cloud.rgb.insert(cloud.rgb.end(), c, c + 3);
      char line[128];
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g %d %d %d\n", static_cast<double>(p[0]),
                    static_cast<double>(p[1]), static_cast<double>(p[2]), c[0], c[1], c[2]);
      text << line;
    }
    cloud.width = 300;
    cloud.height = 1;
    WritePcd(pcd_, cloud, PcdEncoding::kBinary);
  }

  CliRun Features(const std::string& args) {
    return RunTessera("features '" + pcd_.string() + "' " + args);
  }

  TempDir dir_;
  fs::path pcd_ = dir_ / "cloud.pcd";
  fs::path points_ = dir_ / "cloud.txt";
};

TEST_F(CliFeatures, JsonAgreesWithNumpy) {
  const CliRun run = Features("--voxel 0.2,0.1,0.25,0.8,0.7,0.9 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result["points"], 300);
  EXPECT_GT(result["points_in_voxel"].get<int>(), 20);
  ASSERT_EQ(result["features"].size(), 30u);
  EXPECT_EQ(result["features"][0], result["points_in_voxel"]);
  EXPECT_EQ(result["names"][2], "sphericity");
  const fs::path out = dir_ / "features.json";
  std::ofstream(out) << run.out;
  const std::string check = "/usr/bin/python3 '" +
                            SourcePath("tests/app/check_features.py").string() + "' '" +
                            points_.string() + "' '" + out.string() + "'";
  EXPECT_EQ(std::system(check.c_str()), 0) << check;
}

TEST_F(CliFeatures, FewPointsAreNullAndMissing) {
  const CliRun json = Features("--voxel 0.5,0.5,0.5,0.51,0.51,0.51 --json");
  ASSERT_EQ(json.status, 0) << json.err;
  const auto result = nlohmann::json::parse(json.out);
  EXPECT_LT(result["points_in_voxel"].get<int>(), 4);
  for (const auto& value : result["features"]) EXPECT_TRUE(value.is_null());
  const CliRun text = Features("--voxel 0.5,0.5,0.5,0.51,0.51,0.51");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(Lines(text.out), 31);
  EXPECT_NE(text.out.find("f9   residual_planarity   missing\n"), std::string::npos) << text.out;
}

TEST_F(CliFeatures, TextHasOneLinePerFeature) {
  const CliRun run = Features("--voxel 0,0,0,1,1,1");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(Lines(run.out), 31);
  EXPECT_EQ(run.out.rfind("300 of 300 points in the voxel\n", 0), 0u) << run.out;
  EXPECT_NE(run.out.find("f2   density              1\n"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("missing"), std::string::npos);
}

TEST_F(CliFeatures, BadInputIsOneLine) {
  ExpectInputError(Features("--voxel 0,0,0,1,1"), "--voxel");
  ExpectInputError(Features("--voxel 0,0,0,1,1,x"), "--voxel");
  ExpectInputError(Features("--voxel 0,0,0,1,1,1,"), "--voxel");
  ExpectInputError(Features("--voxel 1,0,0,1,1,1"), "--voxel");
  ExpectInputError(Features("--voxel 0,0,0,1,1,nan"), "--voxel");
  ExpectInputError(Features("--voxel -1500,0,0,1500,1,1"), "--voxel");  // beyond the grid's range
  ExpectInputError(Features(""), "--voxel");
  ExpectInputError(
      RunTessera("features '" + (dir_ / "none.pcd").string() + "' --voxel 0,0,0,1,1,1"),
      "none.pcd");
  const fs::path junk = dir_ / "junk.pcd";
  std::ofstream(junk) << "not a point cloud\n";
  ExpectInputError(RunTessera("features '" + junk.string() + "' --voxel 0,0,0,1,1,1"), "junk.pcd");
}

TEST(CliFeaturesRealData, SrlTestCloud) {
  TESSERA_REQUIRE_REALDATA(pcd, "srl/test_cloud.pcd");
  const CliRun run =
      RunTessera("features '" + pcd.string() + "' --voxel -1,-1,-0.5,1,1,2.5 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result["points"], 13571);
  EXPECT_EQ(result["points_in_voxel"], 13571);
  const auto& f = result["features"];
  for (const auto& value : f) ASSERT_FALSE(value.is_null());
  EXPECT_DOUBLE_EQ(f[1].get<double>(), 1.0);
  EXPECT_GT(f[11].get<double>(), 1.4);  // a standing adult
  EXPECT_LT(f[11].get<double>(), 2.1);
  EXPECT_GT(f[4].get<double>(), 0.5);  // a person is a tall, thin shape
  // The head alone: a small, roundish voxel with fewer points.
  const CliRun head =
      RunTessera("features '" + pcd.string() + "' --voxel -0.3,-0.3,1.5,0.3,0.3,2.5 --json");
  ASSERT_EQ(head.status, 0) << head.err;
  const auto h = nlohmann::json::parse(head.out);
  EXPECT_GT(h["points_in_voxel"].get<int>(), 100);
  EXPECT_LT(h["features"][1].get<double>(), 0.3);
}

}  // namespace
}  // namespace tessera::testing
