// f7 and f8 over columns of coordinates (the feature row's vector code, docs/PERFORMANCE.md,
// Feature rows) against the point list the definition uses: the same bits for every count
// (every incomplete last group of lanes), for ties of the rounding and for large voxels.

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <random>
#include <vector>

#include "core/features/voxel_moments.h"

namespace tessera::detail {
namespace {

struct Points {
  std::vector<int32_t> x, y, z;
  std::vector<GridPoint> list;
};

Points RandomPoints(size_t n, int32_t bound, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int32_t> coordinate(-bound, bound);
  Points p;
  for (size_t k = 0; k < n; ++k) {
    p.x.push_back(coordinate(rng));
    p.y.push_back(coordinate(rng));
    p.z.push_back(coordinate(rng));
    p.list.push_back({p.x.back(), p.y.back(), p.z.back()});
  }
  return p;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameBits(const Points& p, int64_t bound, const std::array<double, 3>& mean,
                    const std::array<double, 3>& median) {
  std::array<double, 30> expected{}, actual{};
  expected[5] = actual[5] = 12345.678;  // f6, which f7 divides by
  PointFeatures(p.list, mean, median, kPointFeatureBits, expected.data());
  PointFeatures(PointColumns{p.x.data(), p.y.data(), p.z.data(), p.x.size(), bound}, mean, median,
                kPointFeatureBits, actual.data());
  EXPECT_TRUE(SameBits(expected[6], actual[6])) << expected[6] << " against " << actual[6];
  EXPECT_TRUE(SameBits(expected[7], actual[7])) << expected[7] << " against " << actual[7];
}

TEST(PointFeatures, ColumnsGiveTheBitsOfThePointListForEveryCount) {
  for (size_t n = 1; n <= 41; ++n) {
    SCOPED_TRACE(n);
    const int32_t bound = 1 << 19;
    ExpectSameBits(RandomPoints(n, bound, static_cast<uint32_t>(n)), bound,
                   {123.25, -4567.75, 89.125}, {-3.5, 17.0, 250000.5});
  }
}

TEST(PointFeatures, TiesOfTheRoundingGoToEvenInBoth) {
  // Halves on two axes make every squared distance end in .5: the rounding's ties.
  const int32_t bound = 1000;
  ExpectSameBits(RandomPoints(64, bound, 7), bound, {0.5, 0.5, 0.0}, {0.5, -0.5, 0.0});
}

TEST(PointFeatures, VoxelsTooLargeForTheVectorCodeGiveTheSameBits) {
  const int32_t bound = (1 << 30) - 1;
  ExpectSameBits(RandomPoints(23, bound, 3), bound, {1e8, -2e8, 3.5}, {0.0, 0.5, -1e9});
}

}  // namespace
}  // namespace tessera::detail
