#pragma once

#include <filesystem>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <string>

namespace tessera {

// Checks that `path` can be written as an output: its folder exists and is a folder. Throws
// InputError naming the path otherwise. Called before any work starts.
void CheckOutputPath(const std::filesystem::path& path);

// Writes `path` through a temporary name in the same folder and renames it when complete, so an
// interrupted or failed write never leaves a file that looks whole (and an existing file stays as
// it was until the rename). `write` gets the temporary path. Temporaries that killed runs left
// beside `path` are removed first (io/files/temporary_files.h).
void WriteAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path&)>& write);

// Writes `text` to `path` (replacing it); InputError naming the file when it cannot be written
// completely (no folder, disk full). Not atomic: for files inside a folder that is itself renamed
// into place when complete.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

// The whole of a text file (model files, configs); InputError naming it when it is missing, not a
// regular file, or cannot be read.
std::string ReadTextFile(const std::filesystem::path& path);

// Creates `folder` and its parents; InputError naming it when that fails.
void MakeFolders(const std::filesystem::path& folder);

// Depth in metres (CV_32FC1, NaN = missing) as the uint16 units a depth PNG stores (1000 per metre
// for mm, 5000 for TUM); missing and out-of-range values become 0, the formats' "no depth".
cv::Mat EncodeDepth(const cv::Mat& metres, double units_per_metre);

// Writes an image: CV_8UC3 is taken as R, G, B (converted once for OpenCV), CV_8UC1 and CV_16UC1
// as they are. The format follows the extension (.png, .jpg, .tiff).
void WriteImage(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace tessera
