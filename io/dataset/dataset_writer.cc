// The dataset file writer (schemas/dataset_file.md). Every extendible dataset is a Column: rows
// are copied into a buffer of one chunk; a full chunk is written through HDF5's filter pipeline
// (compression_threads == 0) or handed to a ChunkPipeline whose workers shuffle and deflate it
// exactly as HDF5's filters would, and whose single writer thread stores the chunks in submission
// order with H5Dwrite_chunk, so the file does not depend on the number of workers.

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "core/util/error.h"
#include "core/util/worker_pool.h"
#include "io/dataset/dataset_file.h"
#include "io/dataset/hdf5_util.h"

namespace tessera {
namespace {

static_assert(std::endian::native == std::endian::little,
              "chunks are written in the file's little-endian layout straight from memory");

constexpr size_t kSourceLength = 12;  // "ground_truth", the longest DetectionSource text

bool IsSafeName(const std::string& name) {
  if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// HDF5's shuffle filter (H5Z__filter_shuffle): byte j of element i goes to j * n + i; trailing
// bytes that do not fill an element stay in place.
void Shuffle(const uint8_t* src, size_t bytes, size_t element_size, uint8_t* dst) {
  const size_t n = element_size > 0 ? bytes / element_size : 0;
  if (element_size <= 1 || n <= 1) {
    std::memcpy(dst, src, bytes);
    return;
  }
  for (size_t j = 0; j < element_size; ++j) {
    uint8_t* out = dst + j * n;
    const uint8_t* in = src + j;
    for (size_t i = 0; i < n; ++i) out[i] = in[i * element_size];
  }
  const size_t done = n * element_size;
  if (done < bytes) std::memcpy(dst + done, src + done, bytes - done);
}

// Byte buffers reused by size, so that steady streaming allocates nothing.
class BufferPool {
 public:
  std::vector<uint8_t> Take(size_t size) {
    std::lock_guard lock(mutex_);
    auto& free = free_[size];
    if (free.empty()) return std::vector<uint8_t>(size);
    std::vector<uint8_t> buffer = std::move(free.back());
    free.pop_back();
    buffer.resize(size);
    return buffer;
  }
  void Give(std::vector<uint8_t> buffer) {
    if (buffer.capacity() == 0) return;
    std::lock_guard lock(mutex_);
    free_[buffer.capacity()].push_back(std::move(buffer));
  }

 private:
  std::mutex mutex_;
  std::map<size_t, std::vector<std::vector<uint8_t>>> free_;
};

// One extendible dataset written a chunk at a time.
struct Column {
  std::string name;
  hdf5::Dataset dataset;
  hdf5::Datatype owned_type;  // string types
  hid_t mem_type = H5I_INVALID_HID;
  size_t element_size = 0;  // bytes of one element (the shuffle's element)
  size_t row_bytes = 0;     // bytes of one row of the leading dimension
  hsize_t chunk_rows = 0;
  size_t rank = 1;
  std::vector<uint8_t> buffer;  // one chunk
  hsize_t buffered = 0;         // rows in `buffer`
  hsize_t emitted = 0;          // rows handed on (written or queued)
  hsize_t extent = 0;           // dataset extent in the file (touched by the HDF5 thread only)

  size_t ChunkBytes() const { return static_cast<size_t>(chunk_rows) * row_bytes; }
};

struct ChunkJob {
  Column* column = nullptr;
  hsize_t first_row = 0;  // chunk offset in the leading dimension
  hsize_t extent = 0;     // rows of the dataset once this chunk is in
  std::vector<uint8_t> raw;
  std::vector<uint8_t> packed;
};

// Shuffles and deflates chunks on `threads` workers; one more thread stores them in submission
// order. HDF5 is called from that thread only while the pipeline is busy.
class ChunkPipeline {
 public:
  ChunkPipeline(int threads, int level, size_t max_queued, std::filesystem::path path,
                BufferPool* pool)
      : level_(level),
        path_(std::move(path)),
        pool_(pool),
        scratch_(static_cast<size_t>(threads)),
        pipeline_(
            threads, max_queued, [this](ChunkJob& job, int worker) { Compress(job, worker); },
            [this](ChunkJob& job) { Store(job); }) {}
  ChunkPipeline(const ChunkPipeline&) = delete;
  ChunkPipeline& operator=(const ChunkPipeline&) = delete;

  // Queues a chunk; waits while the queue is full. Throws an earlier chunk's error, if any.
  void Submit(ChunkJob job) { pipeline_.Submit(std::move(job)); }
  // Waits until every queued chunk is written.
  void Drain() { pipeline_.Drain(); }
  void ThrowIfFailedNow() { pipeline_.Check(); }
  void Stop() { pipeline_.Stop(); }

 private:
  struct Scratch {
    std::vector<uint8_t> shuffled;
    std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> compressor{
        nullptr, &libdeflate_free_compressor};
  };

  // libdeflate, not zlib: its level 1 is about three times as fast on these chunks and writes the
  // same zlib stream, which HDF5's deflate filter reads (docs/PERFORMANCE.md). zlib stays for
  // level 0 (stored blocks), which libdeflate 1.14 does not offer.
  void Compress(ChunkJob& job, int worker) {
    Scratch& scratch = scratch_[static_cast<size_t>(worker)];
    if (level_ > 0 && !scratch.compressor) {
      scratch.compressor.reset(libdeflate_alloc_compressor(level_));
    }
    const size_t bytes = job.raw.size();
    scratch.shuffled.resize(bytes);
    Shuffle(job.raw.data(), bytes, job.column->element_size, scratch.shuffled.data());
    size_t packed_size = 0;
    if (scratch.compressor) {
      job.packed = pool_->Take(libdeflate_zlib_compress_bound(scratch.compressor.get(), bytes));
      packed_size = libdeflate_zlib_compress(scratch.compressor.get(), scratch.shuffled.data(),
                                             bytes, job.packed.data(), job.packed.size());
    } else {
      uLongf size = compressBound(static_cast<uLong>(bytes));
      job.packed = pool_->Take(static_cast<size_t>(size));
      if (compress2(job.packed.data(), &size, scratch.shuffled.data(), static_cast<uLong>(bytes),
                    level_) == Z_OK) {
        packed_size = static_cast<size_t>(size);
      }
    }
    if (packed_size == 0) throw InputError(path_, "cannot write: compression failed");
    job.packed.resize(packed_size);
  }

  void Store(ChunkJob& job) {
    hdf5::SilenceErrors();  // per thread
    Column& column = *job.column;
    std::vector<hsize_t> offset(column.rank, 0);
    offset[0] = job.first_row;
    if (job.extent > column.extent) {
      std::vector<hsize_t> dims = hdf5::Dimensions(column.dataset.get(), path_);
      dims[0] = job.extent;
      hdf5::CheckStatus(H5Dset_extent(column.dataset.get(), dims.data()), path_, "cannot write");
      column.extent = job.extent;
    }
    hdf5::CheckStatus(H5Dwrite_chunk(column.dataset.get(), H5P_DEFAULT, 0, offset.data(),
                                     job.packed.size(), job.packed.data()),
                      path_, "cannot write");
    pool_->Give(std::move(job.raw));
    pool_->Give(std::move(job.packed));
  }

  const int level_;
  const std::filesystem::path path_;
  BufferPool* pool_;
  std::vector<Scratch> scratch_;  // per worker
  OrderedPipeline<ChunkJob> pipeline_;
};

}  // namespace

class DatasetWriter::Impl {
 public:
  Impl(std::filesystem::path path, DatasetHeader header, std::vector<DatasetPerson> persons,
       DatasetWriterOptions options);
  ~Impl();

  void Append(const DatasetSample& sample);
  void Finish(const std::vector<AttributeAgreement>& agreement);

  int64_t samples = 0;
  uint64_t points = 0;

 private:
  Column& AddColumn(hid_t group, const std::string& name, hid_t file_type, hid_t mem_type,
                    size_t element_size, const std::vector<hsize_t>& trailing, int chunk_rows,
                    hdf5::Datatype owned_type = {});
  Column& AddStringColumn(hid_t group, const std::string& name, size_t length, int chunk_rows);

  // Copies rows into the column, emitting full chunks.
  void Put(Column& column, const void* rows, hsize_t count = 1);
  void PutZeros(Column& column, hsize_t count);
  void PutString(Column& column, const std::string& value);
  template <typename T>
  void PutValue(Column& column, T value) {
    Put(column, &value);
  }
  void PutMat(Column& column, const cv::Mat& mat, int type);
  void Emit(Column& column);
  void WriteDirect(Column& column, const uint8_t* data, hsize_t first_row, hsize_t rows);
  void FlushAll();
  void Drain();
  void CheckUsable() const;

  void WriteRecordingColumns();
  void WritePersons();
  void WriteAgreement(const std::vector<AttributeAgreement>& agreement);
  void WriteRootAttributes();
  void Close();
  void Teardown();
  void Create();

  const std::filesystem::path path_;
  const DatasetHeader header_;
  const std::vector<DatasetPerson> persons_;
  const DatasetWriterOptions options_;
  std::unordered_map<std::string, int32_t> person_index_;
  std::vector<int64_t> person_samples_;
  size_t person_length_ = 1;
  size_t subject_length_ = 1;
  // recording_id -> name and sequence kind, for /samples/recording and sequence_kind at Finish.
  std::map<int64_t, std::pair<std::string, std::string>> recordings_;

  BufferPool pool_;
  hdf5::File file_;
  hdf5::Plist dapl_;
  hdf5::Group clouds_, samples_group_, labels_group_, votes_group_, crops_;
  std::vector<std::unique_ptr<Column>> columns_;
  Column* xyz_ = nullptr;
  Column* rgb_ = nullptr;
  Column* offsets_ = nullptr;
  Column *person_ = nullptr, *recording_id_ = nullptr, *sequence_ = nullptr, *frame_ = nullptr;
  Column *detection_id_ = nullptr, *timestamp_ = nullptr, *distance_ = nullptr;
  Column *bearing_ = nullptr, *orientation_ = nullptr, *visible_ = nullptr, *source_ = nullptr;
  Column *from_mask_ = nullptr, *box_ = nullptr, *point_count_ = nullptr;
  Column *person_index_column_ = nullptr, *subject_ = nullptr;
  Column *crop_rgb_ = nullptr, *crop_depth_ = nullptr, *crop_mask_ = nullptr;
  std::vector<Column*> labels_, votes_;
  std::unique_ptr<ChunkPipeline> pipeline_;  // compression_threads > 0
  bool finished_ = false;
  bool broken_ = false;  // a write failed: the file is incomplete
};

DatasetWriter::Impl::Impl(std::filesystem::path path, DatasetHeader header,
                          std::vector<DatasetPerson> persons, DatasetWriterOptions options)
    : path_(std::move(path)),
      header_(std::move(header)),
      persons_(std::move(persons)),
      options_(options) {
  hdf5::SilenceErrors();
  const size_t attributes = header_.attributes.size();
  for (const auto& name : header_.attributes) {
    if (!IsSafeName(name)) {
      throw std::invalid_argument("attribute name '" + name +
                                  "' is not of the form [a-z][a-z0-9_]*");
    }
  }
  if (std::set<std::string>(header_.attributes.begin(), header_.attributes.end()).size() !=
      attributes) {
    throw std::invalid_argument("attribute names repeat");
  }
  std::vector<std::string> codes, subjects;
  for (size_t i = 0; i < persons_.size(); ++i) {
    const DatasetPerson& person = persons_[i];
    if (person.labels.size() != attributes || person.votes.size() != attributes ||
        person.basis.size() != attributes || person.truth.size() != attributes) {
      throw std::invalid_argument("person " + person.code +
                                  " needs one label, vote count, basis "
                                  "and truth per attribute");
    }
    if (!person_index_.emplace(person.code, static_cast<int32_t>(i)).second) {
      throw std::invalid_argument("person " + person.code + " repeats");
    }
    codes.push_back(person.code);
    subjects.push_back(person.subject);
  }
  person_samples_.assign(persons_.size(), 0);
  person_length_ = hdf5::LongestString(codes);
  subject_length_ = hdf5::LongestString(subjects);
  if (options_.gzip_level < 0 || options_.gzip_level > 9) {
    throw InputError("gzip level", "must be 0 to 9, not " + std::to_string(options_.gzip_level));
  }
  if (options_.compression_threads < 0 || options_.sample_chunk < 1 || options_.point_chunk < 1 ||
      options_.crop_chunk < 1 || options_.max_queued_chunks < 0) {
    throw std::invalid_argument("dataset writer options out of range");
  }

  try {
    Create();
  } catch (...) {
    Teardown();
    throw;
  }
}

void DatasetWriter::Impl::Create() {
  const hdf5::Plist fcpl(hdf5::Check(H5Pcreate(H5P_FILE_CREATE), path_, "cannot create"));
  hdf5::CheckStatus(H5Pset_obj_track_times(fcpl.get(), 0), path_, "cannot create");
  const hdf5::Plist fapl(hdf5::Check(H5Pcreate(H5P_FILE_ACCESS), path_, "cannot create"));
  hdf5::CheckStatus(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_EARLIEST, H5F_LIBVER_V18), path_,
                    "cannot create");
  file_ = hdf5::File(hdf5::Check(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()),
                                 path_, "cannot create"));
  // Chunks are written whole, so the writer needs no chunk cache.
  dapl_ = hdf5::Plist(hdf5::Check(H5Pcreate(H5P_DATASET_ACCESS), path_, "cannot create"));
  hdf5::CheckStatus(H5Pset_chunk_cache(dapl_.get(), H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 0, 1.0), path_,
                    "cannot create");

  clouds_ = hdf5::CreateGroup(file_.get(), "clouds", path_);
  samples_group_ = hdf5::CreateGroup(file_.get(), "samples", path_);
  labels_group_ = hdf5::CreateGroup(file_.get(), "labels", path_);
  votes_group_ = hdf5::CreateGroup(file_.get(), "votes", path_);
  crops_ = hdf5::CreateGroup(file_.get(), "crops", path_);

  const int sc = options_.sample_chunk;
  const hid_t clouds = clouds_.get();
  xyz_ = &AddColumn(clouds, "xyz", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, 4, {3}, options_.point_chunk);
  rgb_ = &AddColumn(clouds, "rgb", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, {3}, options_.point_chunk);
  offsets_ = &AddColumn(clouds, "offsets", H5T_STD_U64LE, H5T_NATIVE_UINT64, 8, {}, sc);

  const hid_t s = samples_group_.get();
  person_ = &AddStringColumn(s, "person", person_length_, sc);
  recording_id_ = &AddColumn(s, "recording_id", H5T_STD_I64LE, H5T_NATIVE_INT64, 8, {}, sc);
  sequence_ = &AddColumn(s, "sequence", H5T_STD_I32LE, H5T_NATIVE_INT32, 4, {}, sc);
  frame_ = &AddColumn(s, "frame", H5T_STD_I64LE, H5T_NATIVE_INT64, 8, {}, sc);
  detection_id_ = &AddColumn(s, "detection_id", H5T_STD_I64LE, H5T_NATIVE_INT64, 8, {}, sc);
  timestamp_ = &AddColumn(s, "timestamp", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, {}, sc);
  distance_ = &AddColumn(s, "distance", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, {}, sc);
  bearing_ = &AddColumn(s, "bearing_deg", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, {}, sc);
  orientation_ = &AddColumn(s, "orientation_deg", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, {}, sc);
  visible_ = &AddColumn(s, "visible_fraction", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, {}, sc);
  source_ = &AddStringColumn(s, "source", kSourceLength, sc);
  from_mask_ = &AddColumn(s, "from_mask", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, {}, sc);
  box_ = &AddColumn(s, "box", H5T_STD_I32LE, H5T_NATIVE_INT32, 4, {4}, sc);
  point_count_ = &AddColumn(s, "point_count", H5T_STD_U32LE, H5T_NATIVE_UINT32, 4, {}, sc);
  person_index_column_ = &AddColumn(s, "person_index", H5T_STD_I32LE, H5T_NATIVE_INT32, 4, {}, sc);
  subject_ = &AddStringColumn(s, "subject", subject_length_, sc);

  for (const auto& attribute : header_.attributes) {
    labels_.push_back(
        &AddColumn(labels_group_.get(), attribute, H5T_STD_I8LE, H5T_NATIVE_INT8, 1, {}, sc));
    votes_.push_back(
        &AddColumn(votes_group_.get(), attribute, H5T_STD_U16LE, H5T_NATIVE_UINT16, 2, {3}, sc));
  }

  const hsize_t h = kCropHeight, w = kCropWidth;
  const int cc = options_.crop_chunk;
  crop_rgb_ = &AddColumn(crops_.get(), "rgb", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, {h, w, 3}, cc);
  crop_depth_ = &AddColumn(crops_.get(), "depth", H5T_STD_U16LE, H5T_NATIVE_UINT16, 2, {h, w}, cc);
  crop_mask_ = &AddColumn(crops_.get(), "mask", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, {h, w}, cc);

  if (options_.compression_threads > 0) {
    const size_t threads = static_cast<size_t>(options_.compression_threads);
    const size_t queued = options_.max_queued_chunks > 0
                              ? static_cast<size_t>(options_.max_queued_chunks)
                              : std::max<size_t>(8, 4 * threads);
    pipeline_ = std::make_unique<ChunkPipeline>(options_.compression_threads, options_.gzip_level,
                                                queued, path_, &pool_);
  }
  PutValue<uint64_t>(*offsets_, 0);
}

DatasetWriter::Impl::~Impl() { Teardown(); }

void DatasetWriter::Impl::Teardown() {
  // Stop the threads before the datasets they write go away, then close everything, ignoring
  // errors. An unfinished file is abandoned: emptied, and closed so that the close cannot fail.
  if (pipeline_) pipeline_->Stop();
  pipeline_.reset();
  columns_.clear();
  crops_.Reset();
  votes_group_.Reset();
  labels_group_.Reset();
  samples_group_.Reset();
  clouds_.Reset();
  dapl_.Reset();
  hdf5::Abandon(file_);
  H5Eclear2(H5E_DEFAULT);
}

Column& DatasetWriter::Impl::AddColumn(hid_t group, const std::string& name, hid_t file_type,
                                       hid_t mem_type, size_t element_size,
                                       const std::vector<hsize_t>& trailing, int chunk_rows,
                                       hdf5::Datatype owned_type) {
  auto column = std::make_unique<Column>();
  column->name = name;
  column->mem_type = mem_type;
  column->element_size = element_size;
  column->chunk_rows = static_cast<hsize_t>(chunk_rows);
  column->rank = 1 + trailing.size();
  size_t row_elements = 1;
  for (const hsize_t d : trailing) row_elements *= static_cast<size_t>(d);
  column->row_bytes = row_elements * element_size;

  std::vector<hsize_t> dims = {0}, max_dims = {H5S_UNLIMITED}, chunk = {column->chunk_rows};
  for (const hsize_t d : trailing) {
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(d);
  }
  const int rank = static_cast<int>(column->rank);
  const hdf5::Dataspace space(hdf5::Check(H5Screate_simple(rank, dims.data(), max_dims.data()),
                                          path_, "cannot create dataset " + name));
  const hdf5::Plist dcpl = hdf5::DatasetCreatePlist(path_);
  hdf5::CheckStatus(H5Pset_chunk(dcpl.get(), rank, chunk.data()), path_, "cannot create " + name);
  hdf5::CheckStatus(H5Pset_shuffle(dcpl.get()), path_, "cannot create " + name);
  hdf5::CheckStatus(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options_.gzip_level)), path_,
                    "cannot create " + name);
  column->dataset = hdf5::Dataset(hdf5::Check(
      H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), dapl_.get()),
      path_, "cannot create dataset " + name));
  column->owned_type = std::move(owned_type);
  column->buffer = pool_.Take(column->ChunkBytes());
  columns_.push_back(std::move(column));
  return *columns_.back();
}

Column& DatasetWriter::Impl::AddStringColumn(hid_t group, const std::string& name, size_t length,
                                             int chunk_rows) {
  hdf5::Datatype type = hdf5::FixedString(length, path_);
  const hid_t id = type.get();
  return AddColumn(group, name, id, id, length, {}, chunk_rows, std::move(type));
}

void DatasetWriter::Impl::Put(Column& column, const void* rows, hsize_t count) {
  const auto* src = static_cast<const uint8_t*>(rows);
  while (count > 0) {
    const hsize_t n = std::min(count, column.chunk_rows - column.buffered);
    const size_t bytes = static_cast<size_t>(n) * column.row_bytes;
    std::memcpy(column.buffer.data() + static_cast<size_t>(column.buffered) * column.row_bytes, src,
                bytes);
    src += bytes;
    count -= n;
    column.buffered += n;
    if (column.buffered == column.chunk_rows) Emit(column);
  }
}

void DatasetWriter::Impl::PutZeros(Column& column, hsize_t count) {
  while (count > 0) {
    const hsize_t n = std::min(count, column.chunk_rows - column.buffered);
    std::memset(column.buffer.data() + static_cast<size_t>(column.buffered) * column.row_bytes, 0,
                static_cast<size_t>(n) * column.row_bytes);
    count -= n;
    column.buffered += n;
    if (column.buffered == column.chunk_rows) Emit(column);
  }
}

void DatasetWriter::Impl::PutString(Column& column, const std::string& value) {
  uint8_t* cell = column.buffer.data() + static_cast<size_t>(column.buffered) * column.row_bytes;
  std::memset(cell, 0, column.row_bytes);
  std::memcpy(cell, value.data(), std::min(value.size(), column.row_bytes));
  if (++column.buffered == column.chunk_rows) Emit(column);
}

void DatasetWriter::Impl::PutMat(Column& column, const cv::Mat& mat, int type) {
  if (mat.empty()) {
    PutZeros(column, 1);
    return;
  }
  if (mat.type() != type || mat.rows != kCropHeight || mat.cols != kCropWidth) {
    throw std::invalid_argument("crops must be " + std::to_string(kCropHeight) + " x " +
                                std::to_string(kCropWidth) + " of the documented type");
  }
  uint8_t* cell = column.buffer.data() + static_cast<size_t>(column.buffered) * column.row_bytes;
  const size_t row = column.row_bytes / static_cast<size_t>(kCropHeight);
  for (int y = 0; y < kCropHeight; ++y) {
    std::memcpy(cell + static_cast<size_t>(y) * row, mat.ptr(y), row);
  }
  if (++column.buffered == column.chunk_rows) Emit(column);
}

void DatasetWriter::Impl::WriteDirect(Column& column, const uint8_t* data, hsize_t first_row,
                                      hsize_t rows) {
  std::vector<hsize_t> dims = hdf5::Dimensions(column.dataset.get(), path_);
  dims[0] = first_row + rows;
  hdf5::CheckStatus(H5Dset_extent(column.dataset.get(), dims.data()), path_, "cannot write");
  column.extent = dims[0];
  std::vector<hsize_t> start(column.rank, 0), count = dims;
  start[0] = first_row;
  count[0] = rows;
  const hdf5::Dataspace file_space(
      hdf5::Check(H5Dget_space(column.dataset.get()), path_, "cannot write"));
  hdf5::CheckStatus(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                                        count.data(), nullptr),
                    path_, "cannot write");
  const hdf5::Dataspace mem_space(
      hdf5::Check(H5Screate_simple(static_cast<int>(column.rank), count.data(), nullptr), path_,
                  "cannot write"));
  hdf5::CheckStatus(H5Dwrite(column.dataset.get(), column.mem_type, mem_space.get(),
                             file_space.get(), H5P_DEFAULT, data),
                    path_, "cannot write");
}

void DatasetWriter::Impl::Emit(Column& column) {
  const hsize_t rows = column.buffered;
  if (rows == 0) return;
  const hsize_t first_row = column.emitted;
  column.emitted += rows;
  column.buffered = 0;
  try {
    if (!pipeline_) {
      WriteDirect(column, column.buffer.data(), first_row, rows);
      return;
    }
    // The last chunk is padded with zeros; the extent says how many rows are real.
    const size_t used = static_cast<size_t>(rows) * column.row_bytes;
    std::memset(column.buffer.data() + used, 0, column.buffer.size() - used);
    ChunkJob job;
    job.column = &column;
    job.first_row = first_row;
    job.extent = first_row + rows;
    job.raw = std::exchange(column.buffer, pool_.Take(column.ChunkBytes()));
    pipeline_->Submit(std::move(job));
  } catch (...) {
    broken_ = true;
    throw;
  }
}

void DatasetWriter::Impl::CheckUsable() const {
  if (finished_) throw std::logic_error("the dataset writer is finished");
  if (broken_) throw InputError(path_, "cannot write: an earlier write failed");
}

void DatasetWriter::Impl::Append(const DatasetSample& sample) {
  CheckUsable();
  hdf5::SilenceErrors();
  const auto found = person_index_.find(sample.person);
  if (found == person_index_.end()) {
    throw std::invalid_argument("sample of unknown person " + sample.person);
  }
  const PointCloud& cloud = sample.cloud;
  if (cloud.xyz.size() % 3 != 0 || (!cloud.rgb.empty() && cloud.rgb.size() != cloud.xyz.size())) {
    throw std::invalid_argument("cloud arrays of a sample of " + sample.person + " differ in size");
  }
  if (cloud.size() > std::numeric_limits<uint32_t>::max()) {
    throw std::invalid_argument("cloud too large");
  }
  const auto check_crop = [](const cv::Mat& mat, int type) {
    if (!mat.empty() && (mat.type() != type || mat.rows != kCropHeight || mat.cols != kCropWidth)) {
      throw std::invalid_argument("crops must be " + std::to_string(kCropHeight) + " x " +
                                  std::to_string(kCropWidth) + " of the documented type");
    }
  };
  check_crop(sample.crop_rgb, CV_8UC3);
  check_crop(sample.crop_depth, CV_16UC1);
  check_crop(sample.crop_mask, CV_8UC1);
  const auto recording = recordings_.find(sample.recording_id);
  if (recording == recordings_.end()) {
    recordings_.emplace(sample.recording_id, std::pair{sample.recording, sample.sequence_kind});
  } else if (recording->second.first != sample.recording ||
             recording->second.second != sample.sequence_kind) {
    throw std::invalid_argument("recording " + std::to_string(sample.recording_id) +
                                " has two names or sequence kinds");
  }
  if (pipeline_) pipeline_->ThrowIfFailedNow();

  const int32_t index = found->second;
  const DatasetPerson& person = persons_[static_cast<size_t>(index)];
  const hsize_t n = cloud.size();
  Put(*xyz_, cloud.xyz.data(), n);
  if (cloud.rgb.empty()) {
    PutZeros(*rgb_, n);
  } else {
    Put(*rgb_, cloud.rgb.data(), n);
  }
  points += n;
  PutValue<uint64_t>(*offsets_, points);

  PutString(*person_, sample.person);
  PutValue<int64_t>(*recording_id_, sample.recording_id);
  PutValue<int32_t>(*sequence_, sample.sequence);
  PutValue<int64_t>(*frame_, sample.frame);
  PutValue<int64_t>(*detection_id_, sample.detection_id);
  PutValue<double>(*timestamp_, sample.timestamp);
  PutValue<double>(*distance_, sample.distance);
  PutValue<double>(*bearing_, sample.bearing_deg);
  PutValue<double>(*orientation_, sample.orientation_deg);
  PutValue<double>(*visible_, sample.visible_fraction);
  PutString(*source_, ToString(sample.source));
  PutValue<uint8_t>(*from_mask_, sample.from_mask ? 1 : 0);
  const int32_t box[4] = {sample.box.x0, sample.box.y0, sample.box.x1, sample.box.y1};
  Put(*box_, box);
  PutValue<uint32_t>(*point_count_, static_cast<uint32_t>(n));
  PutValue<int32_t>(*person_index_column_, index);
  PutString(*subject_, person.subject);
  for (size_t a = 0; a < labels_.size(); ++a) {
    PutValue<int8_t>(*labels_[a], person.labels[a]);
    Put(*votes_[a], person.votes[a].data());
  }
  PutMat(*crop_rgb_, sample.crop_rgb, CV_8UC3);
  PutMat(*crop_depth_, sample.crop_depth, CV_16UC1);
  PutMat(*crop_mask_, sample.crop_mask, CV_8UC1);
  ++person_samples_[static_cast<size_t>(index)];
  ++samples;
}

void DatasetWriter::Impl::FlushAll() {
  for (auto& column : columns_) Emit(*column);
}

void DatasetWriter::Impl::Drain() {
  if (!pipeline_) return;
  try {
    pipeline_->Drain();
  } catch (...) {
    broken_ = true;
    throw;
  }
}

void DatasetWriter::Impl::WriteRecordingColumns() {
  std::vector<std::string> names, kinds;
  for (const auto& [id, recording] : recordings_) {
    names.push_back(recording.first);
    kinds.push_back(recording.second);
  }
  const int sc = options_.sample_chunk;
  Column& name_column =
      AddStringColumn(samples_group_.get(), "recording", hdf5::LongestString(names), sc);
  Column& kind_column =
      AddStringColumn(samples_group_.get(), "sequence_kind", hdf5::LongestString(kinds), sc);
  // Read /samples/recording_id back a chunk at a time (it is complete on disk after Drain).
  std::vector<int64_t> ids(static_cast<size_t>(sc));
  for (hsize_t first = 0; first < static_cast<hsize_t>(samples);
       first += static_cast<hsize_t>(sc)) {
    const hsize_t count =
        std::min<hsize_t>(static_cast<hsize_t>(sc), static_cast<hsize_t>(samples) - first);
    hdf5::ReadRows(recording_id_->dataset.get(), H5T_NATIVE_INT64, first, count, ids.data(), path_,
                   "recording_id");
    for (hsize_t i = 0; i < count; ++i) {
      const auto& recording = recordings_.at(ids[static_cast<size_t>(i)]);
      PutString(name_column, recording.first);
      PutString(kind_column, recording.second);
    }
  }
  Emit(name_column);
  Emit(kind_column);
  Drain();
}

void DatasetWriter::Impl::WritePersons() {
  const hdf5::Group group = hdf5::CreateGroup(file_.get(), "persons", path_);
  std::vector<std::string> codes, subjects, datasets;
  for (const auto& person : persons_) {
    codes.push_back(person.code);
    subjects.push_back(person.subject);
    datasets.push_back(person.dataset);
  }
  hdf5::WriteStringDataset(group.get(), "code", codes, path_);
  hdf5::WriteStringDataset(group.get(), "subject", subjects, path_);
  hdf5::WriteStringDataset(group.get(), "dataset", datasets, path_);
  const hsize_t p = persons_.size();
  hdf5::WriteSmallDataset(group.get(), "sample_count", H5T_STD_I64LE, H5T_NATIVE_INT64, {p},
                          person_samples_.data(), path_);
  const hdf5::Group labels = hdf5::CreateGroup(group.get(), "labels", path_);
  const hdf5::Group votes = hdf5::CreateGroup(group.get(), "votes", path_);
  const hdf5::Group basis = hdf5::CreateGroup(group.get(), "basis", path_);
  const hdf5::Group truth = hdf5::CreateGroup(group.get(), "truth", path_);
  for (size_t a = 0; a < header_.attributes.size(); ++a) {
    const std::string& name = header_.attributes[a];
    std::vector<int8_t> label_values, basis_values, truth_values;
    std::vector<uint16_t> vote_values;
    for (const auto& person : persons_) {
      label_values.push_back(person.labels[a]);
      basis_values.push_back(person.basis[a]);
      truth_values.push_back(person.truth[a]);
      vote_values.insert(vote_values.end(), person.votes[a].begin(), person.votes[a].end());
    }
    hdf5::WriteSmallDataset(labels.get(), name, H5T_STD_I8LE, H5T_NATIVE_INT8, {p},
                            label_values.data(), path_);
    hdf5::WriteSmallDataset(votes.get(), name, H5T_STD_U16LE, H5T_NATIVE_UINT16, {p, 3},
                            vote_values.data(), path_);
    hdf5::WriteSmallDataset(basis.get(), name, H5T_STD_I8LE, H5T_NATIVE_INT8, {p},
                            basis_values.data(), path_);
    hdf5::WriteSmallDataset(truth.get(), name, H5T_STD_I8LE, H5T_NATIVE_INT8, {p},
                            truth_values.data(), path_);
  }
}

void DatasetWriter::Impl::WriteAgreement(const std::vector<AttributeAgreement>& agreement) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const hdf5::Group group = hdf5::CreateGroup(file_.get(), "agreement", path_);
  for (size_t a = 0; a < header_.attributes.size(); ++a) {
    const AttributeAgreement& figures = agreement[a];
    const hdf5::Group g = hdf5::CreateGroup(group.get(), header_.attributes[a], path_);
    hdf5::WriteAttribute(g.get(), "fleiss_kappa", figures.fleiss_kappa.value_or(nan), path_);
    hdf5::WriteAttribute(g.get(), "fleiss_persons", int64_t{figures.fleiss_persons}, path_);
    hdf5::WriteAttribute(g.get(), "krippendorff_alpha", figures.krippendorff_alpha.value_or(nan),
                         path_);
    hdf5::WriteAttribute(g.get(), "alpha_votes", int64_t{figures.alpha_votes}, path_);
    hdf5::WriteStringDataset(g.get(), "annotators", figures.annotators, path_);
    std::vector<std::string> pairs;
    std::vector<double> kappas;
    std::vector<int64_t> persons;
    for (const auto& pair : figures.cohen_kappa) {
      pairs.push_back(pair.annotator_a);
      pairs.push_back(pair.annotator_b);
      kappas.push_back(pair.kappa.value_or(nan));
      persons.push_back(pair.persons);
    }
    const hsize_t k = figures.cohen_kappa.size();
    hdf5::WriteStringDataset(g.get(), "cohen_pairs", pairs, path_, 2);
    hdf5::WriteSmallDataset(g.get(), "cohen_kappa", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {k},
                            kappas.data(), path_);
    hdf5::WriteSmallDataset(g.get(), "cohen_persons", H5T_STD_I64LE, H5T_NATIVE_INT64, {k},
                            persons.data(), path_);
  }
}

void DatasetWriter::Impl::WriteRootAttributes() {
  const hid_t root = file_.get();
  hdf5::WriteAttribute(root, "schema_version", int64_t{kDatasetSchemaVersion}, path_);
  hdf5::WriteAttribute(root, "tool_version", header_.tool_version, path_);
  hdf5::WriteAttribute(root, "source_project", header_.source_project, path_);
  hdf5::WriteAttribute(root, "export_options", header_.export_options_json, path_);
  hdf5::WriteAttribute(root, "attributes", header_.attributes, path_);
}

void DatasetWriter::Impl::Close() {
  if (pipeline_) pipeline_->Stop();
  pipeline_.reset();
  bool ok = true;
  for (auto& column : columns_) ok = column->dataset.Reset() && ok;
  ok = crops_.Reset() && ok;
  ok = votes_group_.Reset() && ok;
  ok = labels_group_.Reset() && ok;
  ok = samples_group_.Reset() && ok;
  ok = clouds_.Reset() && ok;
  dapl_.Reset();
  if (!ok) hdf5::Fail(path_, "cannot write");
  // Flush first: a failed flush leaves the file open (and then abandoned), a failed close would
  // leave a dangling identifier.
  hdf5::CheckStatus(H5Fflush(file_.get(), H5F_SCOPE_LOCAL), path_, "cannot write");
  if (!file_.Reset()) hdf5::Fail(path_, "cannot write");
}

void DatasetWriter::Impl::Finish(const std::vector<AttributeAgreement>& agreement) {
  CheckUsable();
  hdf5::SilenceErrors();
  if (agreement.size() != header_.attributes.size()) {
    throw std::invalid_argument("Finish needs the agreement of every attribute");
  }
  try {
    FlushAll();
    Drain();
    WriteRecordingColumns();
    WritePersons();
    WriteAgreement(agreement);
    WriteRootAttributes();
    Close();
  } catch (...) {
    broken_ = true;
    throw;
  }
  finished_ = true;
}

DatasetWriter::DatasetWriter(const std::filesystem::path& path, DatasetHeader header,
                             std::vector<DatasetPerson> persons, DatasetWriterOptions options)
    : impl_(std::make_unique<Impl>(path, std::move(header), std::move(persons), options)) {}

DatasetWriter::~DatasetWriter() = default;

void DatasetWriter::Append(const DatasetSample& sample) { impl_->Append(sample); }

void DatasetWriter::Finish(const std::vector<AttributeAgreement>& agreement) {
  impl_->Finish(agreement);
}

int64_t DatasetWriter::samples() const { return impl_->samples; }

int64_t DatasetWriter::points() const { return static_cast<int64_t>(impl_->points); }

}  // namespace tessera
