// The vote CSV a lab's annotation tool exports (docs/RELIABILITY.md, Fuzzing).
#include "io/files/vote_csv.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const auto path = fuzz::WriteInput("votes.csv", data, size);
  fuzz::Refusable([&] { ReadVoteCsv(path, false); });
  fuzz::Refusable([&] { ReadVoteCsv(path, true); });
  return 0;
}
