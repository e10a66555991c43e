#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/util/progress.h"

namespace tessera {

struct SynthOptions {
  std::filesystem::path config;  // e.g. sample_data/demo.json
  std::filesystem::path out;     // folder to create; must not exist
  std::optional<uint64_t> seed;  // overrides the config's seed
  bool persons_only = false;     // population, votes and groundtruth.txt only; no rendering
  int threads = 0;               // recordings rendered at once; 0 = one per core
  bool discard_partial = false;  // remove `<out>.partial` left by a killed run

  // Throws InputError naming the option that is wrong.
  void Check() const;
};

struct SynthRecordingSummary {
  std::string name;
  std::string sequence_kind;
  std::vector<std::string> persons;
  int64_t frames = 0;
};

struct SynthResult {
  std::filesystem::path out;
  uint64_t seed = 0;
  int64_t persons = 0;
  int64_t subjects = 0;
  int64_t votes = 0;
  int64_t frames = 0;
  int64_t srl_clouds = 0;
  std::vector<SynthRecordingSummary> recordings;
};

// Generates a synthetic dataset (schemas/synth_output.md): the population with its true attributes
// and simulated votes, one Tessera recording folder per SRL sequence of every person and per home
// scene, and optionally the SRL layout. Everything is written under `<out>.partial` and renamed to
// `out` when complete; a bad config, a stop request or a failure leaves nothing behind. The same
// config and seed give identical files whatever the number of threads.
SynthResult RunSynth(const SynthOptions& options, ProgressSink& progress,
                     std::stop_token stop = {});

}  // namespace tessera
