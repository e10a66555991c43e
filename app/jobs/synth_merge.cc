// `tessera merge synth`: shard folders of one run joined into the folder the unsharded run writes
// (docs/scaling.md, synth).
#include <nlohmann/json.hpp>
#include <system_error>

#include "app/jobs/synth_job.h"
#include "app/jobs/synth_shard_file.h"
#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/files/shard_files.h"
#include "io/files/temporary_files.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::vector<json> ReadSynthShards(const fs::path& folder) {
  std::vector<json> shards =
      ReadJsonShards(folder, synth_shard::kPrefix, synth_shard::kSuffix, synth_shard::kInner,
                     synth_shard::kFormat, synth_shard::kVersion, {"manifest", "total"});
  const size_t n = shards.size();
  for (size_t k = 0; k < n; ++k) {
    const json& j = shards[k];
    json expected = json::array();
    for (size_t i = k; i < j["total"].get<size_t>(); i += n) expected.push_back(i);
    if (j.value("indices", json()) != expected || !j.contains("recordings") ||
        j["recordings"].size() != expected.size()) {
      throw InputError(folder / ShardFileName(synth_shard::kPrefix, j["run"],
                                              {uint32_t(k), uint32_t(n)}, synth_shard::kSuffix),
                       "is incomplete: it does not hold recordings " + std::to_string(k) + ", " +
                           std::to_string(k + n) + ", ... of the run");
    }
  }
  return shards;
}

// Hard link where the filesystem allows (no copy, the shard intact), a copy otherwise.
void LinkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (!ec) return;
  fs::copy_file(from, to, ec);
  if (ec) throw InputError(to, "cannot be written: " + ec.message());
}

// Every file of the shard folder but shard.json, to the same place under `out`; a file another
// shard gave already means the shards overlap.
void TakeShardFiles(const fs::path& shard, const fs::path& out) {
  for (auto it = fs::recursive_directory_iterator(shard); it != fs::recursive_directory_iterator();
       ++it) {
    const fs::path relative = it->path().lexically_relative(shard);
    if (relative == synth_shard::kInner) continue;
    const fs::path target = out / relative;
    if (it->is_directory()) {
      fs::create_directories(target);
    } else if (fs::exists(target)) {
      throw InputError(it->path(), "is in another shard too: the shards overlap");
    } else {
      LinkOrCopy(it->path(), target);
    }
  }
}

}  // namespace

SynthResult RunMergeSynth(const MergeSynthOptions& options, ProgressSink& progress) {
  if (options.shard_dir.empty()) throw InputError("--shard-dir", "is required");
  if (options.out.empty()) throw InputError("--out", "is required");
  std::error_code ec;
  if (fs::exists(options.out, ec))
    throw InputError(options.out, "exists already; choose a new folder");
  const std::vector<json> shards = ReadSynthShards(options.shard_dir);
  const size_t n = shards.size();
  json manifest = shards[0]["manifest"];
  json recordings = json::array();
  int64_t frames = 0, srl_clouds = 0;
  for (size_t i = 0; i < shards[0]["total"].get<size_t>(); ++i)
    recordings.push_back(shards[i % n]["recordings"][i / n]);
  for (const json& s : shards) {
    frames += s["frames"].get<int64_t>();
    srl_clouds += s["srl_clouds"].get<int64_t>();
  }
  manifest["recordings"] = recordings;
  manifest["frames"] = frames;
  manifest["srl_clouds"] = srl_clouds;

  const fs::path partial =
      ClaimPartialFolder(options.out, options.discard_partial, "--discard-partial");
  try {
    for (size_t k = 0; k < n; ++k) {
      progress.Report("joining shards", static_cast<int64_t>(k), static_cast<int64_t>(n));
      TakeShardFiles(
          options.shard_dir / ShardFileName(synth_shard::kPrefix, shards[k]["run"],
                                            {uint32_t(k), uint32_t(n)}, synth_shard::kSuffix),
          partial);
    }
    WriteTextFile(partial / "synth.json", manifest.dump(2) + "\n");
    if (fs::exists(options.out, ec)) throw InputError(options.out, "appeared while merging");
    FinishPartialFolder(partial, options.out);
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  SynthResult result;
  result.out = options.out;
  result.seed = manifest["seed"].get<uint64_t>();
  result.persons = manifest["persons"].get<int64_t>();
  result.subjects = manifest["subjects"].get<int64_t>();
  result.votes = manifest["votes"].get<int64_t>();
  result.frames = frames;
  result.srl_clouds = srl_clouds;
  for (const json& r : recordings) {
    result.recordings.push_back(
        {r["name"].get<std::string>(), r["sequence_kind"].get<std::string>(),
         r["persons"].get<std::vector<std::string>>(), r["frames"].get<int64_t>()});
  }
  return result;
}

}  // namespace tessera
