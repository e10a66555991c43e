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
  // Shard K of N (docs/scaling.md): recordings K, K + N, ... (the population files with shard 0)
  // into a folder of `shard_dir` instead of `out`; `tessera merge synth` joins the N.
  std::string shard;  // "K/N"; empty: the whole run into `out`
  std::filesystem::path shard_dir;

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
  std::filesystem::path out;  // the folder written (a shard's folder for a shard)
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

// `tessera merge synth`: the N shard folders of one run joined into `out`, byte for byte the
// folder the unsharded run writes. Files are hard-linked from the shards where the filesystem
// allows (copied otherwise), so the shards stay intact. A missing, foreign, duplicated or
// incomplete shard is refused with InputError and `out` is not created.
struct MergeSynthOptions {
  std::filesystem::path shard_dir;
  std::filesystem::path out;
  bool discard_partial = false;
};
SynthResult RunMergeSynth(const MergeSynthOptions& options, ProgressSink& progress);

}  // namespace tessera
