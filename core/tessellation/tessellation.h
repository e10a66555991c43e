#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types/voxel_bounds.h"

namespace tessera {

// Tessellations of the parent volume B (seed paper 000, Sec. III-A, Algorithm 1;
// docs/tessellations.md).
//
// Frame: the person crop of docs/design.md (x along the line of sight, y left, z up, feet at z = 0,
// the person's axis at x = y = 0). B is W × D × H metres: width W along y, depth D along x, height
// H along z (the paper's w, d, h order), centred on the axis in x and y and standing on z = 0:
//   B = [-D/2, D/2] × [-W/2, W/2] × [0, H]   (closed).
// Sizes, cell counts and protrusions below are in that W, D, H order; voxel boxes are in x, y, z.
//
// Exactness: all of the algorithm runs in integer micrometres (B and θ must be whole micrometres;
// the paper's voxel sizes are), so the validity test never sees rounding. In doubles it would: the
// height 0.3 · 3 is 0.8999999999999999, 1.8 over it 2.0000000000000004, and an exact fit of two
// cells would count three and be rejected.
//
// Algorithm 1: for each scale s and proportion c = (w, d, h), the voxel size is s·c; it is valid
// when rem(B_i, size_i) < θ on all three axes, with rem(a, b) = |a − ⌈a/b⌉·b| (the strict "<" of
// the paper: θ = 0 admits nothing). Sizes repeated by several (s, c) count once (the paper's set
// union). Each valid size gives two tessellations, so |T| = 2 × valid sizes:
//  - regular: n_i = ⌈B_i / size_i⌉ cells per axis, face to face. The grid's extent n_i·size_i
//    exceeds B by rem_i < θ: in x and y it is centred on the axis (protruding rem/2 on each side,
//    so left and right stay symmetric), in z it starts at the floor and protrudes above the head.
//  - offset: the same grid's cut planes moved by half a voxel on every axis, clipped to the
//    regular grid's extent: per axis a half cell, n_i − 1 full cells, a half cell (n_i + 1 cells;
//    an axis with one cell is cut in two halves). It covers exactly what the regular grid covers,
//    so it too is gapless, its voxels straddle the regular voxels' faces, and it never equals it.
// Protruding cells keep their full nominal box (they are not clipped to B: the points are, by the
// crop). A cell that lies wholly outside B except perhaps for one face (possible only at the top
// of the offset copy, when rem_h ≥ h/2) holds no point and is dropped.
//
// Voxel face semantics: cells are half-open [lo, hi) on each axis, except that the face on or
// beyond B's outer face is closed, so B's outer faces are closed and every point of the closed B
// lies in exactly one voxel of each tessellation (see Voxel::Contains).

// A proportion (w, d, h) in quarters, so the paper's 1.25 and 2.5 are whole numbers (5 and 10).
struct Proportion {
  int w = 4;
  int d = 4;
  int h = 4;
};

// The paper's scales s = 0.1, 0.2, ..., 0.8 m, in micrometres.
std::vector<int64_t> PaperScalesMicrometres();
// Every distinct permutation of the paper's 13 triples (37 in all), in the paper's order of the
// triples and, within one, in lexicographic (w, d, h) order.
std::vector<Proportion> PaperProportions();

struct TessellationOptions {
  // Defaults: 0.6 × 0.6 × 1.8 m is the public reference implementation's parent volume (the paper
  // gives none); its height is the paper's III-D scaling target, so a scaled person fills B.
  double box_width = 0.6;   // W, along y (m)
  double box_depth = 0.6;   // D, along x (m)
  double box_height = 1.8;  // H, along z (m)
  // θ (m): the paper allows "slightly protruding voxels" without giving θ; 0.1 m lets a grid stick
  // out by less than 5 cm on either side in x and y and less than 10 cm above the head.
  double theta = 0.1;
  std::vector<int64_t> scales_um = PaperScalesMicrometres();
  std::vector<Proportion> proportions = PaperProportions();

  // Throws std::invalid_argument naming what is wrong.
  void Check() const;
};

// Each throws std::invalid_argument: sides in (0, 3] m, θ in (0, 1] m, whole micrometres (the
// bounds keep the voxel count in memory and the integer arithmetic far from overflow).
void CheckBox(double width, double depth, double height);
void CheckTheta(double theta);

// rem(a, b) = |a − ⌈a/b⌉·b| of Algorithm 1, for a, b > 0: by how much n = ⌈a/b⌉ cells overshoot a.
int64_t CeilRemainder(int64_t a, int64_t b);
// Algorithm 1's validity test, exactly, in micrometres (W, D, H order).
bool IsValidVoxelSize(const std::array<int64_t, 3>& box_um, const std::array<int64_t, 3>& size_um,
                      int64_t theta_um);

struct Tessellation {
  int index = 0;                           // position in TessellationSet::tessellations
  std::array<int64_t, 3> size_um{};        // voxel size w, d, h (µm)
  std::array<double, 3> size{};            // the same in metres
  std::array<int, 3> cells{};              // n_w, n_d, n_h of the regular grid
  std::array<int64_t, 3> protrusion_um{};  // rem per axis (W, D, H), < θ
  bool offset = false;                     // the half-voxel offset copy
  std::size_t first_voxel = 0;             // its voxels are voxels[first_voxel, + voxel_count)
  std::size_t voxel_count = 0;
};

// A voxel of a tessellation: its bounds (core/types/voxel_bounds.h) and the tessellation it
// belongs to.
struct Voxel : VoxelBounds {
  int tessellation = 0;  // index into TessellationSet::tessellations
};

struct TessellationSet {
  TessellationOptions options;
  std::vector<Tessellation>
      tessellations;          // per valid size in Algorithm 1's order: regular, offset
  std::vector<Voxel> voxels;  // all tessellations' voxels; within one, x fastest, then y, then z
};

// Algorithm 1. Checks the options first (std::invalid_argument).
TessellationSet GenerateTessellations(const TessellationOptions& options = {});

}  // namespace tessera
