// Reads a dataset's layout message from the file's bytes (HDF5 File Format Specification,
// version 1 object headers, section IV.A.1.a, and the Data Layout message, IV.A.2.i).

#include "io/dataset/hdf5_layout_check.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <vector>

#include "core/util/error.h"
#include "io/dataset/hdf5_util.h"

namespace tessera::hdf5 {
namespace {

constexpr uint16_t kDataspaceMessage = 0x0001;
constexpr uint16_t kContinuationMessage = 0x0010;
constexpr uint16_t kLayoutMessage = 0x0008;
constexpr uint8_t kChunkedClass = 2;
constexpr int kMaxChunks = 64;  // object header chunks followed; Tessera's files have one or two

// The bytes [offset, offset + size) of the file, or empty when they are not all in it.
std::vector<uint8_t> ReadBytes(int fd, uint64_t offset, uint64_t size, uint64_t file_size) {
  if (offset > file_size || size > file_size - offset) return {};
  std::vector<uint8_t> bytes(size);
  size_t done = 0;
  while (done < size) {
    const ssize_t n =
        ::pread(fd, bytes.data() + done, size - done, static_cast<off_t>(offset + done));
    if (n <= 0) return {};
    done += static_cast<size_t>(n);
  }
  return bytes;
}

uint64_t Little(const std::vector<uint8_t>& bytes, size_t at, size_t width) {
  uint64_t value = 0;
  for (size_t i = 0; i < width; ++i) value |= uint64_t{bytes[at + i]} << (8 * i);
  return value;
}

class LayoutReader {
 public:
  LayoutReader(const std::filesystem::path& path, const std::string& name, size_t sizeof_addr,
               size_t sizeof_size, uint64_t base)
      : path_(path), name_(name), addr_(sizeof_addr), size_(sizeof_size), base_(base) {}

  void Check(uint64_t header_address) {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path_, "cannot read " + name_);
    const off_t end = ::lseek(fd, 0, SEEK_END);
    try {
      CheckHeader(fd, base_ + header_address, end < 0 ? 0 : static_cast<uint64_t>(end));
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
  }

 private:
  [[noreturn]] void Refuse(const std::string& what) const {
    throw InputError(path_, "malformed dataset file: dataset " + name_ + " " + what);
  }

  void CheckHeader(int fd, uint64_t at, uint64_t file_size) {
    const std::vector<uint8_t> prefix = ReadBytes(fd, at, 16, file_size);
    if (prefix.empty()) Refuse("has an object header outside the file");
    if (prefix[0] != 1) Refuse("has an object header of a version Tessera does not write");
    std::vector<std::pair<uint64_t, uint64_t>> chunks = {{at + 16, Little(prefix, 8, 4)}};
    std::vector<uint8_t> layout;
    int space_rank = -1;
    for (size_t c = 0; c < chunks.size(); ++c) {
      if (c == kMaxChunks) Refuse("has an object header of too many parts");
      const std::vector<uint8_t> chunk =
          ReadBytes(fd, chunks[c].first, chunks[c].second, file_size);
      if (chunk.empty() && chunks[c].second > 0) Refuse("has an object header outside the file");
      for (size_t m = 0; m + 8 <= chunk.size();) {
        const auto type = static_cast<uint16_t>(Little(chunk, m, 2));
        const size_t size = Little(chunk, m + 2, 2);
        if (m + 8 + size > chunk.size()) Refuse("has a header message longer than its header");
        const std::vector<uint8_t> data(chunk.begin() + static_cast<ptrdiff_t>(m + 8),
                                        chunk.begin() + static_cast<ptrdiff_t>(m + 8 + size));
        if (type == kLayoutMessage) layout = data;
        if (type == kDataspaceMessage && data.size() >= 2) space_rank = data[1];
        if (type == kContinuationMessage) {
          if (data.size() < addr_ + size_) Refuse("has a short continuation message");
          chunks.emplace_back(base_ + Little(data, 0, addr_), Little(data, addr_, size_));
        }
        m += 8 + size;
      }
    }
    if (!layout.empty()) CheckLayout(layout, space_rank);
  }

  // A chunked layout has a dimension per axis of the dataspace and one for the element size;
  // libhdf5 1.10 divides by each without checking either.
  void CheckLayout(const std::vector<uint8_t>& data, int space_rank) const {
    if (data.size() < 3) Refuse("has a short layout message");
    const uint8_t version = data[0];
    size_t rank = 0, dims_at = 0;
    if (version == 3) {
      if (data[1] != kChunkedClass) return;
      rank = data[2];
      dims_at = 3 + addr_;
    } else if (version == 1 || version == 2) {
      if (data[2] != kChunkedClass) return;
      rank = data[1];
      dims_at = 8 + addr_;
    } else {
      Refuse("has a layout message of a version Tessera does not write");
    }
    if (space_rank < 0 || rank != static_cast<size_t>(space_rank) + 1) {
      Refuse("declares chunks of another rank than its data");
    }
    if (data.size() < dims_at + 4 * rank) Refuse("has a short layout message");
    for (size_t d = 0; d < rank; ++d) {
      if (Little(data, dims_at + 4 * d, 4) == 0) Refuse("declares a chunk dimension of 0");
    }
  }

  const std::filesystem::path& path_;
  const std::string& name_;
  const size_t addr_, size_;
  const uint64_t base_;
};

}  // namespace

void CheckChunkDimensions(hid_t parent, const std::string& name,
                          const std::filesystem::path& path) {
  H5O_info_t info{};
  CheckStatus(
      H5Oget_info_by_name2(parent, name.c_str(), &info, H5O_INFO_BASIC | H5O_INFO_HDR, H5P_DEFAULT),
      path, "cannot open " + name);
  if (info.type != H5O_TYPE_DATASET) return;  // H5Dopen refuses it
  const File file(Check(H5Iget_file_id(parent), path, "cannot open " + name));
  const Plist fcpl(Check(H5Fget_create_plist(file.get()), path, "cannot open " + name));
  size_t sizeof_addr = 0, sizeof_size = 0;
  hsize_t userblock = 0;
  CheckStatus(H5Pget_sizes(fcpl.get(), &sizeof_addr, &sizeof_size), path, "cannot open " + name);
  CheckStatus(H5Pget_userblock(fcpl.get(), &userblock), path, "cannot open " + name);
  if (sizeof_addr < 1 || sizeof_addr > 8 || sizeof_size < 1 || sizeof_size > 8) {
    throw InputError(path, "malformed dataset file: address sizes out of range");
  }
  LayoutReader(path, name, sizeof_addr, sizeof_size, userblock).Check(info.addr);
}

}  // namespace tessera::hdf5
