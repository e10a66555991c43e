// The text files of a recording folder, each in turn replaced by the input inside a valid
// fixture, so a reader gets past the others: TUM's rgb.txt and depth.txt, Tessera's
// recording.json and ground_truth.jsonl (docs/RELIABILITY.md, Fuzzing).
#include "io/fixtures/fixture_recordings.h"
#include "io/readers/format_readers.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

namespace fs = std::filesystem;
using namespace tessera;

struct Fixture {
  fs::path folder;
  std::string file;  // the file the input replaces
  std::string original;
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::vector<Fixture>& Fixtures() {
  static const std::vector<Fixture> fixtures = [] {
    const fs::path tum = fuzz::WorkDir() / "tum", ours = fuzz::WorkDir() / "tessera";
    WriteTumFixture(tum, 3);
    WriteTesseraFixture(ours, 3);
    std::vector<Fixture> f = {{tum, "rgb.txt", ""},
                              {tum, "depth.txt", ""},
                              {ours, "recording.json", ""},
                              {ours, "ground_truth.jsonl", ""}};
    for (Fixture& x : f) x.original = Slurp(x.folder / x.file);
    return f;
  }();
  return fixtures;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const ReaderOptions options;
  for (const Fixture& f : Fixtures()) {
    fuzz::WriteInput((f.folder.filename() / f.file).string(), data, size);
    fuzz::Refusable([&] {
      if (f.folder.filename() == "tum") {
        IndexTum(f.folder, options);
      } else {
        IndexTessera(f.folder, options);
      }
    });
    std::ofstream(f.folder / f.file, std::ios::binary | std::ios::trunc) << f.original;
  }
  return 0;
}
