#pragma once

// The HOG baseline's descriptors of an evaluation's rows, kept in the feature cache folder so that
// evaluation shards and later evaluations of the same dataset do not compute them again
// (docs/feature_cache.md, HOG descriptors). One file per key (dataset hash, descriptor, rows):
// "TESSHOG1", the key's length and text, rows and columns (uint64), whether any row had image
// crops (one byte), then the float32 rows.

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>

namespace tessera {

struct HogTableFile {
  cv::Mat features;  // CV_32F
  bool available = false;
};

// hog-<hash of key>.f32 in `folder`.
std::filesystem::path HogTableFilePath(const std::filesystem::path& folder, const std::string& key);
// The file's table when it is complete and of `key` with `rows` x `columns`; nullopt otherwise.
std::optional<HogTableFile> ReadHogTableFile(const std::filesystem::path& path,
                                             const std::string& key, int rows, int columns);
// Written under a temporary name and renamed; InputError naming `path` when it cannot be.
void WriteHogTableFile(const std::filesystem::path& path, const std::string& key,
                       const HogTableFile& table);

}  // namespace tessera
