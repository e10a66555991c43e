#include "io/features/hog_table_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <opencv2/core.hpp>

#include "tests/support/test_support.h"

namespace tessera {
namespace {
namespace fs = std::filesystem;

// docs/feature_cache.md, HOG descriptors: what is written reads back bit for bit under its key
// and shape, and nothing else is taken for it.
TEST(HogTableFile, ReadsBackItsOwnKeyAndShapeOnly) {
  testing::TempDir dir;
  HogTableFile table;
  table.features.create(3, 5, CV_32F);
  cv::randu(table.features, -1.0, 1.0);
  table.features.at<float>(1, 2) = std::numeric_limits<float>::quiet_NaN();
  table.available = true;
  const fs::path path = HogTableFilePath(dir.path(), "key 1\n");
  EXPECT_EQ(path.parent_path(), dir.path());
  EXPECT_EQ(path.filename().string().rfind("hog-", 0), 0u);
  EXPECT_NE(HogTableFilePath(dir.path(), "key 2\n"), path);
  WriteHogTableFile(path, "key 1\n", table);

  const std::optional<HogTableFile> back = ReadHogTableFile(path, "key 1\n", 3, 5);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE(back->available);
  EXPECT_EQ(std::memcmp(back->features.data, table.features.data, 15 * sizeof(float)), 0);
  EXPECT_FALSE(ReadHogTableFile(path, "key 2\n", 3, 5).has_value());
  EXPECT_FALSE(ReadHogTableFile(path, "key 1\n", 4, 5).has_value());
  EXPECT_FALSE(ReadHogTableFile(path, "key 1\n", 3, 6).has_value());
  EXPECT_FALSE(ReadHogTableFile(dir / "none.f32", "key 1\n", 3, 5).has_value());
  fs::resize_file(path, fs::file_size(path) - 4);
  EXPECT_FALSE(ReadHogTableFile(path, "key 1\n", 3, 5).has_value());
}

}  // namespace
}  // namespace tessera
