#pragma once

// detail::HueCode and detail::SaturationCode (core/features/voxel_moments.h) for runs of points,
// several points per instruction. Not part of the public interface.

#include <cstddef>
#include <cstdint>

namespace tessera {

// The H and S codes of the `count` colours rgb[k] (packed R | G << 8 | B << 16) into hue[k]
// and saturation[k], each the same integer as the scalar definition gives.
void EncodeHueSaturation(const int32_t* rgb, size_t count, int32_t* hue, int32_t* saturation);

}  // namespace tessera
