// The feature matrix cache (docs/feature_cache.md): one file per key, a small header and the
// row-major float32 matrix from a page boundary, written under a temporary name and renamed.

#include "io/features/feature_cache.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "core/util/error.h"
#include "core/util/random.h"
#include "io/files/temporary_files.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

static_assert(std::endian::native == std::endian::little, "the cache file is little-endian");

constexpr char kMagic[8] = {'T', 'E', 'S', 'S', 'F', 'E', 'A', 'T'};
// Bump when the layout or the value of any feature changes: older files are then rebuilt.
constexpr uint32_t kLayoutVersion = 2;  // 2: features from exact sums on the 2^-20 m grid
constexpr uint64_t kFixedHeaderBytes = 48;
constexpr uint64_t kPage = 4096;  // the matrix starts on a page boundary on any usual system
constexpr size_t kHashBlockBytes = size_t{4} << 20;
constexpr size_t kCloudBlock = 32;  // clouds per DatasetReader::Clouds call

std::string ErrnoText(int error) { return std::strerror(error); }

// Closes a file descriptor when it goes away.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int Release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

std::string Hex(uint64_t value, int digits) {
  std::string text(static_cast<size_t>(digits), '0');
  for (int i = digits - 1; i >= 0 && value != 0; --i, value >>= 4) {
    text[static_cast<size_t>(i)] = "0123456789abcdef"[value & 0xf];
  }
  return text;
}

std::string Number(double value) {  // shortest text that reads back as the same double
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

std::string SelectionKey(const std::vector<uint32_t>& samples) {
  if (samples.empty()) return "all";
  const std::string_view bytes(reinterpret_cast<const char*>(samples.data()),
                               samples.size() * sizeof(uint32_t));
  return std::to_string(samples.size()) + " " + Hex(Fnv1a(bytes), 16);
}

std::string CacheKey(const std::string& dataset_hash, const TessellationSet& set,
                     const PreprocessOptions& preprocessing, const std::vector<uint32_t>& samples) {
  const TessellationOptions& o = set.options;
  std::string key = "tessera feature cache\nlayout " + std::to_string(kLayoutVersion) +
                    "\ndataset " + dataset_hash + "\nbox " + Number(o.box_width) + " " +
                    Number(o.box_depth) + " " + Number(o.box_height) + "\ntheta " +
                    Number(o.theta) + "\nscales_um";
  for (const int64_t s : o.scales_um) key += " " + std::to_string(s);
  key += "\nproportions_quarters";
  for (const Proportion& p : o.proportions) {
    key += " " + std::to_string(p.w) + ":" + std::to_string(p.d) + ":" + std::to_string(p.h);
  }
  key += "\nvoxels " + std::to_string(set.voxels.size()) + "\nfeatures " +
         std::to_string(kFeatureCount) + "\nscale ";
  key += preprocessing.scale ? "on " + Number(preprocessing.scale_height) : std::string("off");
  return key + "\nsamples " + SelectionKey(samples) + "\n";
}

uint64_t DataOffset(const std::string& key) {
  const uint64_t header = kFixedHeaderBytes + key.size();
  return (header + kPage - 1) / kPage * kPage;
}

void PutU64(std::string& out, size_t at, uint64_t value) {
  for (size_t i = 0; i < 8; ++i) out[at + i] = static_cast<char>(value >> (8 * i) & 0xff);
}
void PutU32(std::string& out, size_t at, uint32_t value) {
  for (size_t i = 0; i < 4; ++i) out[at + i] = static_cast<char>(value >> (8 * i) & 0xff);
}

// magic, u32 layout version, u32 0, u64 data offset, rows, columns, key bytes; the key; zeros.
std::string EncodeHeader(const std::string& key, uint64_t rows, uint64_t columns) {
  std::string header(DataOffset(key), '\0');
  std::memcpy(header.data(), kMagic, sizeof kMagic);
  PutU32(header, 8, kLayoutVersion);
  PutU64(header, 16, DataOffset(key));
  PutU64(header, 24, rows);
  PutU64(header, 32, columns);
  PutU64(header, 40, key.size());
  std::memcpy(header.data() + kFixedHeaderBytes, key.data(), key.size());
  return header;
}

void WriteAt(int fd, const void* data, size_t bytes, uint64_t offset, const fs::path& path) {
  const auto* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd, p, bytes, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(path,
                       "cannot write the feature cache: " + ErrnoText(n < 0 ? errno : ENOSPC));
    }
    p += n;
    bytes -= static_cast<size_t>(n);
    offset += static_cast<uint64_t>(n);
  }
}

bool ReadAt(int fd, void* data, size_t bytes, uint64_t offset) {
  auto* p = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pread(fd, p, bytes, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<size_t>(n);
    offset += static_cast<uint64_t>(n);
  }
  return true;
}

// What one cache file must hold.
struct Expected {
  fs::path path;
  std::string key;
  uint64_t rows = 0;
  uint64_t columns = 0;
  uint64_t Bytes() const { return DataOffset(key) + rows * columns * sizeof(float); }
};

// Whether the open file is complete and of this key (anything else is rebuilt, never trusted).
bool HeaderMatches(int fd, const Expected& e) {
  struct stat info {};
  if (::fstat(fd, &info) != 0 || static_cast<uint64_t>(info.st_size) != e.Bytes()) return false;
  std::string header(kFixedHeaderBytes + e.key.size(), '\0');
  if (!ReadAt(fd, header.data(), header.size(), 0)) return false;
  return header == EncodeHeader(e.key, e.rows, e.columns).substr(0, header.size());
}

}  // namespace

std::string FileContentHash(const fs::path& path) {
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) throw InputError(path, "cannot open: " + ErrnoText(errno));
  std::vector<char> block(kHashBlockBytes);
  uint32_t crc = 0;
  uint64_t size = 0;
  for (;;) {
    const ssize_t n = ::read(fd.get(), block.data(), block.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, "cannot read: " + ErrnoText(errno));
    if (n == 0) break;
    crc = libdeflate_crc32(crc, block.data(), static_cast<size_t>(n));
    size += static_cast<uint64_t>(n);
  }
  return "crc32:" + Hex(crc, 8) + ",bytes:" + std::to_string(size);
}

class FeatureCache::Impl {
 public:
  fs::path path;
  size_t rows = 0;  // dataset rows
  size_t columns = 0;
  std::vector<int64_t> slot;  // dataset row -> row of the file, -1 when not selected
  bool built = false;
  void* map = nullptr;
  size_t map_bytes = 0;
  const float* data = nullptr;

  ~Impl() {
    if (map != nullptr) ::munmap(map, map_bytes);
  }
  // Maps the file when it is complete and of this key.
  bool TryOpen(const Expected& e);
};

bool FeatureCache::Impl::TryOpen(const Expected& e) {
  const Fd fd(::open(e.path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0 || !HeaderMatches(fd.get(), e)) return false;
  void* mapped = ::mmap(nullptr, e.Bytes(), PROT_READ, MAP_SHARED, fd.get(), 0);
  if (mapped == MAP_FAILED) {
    throw InputError(e.path, "cannot map the feature cache: " + ErrnoText(errno));
  }
  map = mapped;
  map_bytes = e.Bytes();
  data = reinterpret_cast<const float*>(static_cast<const char*>(mapped) + DataOffset(e.key));
  path = e.path;
  rows = e.rows;
  columns = e.columns;
  return true;
}

namespace {

// Computes the rows of the matrix into the temporary file: the calling thread reads the clouds in
// blocks (HDF5 is one global lock) and reports progress, workers compute rows and write them at
// their offsets, so the file is the same whatever the number of workers.
class RowBuilder {
 public:
  RowBuilder(const DatasetReader& dataset, const std::vector<uint32_t>& samples,
             const TessellationSet& set, const PreprocessOptions& preprocessing, int fd,
             uint64_t data_offset, const fs::path& path, ProgressSink& progress,
             const std::stop_token& stop)
      : dataset_(dataset),
        samples_(samples),
        set_(set),
        preprocessing_(preprocessing),
        fd_(fd),
        data_offset_(data_offset),
        path_(path),
        progress_(progress),
        stop_(stop) {}

  void Run(int threads);

 private:
  struct Job {
    size_t row = 0;
    PointCloud cloud;
  };
  void Feed();
  void Work();
  void Compute(const Job& job, std::vector<float>& row) const;
  void Fail(std::exception_ptr error);
  // Waits until `ready` holds, reporting progress on the way; false when stopped or failed.
  template <typename Ready>
  bool WaitReporting(std::unique_lock<std::mutex>& lock, Ready ready);

  const DatasetReader& dataset_;
  const std::vector<uint32_t>& samples_;  // the dataset rows to compute, ascending
  const TessellationSet& set_;
  const PreprocessOptions& preprocessing_;
  const int fd_;
  const uint64_t data_offset_;
  const fs::path& path_;
  ProgressSink& progress_;
  const std::stop_token& stop_;

  std::mutex mutex_;
  std::condition_variable_any changed_;
  std::deque<Job> queue_;
  size_t capacity_ = 1;
  size_t done_ = 0;
  int64_t reported_ = -1;
  bool fed_ = false;
  std::exception_ptr error_;
};

void RowBuilder::Run(int threads) {
  capacity_ = std::max(2 * kCloudBlock, size_t{4} * static_cast<size_t>(threads));
  std::vector<std::thread> workers;
  try {
    for (int i = 0; i < threads; ++i) workers.emplace_back([this] { Work(); });
    Feed();
  } catch (...) {
    Fail(std::current_exception());
  }
  for (std::thread& w : workers) w.join();
  if (error_) std::rethrow_exception(error_);
  ThrowIfStopped(stop_);
}

void RowBuilder::Fail(std::exception_ptr error) {
  const std::lock_guard lock(mutex_);
  if (!error_) error_ = std::move(error);
  changed_.notify_all();
}

template <typename Ready>
bool RowBuilder::WaitReporting(std::unique_lock<std::mutex>& lock, Ready ready) {
  const auto total = static_cast<int64_t>(samples_.size());
  for (;;) {
    const auto done = static_cast<int64_t>(done_);
    if (done != reported_) {
      reported_ = done;
      lock.unlock();  // the sink may be slow; workers go on meanwhile
      progress_.Report("computing features", done, total);
      lock.lock();
      continue;
    }
    if (error_ || stop_.stop_requested()) return false;
    if (ready()) return true;
    changed_.wait(lock, stop_,
                  [&] { return error_ || ready() || static_cast<int64_t>(done_) != done; });
  }
}

void RowBuilder::Feed() {
  const size_t total = samples_.size();
  // Blocks of consecutive dataset rows, each read at once, holding only selected rows.
  for (size_t k = 0; k < total;) {
    ThrowIfStopped(stop_);
    const size_t first = samples_[k];
    size_t end = k;
    while (end < total && samples_[end] < first + kCloudBlock) ++end;
    std::vector<PointCloud> clouds = dataset_.Clouds(first, samples_[end - 1] - first + 1);
    for (; k < end; ++k) {
      std::unique_lock lock(mutex_);
      if (!WaitReporting(lock, [&] { return queue_.size() < capacity_; })) return;
      queue_.push_back({k, std::move(clouds[samples_[k] - first])});
      changed_.notify_all();
    }
  }
  std::unique_lock lock(mutex_);
  fed_ = true;
  changed_.notify_all();
  WaitReporting(lock, [&] { return done_ == total; });
}

void RowBuilder::Work() {
  std::vector<float> row(FeatureColumnCount(set_));
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, stop_, [&] { return error_ || !queue_.empty() || fed_; });
      if (error_ || stop_.stop_requested() || queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      changed_.notify_all();
    }
    try {
      Compute(job, row);
    } catch (...) {
      Fail(std::current_exception());
      return;
    }
    const std::lock_guard lock(mutex_);
    ++done_;
    changed_.notify_all();
  }
}

void RowBuilder::Compute(const Job& job, std::vector<float>& row) const {
  ComputeFeatureRow(Preprocess(job.cloud, preprocessing_, set_.options), set_, row);
  const uint64_t row_bytes = row.size() * sizeof(float);
  WriteAt(fd_, row.data(), row_bytes, data_offset_ + job.row * row_bytes, path_);
}

// Reserves the whole file first, so a full disk shows before any work.
void Reserve(int fd, uint64_t bytes, const fs::path& path) {
  const int error = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes));
  if (error == 0) return;
  if (error != EOPNOTSUPP && error != EINVAL) {
    throw InputError(path, "cannot write the feature cache: " + ErrnoText(error));
  }
  if (::ftruncate(fd, static_cast<off_t>(bytes)) != 0) {
    throw InputError(path, "cannot write the feature cache: " + ErrnoText(errno));
  }
}

struct BuildInputs {
  const DatasetReader& dataset;
  const std::vector<uint32_t>& samples;
  const TessellationSet& set;
  const PreprocessOptions& preprocessing;
  int threads;
  ProgressSink& progress;
  const std::stop_token& stop;
};

void WriteCacheFile(const fs::path& temp, const Expected& e, const BuildInputs& in) {
  Fd fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  if (fd.get() < 0) {
    throw InputError(temp.parent_path(),
                     "cannot create the feature cache in this folder: " + ErrnoText(errno));
  }
  Reserve(fd.get(), e.Bytes(), e.path);
  const std::string header = EncodeHeader(e.key, e.rows, e.columns);
  WriteAt(fd.get(), header.data(), header.size(), 0, e.path);
  RowBuilder(in.dataset, in.samples, in.set, in.preprocessing, fd.get(), DataOffset(e.key), e.path,
             in.progress, in.stop)
      .Run(in.threads);
  if (::fdatasync(fd.get()) != 0 || ::close(fd.Release()) != 0) {
    throw InputError(e.path, "cannot write the feature cache: " + ErrnoText(errno));
  }
}

void Build(const Expected& e, const BuildInputs& in) {
  RemoveStaleTemporaries(e.path);
  const fs::path temp = TemporarySibling(e.path, "partial");
  try {
    WriteCacheFile(temp, e, in);
    if (::rename(temp.c_str(), e.path.c_str()) != 0) {
      throw InputError(e.path, "cannot rename the finished feature cache: " + ErrnoText(errno));
    }
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
}

// Whether the folder was created now (and so is removed again if the first build fails).
bool MakeCacheFolder(const fs::path& folder) {
  if (folder.empty()) throw InputError("feature cache", "no cache folder given");
  std::error_code ec;
  const bool created = fs::create_directories(folder, ec);
  if (ec) throw InputError(folder, "cannot create the feature cache folder: " + ec.message());
  return created;
}

}  // namespace

FeatureCache FeatureCache::OpenOrBuild(const fs::path& dataset_path, const DatasetReader& dataset,
                                       const TessellationSet& set,
                                       const PreprocessOptions& preprocessing,
                                       const Options& options, ProgressSink& progress,
                                       const std::stop_token& stop) {
  if (options.threads < 0) throw std::invalid_argument("FeatureCache: threads must be >= 0");
  const bool created_folder = MakeCacheFolder(options.cache_dir);
  std::vector<uint32_t> samples = options.samples;
  if (samples.empty()) {
    samples.resize(dataset.size());
    std::iota(samples.begin(), samples.end(), 0u);
  }
  if (!std::is_sorted(samples.begin(), samples.end()) ||
      std::adjacent_find(samples.begin(), samples.end()) != samples.end() ||
      (!samples.empty() && samples.back() >= dataset.size())) {
    throw std::invalid_argument("FeatureCache: the samples must be ascending dataset rows");
  }
  Expected e;
  e.key = CacheKey(FileContentHash(dataset_path), set, preprocessing, options.samples);
  e.path = options.cache_dir / ("features-" + Hex(Fnv1a(e.key), 16) + ".f32cache");
  e.rows = samples.size();
  e.columns = FeatureColumnCount(set);
  FeatureCache cache;
  if (!cache.impl_->TryOpen(e)) {
    const int threads = options.threads > 0
                            ? options.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    try {
      Build(e, {dataset, samples, set, preprocessing, threads, progress, stop});
    } catch (...) {
      std::error_code ec;
      if (created_folder) fs::remove(options.cache_dir, ec);  // only if still empty
      throw;
    }
    if (!cache.impl_->TryOpen(e)) {
      throw InputError(e.path, "the feature cache just written does not read back");
    }
    cache.impl_->built = true;
  }
  cache.impl_->rows = dataset.size();
  cache.impl_->slot.assign(dataset.size(), -1);
  for (size_t k = 0; k < samples.size(); ++k)
    cache.impl_->slot[samples[k]] = static_cast<int64_t>(k);
  return cache;
}

FeatureCache::FeatureCache() : impl_(std::make_unique<Impl>()) {}
FeatureCache::FeatureCache(FeatureCache&&) noexcept = default;
FeatureCache& FeatureCache::operator=(FeatureCache&&) noexcept = default;
FeatureCache::~FeatureCache() = default;

size_t FeatureCache::rows() const { return impl_->rows; }
size_t FeatureCache::columns() const { return impl_->columns; }
const fs::path& FeatureCache::path() const { return impl_->path; }
bool FeatureCache::was_built() const { return impl_->built; }

bool FeatureCache::Holds(size_t row) const { return row < impl_->rows && impl_->slot[row] >= 0; }

std::span<const float> FeatureCache::Row(size_t row) const {
  if (!Holds(row)) throw std::out_of_range("FeatureCache::Row: the row is not in the cache");
  return {impl_->data + static_cast<size_t>(impl_->slot[row]) * impl_->columns, impl_->columns};
}

void FeatureCache::Gather(size_t row, std::span<const uint32_t> columns,
                          std::span<float> out) const {
  if (out.size() != columns.size()) {
    throw std::invalid_argument("FeatureCache::Gather: as many outputs as columns are needed");
  }
  const float* values = Row(row).data();
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] >= impl_->columns)
      throw std::out_of_range("FeatureCache::Gather: no such column");
    out[i] = values[columns[i]];
  }
}

}  // namespace tessera
