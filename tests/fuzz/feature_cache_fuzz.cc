// The memory-mapped feature cache (docs/feature_cache.md; docs/RELIABILITY.md, Fuzzing): the input
// takes the place of the cache file of a one-sample dataset, which is then opened. A file that is
// not exactly of its key and size must be rebuilt, never trusted; one that is must read back.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <span>
#include <vector>

#include "io/features/feature_cache.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

using namespace tessera;

// The seed dataset of the dataset target, and two coarse tessellations, so that a rebuild (what
// most inputs cause) costs well under a millisecond.
struct Setup {
  std::filesystem::path dataset_path = TESSERA_FUZZ_DATASET;
  DatasetReader dataset = DatasetReader::Open(dataset_path);
  TessellationSet set = [] {
    TessellationOptions coarse;
    coarse.scales_um = {300'000, 600'000};
    return GenerateTessellations(coarse);
  }();
  FeatureCache::Options options{fuzz::WorkDir() / "cache", 1, {}};

  FeatureCache Open() const {
    NullProgress progress;
    return FeatureCache::OpenOrBuild(dataset_path, dataset, set, {}, options, progress);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Setup setup;
  static const std::filesystem::path cache_file = [] {
    const std::filesystem::path path = setup.Open().path();
    // How tests/fuzz/corpus/feature_cache/valid.f32cache was made.
    if (const char* seed = std::getenv("TESSERA_FUZZ_WRITE_SEED")) {
      std::filesystem::copy_file(path, seed, std::filesystem::copy_options::overwrite_existing);
    }
    return path;
  }();
  {
    std::ofstream out(cache_file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  fuzz::Refusable([&] {
    const FeatureCache cache = setup.Open();
    if (cache.rows() != setup.dataset.size() || cache.columns() != FeatureColumnCount(setup.set)) {
      std::abort();  // a file of another shape was taken for this key's
    }
    // Both readers of a row, the span over the mapping and Gather, must see the same values.
    const std::vector<uint32_t> columns = {0, static_cast<uint32_t>(cache.columns() - 1)};
    std::vector<float> gathered(columns.size());
    for (size_t row = 0; row < cache.rows(); ++row) {
      if (!cache.Holds(row)) continue;
      const std::span<const float> values = cache.Row(row);
      cache.Gather(row, columns, gathered);
      for (size_t i = 0; i < columns.size(); ++i) {
        const float a = values[columns[i]], b = gathered[i];
        if (!(a == b || (std::isnan(a) && std::isnan(b)))) std::abort();
      }
    }
  });
  return 0;
}
