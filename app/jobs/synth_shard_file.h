#pragma once

// What a synth shard folder holds beside its files (docs/scaling.md, synth): shard.json, with the
// manifest of the whole run less its recordings, and the recordings this shard rendered.

namespace tessera::synth_shard {

constexpr const char* kPrefix = "synth";
constexpr const char* kSuffix = "";
constexpr const char* kInner = "shard.json";
constexpr const char* kFormat = "tessera synth shard";
constexpr int kVersion = 1;

}  // namespace tessera::synth_shard
