// The only translation unit of io/ that includes PCL's PCD reader and writer (docs/design.md, build
// pitfalls: pcd_io.h is heavy). Everything goes through pcl::PCLPointCloud2 so no point-type
// templates are instantiated here.

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/pcd/pcd_layout.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

// PCL reports problems on stderr itself; Tessera promises one line per error, its own.
void SilencePcl() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

struct FieldAt {
  uint32_t offset = 0;
  uint8_t datatype = 0;
};

std::optional<FieldAt> FindField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const pcl::PCLPointField& field : blob.fields) {
    if (field.name == name) return FieldAt{field.offset, field.datatype};
  }
  return std::nullopt;
}

float ReadCoordinate(const uint8_t* point, const FieldAt& field) {
  if (field.datatype == pcl::PCLPointField::FLOAT64) {
    double value = 0.0;
    std::memcpy(&value, point + field.offset, sizeof(value));
    return static_cast<float>(value);
  }
  float value = 0.0f;
  std::memcpy(&value, point + field.offset, sizeof(value));
  return value;
}

// PCL packs colour as 0x00RRGGBB (rgba: 0xAARRGGBB) in the bits of a float or uint32.
void ReadColour(const uint8_t* point, const FieldAt& field, std::vector<uint8_t>& rgb) {
  uint32_t packed = 0;
  std::memcpy(&packed, point + field.offset, sizeof(packed));
  rgb.push_back(static_cast<uint8_t>((packed >> 16) & 0xFFu));
  rgb.push_back(static_cast<uint8_t>((packed >> 8) & 0xFFu));
  rgb.push_back(static_cast<uint8_t>(packed & 0xFFu));
}

PointCloud ToPointCloud(const pcl::PCLPointCloud2& blob, const fs::path& path) {
  const auto x = FindField(blob, "x");
  const auto y = FindField(blob, "y");
  const auto z = FindField(blob, "z");
  if (!x || !y || !z) throw InputError(path, "has no x, y, z fields");
  auto colour = FindField(blob, "rgb");
  if (!colour) colour = FindField(blob, "rgba");
  const size_t n = static_cast<size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step) throw InputError(path, "corrupt point data");
  const bool organized = blob.height > 1;
  PointCloud cloud;
  cloud.xyz.reserve(3 * n);
  if (colour) cloud.rgb.reserve(3 * n);
  const float nan = std::nanf("");
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* point = blob.data.data() + i * blob.point_step;
    float p[3] = {ReadCoordinate(point, *x), ReadCoordinate(point, *y), ReadCoordinate(point, *z)};
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    if (!finite && !organized) continue;
    if (!finite) p[0] = p[1] = p[2] = nan;
    cloud.xyz.insert(cloud.xyz.end(), p, p + 3);
    if (colour) ReadColour(point, *colour, cloud.rgb);
  }
  cloud.width = organized ? static_cast<int>(blob.width) : static_cast<int>(cloud.size());
  cloud.height = organized ? static_cast<int>(blob.height) : 1;
  return cloud;
}

pcl::PCLPointField Field(const std::string& name, uint32_t offset) {
  pcl::PCLPointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = pcl::PCLPointField::FLOAT32;
  field.count = 1;
  return field;
}

pcl::PCLPointCloud2 ToBlob(const PointCloud& cloud) {
  const bool organized = cloud.IsOrganized();
  if (organized &&
      static_cast<size_t>(cloud.width) * static_cast<size_t>(cloud.height) != cloud.size()) {
    throw std::invalid_argument("WritePcd: organized cloud size does not match width x height");
  }
  if (cloud.HasColour() && cloud.rgb.size() != cloud.xyz.size()) {
    throw std::invalid_argument("WritePcd: rgb and xyz sizes differ");
  }
  pcl::PCLPointCloud2 blob;
  blob.width = static_cast<uint32_t>(organized ? cloud.width : static_cast<int>(cloud.size()));
  blob.height = organized ? static_cast<uint32_t>(cloud.height) : 1;
  blob.fields = {Field("x", 0), Field("y", 4), Field("z", 8)};
  if (cloud.HasColour()) blob.fields.push_back(Field("rgb", 12));
  blob.point_step = cloud.HasColour() ? 16 : 12;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = true;
  blob.data.resize(cloud.size() * blob.point_step);
  for (size_t i = 0; i < cloud.size(); ++i) {
    uint8_t* point = blob.data.data() + i * blob.point_step;
    std::memcpy(point, &cloud.xyz[3 * i], 3 * sizeof(float));
    if (!std::isfinite(cloud.xyz[3 * i + 2])) blob.is_dense = false;
    if (!cloud.HasColour()) continue;
    const uint32_t packed = (uint32_t{cloud.rgb[3 * i]} << 16) |
                            (uint32_t{cloud.rgb[3 * i + 1]} << 8) | uint32_t{cloud.rgb[3 * i + 2]};
    std::memcpy(point + 12, &packed, sizeof(packed));
  }
  return blob;
}

// The bytes of a binary or binary_compressed file, formed in memory by PCL. PCL's own file writers
// for these map the output and copy into the mapping, which dies of SIGBUS when the filesystem
// cannot back a page (found filling a tmpfs; docs/RELIABILITY.md, Full disk); written through a
// stream instead, a full disk is an error that names the file.
std::string EncodeBlob(const pcl::PCLPointCloud2& blob, PcdEncoding encoding) {
  pcl::PCDWriter writer;
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  if (encoding == PcdEncoding::kBinary) {
    std::string bytes = writer.generateHeaderBinary(blob, origin, orientation) + "DATA binary\n";
    bytes.append(reinterpret_cast<const char*>(blob.data.data()), blob.data.size());
    return bytes;
  }
  std::ostringstream out;
  if (writer.writeBinaryCompressed(out, blob, origin, orientation) != 0) {
    throw std::runtime_error("PCL cannot compress the cloud");
  }
  return std::move(out).str();
}

}  // namespace

PointCloud ReadPcd(const fs::path& path) {
  SilencePcl();
  const pcd_detail::PcdLayout layout = pcd_detail::ReadPcdLayout(path);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int result = -1;
  try {
    result = pcl::PCDReader().read(path.string(), blob, origin, orientation, version, 0);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot be read: ") + e.what());
  }
  if (result < 0) throw InputError(path, "corrupt point data (PCL cannot read it)");
  if (static_cast<int64_t>(blob.width) * blob.height != layout.header.points) {
    throw InputError(path, "corrupt point data (fewer points than the header declares)");
  }
  return ToPointCloud(blob, path);
}

void WritePcd(const fs::path& path, const PointCloud& cloud, PcdEncoding encoding) {
  SilencePcl();
  const pcl::PCLPointCloud2 blob = ToBlob(cloud);
  WriteAtomically(path, [&](const fs::path& temporary) {
    try {
      if (encoding != PcdEncoding::kAscii) {
        WriteTextFile(temporary, EncodeBlob(blob, encoding));
        return;
      }
      // 9 significant digits make every float round-trip exactly. PCL does not check its stream,
      // so the file is read back: one cut short by a full disk has fewer points than declared.
      if (pcl::PCDWriter().writeASCII(temporary.string(), blob, Eigen::Vector4f::Zero(),
                                      Eigen::Quaternionf::Identity(), 9) < 0) {
        throw std::runtime_error("PCL cannot write it");
      }
      try {
        ReadPcd(temporary);
      } catch (const InputError&) {
        throw InputError(path, "cannot write (disk full?)");
      }
    } catch (const InputError& e) {
      throw InputError(path, e.what());  // the final name, not the temporary one
    } catch (const std::exception& e) {
      throw InputError(path, std::string("cannot be written: ") + e.what());
    }
  });
}

}  // namespace tessera
