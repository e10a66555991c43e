#include "io/pcd/pcd_file.h"

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "core/util/error.h"
#include "tests/io/pcl/pcl_fixtures.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ReadFileBytes;
using testing::TempDir;
using testing::WriteFileBytes;
using testing::WriteText;

const Intrinsics kSmall{16, 12, 20.0, 20.0, 7.5, 5.5};

// NaN compares unequal to itself; positions of NaN must match instead.
void ExpectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (size_t i = 0; i < a.xyz.size(); ++i) {
    if (std::isnan(a.xyz[i])) {
      EXPECT_TRUE(std::isnan(b.xyz[i])) << "value " << i;
    } else {
      EXPECT_EQ(a.xyz[i], b.xyz[i]) << "value " << i;
    }
  }
  EXPECT_EQ(a.rgb, b.rgb);
}

// Checks that `f` throws an InputError about `path` whose message holds `words`.
template <typename F>
void ExpectInputError(F&& f, const fs::path& path, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), path.string());
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// WritePcd forms binary files in memory, because PCL's file writers map their output and die of
// SIGBUS on a full disk: the bytes must still be those PCL's writer gives for the same cloud.
TEST(PcdFile, BinaryFilesHoldTheBytesOfPclsOwnWriter) {
  TempDir dir;
  for (const PcdEncoding encoding : {PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    const fs::path ours = dir / "ours.pcd", theirs = dir / "pcl.pcd";
    WritePcd(ours, testing::SyntheticFrame(kSmall), encoding);
    pcl::PCLPointCloud2 blob;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    ASSERT_EQ(pcl::PCDReader().read(ours.string(), blob, origin, orientation, version), 0);
    pcl::PCDWriter writer;
    ASSERT_EQ(encoding == PcdEncoding::kBinary
                  ? writer.writeBinary(theirs.string(), blob, origin, orientation)
                  : writer.writeBinaryCompressed(theirs.string(), blob, origin, orientation),
              0);
    // PCL's writer leaves its mapping's page-rounding as zeros after the data; readers ignore them.
    const std::string mine = ReadFileBytes(ours), pcl = ReadFileBytes(theirs);
    ASSERT_LE(mine.size(), pcl.size());
    EXPECT_EQ(mine, pcl.substr(0, mine.size())) << static_cast<int>(encoding);
    EXPECT_EQ(pcl.find_first_not_of('\0', mine.size()), std::string::npos);
    EXPECT_LT(pcl.size() - mine.size(), 4096u);
  }
}

class PcdRoundTrip : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdRoundTrip, OrganizedWithColourAndNan) {
  TempDir dir;
  const PointCloud cloud = testing::SyntheticFrame(kSmall);
  WritePcd(dir / "frame.pcd", cloud, GetParam());
  const PcdHeader header = ReadPcdHeader(dir / "frame.pcd");
  EXPECT_EQ(header.encoding, GetParam());
  EXPECT_EQ(header.width, 16);
  EXPECT_EQ(header.height, 12);
  EXPECT_EQ(header.points, 192);
  EXPECT_TRUE(header.IsOrganized());
  EXPECT_TRUE(header.HasColour());
  ExpectSameCloud(cloud, ReadPcd(dir / "frame.pcd"));
}

TEST_P(PcdRoundTrip, UnorganizedDropsNanPoints) {
  TempDir dir;
  const PointCloud cloud = testing::SyntheticCrop();
  WritePcd(dir / "crop.pcd", cloud, GetParam());
  const PointCloud read = ReadPcd(dir / "crop.pcd");
  ASSERT_EQ(read.size(), cloud.size() - 2);
  EXPECT_EQ(read.width, static_cast<int>(read.size()));
  EXPECT_EQ(read.height, 1);
  EXPECT_EQ(read.xyz[3 * 17], cloud.xyz[3 * 18]);  // point 17 was NaN
  EXPECT_EQ(read.rgb[3 * 17 + 2], cloud.rgb[3 * 18 + 2]);
}

TEST_P(PcdRoundTrip, WithoutColour) {
  TempDir dir;
  PointCloud cloud = testing::SyntheticFrame(kSmall);
  cloud.rgb.clear();
  WritePcd(dir / "grey.pcd", cloud, GetParam());
  EXPECT_FALSE(ReadPcdHeader(dir / "grey.pcd").HasColour());
  ExpectSameCloud(cloud, ReadPcd(dir / "grey.pcd"));
}

// Where the declared data of a PCD file ends. PCL's binary writer pads its files to a page beyond
// the header, so cutting the file's end alone may only cut padding.
size_t EndOfData(const std::string& bytes, PcdEncoding encoding, size_t points,
                 size_t point_bytes) {
  if (encoding == PcdEncoding::kAscii) return bytes.size();
  const size_t data = bytes.find('\n', bytes.find("\nDATA ") + 1) + 1;
  if (encoding == PcdEncoding::kBinary) return data + points * point_bytes;
  uint32_t compressed = 0;
  std::memcpy(&compressed, bytes.data() + data, sizeof(compressed));
  return data + 8 + compressed;
}

TEST_P(PcdRoundTrip, TruncatedFileIsRefused) {
  TempDir dir;
  WritePcd(dir / "frame.pcd", testing::SyntheticFrame(kSmall), GetParam());
  const std::string bytes = ReadFileBytes(dir / "frame.pcd");
  const size_t end = EndOfData(bytes, GetParam(), 192, 16);
  ASSERT_LE(end, bytes.size());
  // ASCII loses whole lines, binary data loses its tail.
  const size_t cut =
      GetParam() == PcdEncoding::kAscii ? bytes.rfind('\n', bytes.size() - 2) + 1 : end - 40;
  WriteFileBytes(dir / "short.pcd", bytes.substr(0, cut));
  const std::string words = GetParam() == PcdEncoding::kAscii ? "corrupt" : "truncated";
  ExpectInputError([&] { ReadPcd(dir / "short.pcd"); }, dir / "short.pcd", words);
  if (GetParam() != PcdEncoding::kAscii) {
    ExpectInputError([&] { ReadPcdHeader(dir / "short.pcd"); }, dir / "short.pcd", words);
  }
}

TEST_P(PcdRoundTrip, BytesAfterTheDataAreAccepted) {
  TempDir dir;
  const PointCloud cloud = testing::SyntheticCrop();
  WritePcd(dir / "crop.pcd", cloud, GetParam());
  // Zeros, not text: an ASCII reader must stop at POINTS, as the SRL clouds need in binary.
  const std::string extra = GetParam() == PcdEncoding::kAscii ? "" : std::string(3914, '\0');
  WriteFileBytes(dir / "long.pcd", ReadFileBytes(dir / "crop.pcd") + extra);
  EXPECT_EQ(ReadPcd(dir / "long.pcd").size(), cloud.size() - 2);
}

INSTANTIATE_TEST_SUITE_P(Encodings, PcdRoundTrip,
                         ::testing::Values(PcdEncoding::kAscii, PcdEncoding::kBinary,
                                           PcdEncoding::kBinaryCompressed));

TEST(PcdFile, TruncatedHeaderOfCompressedDataIsRefused) {
  TempDir dir;
  WritePcd(dir / "frame.pcd", testing::SyntheticFrame(kSmall), PcdEncoding::kBinaryCompressed);
  const std::string bytes = ReadFileBytes(dir / "frame.pcd");
  WriteFileBytes(dir / "short.pcd", bytes.substr(0, bytes.find("DATA binary_compressed\n") + 27));
  ExpectInputError([&] { ReadPcdHeader(dir / "short.pcd"); }, dir / "short.pcd", "truncated");
}

TEST(PcdFile, CorruptCompressedDataIsRefused) {
  TempDir dir;
  WritePcd(dir / "frame.pcd", testing::SyntheticFrame(kSmall), PcdEncoding::kBinaryCompressed);
  std::string bytes = ReadFileBytes(dir / "frame.pcd");
  const size_t data = bytes.find("DATA binary_compressed\n") + 23 + 8;
  for (size_t i = data; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xE0);
  WriteFileBytes(dir / "bad.pcd", bytes);
  ExpectInputError([&] { ReadPcd(dir / "bad.pcd"); }, dir / "bad.pcd", "corrupt");
}

const char* const kGoodHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";

// Found by fuzzing (docs/RELIABILITY.md, Fuzzing): PCL goes on parsing header lines after DATA,
// so a second header there made it read a body nothing had checked.
TEST(PcdFile, HeaderLinesAfterDataAreRefused) {
  TempDir dir;
  const std::string second =
      "# comment\n\nPOINTS 2000000000\nDATA binary_compressed\n" + std::string(16, '\xff');
  WriteText(dir / "two.pcd",
            std::string(kGoodHeader).substr(0, std::string(kGoodHeader).find("1 2 3")) + second);
  ExpectInputError([&] { ReadPcd(dir / "two.pcd"); }, dir / "two.pcd", "POINTS line after DATA");
}

// A compressed block claiming more than LZF can expand its bytes into is refused before PCL
// allocates it.
TEST(PcdFile, ACompressedBlockClaimingTooMuchIsRefused) {
  TempDir dir;
  std::string header = std::string(kGoodHeader).substr(0, std::string(kGoodHeader).find("DATA"));
  header.replace(header.find("WIDTH 2"), 7, "WIDTH 50000000");
  header.replace(header.find("POINTS 2"), 8, "POINTS 50000000");
  const uint32_t sizes[2] = {16, 50000000u * 12u};
  std::string bytes = header + "DATA binary_compressed\n";
  bytes.append(reinterpret_cast<const char*>(sizes), sizeof(sizes));
  bytes.append(16, '\x1f');
  WriteFileBytes(dir / "big.pcd", bytes);
  ExpectInputError([&] { ReadPcd(dir / "big.pcd"); }, dir / "big.pcd", "cannot hold");
}

TEST(PcdFile, ReadsAHandWrittenAsciiFile) {
  TempDir dir;
  WriteText(dir / "hand.pcd", kGoodHeader);
  const PointCloud cloud = ReadPcd(dir / "hand.pcd");
  EXPECT_EQ(cloud.xyz, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_FALSE(cloud.HasColour());
}

TEST(PcdFile, ReadsPackedColourInRgbOrder) {
  TempDir dir;
  // rgba as PCL's OpenNI grabber writes it: 0xAARRGGBB in a uint32; 0xFF102030 = 4279246896.
  WriteText(dir / "rgba.pcd",
            "VERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
            "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4279246896\n");
  const PointCloud cloud = ReadPcd(dir / "rgba.pcd");
  EXPECT_EQ(cloud.rgb, (std::vector<uint8_t>{0x10, 0x20, 0x30}));
}

struct BadHeader {
  const char* name;
  std::string from, to;  // replaced in kGoodHeader
  const char* words;
};

class MalformedPcd : public ::testing::TestWithParam<BadHeader> {};

TEST_P(MalformedPcd, IsRefusedNamingTheFile) {
  TempDir dir;
  std::string text = kGoodHeader;
  const BadHeader& bad = GetParam();
  if (!bad.from.empty()) text.replace(text.find(bad.from), bad.from.size(), bad.to);
  WriteText(dir / "bad.pcd", text);
  ExpectInputError([&] { ReadPcdHeader(dir / "bad.pcd"); }, dir / "bad.pcd", bad.words);
  ExpectInputError([&] { ReadPcd(dir / "bad.pcd"); }, dir / "bad.pcd", bad.words);
}

INSTANTIATE_TEST_SUITE_P(
    Headers, MalformedPcd,
    ::testing::Values(BadHeader{"NoFields", "FIELDS x y z\n", "", "no FIELDS"},
                      BadHeader{"SizeCount", "SIZE 4 4 4", "SIZE 4 4", "SIZE has 2 entries"},
                      BadHeader{"BadType", "TYPE F F F", "TYPE F F Q", "field z"},
                      BadHeader{"BadNumber", "WIDTH 2", "WIDTH two", "WIDTH value"},
                      BadHeader{"SizeMismatch", "POINTS 2", "POINTS 3", "does not match"},
                      BadHeader{"UnknownData", "DATA ascii", "DATA zip", "unknown DATA"},
                      BadHeader{"NoData", "DATA ascii\n1 2 3\n4 5 6\n", "", "no DATA"},
                      BadHeader{"NotPcd", "# .PCD v0.7", "\x89PNG\r\n", "not a PCD file"},
                      BadHeader{"NoXyz", "FIELDS x y z", "FIELDS a b c", "no x, y, z"}),
    [](const ::testing::TestParamInfo<BadHeader>& p) { return std::string(p.param.name); });

TEST(PcdFile, EmptyFileIsRefused) {
  TempDir dir;
  WriteText(dir / "empty.pcd", "");
  ExpectInputError([&] { ReadPcd(dir / "empty.pcd"); }, dir / "empty.pcd", "is empty");
}

TEST(PcdFile, MissingFileIsRefused) {
  TempDir dir;
  ExpectInputError([&] { ReadPcd(dir / "none.pcd"); }, dir / "none.pcd", "does not exist");
}

TEST(PcdFile, ShortAsciiDataIsRefused) {
  TempDir dir;
  std::string text = kGoodHeader;
  text.resize(text.size() - 6);  // drop the second point
  WriteText(dir / "short.pcd", text);
  ExpectInputError([&] { ReadPcd(dir / "short.pcd"); }, dir / "short.pcd", "corrupt");
}

}  // namespace
}  // namespace tessera
