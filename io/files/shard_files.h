#pragma once

// The files of a sharded job (docs/scaling.md): shard K of N (0-based) of a run writes
// <prefix>-<run>.shard-K-of-N<suffix> into the shard folder, <run> being 16 hex digits that name
// the run (a hash of what makes its result), and a merge takes the N files of one run.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tessera {

struct Shard {
  uint32_t index = 0;
  uint32_t count = 1;
};
// "K/N" with 0 <= K < N; InputError naming `option` otherwise.
Shard ParseShard(const std::string& option, const std::string& text);
// --shard and --shard-dir of a job: both or neither, the shard well-formed; InputError otherwise.
void CheckShardOptions(const std::string& shard, const std::filesystem::path& shard_dir);

struct ShardFile {
  std::filesystem::path path;
  std::string run;  // 16 hex digits
  uint32_t index = 0, count = 0;
};

// The name of a run: 16 hex digits of a hash of `what`, the text of everything its result follows
// from.
std::string RunNameOf(const std::string& what);

std::string ShardFileName(const std::string& prefix, const std::string& run, Shard shard,
                          const std::string& suffix);

// The N files of the one run of `prefix` and `suffix` in `folder`, by index. InputError naming the
// folder when it cannot be listed, holds no such shard or the shards of several runs (another run
// name or another N), or naming the first missing file (a shard whose job was killed or has not
// run; temporary files do not count).
std::vector<ShardFile> ShardsOfOneRun(const std::filesystem::path& folder,
                                      const std::string& prefix, const std::string& suffix);

// The JSON shard files of one run (ShardsOfOneRun), each parsed and checked: its "format" and
// "version" are `format` and `version`, its "run", "shard" and "of" are what its name says, and
// each member named in `same` equals the first shard's. `inner` names the JSON file inside a shard
// that is a folder ("" when the shard is the file). InputError naming the shard otherwise.
std::vector<nlohmann::json> ReadJsonShards(const std::filesystem::path& folder,
                                           const std::string& prefix, const std::string& suffix,
                                           const std::string& inner, const std::string& format,
                                           int version, const std::vector<std::string>& same);

}  // namespace tessera
