#pragma once

// Small helpers over the HDF5 C API for the dataset file (io/dataset only): RAII handles for hid_t
// and the translation of HDF5 failures into InputError naming the file.

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace tessera::hdf5 {

// Owns one identifier and closes it with `Close` (H5Fclose, H5Dclose, ...).
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { Reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      Reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; returns false when the close failed (the identifier is released either way).
  bool Reset() {
    bool ok = true;
    if (id_ >= 0) ok = Close(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Dataspace = Handle<H5Sclose>;
using Datatype = Handle<H5Tclose>;
using Plist = Handle<H5Pclose>;
using Attribute = Handle<H5Aclose>;

// Closes a file that failed to write without letting the close fail: HDF5 1.10 keeps a file
// identifier whose close failed (e.g. the final metadata flush on a full disk) pointing at freed
// memory, so instead the file is truncated to 0 bytes (freeing its space; an empty file is not
// mistaken for a dataset) and HDF5's descriptor is swapped for an anonymous in-memory file that
// takes the last metadata writes. Falls back to a plain close when the driver is not sec2.
void Abandon(File& file);

// Turns off HDF5's automatic error printing for the calling thread (the error stack is per thread
// in the thread-safe library). Cheap; call it at every entry point and in every worker thread.
void SilenceErrors();

// One line describing the error on the calling thread's HDF5 error stack: the system's message
// when a system call failed (e.g. "No space left on device"), otherwise the innermost HDF5 message.
// Clears the stack.
std::string LastErrorMessage();

// Throws InputError(path, what + ": " + LastErrorMessage()).
[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what);

// Returns `id` or throws through Fail when it is negative.
hid_t Check(hid_t id, const std::filesystem::path& path, const std::string& what);
void CheckStatus(herr_t status, const std::filesystem::path& path, const std::string& what);

// A fixed-length, null-padded UTF-8 string type of `length` bytes (at least 1).
Datatype FixedString(size_t length, const std::filesystem::path& path);
// The longest of `values` in bytes, at least 1.
size_t LongestString(const std::vector<std::string>& values);
// Packs `values` into `length`-byte null-padded cells.
std::vector<char> PackStrings(const std::vector<std::string>& values, size_t length);
// The strings of `count` null-padded `length`-byte cells.
std::vector<std::string> UnpackStrings(const std::vector<char>& cells, size_t length, size_t count);

// Property lists: every group and dataset of a Tessera file is created without timestamps.
Plist GroupCreatePlist(const std::filesystem::path& path);
Plist DatasetCreatePlist(const std::filesystem::path& path);

Group CreateGroup(hid_t parent, const std::string& name, const std::filesystem::path& path);
Group OpenGroup(hid_t parent, const std::string& name, const std::filesystem::path& path);
Dataset OpenDataset(hid_t parent, const std::string& name, const std::filesystem::path& path,
                    hid_t dapl = H5P_DEFAULT);
bool Exists(hid_t parent, const std::string& name);

// Scalar and 1-D attributes.
void WriteAttribute(hid_t object, const std::string& name, int64_t value,
                    const std::filesystem::path& path);
void WriteAttribute(hid_t object, const std::string& name, double value,
                    const std::filesystem::path& path);
void WriteAttribute(hid_t object, const std::string& name, const std::string& value,
                    const std::filesystem::path& path);
void WriteAttribute(hid_t object, const std::string& name, const std::vector<std::string>& values,
                    const std::filesystem::path& path);
// Refuses a file whose attribute messages of `object` libhdf5 could not decode safely
// (CheckAttributeMessages) before it looks up `name`.
bool HasAttribute(hid_t object, const std::string& name, const std::filesystem::path& path);
int64_t ReadInt64Attribute(hid_t object, const std::string& name,
                           const std::filesystem::path& path);
double ReadDoubleAttribute(hid_t object, const std::string& name,
                           const std::filesystem::path& path);
std::string ReadStringAttribute(hid_t object, const std::string& name,
                                const std::filesystem::path& path);
std::vector<std::string> ReadStringListAttribute(hid_t object, const std::string& name,
                                                 const std::filesystem::path& path);

// A small non-extendible (contiguous) dataset of `dims` written at once from `data` (memory type
// `mem_type`, file type `file_type`); `data` may be null when the dataset is empty.
void WriteSmallDataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
                       const std::vector<hsize_t>& dims, const void* data,
                       const std::filesystem::path& path);
void WriteStringDataset(hid_t parent, const std::string& name,
                        const std::vector<std::string>& values, const std::filesystem::path& path,
                        size_t columns = 1);

// The current dimensions of a dataset.
std::vector<hsize_t> Dimensions(hid_t dataset, const std::filesystem::path& path);

// Refuses (InputError) a dataset whose declared size, `element_bytes` per element, is more than
// its stored bytes could hold: beyond deflate's largest ratio (1032:1) plus 1 MiB. HDF5 lets a
// file declare any dimensions without storing them, and reading such a claim would allocate for
// data that is not there (docs/RELIABILITY.md, Hostile content).
void CheckClaimedSize(hid_t dataset, size_t element_bytes, const std::filesystem::path& path,
                      const std::string& name);

// Reads a whole dataset of `expected_rank` dimensions as `mem_type` elements of T (`dims`
// returns the dimensions). Throws InputError when the rank differs or the size is a false claim
// (CheckClaimedSize).
template <typename T>
std::vector<T> ReadAll(hid_t dataset, hid_t mem_type, size_t expected_rank,
                       std::vector<hsize_t>* dims, const std::filesystem::path& path,
                       const std::string& name);
// Reads a whole fixed-length string dataset (1-D, or 2-D whose rows are flattened).
std::vector<std::string> ReadStrings(hid_t dataset, const std::filesystem::path& path,
                                     const std::string& name, std::vector<hsize_t>* dims = nullptr);

// Reads rows [first, first + count) of the leading dimension of `dataset` into `out` (which holds
// count * row_elements elements of `mem_type`).
void ReadRows(hid_t dataset, hid_t mem_type, hsize_t first, hsize_t count, void* out,
              const std::filesystem::path& path, const std::string& name);

}  // namespace tessera::hdf5
