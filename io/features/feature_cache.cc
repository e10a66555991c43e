// The feature matrix cache (docs/feature_cache.md): one file per key, a small header and the
// row-major float32 matrix from a page boundary, written under a temporary name and renamed.

#include "io/features/feature_cache.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include "core/util/error.h"
#include "core/util/random.h"
#include "core/util/worker_pool.h"
#include "io/files/shard_files.h"
#include "io/files/temporary_files.h"
#include "io/files/unique_fd.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

static_assert(std::endian::native == std::endian::little, "the cache file is little-endian");

constexpr char kMagic[8] = {'T', 'E', 'S', 'S', 'F', 'E', 'A', 'T'};
// Bump when the layout or the value of any feature changes: older files are then rebuilt.
constexpr uint32_t kLayoutVersion = 2;  // 2: features from exact sums on the 2^-20 m grid
constexpr uint64_t kFixedHeaderBytes = 48;
constexpr uint64_t kPage = 4096;    // the matrix starts on a page boundary on any usual system
constexpr size_t kCloudBlock = 32;  // clouds per DatasetReader::Clouds call

std::string ErrnoText(int error) { return std::strerror(error); }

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
  const UniqueFd fd(::open(e.path.c_str(), O_RDONLY | O_CLOEXEC));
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

// Hands the selected clouds to the threads computing rows, reading the dataset (one reader, not
// thread-safe) a block of consecutive rows at a time. Clouds are asked for roughly in increasing
// order, so each block is read once and dropped when its last cloud has been taken. A thread that
// takes a cloud near the end of what is read reads the next block then, while the others go on
// computing, so that reading overlaps the work as a reader thread of its own would.
class CloudFeeder {
 public:
  CloudFeeder(const DatasetReader& dataset, const std::vector<uint32_t>& samples)
      : dataset_(dataset), samples_(samples) {}

  // The cloud of samples[k]; each k is taken once.
  PointCloud Take(size_t k) {
    std::unique_lock lock(mutex_);
    while (read_ <= k) {
      if (reading_) {
        read_done_.wait(lock);
      } else {
        ReadNextBlock(lock);
      }
    }
    auto block = std::prev(blocks_.upper_bound(k));
    PointCloud cloud = std::move(block->second.clouds[samples_[k] - block->second.first_row]);
    if (--block->second.left == 0) blocks_.erase(block);
    if (!reading_ && read_ < samples_.size() && read_ <= k + kCloudBlock) ReadNextBlock(lock);
    return cloud;
  }

 private:
  struct Block {
    uint32_t first_row = 0;
    std::vector<PointCloud> clouds;  // dataset rows first_row.., only the selected ones filled
    size_t left = 0;                 // selected clouds not yet taken
  };

  // Reads the block after those read, with the lock released meanwhile.
  void ReadNextBlock(std::unique_lock<std::mutex>& lock) {
    reading_ = true;
    const size_t begin = read_;
    const uint32_t first = samples_[begin];
    size_t end = begin;
    while (end < samples_.size() && samples_[end] < first + kCloudBlock) ++end;
    Block block;
    block.first_row = first;
    block.left = end - begin;
    lock.unlock();
    try {
      block.clouds = dataset_.Clouds(first, samples_[end - 1] - first + 1);
    } catch (...) {
      lock.lock();
      reading_ = false;
      read_done_.notify_all();
      throw;
    }
    lock.lock();
    blocks_.emplace(begin, std::move(block));
    read_ = end;
    reading_ = false;
    read_done_.notify_all();
  }

  const DatasetReader& dataset_;
  const std::vector<uint32_t>& samples_;  // the dataset rows to compute, ascending
  std::mutex mutex_;
  std::condition_variable read_done_;
  std::map<size_t, Block> blocks_;  // by the index in samples_ of their first cloud
  size_t read_ = 0;                 // samples_[..read_) are in blocks read so far
  bool reading_ = false;            // a thread is reading the block from read_
};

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

// Row k of the matrix from the cloud of samples[k], on every thread; the rows land at their own
// offsets, so the file does not depend on which thread computed which.
void ComputeRows(const BuildInputs& in, int fd, uint64_t data_offset, const fs::path& path) {
  const size_t total = in.samples.size();
  const int threads = WorkerThreads(in.threads, total);
  std::vector<std::vector<float>> rows(static_cast<size_t>(threads),
                                       std::vector<float>(FeatureColumnCount(in.set)));
  CloudFeeder feeder(in.dataset, in.samples);
  std::atomic<size_t> done{0};
  const auto report = [&] {
    in.progress.Report("computing features", static_cast<int64_t>(done.load()),
                       static_cast<int64_t>(total));
  };
  ParallelFor(total, {threads, in.stop, report}, [&](size_t k, int worker, std::stop_token) {
    std::vector<float>& row = rows[static_cast<size_t>(worker)];
    ComputeFeatureRow(Preprocess(feeder.Take(k), in.preprocessing, in.set.options), in.set, row);
    const uint64_t row_bytes = row.size() * sizeof(float);
    WriteAt(fd, row.data(), row_bytes, data_offset + k * row_bytes, path);
    ++done;
  });
}

// Writes the file of `e` under a temporary name, its rows by write_rows(fd, data offset), and
// renames it when complete (docs/feature_cache.md, Opening and building).
using RowWriter = std::function<void(int fd, uint64_t data_offset)>;
void WriteCacheFile(const fs::path& temp, const Expected& e, const RowWriter& write_rows) {
  UniqueFd fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  if (fd.get() < 0) {
    throw InputError(temp.parent_path(),
                     "cannot create the feature cache in this folder: " + ErrnoText(errno));
  }
  Reserve(fd.get(), e.Bytes(), e.path);
  const std::string header = EncodeHeader(e.key, e.rows, e.columns);
  WriteAt(fd.get(), header.data(), header.size(), 0, e.path);
  write_rows(fd.get(), DataOffset(e.key));
  if (::fdatasync(fd.get()) != 0 || ::close(fd.Release()) != 0) {
    throw InputError(e.path, "cannot write the feature cache: " + ErrnoText(errno));
  }
}

void WriteAndRename(const Expected& e, const RowWriter& write_rows) {
  RemoveStaleTemporaries(e.path);
  const fs::path temp = TemporarySibling(e.path, "partial");
  try {
    WriteCacheFile(temp, e, write_rows);
    if (::rename(temp.c_str(), e.path.c_str()) != 0) {
      throw InputError(e.path, "cannot rename the finished feature cache: " + ErrnoText(errno));
    }
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
}

void Build(const Expected& e, const BuildInputs& in) {
  WriteAndRename(e,
                 [&](int fd, uint64_t data_offset) { ComputeRows(in, fd, data_offset, e.path); });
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

namespace {

// The ascending dataset rows of `options` (all when none are given), checked.
std::vector<uint32_t> SelectedRows(const DatasetReader& dataset,
                                   const FeatureCache::Options& options) {
  if (options.threads < 0) throw std::invalid_argument("FeatureCache: threads must be >= 0");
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
  return samples;
}

std::string KeyHash(const std::string& key) { return Hex(Fnv1a(key), 16); }

// What a shard's header adds to the key of the whole file.
std::string ShardKeyLine(Shard shard, uint64_t first, uint64_t end, uint64_t total) {
  return "shard " + std::to_string(shard.index) + " of " + std::to_string(shard.count) + ", rows " +
         std::to_string(first) + "-" + std::to_string(end) + " of " + std::to_string(total) + "\n";
}
uint64_t ShardStart(Shard shard, uint64_t total, uint32_t index) {
  return total * index / shard.count;
}

// The header of a complete cache or shard file; InputError naming it otherwise.
struct FileHeader {
  std::string key;
  uint64_t rows = 0, columns = 0, data_offset = 0;
};
uint64_t GetU64(const unsigned char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | p[i];
  return v;
}
FileHeader ReadCompleteHeader(int fd, const fs::path& path) {
  unsigned char fixed[kFixedHeaderBytes];
  if (!ReadAt(fd, fixed, sizeof fixed, 0) || std::memcmp(fixed, kMagic, sizeof kMagic) != 0 ||
      GetU64(fixed + 8) != kLayoutVersion) {  // the u32 version, then the reserved u32 0
    throw InputError(path,
                     "is not a feature cache shard of layout " + std::to_string(kLayoutVersion));
  }
  FileHeader h;
  h.data_offset = GetU64(fixed + 16);
  h.rows = GetU64(fixed + 24);
  h.columns = GetU64(fixed + 32);
  const uint64_t key_bytes = GetU64(fixed + 40);
  constexpr uint64_t kLargestKey = uint64_t{1} << 20;
  if (key_bytes > kLargestKey || h.columns == 0 || h.columns > (uint64_t{1} << 32) ||
      h.rows > (uint64_t{1} << 32)) {
    throw InputError(path, "has a feature cache header out of range");
  }
  h.key.resize(key_bytes);
  if (!ReadAt(fd, h.key.data(), key_bytes, kFixedHeaderBytes) ||
      h.data_offset != DataOffset(h.key)) {
    throw InputError(path, "has a feature cache header out of range");
  }
  struct stat info {};
  const uint64_t bytes = h.data_offset + h.rows * h.columns * sizeof(float);
  if (::fstat(fd, &info) != 0 || static_cast<uint64_t>(info.st_size) != bytes) {
    throw InputError(path, "is incomplete: " + std::to_string(info.st_size) + " bytes of " +
                               std::to_string(bytes));
  }
  return h;
}

void CopyRows(int from, const fs::path& from_path, uint64_t from_offset, int to,
              const fs::path& to_path, uint64_t to_offset, uint64_t bytes) {
  constexpr uint64_t kBlock = uint64_t{16} << 20;
  std::vector<char> block(static_cast<size_t>(std::min(bytes, kBlock)));
  for (uint64_t done = 0; done < bytes;) {
    const size_t n = static_cast<size_t>(std::min(kBlock, bytes - done));
    if (!ReadAt(from, block.data(), n, from_offset + done)) {
      throw InputError(from_path, "cannot read: " + ErrnoText(errno));
    }
    WriteAt(to, block.data(), n, to_offset + done, to_path);
    done += n;
  }
}

}  // namespace

FeatureCache FeatureCache::OpenOrBuild(const fs::path& dataset_path, const DatasetReader& dataset,
                                       const TessellationSet& set,
                                       const PreprocessOptions& preprocessing,
                                       const Options& options, ProgressSink& progress,
                                       const std::stop_token& stop) {
  const std::vector<uint32_t> samples = SelectedRows(dataset, options);
  const bool created_folder = MakeCacheFolder(options.cache_dir);
  Expected e;
  e.key = CacheKey(FileContentHash(dataset_path), set, preprocessing, options.samples);
  e.path = options.cache_dir / ("features-" + KeyHash(e.key) + ".f32cache");
  e.rows = samples.size();
  e.columns = FeatureColumnCount(set);
  FeatureCache cache;
  if (!cache.impl_->TryOpen(e)) {
    try {
      Build(e, {dataset, samples, set, preprocessing, options.threads, progress, stop});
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

fs::path FeatureCache::BuildShard(const fs::path& dataset_path, const DatasetReader& dataset,
                                  const TessellationSet& set,
                                  const PreprocessOptions& preprocessing, const Options& options,
                                  Shard shard, const fs::path& shard_dir, ProgressSink& progress,
                                  const std::stop_token& stop) {
  const std::vector<uint32_t> samples = SelectedRows(dataset, options);
  MakeCacheFolder(shard_dir);
  const std::string key =
      CacheKey(FileContentHash(dataset_path, shard_dir), set, preprocessing, options.samples);
  const uint64_t total = samples.size();
  const uint64_t first = ShardStart(shard, total, shard.index);
  const uint64_t end = ShardStart(shard, total, shard.index + 1);
  Expected e;
  e.key = key + ShardKeyLine(shard, first, end, total);
  e.path = shard_dir / ShardFileName("features", KeyHash(key), shard, ".f32cache");
  e.rows = end - first;
  e.columns = FeatureColumnCount(set);
  const UniqueFd existing(::open(e.path.c_str(), O_RDONLY | O_CLOEXEC));
  if (existing.get() >= 0 && HeaderMatches(existing.get(), e)) return e.path;
  const std::vector<uint32_t> slice(samples.begin() + static_cast<std::ptrdiff_t>(first),
                                    samples.begin() + static_cast<std::ptrdiff_t>(end));
  Build(e, {dataset, slice, set, preprocessing, options.threads, progress, stop});
  return e.path;
}

fs::path FeatureCache::MergeShards(const fs::path& shard_dir, const fs::path& cache_dir) {
  const std::vector<ShardFile> shards = ShardsOfOneRun(shard_dir, "features", ".f32cache");
  const auto count = static_cast<uint32_t>(shards.size());
  std::deque<UniqueFd> files;  // UniqueFd does not move
  std::vector<FileHeader> headers;
  std::string key;  // of the whole file
  uint64_t total = 0;
  for (const ShardFile& f : shards) {
    files.emplace_back(::open(f.path.c_str(), O_RDONLY | O_CLOEXEC));
    if (files.back().get() < 0) throw InputError(f.path, "cannot open: " + ErrnoText(errno));
    FileHeader h = ReadCompleteHeader(files.back().get(), f.path);
    const size_t line = h.key.size() < 2 ? std::string::npos : h.key.rfind('\n', h.key.size() - 2);
    if (line == std::string::npos || h.key.compare(line + 1, 6, "shard ") != 0) {
      throw InputError(f.path, "is a feature cache, not a shard of one");
    }
    const std::string_view common(h.key.data(), line + 1);
    if (f.index == 0) {
      key = std::string(common);
      const std::string_view last = std::string_view(h.key).substr(line + 1);
      const size_t of = last.rfind(" of ");
      const std::string_view number = last.substr(of + 4, last.size() - of - 5);
      std::from_chars(number.data(), number.data() + number.size(), total);
    }
    const Shard shard{f.index, count};
    const uint64_t first = ShardStart(shard, total, f.index);
    const uint64_t end = ShardStart(shard, total, f.index + 1);
    const bool same_columns = headers.empty() || h.columns == headers.front().columns;
    if (common != key || KeyHash(key) != f.run ||
        h.key.substr(line + 1) != ShardKeyLine(shard, first, end, total) || h.rows != end - first ||
        !same_columns) {
      throw InputError(f.path, "is not shard " + std::to_string(f.index) + " of " +
                                   std::to_string(count) +
                                   " of the run its name says (other options, another dataset, "
                                   "or renamed)");
    }
    headers.push_back(std::move(h));
  }
  MakeCacheFolder(cache_dir);
  Expected e;
  e.key = key;
  e.path = cache_dir / ("features-" + KeyHash(key) + ".f32cache");
  e.rows = total;
  e.columns = headers.front().columns;
  const uint64_t row_bytes = e.columns * sizeof(float);
  WriteAndRename(e, [&](int out, uint64_t data_offset) {
    for (size_t k = 0; k < shards.size(); ++k) {
      const uint64_t first = ShardStart({shards[k].index, count}, total, shards[k].index);
      CopyRows(files[k].get(), shards[k].path, headers[k].data_offset, out, e.path,
               data_offset + first * row_bytes, headers[k].rows * row_bytes);
    }
  });
  return e.path;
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
