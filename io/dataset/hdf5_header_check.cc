// Reads an object's header messages from the file's bytes (HDF5 File Format Specification,
// version 1 object headers, section IV.A.1.a; the Dataspace, Datatype, Data Layout and Attribute
// messages, IV.A.2.b, d, i and m).

#include "io/dataset/hdf5_header_check.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "core/util/error.h"
#include "io/dataset/hdf5_util.h"

namespace tessera::hdf5 {
namespace {

constexpr uint16_t kDataspaceMessage = 0x0001;
constexpr uint16_t kLayoutMessage = 0x0008;
constexpr uint16_t kAttributeMessage = 0x000C;
constexpr uint16_t kContinuationMessage = 0x0010;
constexpr uint8_t kSharedMessage = 0x02;  // message flag: the message lives elsewhere
constexpr uint8_t kChunkedClass = 2;
constexpr int kMaxChunks = 64;  // object header chunks followed; Tessera's files have one or two
constexpr size_t kMaxRank = 32;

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

struct Message {
  uint16_t type = 0;
  uint8_t flags = 0;
  std::vector<uint8_t> data;
};

// How the file encodes addresses and lengths, and where its HDF5 part begins.
struct FileSizes {
  size_t addr = 8, size = 8;
  uint64_t base = 0;
};

FileSizes ReadFileSizes(hid_t object, const std::filesystem::path& path, const std::string& what) {
  const File file(Check(H5Iget_file_id(object), path, what));
  const Plist fcpl(Check(H5Fget_create_plist(file.get()), path, what));
  FileSizes sizes;
  hsize_t userblock = 0;
  CheckStatus(H5Pget_sizes(fcpl.get(), &sizes.addr, &sizes.size), path, what);
  CheckStatus(H5Pget_userblock(fcpl.get(), &userblock), path, what);
  if (sizes.addr < 1 || sizes.addr > 8 || sizes.size < 1 || sizes.size > 8) {
    throw InputError(path, "malformed dataset file: address sizes out of range");
  }
  sizes.base = userblock;
  return sizes;
}

class HeaderCheck {
 public:
  HeaderCheck(const std::filesystem::path& path, std::string subject, FileSizes sizes)
      : path_(path), subject_(std::move(subject)), sizes_(sizes) {}

  void Read(uint64_t header_address) {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path_, "cannot read " + subject_);
    const off_t end = ::lseek(fd, 0, SEEK_END);
    try {
      ReadMessages(fd, sizes_.base + header_address, end < 0 ? 0 : static_cast<uint64_t>(end));
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
  }

  // A chunked layout has a dimension per axis of the dataspace and one for the element size.
  void CheckLayout() const {
    int space_rank = -1;
    for (const Message& message : messages_) {
      if (message.type == kDataspaceMessage && message.data.size() >= 2) {
        space_rank = message.data[1];
      }
    }
    for (const Message& message : messages_) {
      if (message.type == kLayoutMessage) CheckLayoutMessage(message.data, space_rank);
    }
  }

  void CheckAttributes() const {
    for (const Message& message : messages_) {
      if (message.type != kAttributeMessage) continue;
      if (message.flags & kSharedMessage) Refuse("has a shared attribute");
      CheckAttributeMessage(message.data);
    }
  }

 private:
  [[noreturn]] void Refuse(const std::string& what) const {
    throw InputError(path_, "malformed dataset file: " + subject_ + " " + what);
  }

  void ReadMessages(int fd, uint64_t at, uint64_t file_size) {
    const std::vector<uint8_t> prefix = ReadBytes(fd, at, 16, file_size);
    if (prefix.empty()) Refuse("has an object header outside the file");
    if (prefix[0] != 1) Refuse("has an object header of a version Tessera does not write");
    std::vector<std::pair<uint64_t, uint64_t>> chunks = {{at + 16, Little(prefix, 8, 4)}};
    for (size_t c = 0; c < chunks.size(); ++c) {
      if (c == kMaxChunks) Refuse("has an object header of too many parts");
      const std::vector<uint8_t> chunk =
          ReadBytes(fd, chunks[c].first, chunks[c].second, file_size);
      if (chunk.empty() && chunks[c].second > 0) Refuse("has an object header outside the file");
      for (size_t m = 0; m + 8 <= chunk.size();) {
        Message message;
        message.type = static_cast<uint16_t>(Little(chunk, m, 2));
        const size_t size = Little(chunk, m + 2, 2);
        message.flags = chunk[m + 4];
        if (m + 8 + size > chunk.size()) Refuse("has a header message longer than its header");
        message.data.assign(chunk.begin() + static_cast<ptrdiff_t>(m + 8),
                            chunk.begin() + static_cast<ptrdiff_t>(m + 8 + size));
        if (message.type == kContinuationMessage) {
          if (size < sizes_.addr + sizes_.size) Refuse("has a short continuation message");
          chunks.emplace_back(sizes_.base + Little(message.data, 0, sizes_.addr),
                              Little(message.data, sizes_.addr, sizes_.size));
        }
        messages_.push_back(std::move(message));
        m += 8 + size;
      }
    }
  }

  // libhdf5 1.10 divides by every chunk dimension without checking it.
  void CheckLayoutMessage(const std::vector<uint8_t>& data, int space_rank) const {
    if (data.size() < 3) Refuse("has a short layout message");
    const uint8_t version = data[0];
    size_t rank = 0, dims_at = 0;
    if (version == 3) {
      if (data[1] != kChunkedClass) return;
      rank = data[2];
      dims_at = 3 + sizes_.addr;
    } else if (version == 1 || version == 2) {
      if (data[2] != kChunkedClass) return;
      rank = data[1];
      dims_at = 8 + sizes_.addr;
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

  // An attribute message holds a name, a datatype, a dataspace and the value. libhdf5 1.10
  // copies each by the length the message claims, and a failed decode of one frees it twice,
  // so every part must lie in the message and decode.
  void CheckAttributeMessage(const std::vector<uint8_t>& m) const {
    if (m.size() < 8) Refuse("has a short attribute message");
    const uint8_t version = m[0];
    if (version < 1 || version > 3) {
      Refuse("has an attribute message of a version Tessera does not write");
    }
    if (version > 1 && m[1] != 0) Refuse("has an attribute of a shared type or dataspace");
    const size_t name_length = Little(m, 2, 2), type_length = Little(m, 4, 2),
                 space_length = Little(m, 6, 2);
    // Version 1 pads each part to 8 bytes; version 3 has a character set byte before the name.
    const auto padded = [version](size_t n) { return version == 1 ? (n + 7) / 8 * 8 : n; };
    const size_t name_at = version == 3 ? 9 : 8;
    const size_t type_at = name_at + padded(name_length);
    const size_t space_at = type_at + padded(type_length);
    const size_t value_at = space_at + padded(space_length);
    if (value_at > m.size()) Refuse("has an attribute message shorter than its parts");
    for (size_t i = 0; i + 1 < name_length; ++i) {
      if (m[name_at + i] == 0) Refuse("has an attribute name shorter than its length");
    }
    if (name_length == 0 || m[name_at + name_length - 1] != 0) {
      Refuse("has an attribute name without its end");
    }
    const uint64_t element = AttributeElementSize(m, type_at, type_length);
    const uint64_t count = AttributeElements(m, space_at, space_length);
    if (count > (m.size() - value_at) / element) {
      Refuse("has an attribute value longer than its message");
    }
  }

  // The size of one element of the datatype at [at, at + length): the types Tessera's writer
  // gives attributes (little- or big-endian integers of all their bits, IEEE floats, fixed-length
  // strings).
  uint64_t AttributeElementSize(const std::vector<uint8_t>& m, size_t at, size_t length) const {
    if (length < 8) Refuse("has a short attribute type");
    const uint8_t type_class = m[at] & 0x0F, type_version = m[at] >> 4;
    if (type_version < 1 || type_version > 3) Refuse("has an attribute type of unknown version");
    const uint64_t size = Little(m, at + 4, 4);
    const uint64_t offset = length >= 12 ? Little(m, at + 8, 2) : 0;
    const uint64_t precision = length >= 12 ? Little(m, at + 10, 2) : 0;
    switch (type_class) {
      case 0:  // fixed-point
        if (length < 12 || (size != 1 && size != 2 && size != 4 && size != 8) || offset != 0 ||
            precision != 8 * size) {
          Refuse("has an attribute of an integer type Tessera does not write");
        }
        return size;
      case 1:  // floating point: sign bit, exponent and mantissa places of IEEE 754
        if (length < 20 || !IsIeeeFloat(m, at, size, offset, precision)) {
          Refuse("has an attribute of a floating-point type Tessera does not write");
        }
        return size;
      case 3:  // string: padding 0 to 2, character set ASCII or UTF-8
        if (size == 0 || (m[at + 1] & 0x0F) > 2 || (m[at + 1] >> 4) > 1) {
          Refuse("has an attribute of a string type Tessera does not write");
        }
        return size;
      default:
        Refuse("has an attribute of a type Tessera does not write");
    }
  }

  static bool IsIeeeFloat(const std::vector<uint8_t>& m, size_t at, uint64_t size, uint64_t offset,
                          uint64_t precision) {
    const uint8_t sign = m[at + 2], exponent_at = m[at + 12], exponent_bits = m[at + 13],
                  mantissa_at = m[at + 14], mantissa_bits = m[at + 15];
    const uint64_t bias = Little(m, at + 16, 4);
    if (offset != 0 || precision != 8 * size || mantissa_at != 0) return false;
    if (size == 4) {
      return sign == 31 && exponent_at == 23 && exponent_bits == 8 && mantissa_bits == 23 &&
             bias == 127;
    }
    return size == 8 && sign == 63 && exponent_at == 52 && exponent_bits == 11 &&
           mantissa_bits == 52 && bias == 1023;
  }

  // The number of elements of the dataspace at [at, at + length): 1 for a scalar, 0 for null.
  uint64_t AttributeElements(const std::vector<uint8_t>& m, size_t at, size_t length) const {
    if (length < 4) Refuse("has a short attribute dataspace");
    const uint8_t version = m[at], rank = m[at + 1], flags = m[at + 2];
    enum { kScalar = 0, kSimple = 1, kNull = 2 };
    size_t dims_at = 0;
    int kind = kScalar;
    if (version == 1) {
      dims_at = 8;
      kind = rank > 0 ? kSimple : kScalar;
    } else if (version == 2) {
      dims_at = 4;
      kind = m[at + 3];
    } else {
      Refuse("has an attribute dataspace of a version Tessera does not write");
    }
    if (kind > kNull || (kind == kSimple) != (rank > 0) || rank > kMaxRank || (flags & ~1u)) {
      Refuse("has a malformed attribute dataspace");
    }
    const size_t dims_bytes = rank * sizes_.size * ((flags & 1u) ? 2 : 1);
    if (dims_at + dims_bytes > length) Refuse("has a short attribute dataspace");
    if (kind != kSimple) return kind == kScalar ? 1 : 0;
    uint64_t count = 1;
    for (size_t d = 0; d < rank; ++d) {
      const uint64_t dim = Little(m, at + dims_at + d * sizes_.size, sizes_.size);
      if (dim != 0 && count > std::numeric_limits<uint64_t>::max() / dim) {
        Refuse("has an attribute of too many elements");
      }
      count *= dim;
    }
    return count;
  }

  const std::filesystem::path& path_;
  const std::string subject_;
  const FileSizes sizes_;
  std::vector<Message> messages_;
};

}  // namespace

void CheckChunkDimensions(hid_t parent, const std::string& name,
                          const std::filesystem::path& path) {
  H5O_info_t info{};
  CheckStatus(
      H5Oget_info_by_name2(parent, name.c_str(), &info, H5O_INFO_BASIC | H5O_INFO_HDR, H5P_DEFAULT),
      path, "cannot open " + name);
  if (info.type != H5O_TYPE_DATASET) return;  // H5Dopen refuses it
  HeaderCheck check(path, "dataset " + name, ReadFileSizes(parent, path, "cannot open " + name));
  check.Read(info.addr);
  check.CheckLayout();
}

void CheckAttributeMessages(hid_t object, const std::filesystem::path& path) {
  H5O_info_t info{};
  CheckStatus(H5Oget_info2(object, &info, H5O_INFO_BASIC), path, "cannot read attributes");
  char name[256] = "";
  H5Iget_name(object, name, sizeof name);
  HeaderCheck check(path, std::string("object ") + (name[0] ? name : "?"),
                    ReadFileSizes(object, path, "cannot read attributes"));
  check.Read(info.addr);
  check.CheckAttributes();
}

}  // namespace tessera::hdf5
