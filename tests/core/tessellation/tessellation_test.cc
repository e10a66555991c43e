#include "core/tessellation/tessellation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

namespace tessera {
namespace {

const Tessellation* Find(const TessellationSet& set, const std::array<int64_t, 3>& size_um,
                         bool offset) {
  for (const Tessellation& t : set.tessellations) {
    if (t.size_um == size_um && t.offset == offset) return &t;
  }
  return nullptr;
}

std::vector<Voxel> VoxelsOf(const TessellationSet& set, const Tessellation& t) {
  const auto first = set.voxels.begin() + static_cast<std::ptrdiff_t>(t.first_voxel);
  return {first, first + static_cast<std::ptrdiff_t>(t.voxel_count)};
}

// Sample coordinates of one axis inside [lo, hi]: both faces, every cut plane inside and every
// midpoint between neighbouring planes, so that each cell and each face is hit.
std::vector<double> Samples(std::vector<double> planes, double lo, double hi) {
  planes.push_back(lo);
  planes.push_back(hi);
  std::vector<double> inside;
  for (const double p : planes) {
    if (p >= lo && p <= hi) inside.push_back(p);
  }
  std::sort(inside.begin(), inside.end());
  inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
  std::vector<double> samples = inside;
  for (std::size_t i = 0; i + 1 < inside.size(); ++i) {
    samples.push_back((inside[i] + inside[i + 1]) / 2);
  }
  return samples;
}

TEST(Tessellation, PaperProportionSetHas37DistinctPermutations) {
  const std::vector<Proportion> p = PaperProportions();
  std::set<std::array<int, 3>> distinct;
  for (const Proportion& c : p) distinct.insert({c.w, c.d, c.h});
  EXPECT_EQ(p.size(), 37u);
  EXPECT_EQ(distinct.size(), 37u);
  EXPECT_EQ(PaperScalesMicrometres().size(), 8u);
}

// The count for the defaults, pinned (docs/tessellations.md explains why it is not the paper's
// 134): B = 0.6 × 0.6 × 1.8 m, θ = 0.1 m give 30 valid sizes.
TEST(Tessellation, DefaultCountIsPinned) {
  const TessellationSet set = GenerateTessellations();
  EXPECT_EQ(set.tessellations.size(), 60u);
  EXPECT_EQ(set.voxels.size(), 12373u);
  std::set<std::array<int64_t, 3>> sizes;
  for (const Tessellation& t : set.tessellations) sizes.insert(t.size_um);
  EXPECT_EQ(sizes.size(), 30u);
  for (std::size_t i = 0; i < set.tessellations.size(); ++i) {
    const Tessellation& t = set.tessellations[i];
    EXPECT_EQ(t.index, static_cast<int>(i));
    EXPECT_EQ(t.offset, i % 2 == 1) << "regular, then its offset copy";
    EXPECT_EQ(t.size_um, set.tessellations[i - i % 2].size_um);
  }
}

// In doubles the voxel height 0.3 · 3 is 0.8999999999999999 and 1.8 divided by it is
// 2.0000000000000004, so a floating ceiling division finds a third cell and a 0.9 m remainder and
// rejects an exact fit: the integer test must accept it.
TEST(Tessellation, ValidityTestIsExact) {
  ASSERT_EQ(std::ceil(1.8 / (0.3 * 3.0)), 3.0) << "the floating pitfall this test is about";
  EXPECT_TRUE(IsValidVoxelSize({600'000, 600'000, 1'800'000}, {300'000, 300'000, 900'000}, 1));
  EXPECT_EQ(CeilRemainder(1'800'000, 600'000), 0);
  EXPECT_EQ(CeilRemainder(1'800'000, 125'000), 75'000);
  EXPECT_EQ(CeilRemainder(600'000, 800'000), 200'000);
  EXPECT_TRUE(IsValidVoxelSize({600'000, 600'000, 1'800'000}, {600'000, 600'000, 600'000}, 1));
  EXPECT_FALSE(IsValidVoxelSize({600'000, 600'000, 1'800'000}, {600'000, 600'000, 600'000}, 0))
      << "the paper's test is strict: θ = 0 admits nothing";

  TessellationOptions exact;
  exact.theta = 0.000001;  // one micrometre: exact tilings only
  const TessellationSet set = GenerateTessellations(exact);
  EXPECT_EQ(set.tessellations.size(), 52u);
  const Tessellation* cube = Find(set, {600'000, 600'000, 600'000}, false);
  ASSERT_NE(cube, nullptr);
  EXPECT_EQ(cube->cells, (std::array<int, 3>{1, 1, 3}));
  EXPECT_EQ(cube->voxel_count, 3u);
  const Tessellation* pillar = Find(set, {300'000, 300'000, 900'000}, false);
  ASSERT_NE(pillar, nullptr);
  EXPECT_EQ(pillar->cells, (std::array<int, 3>{2, 2, 2}));
  for (const Tessellation& t : set.tessellations) {
    EXPECT_EQ(t.protrusion_um, (std::array<int64_t, 3>{0, 0, 0}));
  }
}

TEST(Tessellation, EveryVoxelIsInsideBWithinTolerance) {
  const TessellationSet set = GenerateTessellations();
  const TessellationOptions& o = set.options;
  for (const Tessellation& t : set.tessellations) {
    for (std::size_t a = 0; a < 3; ++a) EXPECT_LT(t.protrusion_um[a], 100'000);
  }
  // In x and y the grid is centred, so it protrudes by under θ/2 on each side; in z only upwards.
  for (const Voxel& v : set.voxels) {
    EXPECT_GT(v.x0, -o.box_depth / 2 - o.theta / 2);
    EXPECT_LT(v.x1, o.box_depth / 2 + o.theta / 2);
    EXPECT_GT(v.y0, -o.box_width / 2 - o.theta / 2);
    EXPECT_LT(v.y1, o.box_width / 2 + o.theta / 2);
    EXPECT_GE(v.z0, 0.0);
    EXPECT_LT(v.z1, o.box_height + o.theta);
    EXPECT_LT(v.x0, v.x1);
    EXPECT_LT(v.y0, v.y1);
    EXPECT_LT(v.z0, v.z1);
    // Every voxel reaches into B (cells outside it are dropped).
    EXPECT_LT(v.x0, o.box_depth / 2);
    EXPECT_LT(v.y0, o.box_width / 2);
    EXPECT_LT(v.z0, o.box_height);
  }
}

// Regular cells are n_w × n_d × n_h full voxels face to face; with the offset copies, every point
// of the closed B (faces, edges and cut planes included) lies in exactly one voxel of each
// tessellation.
TEST(Tessellation, EachTessellationPartitionsTheClosedBox) {
  const TessellationSet set = GenerateTessellations();
  const TessellationOptions& o = set.options;
  for (const Tessellation& t : set.tessellations) {
    const std::vector<Voxel> voxels = VoxelsOf(set, t);
    if (!t.offset) {
      ASSERT_EQ(voxels.size(), static_cast<std::size_t>(t.cells[0] * t.cells[1] * t.cells[2]));
      for (const Voxel& v : voxels) {
        EXPECT_NEAR(v.x1 - v.x0, t.size[1], 1e-12);
        EXPECT_NEAR(v.y1 - v.y0, t.size[0], 1e-12);
        EXPECT_NEAR(v.z1 - v.z0, t.size[2], 1e-12);
      }
    }
    std::vector<double> xs, ys, zs;
    for (const Voxel& v : voxels) {
      xs.insert(xs.end(), {v.x0, v.x1});
      ys.insert(ys.end(), {v.y0, v.y1});
      zs.insert(zs.end(), {v.z0, v.z1});
    }
    xs = Samples(xs, -o.box_depth / 2, o.box_depth / 2);
    ys = Samples(ys, -o.box_width / 2, o.box_width / 2);
    zs = Samples(zs, 0, o.box_height);
    for (const double x : xs) {
      for (const double y : ys) {
        for (const double z : zs) {
          int hits = 0;
          for (const Voxel& v : voxels) hits += v.Contains(x, y, z) ? 1 : 0;
          ASSERT_EQ(hits, 1) << "tessellation " << t.index << " at " << x << "," << y << "," << z;
        }
      }
    }
  }
}

// The offset copy: per axis a half cell, n − 1 full cells shifted by half a voxel, a half cell.
TEST(Tessellation, OffsetCopyHoldsTheDocumentedCells) {
  const TessellationSet set = GenerateTessellations();
  // w = 0.2 (y), d = 0.2 (x), h = 0.3 (z): 3 × 3 × 6 regular cells, an exact fit.
  const Tessellation* t = Find(set, {200'000, 200'000, 300'000}, true);
  ASSERT_NE(t, nullptr);
  const std::vector<Voxel> v = VoxelsOf(set, *t);
  ASSERT_EQ(v.size(), 4u * 4u * 7u);
  // x fastest: the first four voxels run along x at the bottom left corner.
  const std::array<double, 5> x_planes = {-0.3, -0.2, 0.0, 0.2, 0.3};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(v[i].x0, x_planes[i]);
    EXPECT_DOUBLE_EQ(v[i].x1, x_planes[i + 1]);
    EXPECT_DOUBLE_EQ(v[i].y0, -0.3);
    EXPECT_DOUBLE_EQ(v[i].y1, -0.2);
    EXPECT_DOUBLE_EQ(v[i].z0, 0.0);
    EXPECT_DOUBLE_EQ(v[i].z1, 0.15);
    EXPECT_EQ(v[i].closed_x1, i == 3);
  }
  EXPECT_DOUBLE_EQ(v.back().z0, 1.65);
  EXPECT_DOUBLE_EQ(v.back().z1, 1.8);
  EXPECT_TRUE(v.back().closed_z1);

  // h = 0.125: 15 cells reach 1.875 m; the offset copy's top half cell [1.8125, 1.875] lies above
  // B and is dropped, so the cell below it, reaching past B's top, is the closed one.
  const Tessellation* tall = Find(set, {100'000, 100'000, 125'000}, true);
  ASSERT_NE(tall, nullptr);
  EXPECT_EQ(tall->protrusion_um[2], 75'000);
  EXPECT_EQ(tall->voxel_count, 7u * 7u * 15u);
  const Voxel& top = set.voxels[tall->first_voxel + tall->voxel_count - 1];
  EXPECT_DOUBLE_EQ(top.z0, 1.6875);
  EXPECT_DOUBLE_EQ(top.z1, 1.8125);
  EXPECT_TRUE(top.closed_z1);

  // One cell on every axis (the voxel is B): the offset copy cuts B into its eight octants.
  const Tessellation* whole = Find(set, {600'000, 600'000, 1'800'000}, true);
  ASSERT_NE(whole, nullptr);
  ASSERT_EQ(whole->voxel_count, 8u);
  const Voxel& first = set.voxels[whole->first_voxel];
  EXPECT_DOUBLE_EQ(first.x0, -0.3);
  EXPECT_DOUBLE_EQ(first.x1, 0.0);
  EXPECT_DOUBLE_EQ(first.z1, 0.9);
}

TEST(Tessellation, ProtrudingGridIsCentredInXAndY) {
  const TessellationSet set = GenerateTessellations();
  // w = 0.1, d = 0.125: 5 cells of 0.125 m span 0.625 m in x, 12.5 mm beyond each side of B.
  const Tessellation* t = Find(set, {100'000, 125'000, 100'000}, false);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->protrusion_um[1], 25'000);
  const Voxel& first = set.voxels[t->first_voxel];
  EXPECT_DOUBLE_EQ(first.x0, -0.3125);
  EXPECT_DOUBLE_EQ(set.voxels[t->first_voxel + 4].x1, 0.3125);
  EXPECT_DOUBLE_EQ(first.y0, -0.3);
}

TEST(Tessellation, OtherBoxesAndTolerances) {
  TessellationOptions options;
  options.box_width = 0.8;
  options.box_depth = 0.8;
  options.theta = 0.15;
  EXPECT_EQ(GenerateTessellations(options).tessellations.size(), 70u);
}

TEST(Tessellation, BadOptionsAreRefused) {
  EXPECT_THROW(CheckBox(0, 0.6, 1.8), std::invalid_argument);
  EXPECT_THROW(CheckBox(0.6, -0.6, 1.8), std::invalid_argument);
  EXPECT_THROW(CheckBox(0.6, 0.6, std::nan("")), std::invalid_argument);
  EXPECT_THROW(CheckBox(0.6, 0.6, 3.5), std::invalid_argument);
  EXPECT_THROW(CheckBox(0.6000001, 0.6, 1.8), std::invalid_argument);
  EXPECT_NO_THROW(CheckBox(0.625, 0.000001, 3));
  EXPECT_THROW(CheckTheta(0), std::invalid_argument);
  EXPECT_THROW(CheckTheta(1.5), std::invalid_argument);
  TessellationOptions options;
  options.scales_um = {100'001};
  EXPECT_THROW(GenerateTessellations(options), std::invalid_argument);
}

}  // namespace
}  // namespace tessera
