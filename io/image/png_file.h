#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>

namespace tessera {

// Decodes a PNG through libpng with its messages kept off stderr (OpenCV's PNG decoder lets
// libpng print "libpng error: ..." for a corrupt file, and a bad input must give one line only).
// Channels in the file's order: grey, grey + alpha, R G B or R G B A; CV_8U or CV_16U (palette
// and 1/2/4-bit images are expanded to 8 bits). InputError naming the file when it is missing,
// not a PNG, or corrupt.
cv::Mat ReadPng(const std::filesystem::path& path);

// Encodes through libpng with one cheap filter instead of OpenCV's adaptive choice, which costs
// more than the rest of a synthetic frame. CV_8UC1, CV_8UC3 or CV_16UC1; channels in the Mat's
// order (R G B for colour: no conversion to OpenCV's B G R). `compression_level` 0-9: 0 stores,
// 1 is the fast run-length mode, 2-9 are zlib's levels.
// InputError naming the file when it cannot be written or the Mat is of another type.
void WritePng(const std::filesystem::path& path, const cv::Mat& image, int compression_level);

}  // namespace tessera
