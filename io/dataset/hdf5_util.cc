#include "io/dataset/hdf5_util.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "core/util/error.h"
#include "io/dataset/hdf5_header_check.h"

namespace tessera::hdf5 {
namespace {

struct ErrorWalk {
  std::string innermost;
  std::string system;  // the text of "error message = '...'" of a failed system call
};

herr_t CollectError(unsigned n, const H5E_error2_t* error, void* data) {
  auto* walk = static_cast<ErrorWalk*>(data);
  const std::string desc = error->desc != nullptr ? error->desc : "";
  if (n == 0) walk->innermost = desc;
  if (walk->system.empty()) {
    const std::string key = "error message = '";
    const size_t start = desc.find(key);
    if (start != std::string::npos) {
      const size_t end = desc.find('\'', start + key.size());
      if (end != std::string::npos)
        walk->system = desc.substr(start + key.size(), end - start - key.size());
    }
  }
  return 0;
}

}  // namespace

void Abandon(File& file) {
  if (!file.valid()) return;
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file.get(), H5P_DEFAULT, &handle) >= 0 && handle != nullptr) {
    const int fd = *static_cast<int*>(handle);
    if (ftruncate(fd, 0) != 0) {
      // Keep going: the swap below is what makes the close safe.
    }
    const int spare = memfd_create("tessera-abandoned-hdf5", MFD_CLOEXEC);
    if (spare >= 0) {
      dup2(spare, fd);
      close(spare);
    }
  }
  file.Reset();
  H5Eclear2(H5E_DEFAULT);
}

void SilenceErrors() {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

std::string LastErrorMessage() {
  ErrorWalk walk;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, CollectError, &walk);
  H5Eclear2(H5E_DEFAULT);
  if (!walk.system.empty()) return walk.system;
  if (walk.innermost.find("file signature not found") != std::string::npos) {
    return "not an HDF5 file";
  }
  if (walk.innermost.empty()) return "HDF5 error";
  // Keep the message to one line.
  std::string line = walk.innermost;
  std::replace(line.begin(), line.end(), '\n', ' ');
  return line;
}

void Fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path, what + ": " + LastErrorMessage());
}

hid_t Check(hid_t id, const std::filesystem::path& path, const std::string& what) {
  if (id < 0) Fail(path, what);
  return id;
}

void CheckStatus(herr_t status, const std::filesystem::path& path, const std::string& what) {
  if (status < 0) Fail(path, what);
}

Datatype FixedString(size_t length, const std::filesystem::path& path) {
  Datatype type(Check(H5Tcopy(H5T_C_S1), path, "cannot create a string type"));
  CheckStatus(H5Tset_size(type.get(), std::max<size_t>(length, 1)), path,
              "cannot create a string type");
  CheckStatus(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), path, "cannot create a string type");
  CheckStatus(H5Tset_cset(type.get(), H5T_CSET_UTF8), path, "cannot create a string type");
  return type;
}

size_t LongestString(const std::vector<std::string>& values) {
  size_t longest = 1;
  for (const auto& value : values) longest = std::max(longest, value.size());
  return longest;
}

std::vector<char> PackStrings(const std::vector<std::string>& values, size_t length) {
  std::vector<char> cells(values.size() * length, '\0');
  for (size_t i = 0; i < values.size(); ++i) {
    std::memcpy(cells.data() + i * length, values[i].data(), std::min(length, values[i].size()));
  }
  return cells;
}

std::vector<std::string> UnpackStrings(const std::vector<char>& cells, size_t length,
                                       size_t count) {
  std::vector<std::string> values(count);
  for (size_t i = 0; i < count; ++i) {
    const char* cell = cells.data() + i * length;
    size_t size = 0;
    while (size < length && cell[size] != '\0') ++size;
    values[i].assign(cell, size);
  }
  return values;
}

Plist GroupCreatePlist(const std::filesystem::path& path) {
  Plist plist(Check(H5Pcreate(H5P_GROUP_CREATE), path, "cannot create a property list"));
  CheckStatus(H5Pset_obj_track_times(plist.get(), 0), path, "cannot create a property list");
  return plist;
}

Plist DatasetCreatePlist(const std::filesystem::path& path) {
  Plist plist(Check(H5Pcreate(H5P_DATASET_CREATE), path, "cannot create a property list"));
  CheckStatus(H5Pset_obj_track_times(plist.get(), 0), path, "cannot create a property list");
  return plist;
}

Group CreateGroup(hid_t parent, const std::string& name, const std::filesystem::path& path) {
  const Plist gcpl = GroupCreatePlist(path);
  return Group(Check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), path,
                     "cannot create group " + name));
}

Group OpenGroup(hid_t parent, const std::string& name, const std::filesystem::path& path) {
  if (!Exists(parent, name)) throw InputError(path, "malformed dataset file: no group " + name);
  return Group(Check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), path, "cannot open " + name));
}

namespace {

// A byte count for a message, whole, however large.
std::string Bytes(long double bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%.0Lf", bytes);
  return text;
}

// Contiguous and compact data are stored as they are: the layout message's size must hold every
// element. libhdf5 1.10 trusts it and copies the elements out of a buffer of that size, past its
// end (a heap over-read under AddressSanitizer; found by the dataset fuzz target). Unallocated
// storage (size 0) reads as the fill value.
void CheckUncompressedStorage(hid_t dataset, const std::filesystem::path& path,
                              const std::string& name) {
  const hsize_t storage = H5Dget_storage_size(dataset);
  if (storage == 0) return;
  const Plist create(Check(H5Dget_create_plist(dataset), path, "cannot read " + name));
  const H5D_layout_t layout = H5Pget_layout(create.get());
  if (layout != H5D_CONTIGUOUS && layout != H5D_COMPACT) return;
  const Datatype file_type(Check(H5Dget_type(dataset), path, "cannot read " + name));
  long double needed = static_cast<long double>(H5Tget_size(file_type.get()));
  for (const hsize_t d : Dimensions(dataset, path)) needed *= static_cast<long double>(d);
  if (static_cast<long double>(storage) < needed) {
    throw InputError(path, "malformed dataset file: " + name + " stores " +
                               std::to_string(storage) + " bytes for elements of " + Bytes(needed));
  }
}

}  // namespace

Dataset OpenDataset(hid_t parent, const std::string& name, const std::filesystem::path& path,
                    hid_t dapl) {
  if (!Exists(parent, name)) throw InputError(path, "malformed dataset file: no dataset " + name);
  CheckChunkDimensions(parent, name, path);
  Dataset dataset(Check(H5Dopen2(parent, name.c_str(), dapl), path, "cannot open " + name));
  CheckUncompressedStorage(dataset.get(), path, name);
  return dataset;
}

bool Exists(hid_t parent, const std::string& name) {
  const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
  if (exists < 0) H5Eclear2(H5E_DEFAULT);
  return exists > 0;
}

namespace {

void WriteScalarAttribute(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                          const void* value, const std::filesystem::path& path) {
  const Dataspace space(Check(H5Screate(H5S_SCALAR), path, "cannot create a dataspace"));
  const Attribute attribute(
      Check(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            path, "cannot write attribute " + name));
  CheckStatus(H5Awrite(attribute.get(), mem_type, value), path, "cannot write attribute " + name);
}

Attribute OpenAttribute(hid_t object, const std::string& name, const std::filesystem::path& path) {
  if (!HasAttribute(object, name, path)) {
    throw InputError(path, "malformed dataset file: no attribute " + name);
  }
  return Attribute(
      Check(H5Aopen(object, name.c_str(), H5P_DEFAULT), path, "cannot read attribute " + name));
}

// Elements of an attribute's dataspace (1 for a scalar).
hsize_t AttributeElements(hid_t attribute, const std::filesystem::path& path,
                          const std::string& name) {
  const Dataspace space(Check(H5Aget_space(attribute), path, "cannot read attribute " + name));
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) Fail(path, "cannot read attribute " + name);
  return static_cast<hsize_t>(count);
}

// The length of a fixed-length string type. A type of length 0 is refused: the buffer would hold
// no byte per cell while libhdf5 writes one (a heap overflow; found by the dataset fuzz target).
size_t FixedStringLength(hid_t type, const std::filesystem::path& path, const std::string& what) {
  const size_t length = H5Tget_size(type);
  if (length == 0) {
    throw InputError(path, "malformed dataset file: " + what + " has strings of length 0");
  }
  return length;
}

std::vector<std::string> ReadStringCells(hid_t attribute, const std::filesystem::path& path,
                                         const std::string& name) {
  const Datatype type(Check(H5Aget_type(attribute), path, "cannot read attribute " + name));
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0) {
    throw InputError(path,
                     "malformed dataset file: attribute " + name + " is not a fixed-length string");
  }
  const size_t length = FixedStringLength(type.get(), path, "attribute " + name);
  const hsize_t count = AttributeElements(attribute, path, name);
  const Datatype mem = FixedString(length, path);
  std::vector<char> cells(static_cast<size_t>(count) * length + 1, '\0');
  if (count > 0) {
    CheckStatus(H5Aread(attribute, mem.get(), cells.data()), path, "cannot read attribute " + name);
  }
  return UnpackStrings(cells, length, static_cast<size_t>(count));
}

}  // namespace

void WriteAttribute(hid_t object, const std::string& name, int64_t value,
                    const std::filesystem::path& path) {
  WriteScalarAttribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, path);
}

void WriteAttribute(hid_t object, const std::string& name, double value,
                    const std::filesystem::path& path) {
  WriteScalarAttribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, path);
}

void WriteAttribute(hid_t object, const std::string& name, const std::string& value,
                    const std::filesystem::path& path) {
  const size_t length = std::max<size_t>(value.size(), 1);
  const Datatype type = FixedString(length, path);
  const std::vector<char> cells = PackStrings({value}, length);
  WriteScalarAttribute(object, name, type.get(), type.get(), cells.data(), path);
}

void WriteAttribute(hid_t object, const std::string& name, const std::vector<std::string>& values,
                    const std::filesystem::path& path) {
  const size_t length = LongestString(values);
  const Datatype type = FixedString(length, path);
  const hsize_t dims[1] = {values.size()};
  const Dataspace space(
      Check(H5Screate_simple(1, dims, nullptr), path, "cannot create a dataspace"));
  const Attribute attribute(
      Check(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
            path, "cannot write attribute " + name));
  const std::vector<char> cells = PackStrings(values, length);
  if (!values.empty()) {
    CheckStatus(H5Awrite(attribute.get(), type.get(), cells.data()), path,
                "cannot write attribute " + name);
  }
}

bool HasAttribute(hid_t object, const std::string& name, const std::filesystem::path& path) {
  CheckAttributeMessages(object, path);
  const htri_t exists = H5Aexists(object, name.c_str());
  if (exists < 0) H5Eclear2(H5E_DEFAULT);
  return exists > 0;
}

int64_t ReadInt64Attribute(hid_t object, const std::string& name,
                           const std::filesystem::path& path) {
  const Attribute attribute = OpenAttribute(object, name, path);
  if (AttributeElements(attribute.get(), path, name) != 1) {
    throw InputError(path, "malformed dataset file: attribute " + name + " is not a number");
  }
  int64_t value = 0;
  CheckStatus(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value), path,
              "cannot read attribute " + name);
  return value;
}

double ReadDoubleAttribute(hid_t object, const std::string& name,
                           const std::filesystem::path& path) {
  const Attribute attribute = OpenAttribute(object, name, path);
  if (AttributeElements(attribute.get(), path, name) != 1) {
    throw InputError(path, "malformed dataset file: attribute " + name + " is not a number");
  }
  double value = 0.0;
  CheckStatus(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), path,
              "cannot read attribute " + name);
  return value;
}

std::string ReadStringAttribute(hid_t object, const std::string& name,
                                const std::filesystem::path& path) {
  const Attribute attribute = OpenAttribute(object, name, path);
  std::vector<std::string> cells = ReadStringCells(attribute.get(), path, name);
  if (cells.size() != 1) {
    throw InputError(path, "malformed dataset file: attribute " + name + " is not one string");
  }
  return cells[0];
}

std::vector<std::string> ReadStringListAttribute(hid_t object, const std::string& name,
                                                 const std::filesystem::path& path) {
  const Attribute attribute = OpenAttribute(object, name, path);
  return ReadStringCells(attribute.get(), path, name);
}

void WriteSmallDataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
                       const std::vector<hsize_t>& dims, const void* data,
                       const std::filesystem::path& path) {
  const Dataspace space(Check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                              path, "cannot create a dataspace"));
  const Plist dcpl = DatasetCreatePlist(path);
  const Dataset dataset(Check(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                         dcpl.get(), H5P_DEFAULT),
                              path, "cannot create dataset " + name));
  hsize_t elements = 1;
  for (const hsize_t d : dims) elements *= d;
  if (elements > 0 && data != nullptr) {
    CheckStatus(H5Dwrite(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path,
                "cannot write");
  }
}

void WriteStringDataset(hid_t parent, const std::string& name,
                        const std::vector<std::string>& values, const std::filesystem::path& path,
                        size_t columns) {
  const size_t length = LongestString(values);
  const Datatype type = FixedString(length, path);
  const std::vector<char> cells = PackStrings(values, length);
  std::vector<hsize_t> dims = {values.size() / columns};
  if (columns > 1) dims.push_back(columns);
  WriteSmallDataset(parent, name, type.get(), type.get(), dims, cells.data(), path);
}

std::vector<hsize_t> Dimensions(hid_t dataset, const std::filesystem::path& path) {
  const Dataspace space(Check(H5Dget_space(dataset), path, "cannot read a dataspace"));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Fail(path, "cannot read a dataspace");
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) {
    Fail(path, "cannot read a dataspace");
  }
  return dims;
}

void CheckClaimedSize(hid_t dataset, size_t element_bytes, const std::filesystem::path& path,
                      const std::string& name) {
  // The file's element may be larger than the one read: libhdf5 converts through a buffer of the
  // file's (a label of 4 GB per element in a 96 kB file took 4 GB and 10 s; found by the dataset
  // fuzz target).
  const Datatype file_type(Check(H5Dget_type(dataset), path, "cannot read " + name));
  long double claimed =
      static_cast<long double>(std::max(element_bytes, H5Tget_size(file_type.get())));
  for (const hsize_t d : Dimensions(dataset, path)) claimed *= static_cast<long double>(d);
  constexpr long double kDeflateMaxRatio = 1032.0L;
  constexpr long double kSlack = 1024.0L * 1024.0L;
  // The storage size is what the layout message says; a contiguous layout may claim more than
  // the file holds (found by the dataset fuzz target: 4 GB in a 96 kB file), so the file's own
  // size bounds it too.
  const File file(Check(H5Iget_file_id(dataset), path, "cannot read " + name));
  hsize_t file_bytes = 0;
  CheckStatus(H5Fget_filesize(file.get(), &file_bytes), path, "cannot read " + name);
  const auto stored = static_cast<long double>(std::min(H5Dget_storage_size(dataset), file_bytes));
  if (claimed > kDeflateMaxRatio * stored + kSlack) {
    throw InputError(path, "malformed dataset file: " + name + " claims " + Bytes(claimed) +
                               " bytes but stores " + Bytes(stored));
  }
}

namespace {

// Tessera writes every number in the size it is read in. libhdf5 converts other sizes through a
// buffer of the file's elements, whatever their claimed size (4 GB per element took 4 GB), and
// for a floating-point type of 8,200 bytes its chunked read overran that buffer (a heap overflow
// under AddressSanitizer); both found by the dataset fuzz target.
void CheckElementSize(hid_t dataset, hid_t mem_type, const std::filesystem::path& path,
                      const std::string& name) {
  const Datatype file_type(Check(H5Dget_type(dataset), path, "cannot read " + name));
  if (H5Tget_size(file_type.get()) != H5Tget_size(mem_type)) {
    throw InputError(path, "malformed dataset file: " + name + " has elements of " +
                               std::to_string(H5Tget_size(file_type.get())) + " bytes, expected " +
                               std::to_string(H5Tget_size(mem_type)));
  }
}

}  // namespace

template <typename T>
std::vector<T> ReadAll(hid_t dataset, hid_t mem_type, size_t expected_rank,
                       std::vector<hsize_t>* dims, const std::filesystem::path& path,
                       const std::string& name) {
  const std::vector<hsize_t> found = Dimensions(dataset, path);
  if (found.size() != expected_rank) {
    throw InputError(path, "malformed dataset file: " + name + " has " +
                               std::to_string(found.size()) + " dimensions, expected " +
                               std::to_string(expected_rank));
  }
  CheckClaimedSize(dataset, sizeof(T), path, name);
  CheckElementSize(dataset, mem_type, path, name);
  hsize_t elements = 1;
  for (const hsize_t d : found) elements *= d;
  std::vector<T> values(static_cast<size_t>(elements));
  if (elements > 0) {
    CheckStatus(H5Dread(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path,
                "cannot read " + name);
  }
  if (dims != nullptr) *dims = found;
  return values;
}

template std::vector<int8_t> ReadAll<int8_t>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                             const std::filesystem::path&, const std::string&);
template std::vector<uint8_t> ReadAll<uint8_t>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                               const std::filesystem::path&, const std::string&);
template std::vector<uint16_t> ReadAll<uint16_t>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                                 const std::filesystem::path&, const std::string&);
template std::vector<int32_t> ReadAll<int32_t>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                               const std::filesystem::path&, const std::string&);
template std::vector<uint32_t> ReadAll<uint32_t>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                                 const std::filesystem::path&, const std::string&);
template std::vector<int64_t> ReadAll<int64_t>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                               const std::filesystem::path&, const std::string&);
template std::vector<uint64_t> ReadAll<uint64_t>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                                 const std::filesystem::path&, const std::string&);
template std::vector<double> ReadAll<double>(hid_t, hid_t, size_t, std::vector<hsize_t>*,
                                             const std::filesystem::path&, const std::string&);

std::vector<std::string> ReadStrings(hid_t dataset, const std::filesystem::path& path,
                                     const std::string& name, std::vector<hsize_t>* dims) {
  const Datatype type(Check(H5Dget_type(dataset), path, "cannot read " + name));
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0) {
    throw InputError(path, "malformed dataset file: " + name + " is not a fixed-length string");
  }
  const size_t length = FixedStringLength(type.get(), path, name);
  const std::vector<hsize_t> found = Dimensions(dataset, path);
  CheckClaimedSize(dataset, length, path, name);
  hsize_t count = 1;
  for (const hsize_t d : found) count *= d;
  const Datatype mem = FixedString(length, path);
  std::vector<char> cells(static_cast<size_t>(count) * length + 1, '\0');
  if (count > 0) {
    CheckStatus(H5Dread(dataset, mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data()), path,
                "cannot read " + name);
  }
  if (dims != nullptr) *dims = found;
  return UnpackStrings(cells, length, static_cast<size_t>(count));
}

void ReadRows(hid_t dataset, hid_t mem_type, hsize_t first, hsize_t count, void* out,
              const std::filesystem::path& path, const std::string& name) {
  if (count == 0) return;
  std::vector<hsize_t> dims = Dimensions(dataset, path);
  if (dims.empty() || first + count > dims[0]) {
    throw InputError(path, "malformed dataset file: " + name + " is too short");
  }
  CheckElementSize(dataset, mem_type, path, name);
  std::vector<hsize_t> start(dims.size(), 0);
  start[0] = first;
  dims[0] = count;
  const Dataspace file_space(Check(H5Dget_space(dataset), path, "cannot read " + name));
  CheckStatus(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                                  dims.data(), nullptr),
              path, "cannot read " + name);
  const Dataspace mem_space(
      Check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), path,
            "cannot read " + name));
  CheckStatus(H5Dread(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, out), path,
              "cannot read " + name);
}

}  // namespace tessera::hdf5
