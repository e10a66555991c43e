#include "io/dataset/dataset_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <thread>

#include "core/util/error.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::vector<std::string> kAttributes = {"gender", "long_hair", "random_label"};

DatasetHeader MakeHeader() {
  DatasetHeader header;
  header.attributes = kAttributes;
  header.source_project = "/data/projects/lab.db";
  header.tool_version = "0.1.0 (abcdef123456)";
  header.export_options_json = R"({"frame_step":5,"gzip_level":1})";
  return header;
}

std::vector<DatasetPerson> MakePersons() {
  std::vector<DatasetPerson> persons;
  const std::vector<std::string> codes = {"person_001", "p2", "person_0003"};
  for (size_t i = 0; i < codes.size(); ++i) {
    DatasetPerson person;
    person.code = codes[i];
    person.subject = i == 2 ? "subject_a" : "s" + std::to_string(i);
    person.dataset = i == 0 ? "srl" : "synthetic";
    for (size_t a = 0; a < kAttributes.size(); ++a) {
      const int v = static_cast<int>(i + a);
      person.labels.push_back(static_cast<int8_t>((v % 4) - 2));  // -2, -1, 0, 1
      person.votes.push_back(
          {static_cast<uint16_t>(v), static_cast<uint16_t>(2 * v + 1), static_cast<uint16_t>(a)});
      person.basis.push_back(static_cast<int8_t>(v % 3));
      person.truth.push_back(static_cast<int8_t>(v % 3 - 1));
    }
    persons.push_back(std::move(person));
  }
  return persons;
}

std::vector<AttributeAgreement> MakeAgreement() {
  std::vector<AttributeAgreement> agreement(kAttributes.size());
  agreement[0].annotators = {"alice", "bob", "carol"};
  agreement[0].fleiss_kappa = 0.625;
  agreement[0].fleiss_persons = 3;
  agreement[0].krippendorff_alpha = 0.5;
  agreement[0].alpha_votes = 9;
  agreement[0].cohen_kappa = {
      {"alice", "bob", 0.75, 3}, {"alice", "carol", std::nullopt, 1}, {"bob", "carol", -0.25, 2}};
  agreement[1].annotators = {"alice"};
  agreement[1].fleiss_persons = 0;
  // agreement[2]: nobody voted.
  return agreement;
}

size_t PointsOf(size_t i) {
  static const size_t counts[] = {0, 1, 7, 40, 0, 3, 17, 64, 2, 5, 0, 33, 9};
  return counts[i % std::size(counts)];
}

DatasetSample MakeSample(size_t i, size_t points = 0, bool use_points = false) {
  const size_t n = use_points ? points : PointsOf(i);
  DatasetSample s;
  const auto persons = MakePersons();
  s.person = persons[i % persons.size()].code;
  s.recording_id = static_cast<int64_t>(10 + i % 2);
  s.recording = i % 2 == 0 ? "srl/2013-05-01_seq1" : "tum_b";
  s.sequence_kind = i % 2 == 0 ? "frontal" : "";
  s.sequence = i % 2 == 0 ? static_cast<int32_t>(1 + i % 4) : -1;
  s.frame = static_cast<int64_t>(100 + 5 * i);
  s.detection_id = static_cast<int64_t>(1000 + i);
  s.timestamp = 1.5 * static_cast<double>(i);
  if (i % 3 != 0) s.distance = 2.0 + 0.25 * static_cast<double>(i);
  if (i % 4 != 1) s.bearing_deg = -10.0 + static_cast<double>(i);
  if (i % 5 != 2) s.orientation_deg = 3.0 * static_cast<double>(i);
  if (i % 2 == 0) s.visible_fraction = 0.5;
  s.source = static_cast<DetectionSource>(i % 3);
  s.from_mask = i % 2 == 1;
  s.box = PixelBox{static_cast<int>(i), static_cast<int>(2 * i), static_cast<int>(50 + i),
                   static_cast<int>(200 + i)};
  for (size_t j = 0; j < n; ++j) {
    s.cloud.xyz.push_back(static_cast<float>(i) + 0.001f * static_cast<float>(j));
    s.cloud.xyz.push_back(-0.5f * static_cast<float>(j));
    s.cloud.xyz.push_back(0.01f * static_cast<float>(i * j % 180));
    if (i % 6 != 5) {  // some clouds without colour
      s.cloud.rgb.push_back(static_cast<uint8_t>((i + j) % 256));
      s.cloud.rgb.push_back(static_cast<uint8_t>((3 * j) % 256));
      s.cloud.rgb.push_back(static_cast<uint8_t>(i % 256));
    }
  }
  s.cloud.width = static_cast<int>(n);
  s.cloud.height = 1;
  if (i % 4 != 3) {  // some samples without crops
    s.crop_rgb = cv::Mat(kCropHeight, kCropWidth, CV_8UC3);
    s.crop_depth = cv::Mat(kCropHeight, kCropWidth, CV_16UC1);
    s.crop_mask = cv::Mat(kCropHeight, kCropWidth, CV_8UC1);
    for (int y = 0; y < kCropHeight; ++y) {
      for (int x = 0; x < kCropWidth; ++x) {
        const auto k = static_cast<size_t>(y * kCropWidth + x);
        s.crop_rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(
            static_cast<uint8_t>((k + i) % 256), static_cast<uint8_t>(y), static_cast<uint8_t>(x));
        s.crop_depth.at<uint16_t>(y, x) = static_cast<uint16_t>(1000 + 7 * k + i);
        s.crop_mask.at<uint8_t>(y, x) = (x + y + static_cast<int>(i)) % 3 == 0 ? 255 : 0;
      }
    }
  }
  return s;
}

DatasetWriterOptions SmallChunks(int threads) {
  DatasetWriterOptions options;
  options.compression_threads = threads;
  options.sample_chunk = 4;
  options.point_chunk = 16;
  options.crop_chunk = 3;
  options.max_queued_chunks = 2;
  return options;
}

void WriteFile(const fs::path& path, size_t samples, const DatasetWriterOptions& options) {
  DatasetWriter writer(path, MakeHeader(), MakePersons(), options);
  for (size_t i = 0; i < samples; ++i) writer.Append(MakeSample(i));
  EXPECT_EQ(writer.samples(), static_cast<int64_t>(samples));
  writer.Finish(MakeAgreement());
}

bool SameDouble(double a, double b) { return (a != a && b != b) || a == b; }

void ExpectSameMat(const cv::Mat& expected, const cv::Mat& actual, int type) {
  ASSERT_EQ(actual.type(), type);
  ASSERT_EQ(actual.rows, kCropHeight);
  ASSERT_EQ(actual.cols, kCropWidth);
  if (expected.empty()) {
    EXPECT_EQ(cv::countNonZero(actual.reshape(1)), 0);
  } else {
    cv::Mat diff;
    cv::absdiff(expected, actual, diff);
    EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
  }
}

void ExpectRoundTrip(const fs::path& path, size_t samples) {
  const DatasetReader reader = DatasetReader::Open(path);
  const DatasetContents& c = reader.contents();
  EXPECT_EQ(c.schema_version, kDatasetSchemaVersion);
  const DatasetHeader header = MakeHeader();
  EXPECT_EQ(c.header.attributes, header.attributes);
  EXPECT_EQ(c.header.source_project, header.source_project);
  EXPECT_EQ(c.header.tool_version, header.tool_version);
  EXPECT_EQ(c.header.export_options_json, header.export_options_json);
  ASSERT_EQ(reader.size(), samples);
  ASSERT_EQ(c.offsets.size(), samples + 1);
  const auto persons = MakePersons();
  ASSERT_EQ(c.sample_labels.size(), kAttributes.size());
  uint64_t offset = 0;
  for (size_t i = 0; i < samples; ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    const DatasetSample e = MakeSample(i);
    const DatasetSample& a = c.samples[i];
    EXPECT_EQ(a.person, e.person);
    EXPECT_EQ(a.recording_id, e.recording_id);
    EXPECT_EQ(a.recording, e.recording);
    EXPECT_EQ(a.sequence_kind, e.sequence_kind);
    EXPECT_EQ(a.sequence, e.sequence);
    EXPECT_EQ(a.frame, e.frame);
    EXPECT_EQ(a.detection_id, e.detection_id);
    EXPECT_EQ(a.timestamp, e.timestamp);
    EXPECT_TRUE(SameDouble(a.distance, e.distance));
    EXPECT_TRUE(SameDouble(a.bearing_deg, e.bearing_deg));
    EXPECT_TRUE(SameDouble(a.orientation_deg, e.orientation_deg));
    EXPECT_TRUE(SameDouble(a.visible_fraction, e.visible_fraction));
    EXPECT_EQ(a.source, e.source);
    EXPECT_EQ(a.from_mask, e.from_mask);
    EXPECT_EQ(a.box.x0, e.box.x0);
    EXPECT_EQ(a.box.y0, e.box.y0);
    EXPECT_EQ(a.box.x1, e.box.x1);
    EXPECT_EQ(a.box.y1, e.box.y1);
    EXPECT_TRUE(a.cloud.xyz.empty());
    EXPECT_TRUE(a.crop_rgb.empty());
    EXPECT_EQ(c.offsets[i], offset);
    offset += e.cloud.size();

    const PointCloud cloud = reader.Cloud(i);
    EXPECT_EQ(cloud.xyz, e.cloud.xyz);
    if (e.cloud.HasColour()) {
      EXPECT_EQ(cloud.rgb, e.cloud.rgb);
    } else {
      EXPECT_EQ(cloud.rgb, std::vector<uint8_t>(e.cloud.xyz.size(), 0));
    }
    EXPECT_EQ(cloud.width, static_cast<int>(e.cloud.size()));
    EXPECT_EQ(cloud.height, 1);

    const DatasetSample with_crops = reader.WithCrops(i);
    EXPECT_EQ(with_crops.frame, e.frame);
    ExpectSameMat(e.crop_rgb, with_crops.crop_rgb, CV_8UC3);
    ExpectSameMat(e.crop_depth, with_crops.crop_depth, CV_16UC1);
    ExpectSameMat(e.crop_mask, with_crops.crop_mask, CV_8UC1);

    const DatasetPerson* person = nullptr;
    for (const auto& p : persons) {
      if (p.code == e.person) person = &p;
    }
    ASSERT_NE(person, nullptr);
    for (size_t a_index = 0; a_index < kAttributes.size(); ++a_index) {
      EXPECT_EQ(c.sample_labels[a_index][i], person->labels[a_index]);
    }
  }
  EXPECT_EQ(c.offsets[samples], offset);

  ASSERT_EQ(c.persons.size(), persons.size());
  for (size_t i = 0; i < persons.size(); ++i) {
    EXPECT_EQ(c.persons[i].code, persons[i].code);
    EXPECT_EQ(c.persons[i].subject, persons[i].subject);
    EXPECT_EQ(c.persons[i].dataset, persons[i].dataset);
    EXPECT_EQ(c.persons[i].labels, persons[i].labels);
    EXPECT_EQ(c.persons[i].votes, persons[i].votes);
    EXPECT_EQ(c.persons[i].basis, persons[i].basis);
    EXPECT_EQ(c.persons[i].truth, persons[i].truth);
  }

  const auto agreement = MakeAgreement();
  ASSERT_EQ(c.agreement.size(), agreement.size());
  for (size_t a = 0; a < agreement.size(); ++a) {
    SCOPED_TRACE("agreement " + kAttributes[a]);
    const AttributeAgreement& e = agreement[a];
    const AttributeAgreement& r = c.agreement[a];
    EXPECT_EQ(r.annotators, e.annotators);
    EXPECT_EQ(r.fleiss_kappa, e.fleiss_kappa);
    EXPECT_EQ(r.fleiss_persons, e.fleiss_persons);
    EXPECT_EQ(r.krippendorff_alpha, e.krippendorff_alpha);
    EXPECT_EQ(r.alpha_votes, e.alpha_votes);
    ASSERT_EQ(r.cohen_kappa.size(), e.cohen_kappa.size());
    for (size_t k = 0; k < e.cohen_kappa.size(); ++k) {
      EXPECT_EQ(r.cohen_kappa[k].annotator_a, e.cohen_kappa[k].annotator_a);
      EXPECT_EQ(r.cohen_kappa[k].annotator_b, e.cohen_kappa[k].annotator_b);
      EXPECT_EQ(r.cohen_kappa[k].kappa, e.cohen_kappa[k].kappa);
      EXPECT_EQ(r.cohen_kappa[k].persons, e.cohen_kappa[k].persons);
    }
  }
}

// The message of the InputError `f` throws, checking that it names `where`.
template <typename F>
std::string ErrorOf(F&& f, const fs::path& where) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), where.string());
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// HDF5 objects still open in this process (leaked handles).
ssize_t OpenHdf5Objects() {
  const ssize_t count = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (count > 0) {
    std::vector<hid_t> ids(static_cast<size_t>(count));
    H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_ALL, ids.size(), ids.data());
    for (const hid_t id : ids) {
      std::fprintf(stderr, "open HDF5 object: type %d\n", static_cast<int>(H5Iget_type(id)));
    }
  }
  return count;
}

TEST(DatasetFileTest, RoundTripsWithSmallChunksWhateverTheThreads) {
  for (const int threads : {0, 1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    testing::TempDir dir;
    const fs::path path = dir / "set.h5";
    WriteFile(path, 27, SmallChunks(threads));  // 27 samples: 7 sample chunks, 9 crop chunks
    ExpectRoundTrip(path, 27);
    EXPECT_EQ(OpenHdf5Objects(), 0);
  }
}

TEST(DatasetFileTest, RoundTripsWithDefaultChunks) {
  testing::TempDir dir;
  const fs::path path = dir / "set.h5";
  WriteFile(path, 13, DatasetWriterOptions{});
  ExpectRoundTrip(path, 13);
}

TEST(DatasetFileTest, RoundTripsAnEmptyDataset) {
  testing::TempDir dir;
  const fs::path path = dir / "empty.h5";
  {
    DatasetHeader header = MakeHeader();
    header.attributes.clear();
    DatasetWriter writer(path, header, {}, SmallChunks(1));
    writer.Finish({});
  }
  const DatasetReader reader = DatasetReader::Open(path);
  EXPECT_EQ(reader.size(), 0u);
  EXPECT_EQ(reader.contents().offsets, std::vector<uint64_t>{0});
  EXPECT_TRUE(reader.contents().header.attributes.empty());
  EXPECT_TRUE(reader.contents().persons.empty());
  EXPECT_TRUE(reader.Clouds(0, 0).empty());
}

TEST(DatasetFileTest, ManyPointsSpanManyChunks) {
  testing::TempDir dir;
  const fs::path path = dir / "big.h5";
  DatasetWriterOptions options;
  options.compression_threads = 2;
  options.point_chunk = 1000;
  {
    DatasetWriter writer(path, MakeHeader(), MakePersons(), options);
    for (size_t i = 0; i < 10; ++i) writer.Append(MakeSample(i, 1234 * i, true));
    EXPECT_EQ(writer.points(), 1234 * 45);
    writer.Finish(MakeAgreement());
  }
  const DatasetReader reader = DatasetReader::Open(path);
  const std::vector<PointCloud> clouds = reader.Clouds(0, 10);
  for (size_t i = 0; i < 10; ++i) EXPECT_EQ(clouds[i].xyz, MakeSample(i, 1234 * i, true).cloud.xyz);
}

TEST(DatasetFileTest, FilesAreByteIdenticalWhateverTheCompressionThreads) {
  testing::TempDir dir;
  WriteFile(dir / "one.h5", 27, SmallChunks(1));
  // Timestamps, if any were written, would differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  WriteFile(dir / "two.h5", 27, SmallChunks(2));
  DatasetWriterOptions defaults;
  defaults.compression_threads = 1;
  WriteFile(dir / "default1.h5", 13, defaults);
  defaults.compression_threads = 2;
  WriteFile(dir / "default2.h5", 13, defaults);
  const std::string one = testing::ReadFileBytes(dir / "one.h5");
  EXPECT_FALSE(one.empty());
  EXPECT_TRUE(one == testing::ReadFileBytes(dir / "two.h5"));
  EXPECT_TRUE(testing::ReadFileBytes(dir / "default1.h5") ==
              testing::ReadFileBytes(dir / "default2.h5"));
  // And the same without worker threads, run to run.
  WriteFile(dir / "zero_a.h5", 27, SmallChunks(0));
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  WriteFile(dir / "zero_b.h5", 27, SmallChunks(0));
  EXPECT_TRUE(testing::ReadFileBytes(dir / "zero_a.h5") ==
              testing::ReadFileBytes(dir / "zero_b.h5"));
}

TEST(DatasetFileTest, ReadsABlockOfClouds) {
  testing::TempDir dir;
  const fs::path path = dir / "set.h5";
  WriteFile(path, 27, SmallChunks(2));
  const DatasetReader reader = DatasetReader::Open(path);
  const std::vector<PointCloud> block = reader.Clouds(3, 9);
  ASSERT_EQ(block.size(), 9u);
  for (size_t i = 0; i < block.size(); ++i) {
    EXPECT_EQ(block[i].xyz, reader.Cloud(3 + i).xyz);
    EXPECT_EQ(block[i].rgb, reader.Cloud(3 + i).rgb);
    EXPECT_EQ(block[i].size(), PointsOf(3 + i));
  }
  EXPECT_TRUE(reader.Clouds(27, 0).empty());
  EXPECT_THROW(reader.Clouds(20, 8), std::out_of_range);
  EXPECT_THROW(reader.WithCrops(27), std::out_of_range);
  // The reader moves.
  DatasetReader moved = std::move(const_cast<DatasetReader&>(reader));
  EXPECT_EQ(moved.size(), 27u);
}

TEST(DatasetFileTest, WriterRefusesAMissingFolder) {
  testing::TempDir dir;
  const fs::path path = dir / "no" / "such" / "set.h5";
  const std::string message = ErrorOf(
      [&] { DatasetWriter writer(path, MakeHeader(), MakePersons(), SmallChunks(2)); }, path);
  EXPECT_EQ(message, "cannot create: No such file or directory");
  EXPECT_EQ(OpenHdf5Objects(), 0);
}

TEST(DatasetFileTest, WriterRefusesBadArguments) {
  testing::TempDir dir;
  DatasetHeader header = MakeHeader();
  header.attributes.push_back("Bad-Name");
  EXPECT_THROW(DatasetWriter(dir / "a.h5", header, {}, {}), std::invalid_argument);
  DatasetWriter writer(dir / "b.h5", MakeHeader(), MakePersons(), SmallChunks(1));
  DatasetSample sample = MakeSample(1);
  sample.person = "nobody";
  EXPECT_THROW(writer.Append(sample), std::invalid_argument);
  sample = MakeSample(2);
  sample.crop_depth = cv::Mat(10, 10, CV_16UC1);
  EXPECT_THROW(writer.Append(sample), std::invalid_argument);
  writer.Append(MakeSample(3));  // still usable
  EXPECT_EQ(writer.samples(), 1);
}

TEST(DatasetFileTest, ReaderRefusesMissingAndNonHdf5Files) {
  testing::TempDir dir;
  const fs::path missing = dir / "missing.h5";
  EXPECT_EQ(ErrorOf([&] { DatasetReader::Open(missing); }, missing),
            "cannot open: No such file or directory");
  const fs::path text = dir / "notes.h5";
  testing::WriteFileBytes(text, "this is not HDF5\n");
  EXPECT_EQ(ErrorOf([&] { DatasetReader::Open(text); }, text), "not an HDF5 file");
  EXPECT_EQ(OpenHdf5Objects(), 0);
}

TEST(DatasetFileTest, ReaderRefusesAnHdf5FileThatIsNotATesseraDataset) {
  testing::TempDir dir;
  const fs::path path = dir / "other.h5";
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t group = H5Gcreate2(file, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(group);
  H5Fclose(file);
  EXPECT_EQ(ErrorOf([&] { DatasetReader::Open(path); }, path), "not a Tessera dataset file");
  EXPECT_EQ(OpenHdf5Objects(), 0);
}

TEST(DatasetFileTest, AnUnfinishedFileIsNotADataset) {
  testing::TempDir dir;
  const fs::path path = dir / "partial.h5";
  {
    DatasetWriter writer(path, MakeHeader(), MakePersons(), SmallChunks(2));
    for (size_t i = 0; i < 9; ++i) writer.Append(MakeSample(i));
  }  // destroyed without Finish: the file is emptied
  EXPECT_EQ(OpenHdf5Objects(), 0);
  EXPECT_EQ(fs::file_size(path), 0u);
  EXPECT_EQ(ErrorOf([&] { DatasetReader::Open(path); }, path), "not an HDF5 file");
}

TEST(DatasetFileTest, ReaderRefusesANewerSchema) {
  testing::TempDir dir;
  const fs::path path = dir / "newer.h5";
  WriteFile(path, 3, SmallChunks(1));
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t attribute = H5Aopen(file, "schema_version", H5P_DEFAULT);
  ASSERT_GE(attribute, 0);
  const int64_t newer = kDatasetSchemaVersion + 1;
  EXPECT_GE(H5Awrite(attribute, H5T_NATIVE_INT64, &newer), 0);
  H5Aclose(attribute);
  H5Fclose(file);
  EXPECT_EQ(ErrorOf([&] { DatasetReader::Open(path); }, path),
            "written by a newer Tessera (dataset schema " + std::to_string(newer) + ")");
}

// HDF5 lets a file declare any size without storing it; a reader that trusted it would allocate
// terabytes for a file of kilobytes (docs/RELIABILITY.md, Hostile content).
TEST(DatasetFileTest, ReaderRefusesSizesTheFileDoesNotHold) {
  testing::TempDir dir;
  for (const std::string name : {"samples/person", "clouds/xyz"}) {
    const fs::path path = dir / "claims.h5";
    WriteFile(path, 3, SmallChunks(1));
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    ASSERT_GE(H5Ldelete(file, name.c_str(), H5P_DEFAULT), 0);
    const bool cloud = name == "clouds/xyz";
    const hsize_t dims[2] = {hsize_t{1} << 36, 3};
    const hsize_t chunk[2] = {1024, 3};
    const hid_t space = H5Screate_simple(cloud ? 2 : 1, dims, nullptr);
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(plist, cloud ? 2 : 1, chunk);
    const hid_t code = H5Tcopy(H5T_C_S1);
    H5Tset_size(code, 16);
    const hid_t dataset = H5Dcreate2(file, name.c_str(), cloud ? H5T_NATIVE_FLOAT : code, space,
                                     H5P_DEFAULT, plist, H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    H5Dclose(dataset);
    H5Tclose(code);
    H5Pclose(plist);
    H5Sclose(space);
    H5Fclose(file);
    ASSERT_LT(fs::file_size(path), 1u << 20);
    // The person codes' claim (1 TiB) is refused before anything is allocated; the cloud's,
    // whose length must equal the last offset, already by that check (CheckClaimedSize guards it
    // too where the offsets agree).
    const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
    EXPECT_NE(error.find(cloud ? "clouds" : "claims"), std::string::npos) << error;
    fs::remove(path);
  }
}

// Found by the dataset fuzz target: the root group's object header claims 2 PB. libhdf5 asks for
// that much before its read, bounded by the file's length, would fail; malloc refuses, and the
// file is one line (docs/RELIABILITY.md, Fuzzing). Smaller claims (8 and 20 GB, checked by hand)
// get the memory untouched and fail at the read.
TEST(DatasetFileTest, AnObjectHeaderClaimingPetabytesIsOneLine) {
  const fs::path path = testing::SourcePath(
      "tests/fuzz/regressions/dataset/root_object_header_claiming_2_petabytes.h5");
  const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

// Found by the dataset fuzz target: a chunked layout of 0 dimensions for a dataspace of 1, which
// libhdf5 1.10 divides by in H5Dopen (SIGFPE). The layout is checked from the file's bytes first.
TEST(DatasetFileTest, AChunkLayoutOfAnotherRankIsOneLine) {
  const fs::path path =
      testing::SourcePath("tests/fuzz/regressions/dataset/chunk_layout_of_rank_0.h5");
  const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
  EXPECT_NE(error.find("declares chunks of another rank than its data"), std::string::npos)
      << error;
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

// Found by the dataset fuzz target: a label dataset whose element type claims 4 GB. libhdf5 read
// it through a conversion buffer of that size, touched: 4 GB resident and 10 s for a 96 kB file.
// Its contiguous storage holds 12 bytes, which the open now refuses before the claimed size is
// even looked at (ContiguousStorageSmallerThanItsElementsIsOneLine).
TEST(DatasetFileTest, AnElementTypeClaimingGigabytesIsOneLine) {
  const fs::path path =
      testing::SourcePath("tests/fuzz/regressions/dataset/label_element_of_4_gigabytes.h5");
  const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
  EXPECT_NE(error.find("jacket stores 12 bytes for elements of 25769410572"), std::string::npos)
      << error;
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

// Found by a 300 s run of the dataset fuzz target: the person codes' contiguous layout stores 2
// bytes for 60 bytes of strings. libhdf5 copied the 60 out of its 2-byte buffer (a heap over-read
// under AddressSanitizer, garbage in the release build); the file is now refused at the open.
TEST(DatasetFileTest, ContiguousStorageSmallerThanItsElementsIsOneLine) {
  const fs::path path = testing::SourcePath(
      "tests/fuzz/regressions/dataset/string_dataset_storing_2_bytes_for_60.h5");
  const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
  EXPECT_NE(error.find("person stores 2 bytes for elements of 60"), std::string::npos) << error;
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

// Found by the same run: the sequence kinds' string type has length 0. The buffer for the cells
// then held 1 byte, and libhdf5 wrote one per cell (a heap overflow under AddressSanitizer).
TEST(DatasetFileTest, AStringTypeOfLength0IsOneLine) {
  const fs::path path =
      testing::SourcePath("tests/fuzz/regressions/dataset/string_type_of_length_0.h5");
  const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
  EXPECT_NE(error.find("sequence_kind has strings of length 0"), std::string::npos) << error;
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

// Found by the next run: the bearings' floating-point type claims 8,200 bytes per element, and
// libhdf5's chunked read overran its conversion buffer (a heap overflow under AddressSanitizer).
TEST(DatasetFileTest, ANumberOfAnotherSizeThanTesserasIsOneLine) {
  const fs::path path =
      testing::SourcePath("tests/fuzz/regressions/dataset/float_element_of_8200_bytes.h5");
  const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
  EXPECT_NE(error.find("bearing_deg has elements of 8200 bytes, expected 8"), std::string::npos)
      << error;
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

// Where the version 1 attribute message named `name` begins in a file's bytes (HDF5 File Format
// Specification IV.A.2.m: version, a reserved byte, then the name's length with its end, 8 bytes
// before the name), or npos. The name alone may occur elsewhere too (in the export options).
size_t AttributeMessageAt(const std::string& bytes, const std::string& name) {
  const std::string key = name + '\0';
  for (size_t at = bytes.find(key); at != std::string::npos; at = bytes.find(key, at + 1)) {
    if (at >= 8 && bytes[at - 8] == 1 && static_cast<size_t>(bytes[at - 6]) == key.size() &&
        bytes[at - 5] == 0) {
      return at - 8;
    }
  }
  return std::string::npos;
}

size_t Padded8(size_t n) { return (n + 7) / 8 * 8; }

// Found by the dataset fuzz target: libhdf5 1.10 decodes every attribute message of an object
// on an attribute lookup (H5Aexists) and copies each part by the length the message claims (a
// heap over-read, and a use after free on the failed decode, under AddressSanitizer). Each kind
// of damage below is refused from the file's bytes first, with one line naming the object.
TEST(DatasetFileTest, AttributeMessagesLibhdf5CannotDecodeAreOneLine) {
  struct Damage {
    std::string attribute;
    std::function<void(std::string& bytes, size_t message)> patch;
    std::string expected;
  };
  const auto type_at = [](const std::string& bytes, size_t message) {
    return message + 8 + Padded8(static_cast<uint8_t>(bytes[message + 2]));
  };
  const std::vector<Damage> damages = {
      {"attributes",  // the list's one dimension claims a million names
       [&](std::string& bytes, size_t m) {
         const size_t space_at = type_at(bytes, m) + Padded8(static_cast<uint8_t>(bytes[m + 4]));
         bytes[space_at + 8 + 2] = 0x10;
       },
       "object / has an attribute value longer than its message"},
      {"tool_version",  // the name's end is overwritten
       [](std::string& bytes, size_t m) { bytes[m + 8 + 12] = 'X'; },
       "object / has an attribute name without its end"},
      {"schema_version",  // fixed-point becomes variable-length
       [&](std::string& bytes, size_t m) { bytes[type_at(bytes, m)] = 0x19; },
       "object / has an attribute of a type Tessera does not write"},
      {"fleiss_kappa",  // an IEEE double's exponent bias, in whichever group the file holds first
       [&](std::string& bytes, size_t m) { bytes[type_at(bytes, m) + 16] = 0x7F; },
       "has an attribute of a floating-point type Tessera does not write"},
  };
  testing::TempDir dir;
  const fs::path path = dir / "damaged.h5";
  for (const Damage& damage : damages) {
    SCOPED_TRACE(damage.attribute);
    WriteFile(path, 3, SmallChunks(1));
    ASSERT_NO_THROW(DatasetReader::Open(path));
    std::string bytes;
    {
      std::ifstream in(path, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const size_t message = AttributeMessageAt(bytes, damage.attribute);
    ASSERT_NE(message, std::string::npos);
    damage.patch(bytes, message);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
    EXPECT_NE(error.find(damage.expected), std::string::npos) << error;
    EXPECT_NE(error.find("malformed dataset file: object /"), std::string::npos) << error;
    EXPECT_EQ(OpenHdf5Objects(), 0);
    fs::remove(path);
  }
}

// The two inputs of the dataset fuzz target that showed it: a root attribute message whose parts
// claim more bytes than it has; libhdf5 copied them from its header buffer after freeing that
// buffer, or past its end.
TEST(DatasetFileTest, TheFuzzersAttributeMessagesAreOneLine) {
  for (const std::string name : {"attribute_parts_past_their_message_read_after_free.h5",
                                 "attribute_parts_past_their_message_read_past_the_header.h5"}) {
    const fs::path path = testing::SourcePath("tests/fuzz/regressions/dataset/" + name);
    const std::string error = ErrorOf([&] { DatasetReader::Open(path); }, path);
    EXPECT_NE(error.find("object / has an attribute message shorter than its parts"),
              std::string::npos)
        << error;
    EXPECT_EQ(OpenHdf5Objects(), 0);
  }
}

// A full disk, simulated with the file size limit: writes past it fail with EFBIG. (The limit
// also holds for the in-memory file that takes the last writes of an abandoned file, so it is
// lifted before the writer goes away; FullDiskBecomesAnInputError checks the whole path.)
TEST(DatasetFileTest, WriteFailureBecomesAnInputErrorAndLeaksNothing) {
  for (const int threads : {0, 2}) {
    for (const rlim_t limit_bytes : {rlim_t{20 * 1024}, rlim_t{700 * 1024}}) {
      SCOPED_TRACE("threads " + std::to_string(threads) + ", limit " + std::to_string(limit_bytes));
      testing::TempDir dir;
      const fs::path path = dir / "limited.h5";
      rlimit old_limit{};
      ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
      const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
      rlimit limit = old_limit;
      limit.rlim_cur = limit_bytes;
      std::string message;
      std::unique_ptr<DatasetWriter> writer;
      DatasetWriterOptions options;
      options.compression_threads = threads;
      options.gzip_level = 0;  // stored blocks: the file grows with the data
      ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
      try {
        writer = std::make_unique<DatasetWriter>(path, MakeHeader(), MakePersons(), options);
        for (size_t i = 0; i < 100; ++i) writer->Append(MakeSample(i, 2000, true));
        writer->Finish(MakeAgreement());
      } catch (const InputError& e) {
        EXPECT_EQ(e.where(), path.string());
        message = e.what();
      }
      setrlimit(RLIMIT_FSIZE, &old_limit);
      std::signal(SIGXFSZ, old_handler);
      EXPECT_EQ(message, "cannot write: File too large");
      if (writer) {
        EXPECT_THROW(writer->Append(MakeSample(0)), InputError);
        EXPECT_THROW(writer->Finish(MakeAgreement()), InputError);
      }
      writer.reset();
      EXPECT_EQ(OpenHdf5Objects(), 0);
      EXPECT_EQ(fs::file_size(path), 0u);
      EXPECT_THROW(DatasetReader::Open(path), InputError);
    }
  }
}

// A real full disk: a 1 MiB tmpfs of the test's own. Mounting needs root (CI runs as root); the
// test skips otherwise.
TEST(DatasetFileTest, FullDiskBecomesAnInputError) {
  testing::TempDir dir;
  const fs::path folder = dir / "small_disk";
  fs::create_directory(folder);
  if (geteuid() != 0 || mount("tmpfs", folder.c_str(), "tmpfs", 0, "size=1m") != 0)
    GTEST_SKIP() << "mounting a small tmpfs needs root";
  struct Unmount {
    fs::path folder;
    ~Unmount() { umount(folder.c_str()); }
  } unmount{folder};
  const fs::path path = folder / "full.h5";
  for (const int threads : {0, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    std::string message;
    try {
      DatasetWriterOptions options;
      options.compression_threads = threads;
      options.gzip_level = 0;
      DatasetWriter writer(path, MakeHeader(), MakePersons(), options);
      // About 12 MB of points and crops: more than a small tmpfs holds.
      for (size_t i = 0; i < 200; ++i) writer.Append(MakeSample(i, 2000, true));
      writer.Finish(MakeAgreement());
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), path.string());
      message = e.what();
    }
    EXPECT_EQ(message, "cannot write: No space left on device");
    EXPECT_EQ(OpenHdf5Objects(), 0);
    EXPECT_EQ(fs::file_size(path), 0u);  // emptied: the space is free again
    std::error_code ec;
    fs::remove(path, ec);
  }
}

// h5py (Debian's /usr/bin/python3) and h5dump read the file without Tessera.
TEST(DatasetFileTest, OutsideReadersReadTheFile) {
  const fs::path python = "/usr/bin/python3";
  const fs::path h5dump = "/usr/bin/h5dump";
  if (!fs::exists(python) || !fs::exists(h5dump)) GTEST_SKIP() << "needs python3-h5py, hdf5-tools";
  for (const int threads : {0, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    testing::TempDir dir;
    const fs::path path = dir / "set.h5";
    WriteFile(path, 27, SmallChunks(threads));

    json expect;
    expect["samples"] = 27;
    expect["attributes"] = kAttributes;
    json persons = json::array(), counts = json::array(), clouds = json::array();
    json labels = json::object(), frames = json::array(), sources = json::array();
    for (const auto& person : MakePersons()) persons.push_back(person.code);
    uint64_t points = 0;
    for (size_t i = 0; i < 27; ++i) {
      const DatasetSample s = MakeSample(i);
      counts.push_back(s.cloud.size());
      points += s.cloud.size();
      frames.push_back(s.frame);
      sources.push_back(ToString(s.source));
      json xyz = json::array();
      for (const float v : s.cloud.xyz) xyz.push_back(v);
      clouds.push_back(xyz);
    }
    for (size_t a = 0; a < kAttributes.size(); ++a) {
      json values = json::array();
      for (size_t i = 0; i < 27; ++i) {
        const DatasetSample s = MakeSample(i);
        for (const auto& person : MakePersons()) {
          if (person.code == s.person) values.push_back(person.labels[a]);
        }
      }
      labels[kAttributes[a]] = values;
    }
    expect["points"] = points;
    expect["persons"] = persons;
    expect["point_counts"] = counts;
    expect["clouds"] = clouds;
    expect["labels"] = labels;
    expect["frames"] = frames;
    expect["sources"] = sources;
    expect["crop_depth_0_0_0"] = MakeSample(0).crop_depth.at<uint16_t>(0, 0);
    expect["crop_depth_26_5_7"] = MakeSample(26).crop_depth.at<uint16_t>(5, 7);
    testing::WriteFileBytes(dir / "expect.json", expect.dump());

    const std::string script = testing::SourcePath("tests/io/dataset/read_dataset.py").string();
    const std::string run = python.string() + " '" + script + "' '" + path.string() + "' '" +
                            (dir / "expect.json").string() + "'";
    EXPECT_EQ(std::system(run.c_str()), 0) << run;
    const std::string dump = h5dump.string() + " -H '" + path.string() + "' > /dev/null";
    EXPECT_EQ(std::system(dump.c_str()), 0) << dump;
    const std::string full = h5dump.string() + " '" + path.string() + "' > /dev/null";
    EXPECT_EQ(std::system(full.c_str()), 0) << full;
  }
}

}  // namespace
}  // namespace tessera
