#include "io/features/hog_table_file.h"

#include <cstdint>
#include <cstring>
#include <fstream>

#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/files/shard_files.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

constexpr char kHogMagic[8] = {'T', 'E', 'S', 'S', 'H', 'O', 'G', '1'};

template <typename T>
bool ReadValue(std::ifstream& in, T& value) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof value));
}

template <typename T>
void WriteValue(std::ofstream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

}  // namespace

fs::path HogTableFilePath(const fs::path& folder, const std::string& key) {
  return folder / ("hog-" + RunNameOf(key) + ".f32");
}

std::optional<HogTableFile> ReadHogTableFile(const fs::path& path, const std::string& key, int rows,
                                             int columns) {
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof kHogMagic];
  uint64_t key_bytes = 0, file_rows = 0, file_columns = 0;
  uint8_t available = 0;
  if (!in || !in.read(magic, sizeof magic) || std::memcmp(magic, kHogMagic, sizeof magic) != 0 ||
      !ReadValue(in, key_bytes) || key_bytes != key.size()) {
    return std::nullopt;
  }
  std::string file_key(key.size(), '\0');
  if (!in.read(file_key.data(), static_cast<std::streamsize>(key.size())) || file_key != key ||
      !ReadValue(in, file_rows) || !ReadValue(in, file_columns) || !ReadValue(in, available) ||
      file_rows != static_cast<uint64_t>(rows) || file_columns != static_cast<uint64_t>(columns)) {
    return std::nullopt;
  }
  HogTableFile table;
  table.available = available != 0;
  table.features.create(rows, columns, CV_32F);
  const auto bytes = static_cast<std::streamsize>(table.features.total() * sizeof(float));
  if (!in.read(reinterpret_cast<char*>(table.features.data), bytes) || in.peek() != EOF) {
    return std::nullopt;
  }
  return table;
}

void WriteHogTableFile(const fs::path& path, const std::string& key, const HogTableFile& table) {
  MakeFolders(path.parent_path());
  WriteAtomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    out.write(kHogMagic, sizeof kHogMagic);
    WriteValue(out, static_cast<uint64_t>(key.size()));
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    WriteValue(out, static_cast<uint64_t>(table.features.rows));
    WriteValue(out, static_cast<uint64_t>(table.features.cols));
    WriteValue(out, static_cast<uint8_t>(table.available ? 1 : 0));
    const cv::Mat m = table.features.isContinuous() ? table.features : table.features.clone();
    out.write(reinterpret_cast<const char*>(m.data),
              static_cast<std::streamsize>(m.total() * sizeof(float)));
    out.close();
    if (!out) throw InputError(path, "cannot write the HOG descriptors (disk full?)");
  });
}

}  // namespace tessera
