#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/labels/label_table.h"
#include "core/types/ground_truth.h"
#include "core/types/point_cloud.h"

namespace tessera {

// The HDF5 dataset file of docs/design.md (Dataset file), documented in schemas/dataset_file.md.
inline constexpr int kDatasetSchemaVersion = 1;
inline constexpr int kCropWidth = 64;
inline constexpr int kCropHeight = 128;

// One row of /samples: a person seen in one frame, cut out.
struct DatasetSample {
  std::string person;  // person code
  int64_t recording_id = 0;
  std::string recording;      // recording name
  std::string sequence_kind;  // recording's sequence kind, "" when unknown
  int32_t sequence = -1;      // SRL sequence 1-4, -1 when the format has none
  int64_t frame = 0;          // the recording's frame number
  int64_t detection_id = 0;
  double timestamp = 0.0;
  double distance = std::numeric_limits<double>::quiet_NaN();  // NaN = unknown (docs/design.md)
  double bearing_deg = std::numeric_limits<double>::quiet_NaN();
  double orientation_deg = std::numeric_limits<double>::quiet_NaN();
  double visible_fraction = std::numeric_limits<double>::quiet_NaN();
  DetectionSource source = DetectionSource::kGroundTruth;
  bool from_mask = false;  // cut by the instance mask (else segmented around the detection)
  PixelBox box;            // in the depth image
  PointCloud cloud;        // crop frame (docs/design.md, Person crop), with colours
  cv::Mat crop_rgb;        // kCropHeight x kCropWidth CV_8UC3, R G B
  cv::Mat crop_depth;      // kCropHeight x kCropWidth CV_16UC1, millimetres, 0 = none
  cv::Mat crop_mask;       // kCropHeight x kCropWidth CV_8UC1, 255 = person
};

// One row of /persons, with the person's labels and vote counts per attribute (header order).
struct DatasetPerson {
  std::string code;
  std::string subject;
  std::string dataset;
  std::vector<int8_t> labels;                  // codes 1, 0, -1, -2
  std::vector<std::array<uint16_t, 3>> votes;  // yes, no, unsure
  std::vector<int8_t> basis;  // LabelBasis: 0 votes, 1 adjudication, 2 reference, 3 control
  std::vector<int8_t> truth;  // ground truth 1 / 0, -1 when unknown
};

struct DatasetHeader {
  std::vector<std::string> attributes;  // HDF5-safe names, in file order
  std::string source_project;           // absolute path of the project file
  std::string tool_version;             // version and git commit
  std::string export_options_json;      // the export options, frame steps included
};

struct DatasetWriterOptions {
  int gzip_level = 1;
  // Threads that shuffle and deflate full chunks (0: HDF5's own filter pipeline, one chunk at a
  // time in the calling thread). The file is the same whatever the number.
  int compression_threads = 1;
  // Chunk sizes (rows of the leading dimension): per-sample datasets, clouds (points), crops
  // (samples). The defaults keep a chunk between 32 KiB and 1 MiB; tests use small ones.
  int sample_chunk = 4096;
  int point_chunk = 65536;
  int crop_chunk = 8;
  // Chunks queued or being compressed at most before Append waits (0: 4 per thread, at least 8).
  int max_queued_chunks = 0;
};

// Writes a dataset file. Samples are appended in order; everything per person and the agreement
// summary is written by Finish. The caller writes to a temporary name and renames it.
// Throws InputError naming the file on any HDF5 failure (disk full included).
class DatasetWriter {
 public:
  DatasetWriter(const std::filesystem::path& path, DatasetHeader header,
                std::vector<DatasetPerson> persons, DatasetWriterOptions options = {});
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // `sample.person` must be one of the persons; its labels and votes are copied per sample.
  void Append(const DatasetSample& sample);
  // Writes /persons, /agreement and the root attributes, flushes and closes the file.
  void Finish(const std::vector<AttributeAgreement>& agreement);  // header attribute order
  int64_t samples() const;
  int64_t points() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// What a dataset file holds, read at Open: everything but the clouds and crops.
struct DatasetContents {
  int schema_version = 0;
  DatasetHeader header;
  std::vector<DatasetSample> samples;              // metadata only: cloud and crops empty
  std::vector<uint64_t> offsets;                   // samples + 1
  std::vector<std::vector<int8_t>> sample_labels;  // [attribute][sample]
  std::vector<DatasetPerson> persons;
  std::vector<AttributeAgreement> agreement;  // header attribute order
};

// Reads a dataset file without loading the clouds or crops at once: they are read per sample or
// per block of samples through hyperslabs. Throws InputError naming the file when it is missing,
// not HDF5, or not a Tessera dataset of a known schema.
class DatasetReader {
 public:
  static DatasetReader Open(const std::filesystem::path& path);
  DatasetReader(DatasetReader&&) noexcept;
  DatasetReader& operator=(DatasetReader&&) noexcept;
  ~DatasetReader();

  const DatasetContents& contents() const;
  size_t size() const;
  PointCloud Cloud(size_t sample) const;
  // Clouds of samples [first, first + count) with one read per array.
  std::vector<PointCloud> Clouds(size_t first, size_t count) const;
  // Fills crop_rgb, crop_depth and crop_mask of a copy of the sample's metadata.
  DatasetSample WithCrops(size_t sample) const;

 private:
  DatasetReader();
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera
