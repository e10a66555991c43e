#pragma once

// The colour features of the classifier's per-voxel features (masked_features.h). Not part of
// the public interface.

#include <cstdint>
#include <span>
#include <vector>

#include "core/classifier/masked_features.h"

namespace tessera {

constexpr int kHsvFirst = 18;    // f19-f24
constexpr int kYCbCrFirst = 24;  // f25-f30

// Whether `mask` holds an HSV or Y'CbCr feature.
bool NeedsConversion(FeatureMask mask);
// Marks the points `indices` in colours.marked, which must be as long as the cloud.
void MarkForConversion(std::span<const uint32_t> indices, ConvertedColours& colours);
// Converts the marked points into the colour spaces `mask` needs (the union of the voxels').
void ConvertMarkedColours(const ScaledCloudView& cloud, FeatureMask mask,
                          ConvertedColours& colours);

// f13-f30 of `mask` for the points `indices` of a coloured cloud, into f[12..29]; its HSV and
// Y'CbCr values must have been converted.
void ComputeMaskedColourFeatures(const ScaledCloudView& cloud, std::span<const uint32_t> indices,
                                 FeatureMask mask, FeatureScratch& scratch, double* f);

// The first n elements of a scratch buffer, which only ever grows (resizing down and up again
// would write every element anew).
template <typename T>
std::span<T> Buffer(std::vector<T>& buffer, size_t n) {
  if (buffer.size() < n) buffer.resize(n);
  return {buffer.data(), n};
}

}  // namespace tessera
