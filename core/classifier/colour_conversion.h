#pragma once

// RgbToHsv and RgbToYCbCr (core/features/voxel_features.h) for runs of points, several points
// per instruction. Not part of the public interface.

#include <array>
#include <cstddef>
#include <cstdint>

namespace tessera {

// Converts the `count` colours at rgb (3 bytes each) into out[0..count), each value the same
// double as the scalar reference gives.
void ConvertToHsv(const uint8_t* rgb, size_t count, std::array<double, 3>* out);
void ConvertToYCbCr(const uint8_t* rgb, size_t count, std::array<double, 3>* out);

}  // namespace tessera
