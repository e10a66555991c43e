// End-to-end tests of `tessera tessellations`: the real binary, its text and JSON output, and
// one-line errors for a bad --box or --theta.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"

namespace tessera::testing {
namespace {

TEST(CliTessellations, DefaultsGiveThePinnedCount) {
  const CliRun run = RunTessera("tessellations");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out.rfind("60 tessellations, 12373 voxels", 0), 0u) << run.out;
  EXPECT_EQ(Lines(run.out), 2 + 60) << run.out;
  EXPECT_NE(run.out.find("0.3 x 0.3 x 0.9"), std::string::npos) << run.out;
}

TEST(CliTessellations, JsonHasTheCountAndTheList) {
  const CliRun run = RunTessera("tessellations --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc["count"], 60);
  EXPECT_EQ(doc["voxels"], 12373);
  EXPECT_EQ(doc["box"], nlohmann::json({0.6, 0.6, 1.8}));
  EXPECT_EQ(doc["theta"], 0.1);
  ASSERT_EQ(doc["tessellations"].size(), 60u);
  const nlohmann::json& first = doc["tessellations"][0];
  EXPECT_EQ(first["size"], nlohmann::json({0.1, 0.1, 0.1}));
  EXPECT_EQ(first["offset"], false);
  EXPECT_EQ(first["voxels"], 6 * 6 * 18);
  EXPECT_EQ(doc["tessellations"][1]["offset"], true);
  EXPECT_EQ(doc["tessellations"][1]["voxels"], 7 * 7 * 19);
  EXPECT_FALSE(first.contains("voxel_boxes"));
}

TEST(CliTessellations, BoxThetaAndVoxelList) {
  const CliRun run =
      RunTessera("tessellations --box 0.6,0.6,1.8 --theta 0.000001 --json --list-voxels");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc["count"], 52);
  const nlohmann::json& boxes = doc["tessellations"][0]["voxel_boxes"];
  ASSERT_EQ(boxes.size(), 6u * 6u * 18u);
  EXPECT_EQ(boxes[0], nlohmann::json({-0.3, -0.3, 0.0, -0.2, -0.2, 0.1}));

  const CliRun other = RunTessera("tessellations --box 0.8,0.8,1.8 --theta 0.15 --json");
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_EQ(nlohmann::json::parse(other.out)["count"], 70);
}

TEST(CliTessellations, BadBoxOrThetaIsOneLine) {
  ExpectInputError(RunTessera("tessellations --box 0.6,0.6"), "--box: '0.6,0.6' is not W,D,H");
  ExpectInputError(RunTessera("tessellations --box a,b,c"), "--box:");
  ExpectInputError(RunTessera("tessellations --box 0.6,0.6,1.8,"), "--box:");
  ExpectInputError(RunTessera("tessellations --box 0.6,0,1.8"), "--box: depth must be greater");
  ExpectInputError(RunTessera("tessellations --box 0.6,0.6,-1.8"), "--box: height");
  ExpectInputError(RunTessera("tessellations --box 0.6,0.6,9"), "--box: height");
  ExpectInputError(RunTessera("tessellations --box 0.6000001,0.6,1.8"),
                   "--box: width must be a whole number of micrometres");
  ExpectInputError(RunTessera("tessellations --box nan,0.6,1.8"), "--box: width");
  ExpectInputError(RunTessera("tessellations --theta 0"), "--theta: theta must be greater than 0");
  ExpectInputError(RunTessera("tessellations --theta -1"), "--theta:");
  ExpectInputError(RunTessera("tessellations --theta 0.1m"), "--theta: '0.1m' is not a length");
  ExpectInputError(RunTessera("tessellations --theta 2"), "--theta:");
}

}  // namespace
}  // namespace tessera::testing
