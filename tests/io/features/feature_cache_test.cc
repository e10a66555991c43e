// The memory-mapped feature matrix cache (docs/feature_cache.md).
#include "io/features/feature_cache.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cmath>
#include <random>
#include <thread>

#include "core/util/error.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

// A person-like cloud: a noisy cylinder of `height` m with random colours, some points beyond B.
PointCloud PersonCloud(std::mt19937& rng, size_t points, float height) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  PointCloud cloud;
  for (size_t i = 0; i < points; ++i) {
    const float a = 6.2831853f * unit(rng), r = 0.05f + 0.3f * unit(rng);
    cloud.xyz.insert(cloud.xyz.end(), {r * std::cos(a), r * std::sin(a), height * unit(rng)});
    for (int c = 0; c < 3; ++c) cloud.rgb.push_back(static_cast<uint8_t>(rng() % 256));
  }
  cloud.width = static_cast<int>(points);
  cloud.height = 1;
  return cloud;
}

void WriteDataset(const fs::path& path, size_t samples, uint32_t seed) {
  DatasetHeader header;
  header.attributes = {"gender"};
  DatasetPerson person;
  person.code = "person_001";
  person.subject = "s1";
  person.dataset = "synthetic";
  person.labels = {1};
  person.votes = {{{1, 0, 0}}};
  person.basis = {0};
  person.truth = {-1};
  DatasetWriter writer(path, header, {person});
  std::mt19937 rng(seed);
  for (size_t i = 0; i < samples; ++i) {
    DatasetSample sample;
    sample.person = person.code;
    sample.frame = static_cast<int64_t>(i);
    sample.cloud = PersonCloud(rng, 200 + 37 * i, 1.5f + 0.03f * static_cast<float>(i));
    writer.Append(sample);
  }
  writer.Finish({AttributeAgreement{}});
}

// Few tessellations, so that files stay small.
TessellationSet SmallSet(double theta = 0.1) {
  TessellationOptions options;
  options.scales_um = {200'000, 600'000};
  options.theta = theta;
  return GenerateTessellations(options);
}

struct Fixture {
  testing::TempDir dir;
  fs::path dataset_path = dir / "set.h5";
  fs::path cache_dir = dir / "cache";
  Fixture(size_t samples = 7, uint32_t seed = 1) { WriteDataset(dataset_path, samples, seed); }

  FeatureCache Open(const TessellationSet& set, const PreprocessOptions& pre = {}, int threads = 2,
                    const fs::path& folder = {}, std::vector<uint32_t> samples = {}) const {
    NullProgress progress;
    const DatasetReader reader = DatasetReader::Open(dataset_path);
    return FeatureCache::OpenOrBuild(dataset_path, reader, set, pre,
                                     {folder.empty() ? cache_dir : folder, threads, samples},
                                     progress);
  }
};

size_t FilesIn(const fs::path& folder) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++n;
  return n;
}

bool Same(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(FeatureCache, RowsAreTheFeatureRowsOfThePreprocessedClouds) {
  const Fixture f;
  const TessellationSet set = GenerateTessellations();  // the defaults, as training uses them
  const FeatureCache cache = f.Open(set);
  EXPECT_TRUE(cache.was_built());
  ASSERT_EQ(cache.rows(), 7u);
  ASSERT_EQ(cache.columns(), FeatureColumnCount(set));
  const DatasetReader reader = DatasetReader::Open(f.dataset_path);
  std::vector<float> expected(FeatureColumnCount(set));
  for (size_t i = 0; i < cache.rows(); ++i) {
    ComputeFeatureRow(Preprocess(reader.Cloud(i), {}, set.options), set, expected);
    const std::span<const float> row = cache.Row(i);
    size_t differ = 0;
    for (size_t c = 0; c < row.size(); ++c) differ += Same(row[c], expected[c]) ? 0u : 1u;
    EXPECT_EQ(differ, 0u) << "row " << i;
  }
  const std::vector<uint32_t> columns = {0, 31, 5, 370'000};
  std::vector<float> out(columns.size());
  cache.Gather(3, columns, out);
  for (size_t k = 0; k < columns.size(); ++k) EXPECT_TRUE(Same(out[k], cache.Row(3)[columns[k]]));
  EXPECT_THROW(cache.Row(7), std::out_of_range);
  const std::vector<uint32_t> beyond = {static_cast<uint32_t>(cache.columns())};
  EXPECT_THROW(cache.Gather(0, beyond, std::span<float>(out.data(), 1)), std::out_of_range);
}

TEST(FeatureCache, TheFileIsTheSameWhateverTheThreads) {
  const Fixture f(40);
  const TessellationSet set = SmallSet();
  const FeatureCache one = f.Open(set, {}, 1, f.dir / "one");
  const FeatureCache two = f.Open(set, {}, 2, f.dir / "two");
  const FeatureCache three = f.Open(set, {}, 3, f.dir / "three");
  EXPECT_EQ(one.path().filename(), two.path().filename());
  const std::string bytes = testing::ReadFileBytes(one.path());
  EXPECT_EQ(bytes, testing::ReadFileBytes(two.path()));
  EXPECT_EQ(bytes, testing::ReadFileBytes(three.path()));
  EXPECT_EQ(bytes.substr(0, 8), "TESSFEAT");
  EXPECT_EQ(bytes.size(), 4096 + 40 * FeatureColumnCount(set) * sizeof(float));
  EXPECT_EQ(FilesIn(f.dir / "one"), 1u);  // no temporary file left behind
}

TEST(FeatureCache, ASelectionHoldsOnlyItsRowsUnderItsOwnKey) {
  const Fixture f(40);
  const TessellationSet set = SmallSet();
  const FeatureCache all = f.Open(set);
  // Spread over two reading blocks, with gaps, as the frame subsampling leaves them.
  const std::vector<uint32_t> chosen = {1, 2, 9, 17, 33, 39};
  const FeatureCache some = f.Open(set, {}, 2, {}, chosen);
  EXPECT_NE(some.path(), all.path());
  EXPECT_EQ(some.rows(), 40u);  // rows stay dataset rows
  EXPECT_EQ(testing::ReadFileBytes(some.path()).size(),
            4096 + chosen.size() * FeatureColumnCount(set) * sizeof(float));
  for (uint32_t row : chosen) {
    ASSERT_TRUE(some.Holds(row));
    const auto a = all.Row(row), b = some.Row(row);
    for (size_t c = 0; c < a.size(); ++c) ASSERT_TRUE(Same(a[c], b[c])) << row << " " << c;
  }
  EXPECT_FALSE(some.Holds(3));
  EXPECT_THROW(some.Row(3), std::out_of_range);
  EXPECT_FALSE(f.Open(set, {}, 1, {}, chosen).was_built());
  EXPECT_THROW(f.Open(set, {}, 1, {}, {5, 2}), std::invalid_argument);
}

TEST(FeatureCache, ASecondOpenFindsTheFile) {
  const Fixture f;
  const TessellationSet set = SmallSet();
  const fs::path first = f.Open(set).path();
  FeatureCache again = f.Open(set);
  EXPECT_FALSE(again.was_built());
  EXPECT_EQ(again.path(), first);
  EXPECT_EQ(again.rows(), 7u);
  // Moved caches keep their mapping.
  const FeatureCache moved = std::move(again);
  EXPECT_EQ(moved.Row(6).size(), FeatureColumnCount(set));
}

TEST(FeatureCache, AnotherDatasetOrOptionsGiveAnotherFile) {
  Fixture f;
  const TessellationSet set = SmallSet();
  const fs::path base = f.Open(set).path();
  PreprocessOptions unscaled;
  unscaled.scale = false;
  PreprocessOptions taller;
  taller.scale_height = 1.9;
  const FeatureCache a = f.Open(set, unscaled);
  const FeatureCache b = f.Open(set, taller);
  const FeatureCache c = f.Open(SmallSet(0.15));
  for (const FeatureCache* other : {&a, &b, &c}) {
    EXPECT_TRUE(other->was_built());
    EXPECT_NE(other->path(), base);
  }
  EXPECT_NE(a.path(), b.path());
  WriteDataset(f.dataset_path, 7, 2);  // same size, other points
  const FeatureCache d = f.Open(set);
  EXPECT_TRUE(d.was_built());
  EXPECT_NE(d.path(), base);
}

TEST(FeatureCache, ATruncatedOrForeignFileIsRebuilt) {
  const Fixture f;
  const TessellationSet set = SmallSet();
  const fs::path path = f.Open(set).path();
  const std::string bytes = testing::ReadFileBytes(path);
  fs::resize_file(path, bytes.size() - 4);
  const FeatureCache rebuilt = f.Open(set);
  EXPECT_TRUE(rebuilt.was_built());
  EXPECT_EQ(testing::ReadFileBytes(path), bytes);
  std::string foreign = bytes;
  foreign[60] ^= 1;  // inside the key
  testing::WriteFileBytes(path, foreign);
  EXPECT_TRUE(f.Open(set).was_built());
  foreign = bytes;
  foreign[8] = 9;  // another layout version
  testing::WriteFileBytes(path, foreign);
  EXPECT_TRUE(f.Open(set).was_built());
  EXPECT_EQ(testing::ReadFileBytes(path), bytes);
}

// The InputError `open` throws; checks that it names `where`.
template <typename Open>
std::string ErrorOf(Open open, const fs::path& where) {
  try {
    open();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), where.string());
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(FeatureCache, ACacheFolderThatCannotBeMadeIsAnInputError) {
  const Fixture f;
  testing::WriteFileBytes(f.dir / "plain_file", "x");
  const fs::path folder = f.dir / "plain_file" / "cache";
  const std::string message = ErrorOf([&] { f.Open(SmallSet(), {}, 1, folder); }, folder);
  EXPECT_NE(message.find("cannot create the feature cache folder"), std::string::npos) << message;
}

TEST(FeatureCache, AMissingDatasetIsAnInputError) {
  const Fixture f;
  const fs::path missing = f.dir / "missing.h5";
  EXPECT_EQ(ErrorOf([&] { FileContentHash(missing); }, missing),
            "cannot open: No such file or directory");
}

// A small tmpfs of the test's own (mounting needs root; the tests skip otherwise).
struct SmallDisk {
  fs::path folder;
  bool mounted = false;
  SmallDisk(const fs::path& path, const char* options, unsigned long flags = 0) : folder(path) {
    fs::create_directory(folder);
    mounted = geteuid() == 0 && mount("tmpfs", folder.c_str(), "tmpfs", flags, options) == 0;
  }
  ~SmallDisk() {
    if (mounted) umount(folder.c_str());
  }
};

TEST(FeatureCache, AReadOnlyCacheFolderIsAnInputErrorNamingIt) {
  const Fixture f;
  const SmallDisk disk(f.dir / "read_only", "size=1m", MS_RDONLY);
  if (!disk.mounted) GTEST_SKIP() << "mounting a tmpfs needs root";
  const std::string message = ErrorOf([&] { f.Open(SmallSet(), {}, 1, disk.folder); }, disk.folder);
  EXPECT_EQ(message, "cannot create the feature cache in this folder: Read-only file system");
}

TEST(FeatureCache, AFullDiskIsAnInputErrorAndLeavesNoFile) {
  const Fixture f;
  const SmallDisk disk(f.dir / "small_disk", "size=1m");
  if (!disk.mounted) GTEST_SKIP() << "mounting a tmpfs needs root";
  const TessellationSet set = GenerateTessellations();  // 1.5 MB a row
  std::string where;
  try {
    f.Open(set, {}, 2, disk.folder);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    where = e.where();
    EXPECT_STREQ(e.what(), "cannot write the feature cache: No space left on device");
  }
  EXPECT_EQ(fs::path(where).parent_path(), disk.folder);
  EXPECT_EQ(FilesIn(disk.folder), 0u);
}

// Counts the reports and asks for a stop after `stop_after` of them.
// Asks to stop at the first report of at least `stop_at` rows done (never when negative). Reports
// come about every 50 ms and once at the end, so the stop comes before the job is over.
class StoppingProgress final : public ProgressSink {
 public:
  StoppingProgress(std::stop_source& stop, int64_t stop_at) : stop_(stop), after_(stop_at) {}
  void Report(std::string_view, int64_t done, int64_t total) override {
    EXPECT_GE(done, last_);
    last_ = done;
    total_ = total;
    ++reports_;
    if (after_ >= 0 && done >= after_) stop_.request_stop();
  }
  int64_t last_ = -1, total_ = 0, reports_ = 0;

 private:
  std::stop_source& stop_;
  int64_t after_;
};

TEST(FeatureCache, ProgressIsReportedUntilEverySampleIsDone) {
  const Fixture f(20);
  std::stop_source stop;
  StoppingProgress progress(stop, -1);
  const DatasetReader reader = DatasetReader::Open(f.dataset_path);
  FeatureCache::OpenOrBuild(f.dataset_path, reader, SmallSet(), {}, {f.cache_dir, 2, {}}, progress,
                            stop.get_token());
  EXPECT_EQ(progress.last_, 20);
  EXPECT_EQ(progress.total_, 20);
  EXPECT_GE(progress.reports_, 2);
}

TEST(FeatureCache, AStopLeavesNoFile) {
  const Fixture f(60);
  for (const int64_t after : {0, 3}) {
    std::stop_source stop;
    StoppingProgress progress(stop, after);
    const DatasetReader reader = DatasetReader::Open(f.dataset_path);
    EXPECT_THROW(FeatureCache::OpenOrBuild(f.dataset_path, reader, SmallSet(), {},
                                           {f.cache_dir, 2, {}}, progress, stop.get_token()),
                 Cancelled);
    EXPECT_FALSE(std::filesystem::exists(f.cache_dir));  // nor the folder it created for it
  }
  // A folder that was there before stays, empty.
  std::filesystem::create_directories(f.cache_dir);
  std::stop_source stop;
  StoppingProgress progress(stop, 0);
  const DatasetReader reader = DatasetReader::Open(f.dataset_path);
  EXPECT_THROW(FeatureCache::OpenOrBuild(f.dataset_path, reader, SmallSet(), {},
                                         {f.cache_dir, 2, {}}, progress, stop.get_token()),
               Cancelled);
  EXPECT_EQ(FilesIn(f.cache_dir), 0u);
}

TEST(FeatureCache, GatherFromSeveralThreads) {
  const Fixture f;
  const TessellationSet set = SmallSet();
  const FeatureCache cache = f.Open(set);
  std::vector<uint32_t> columns;
  for (uint32_t c = 0; c < cache.columns(); c += 7) columns.push_back(c);
  std::vector<std::vector<float>> out(4, std::vector<float>(columns.size()));
  std::vector<std::thread> threads;
  for (size_t t = 0; t < out.size(); ++t) {
    threads.emplace_back([&, t] { cache.Gather(t, columns, out[t]); });
  }
  for (std::thread& t : threads) t.join();
  for (size_t t = 0; t < out.size(); ++t) {
    for (size_t k = 0; k < columns.size(); ++k) {
      ASSERT_TRUE(Same(out[t][k], cache.Row(t)[columns[k]]));
    }
  }
}

}  // namespace
}  // namespace tessera
