// The dataset file reader (schemas/dataset_file.md): metadata at Open, clouds and crops through
// hyperslabs on demand.

#include <limits>
#include <stdexcept>

#include "core/util/error.h"
#include "io/dataset/dataset_file.h"
#include "io/dataset/hdf5_util.h"

namespace tessera {
namespace {

// Chunk caches of the reader: a few chunks of each bulk dataset (DatasetWriterOptions defaults:
// 768 KiB per xyz chunk, up to 256 KiB per crop chunk).
constexpr size_t kCloudCacheBytes = 8u << 20;
constexpr size_t kCropCacheBytes = 2u << 20;
constexpr size_t kCacheSlots = 1009;  // prime

DetectionSource ParseSource(const std::string& text, const std::filesystem::path& path) {
  if (text == "ground_truth") return DetectionSource::kGroundTruth;
  if (text == "detector") return DetectionSource::kDetector;
  if (text == "manual") return DetectionSource::kManual;
  throw InputError(path, "malformed dataset file: unknown sample source '" + text + "'");
}

std::optional<double> Known(double value) {
  if (value != value) return std::nullopt;  // NaN
  return value;
}

}  // namespace

class DatasetReader::Impl {
 public:
  std::filesystem::path path;
  hdf5::File file;
  hdf5::Dataset xyz, rgb, crop_rgb, crop_depth, crop_mask;
  DatasetContents contents;

  void Load();
  std::vector<PointCloud> Clouds(size_t first, size_t count) const;
  DatasetSample WithCrops(size_t sample) const;

 private:
  template <typename T>
  std::vector<T> Read1D(hid_t group, const std::string& name, hid_t mem_type, size_t rows) const;
  template <typename T>
  std::vector<T> Read2D(hid_t group, const std::string& name, hid_t mem_type, size_t rows,
                        size_t columns) const;
  std::vector<std::string> ReadStrings1D(hid_t group, const std::string& name, size_t rows) const;
  [[noreturn]] void Malformed(const std::string& what) const {
    throw InputError(path, "malformed dataset file: " + what);
  }
};

template <typename T>
std::vector<T> DatasetReader::Impl::Read1D(hid_t group, const std::string& name, hid_t mem_type,
                                           size_t rows) const {
  const hdf5::Dataset dataset = hdf5::OpenDataset(group, name, path);
  std::vector<T> values = hdf5::ReadAll<T>(dataset.get(), mem_type, 1, nullptr, path, name);
  if (values.size() != rows) {
    Malformed(name + " has " + std::to_string(values.size()) + " rows, expected " +
              std::to_string(rows));
  }
  return values;
}

template <typename T>
std::vector<T> DatasetReader::Impl::Read2D(hid_t group, const std::string& name, hid_t mem_type,
                                           size_t rows, size_t columns) const {
  const hdf5::Dataset dataset = hdf5::OpenDataset(group, name, path);
  std::vector<hsize_t> dims;
  std::vector<T> values = hdf5::ReadAll<T>(dataset.get(), mem_type, 2, &dims, path, name);
  if (dims[0] != rows || dims[1] != columns) {
    Malformed(name + " is not " + std::to_string(rows) + " x " + std::to_string(columns));
  }
  return values;
}

std::vector<std::string> DatasetReader::Impl::ReadStrings1D(hid_t group, const std::string& name,
                                                            size_t rows) const {
  const hdf5::Dataset dataset = hdf5::OpenDataset(group, name, path);
  std::vector<hsize_t> dims;
  std::vector<std::string> values = hdf5::ReadStrings(dataset.get(), path, name, &dims);
  if (dims.size() != 1 || values.size() != rows) {
    Malformed(name + " does not have " + std::to_string(rows) + " rows");
  }
  return values;
}

void DatasetReader::Impl::Load() {
  const hid_t root = file.get();
  if (!hdf5::HasAttribute(root, "schema_version", path)) {
    throw InputError(path, "not a Tessera dataset file");
  }
  const int64_t version = hdf5::ReadInt64Attribute(root, "schema_version", path);
  if (version > kDatasetSchemaVersion) {
    throw InputError(path,
                     "written by a newer Tessera (dataset schema " + std::to_string(version) + ")");
  }
  if (version < 1) {
    throw InputError(path, "not a Tessera dataset file (schema " + std::to_string(version) + ")");
  }
  contents.schema_version = static_cast<int>(version);
  DatasetHeader& header = contents.header;
  header.tool_version = hdf5::ReadStringAttribute(root, "tool_version", path);
  header.source_project = hdf5::ReadStringAttribute(root, "source_project", path);
  header.export_options_json = hdf5::ReadStringAttribute(root, "export_options", path);
  header.attributes = hdf5::ReadStringListAttribute(root, "attributes", path);

  // Samples.
  const hdf5::Group samples = hdf5::OpenGroup(root, "samples", path);
  const hid_t s = samples.get();
  const hdf5::Dataset frame_dataset = hdf5::OpenDataset(s, "frame", path);
  const std::vector<hsize_t> frame_dims = hdf5::Dimensions(frame_dataset.get(), path);
  if (frame_dims.size() != 1) Malformed("frame is not 1-D");
  const size_t m = static_cast<size_t>(frame_dims[0]);
  const auto person = ReadStrings1D(s, "person", m);
  const auto recording_id = Read1D<int64_t>(s, "recording_id", H5T_NATIVE_INT64, m);
  const auto recording = ReadStrings1D(s, "recording", m);
  const auto sequence_kind = ReadStrings1D(s, "sequence_kind", m);
  const auto sequence = Read1D<int32_t>(s, "sequence", H5T_NATIVE_INT32, m);
  const auto frame = Read1D<int64_t>(s, "frame", H5T_NATIVE_INT64, m);
  const auto detection_id = Read1D<int64_t>(s, "detection_id", H5T_NATIVE_INT64, m);
  const auto timestamp = Read1D<double>(s, "timestamp", H5T_NATIVE_DOUBLE, m);
  const auto distance = Read1D<double>(s, "distance", H5T_NATIVE_DOUBLE, m);
  const auto bearing = Read1D<double>(s, "bearing_deg", H5T_NATIVE_DOUBLE, m);
  const auto orientation = Read1D<double>(s, "orientation_deg", H5T_NATIVE_DOUBLE, m);
  const auto visible = Read1D<double>(s, "visible_fraction", H5T_NATIVE_DOUBLE, m);
  const auto source = ReadStrings1D(s, "source", m);
  const auto from_mask = Read1D<uint8_t>(s, "from_mask", H5T_NATIVE_UINT8, m);
  const auto box = Read2D<int32_t>(s, "box", H5T_NATIVE_INT32, m, 4);
  const auto point_count = Read1D<uint32_t>(s, "point_count", H5T_NATIVE_UINT32, m);

  const hdf5::Group clouds = hdf5::OpenGroup(root, "clouds", path);
  contents.offsets = Read1D<uint64_t>(clouds.get(), "offsets", H5T_NATIVE_UINT64, m + 1);
  const std::vector<uint64_t>& offsets = contents.offsets;
  if (offsets[0] != 0) Malformed("offsets do not start at 0");

  contents.samples.resize(m);
  for (size_t i = 0; i < m; ++i) {
    DatasetSample& sample = contents.samples[i];
    sample.person = person[i];
    sample.recording_id = recording_id[i];
    sample.recording = recording[i];
    sample.sequence_kind = sequence_kind[i];
    sample.sequence = sequence[i];
    sample.frame = frame[i];
    sample.detection_id = detection_id[i];
    sample.timestamp = timestamp[i];
    sample.distance = distance[i];
    sample.bearing_deg = bearing[i];
    sample.orientation_deg = orientation[i];
    sample.visible_fraction = visible[i];
    sample.source = ParseSource(source[i], path);
    sample.from_mask = from_mask[i] != 0;
    sample.box = PixelBox{box[4 * i], box[4 * i + 1], box[4 * i + 2], box[4 * i + 3]};
    if (offsets[i + 1] < offsets[i] || offsets[i + 1] - offsets[i] != point_count[i]) {
      Malformed("offsets and point_count disagree at sample " + std::to_string(i));
    }
  }

  // Clouds and crops stay on disk.
  const hdf5::Plist cloud_dapl(hdf5::Check(H5Pcreate(H5P_DATASET_ACCESS), path, "cannot open"));
  hdf5::CheckStatus(H5Pset_chunk_cache(cloud_dapl.get(), kCacheSlots, kCloudCacheBytes, 0.75), path,
                    "cannot open");
  const hdf5::Plist crop_dapl(hdf5::Check(H5Pcreate(H5P_DATASET_ACCESS), path, "cannot open"));
  hdf5::CheckStatus(H5Pset_chunk_cache(crop_dapl.get(), kCacheSlots, kCropCacheBytes, 0.75), path,
                    "cannot open");
  xyz = hdf5::OpenDataset(clouds.get(), "xyz", path, cloud_dapl.get());
  rgb = hdf5::OpenDataset(clouds.get(), "rgb", path, cloud_dapl.get());
  for (const hid_t dataset : {xyz.get(), rgb.get()}) {
    const std::vector<hsize_t> dims = hdf5::Dimensions(dataset, path);
    if (dims.size() != 2 || dims[1] != 3 || dims[0] != offsets.back()) {
      Malformed("clouds do not match the offsets");
    }
    // A sample's read allocates what the offsets say: the data must be there.
    hdf5::CheckClaimedSize(dataset, dataset == xyz.get() ? sizeof(float) : 1, path, "clouds");
  }
  const hdf5::Group crops = hdf5::OpenGroup(root, "crops", path);
  crop_rgb = hdf5::OpenDataset(crops.get(), "rgb", path, crop_dapl.get());
  crop_depth = hdf5::OpenDataset(crops.get(), "depth", path, crop_dapl.get());
  crop_mask = hdf5::OpenDataset(crops.get(), "mask", path, crop_dapl.get());
  const std::vector<hsize_t> h_w = {static_cast<hsize_t>(kCropHeight),
                                    static_cast<hsize_t>(kCropWidth)};
  const auto check_crop = [&](hid_t dataset, const std::vector<hsize_t>& trailing) {
    std::vector<hsize_t> expected = {static_cast<hsize_t>(m)};
    expected.insert(expected.end(), trailing.begin(), trailing.end());
    if (hdf5::Dimensions(dataset, path) != expected) Malformed("crops do not match the samples");
  };
  check_crop(crop_rgb.get(), {h_w[0], h_w[1], 3});
  check_crop(crop_depth.get(), h_w);
  check_crop(crop_mask.get(), h_w);

  // Labels per sample.
  const hdf5::Group labels = hdf5::OpenGroup(root, "labels", path);
  for (const auto& attribute : header.attributes) {
    contents.sample_labels.push_back(Read1D<int8_t>(labels.get(), attribute, H5T_NATIVE_INT8, m));
  }

  // Persons.
  const hdf5::Group persons = hdf5::OpenGroup(root, "persons", path);
  const hid_t p = persons.get();
  const hdf5::Dataset code_dataset = hdf5::OpenDataset(p, "code", path);
  const std::vector<std::string> codes = hdf5::ReadStrings(code_dataset.get(), path, "code");
  const size_t np = codes.size();
  const auto subjects = ReadStrings1D(p, "subject", np);
  const auto datasets = ReadStrings1D(p, "dataset", np);
  contents.persons.resize(np);
  for (size_t i = 0; i < np; ++i) {
    contents.persons[i].code = codes[i];
    contents.persons[i].subject = subjects[i];
    contents.persons[i].dataset = datasets[i];
  }
  const hdf5::Group person_labels = hdf5::OpenGroup(p, "labels", path);
  const hdf5::Group person_votes = hdf5::OpenGroup(p, "votes", path);
  const hdf5::Group person_basis = hdf5::OpenGroup(p, "basis", path);
  const hdf5::Group person_truth = hdf5::OpenGroup(p, "truth", path);
  for (const auto& attribute : header.attributes) {
    const auto l = Read1D<int8_t>(person_labels.get(), attribute, H5T_NATIVE_INT8, np);
    const auto v = Read2D<uint16_t>(person_votes.get(), attribute, H5T_NATIVE_UINT16, np, 3);
    const auto b = Read1D<int8_t>(person_basis.get(), attribute, H5T_NATIVE_INT8, np);
    const auto t = Read1D<int8_t>(person_truth.get(), attribute, H5T_NATIVE_INT8, np);
    for (size_t i = 0; i < np; ++i) {
      DatasetPerson& entry = contents.persons[i];
      entry.labels.push_back(l[i]);
      entry.votes.push_back({v[3 * i], v[3 * i + 1], v[3 * i + 2]});
      entry.basis.push_back(b[i]);
      entry.truth.push_back(t[i]);
    }
  }

  // Agreement.
  const hdf5::Group agreement = hdf5::OpenGroup(root, "agreement", path);
  for (const auto& attribute : header.attributes) {
    const hdf5::Group g = hdf5::OpenGroup(agreement.get(), attribute, path);
    AttributeAgreement figures;
    figures.fleiss_kappa = Known(hdf5::ReadDoubleAttribute(g.get(), "fleiss_kappa", path));
    figures.fleiss_persons =
        static_cast<int>(hdf5::ReadInt64Attribute(g.get(), "fleiss_persons", path));
    figures.krippendorff_alpha =
        Known(hdf5::ReadDoubleAttribute(g.get(), "krippendorff_alpha", path));
    figures.alpha_votes = static_cast<int>(hdf5::ReadInt64Attribute(g.get(), "alpha_votes", path));
    const hdf5::Dataset annotators = hdf5::OpenDataset(g.get(), "annotators", path);
    figures.annotators = hdf5::ReadStrings(annotators.get(), path, "annotators");
    const hdf5::Dataset pairs_dataset = hdf5::OpenDataset(g.get(), "cohen_pairs", path);
    std::vector<hsize_t> pair_dims;
    const auto pairs = hdf5::ReadStrings(pairs_dataset.get(), path, "cohen_pairs", &pair_dims);
    if (pair_dims.size() != 2 || pair_dims[1] != 2) Malformed("cohen_pairs is not K x 2");
    const size_t k = static_cast<size_t>(pair_dims[0]);
    const auto kappa = Read1D<double>(g.get(), "cohen_kappa", H5T_NATIVE_DOUBLE, k);
    const auto pair_persons = Read1D<int64_t>(g.get(), "cohen_persons", H5T_NATIVE_INT64, k);
    for (size_t i = 0; i < k; ++i) {
      PairKappa pair;
      pair.annotator_a = pairs[2 * i];
      pair.annotator_b = pairs[2 * i + 1];
      pair.kappa = Known(kappa[i]);
      pair.persons = static_cast<int>(pair_persons[i]);
      figures.cohen_kappa.push_back(std::move(pair));
    }
    contents.agreement.push_back(std::move(figures));
  }
}

std::vector<PointCloud> DatasetReader::Impl::Clouds(size_t first, size_t count) const {
  const size_t m = contents.samples.size();
  if (first > m || count > m - first) {
    throw std::out_of_range("samples " + std::to_string(first) + " + " + std::to_string(count) +
                            " of " + std::to_string(m));
  }
  hdf5::SilenceErrors();
  const uint64_t begin = contents.offsets[first];
  const uint64_t end = contents.offsets[first + count];
  const size_t n = static_cast<size_t>(end - begin);
  std::vector<float> xyz_values(3 * n);
  std::vector<uint8_t> rgb_values(3 * n);
  hdf5::ReadRows(xyz.get(), H5T_NATIVE_FLOAT, begin, n, xyz_values.data(), path, "clouds/xyz");
  hdf5::ReadRows(rgb.get(), H5T_NATIVE_UINT8, begin, n, rgb_values.data(), path, "clouds/rgb");
  std::vector<PointCloud> clouds(count);
  for (size_t i = 0; i < count; ++i) {
    const size_t a = static_cast<size_t>(contents.offsets[first + i] - begin);
    const size_t b = static_cast<size_t>(contents.offsets[first + i + 1] - begin);
    PointCloud& cloud = clouds[i];
    const auto a3 = static_cast<std::ptrdiff_t>(3 * a), b3 = static_cast<std::ptrdiff_t>(3 * b);
    cloud.xyz.assign(xyz_values.begin() + a3, xyz_values.begin() + b3);
    cloud.rgb.assign(rgb_values.begin() + a3, rgb_values.begin() + b3);
    cloud.width = static_cast<int>(b - a);
    cloud.height = 1;
  }
  return clouds;
}

DatasetSample DatasetReader::Impl::WithCrops(size_t sample) const {
  if (sample >= contents.samples.size()) {
    throw std::out_of_range("sample " + std::to_string(sample) + " of " +
                            std::to_string(contents.samples.size()));
  }
  hdf5::SilenceErrors();
  DatasetSample result = contents.samples[sample];
  result.crop_rgb.create(kCropHeight, kCropWidth, CV_8UC3);
  result.crop_depth.create(kCropHeight, kCropWidth, CV_16UC1);
  result.crop_mask.create(kCropHeight, kCropWidth, CV_8UC1);
  hdf5::ReadRows(crop_rgb.get(), H5T_NATIVE_UINT8, sample, 1, result.crop_rgb.data, path,
                 "crops/rgb");
  hdf5::ReadRows(crop_depth.get(), H5T_NATIVE_UINT16, sample, 1, result.crop_depth.data, path,
                 "crops/depth");
  hdf5::ReadRows(crop_mask.get(), H5T_NATIVE_UINT8, sample, 1, result.crop_mask.data, path,
                 "crops/mask");
  return result;
}

DatasetReader::DatasetReader() : impl_(std::make_unique<Impl>()) {}
DatasetReader::DatasetReader(DatasetReader&&) noexcept = default;
DatasetReader& DatasetReader::operator=(DatasetReader&&) noexcept = default;
DatasetReader::~DatasetReader() = default;

DatasetReader DatasetReader::Open(const std::filesystem::path& path) {
  hdf5::SilenceErrors();
  DatasetReader reader;
  Impl& impl = *reader.impl_;
  impl.path = path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path, "cannot open: No such file or directory");
  }
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "cannot open: is a folder");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 < 0) hdf5::Fail(path, "cannot open");
  if (is_hdf5 == 0) throw InputError(path, "not an HDF5 file");
  impl.file = hdf5::File(
      hdf5::Check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path, "cannot open"));
  impl.Load();
  return reader;
}

const DatasetContents& DatasetReader::contents() const { return impl_->contents; }

size_t DatasetReader::size() const { return impl_->contents.samples.size(); }

PointCloud DatasetReader::Cloud(size_t sample) const {
  return std::move(impl_->Clouds(sample, 1).front());
}

std::vector<PointCloud> DatasetReader::Clouds(size_t first, size_t count) const {
  return impl_->Clouds(first, count);
}

DatasetSample DatasetReader::WithCrops(size_t sample) const { return impl_->WithCrops(sample); }

}  // namespace tessera
