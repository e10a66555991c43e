#include "io/files/shard_files.h"

#include <charconv>
#include <map>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

#include "core/util/error.h"
#include "core/util/random.h"
#include "io/files/output_file.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

// Decimal digits only, the whole text.
bool ParseCount(std::string_view text, uint32_t& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

bool IsHex16(std::string_view text) {
  if (text.size() != 16) return false;
  for (const char c : text) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

std::optional<ShardFile> ParseShardName(const fs::path& path, const std::string& prefix,
                                        const std::string& suffix) {
  const std::string name = path.filename().string();
  const std::string head = prefix + "-", middle = ".shard-", of = "-of-";
  const size_t fixed = head.size() + 16 + middle.size() + suffix.size();
  if (name.size() <= fixed || name.compare(0, head.size(), head) != 0 ||
      name.compare(head.size() + 16, middle.size(), middle) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return std::nullopt;
  }
  ShardFile f{path, name.substr(head.size(), 16), 0, 0};
  const std::string_view numbers =
      std::string_view(name).substr(head.size() + 16 + middle.size(), name.size() - fixed);
  const size_t at = numbers.find(of);
  if (!IsHex16(f.run) || at == std::string_view::npos ||
      !ParseCount(numbers.substr(0, at), f.index) ||
      !ParseCount(numbers.substr(at + of.size()), f.count) || f.index >= f.count) {
    return std::nullopt;
  }
  return f;
}

}  // namespace

Shard ParseShard(const std::string& option, const std::string& text) {
  const size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos ||
      !ParseCount(std::string_view(text).substr(0, slash), shard.index) ||
      !ParseCount(std::string_view(text).substr(slash + 1), shard.count) || shard.count == 0 ||
      shard.index >= shard.count) {
    throw InputError(option, "'" + text + "' is not K/N with 0 <= K < N");
  }
  return shard;
}

void CheckShardOptions(const std::string& shard, const fs::path& shard_dir) {
  if (!shard.empty()) {
    ParseShard("--shard", shard);
    if (shard_dir.empty()) throw InputError("--shard", "needs --shard-dir, where shards are kept");
  } else if (!shard_dir.empty()) {
    throw InputError("--shard-dir", "is for shards only: give --shard K/N too");
  }
}

std::string RunNameOf(const std::string& what) {
  const uint64_t h = Fnv1a(what);
  static const char* kDigits = "0123456789abcdef";
  std::string hex(16, '0');
  for (size_t i = 0; i < 16; ++i) hex[15 - i] = kDigits[(h >> (4 * i)) & 15];
  return hex;
}

std::string ShardFileName(const std::string& prefix, const std::string& run, Shard shard,
                          const std::string& suffix) {
  return prefix + "-" + run + ".shard-" + std::to_string(shard.index) + "-of-" +
         std::to_string(shard.count) + suffix;
}

std::vector<ShardFile> ShardsOfOneRun(const fs::path& folder, const std::string& prefix,
                                      const std::string& suffix) {
  std::error_code ec;
  std::map<std::pair<std::string, uint32_t>, std::map<uint32_t, ShardFile>> runs;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    if (const std::optional<ShardFile> f = ParseShardName(entry.path(), prefix, suffix)) {
      runs[{f->run, f->count}][f->index] = *f;
    }
  }
  if (ec) throw InputError(folder, "cannot list the shard folder: " + ec.message());
  if (runs.empty()) throw InputError(folder, "holds no " + prefix + " shards");
  if (runs.size() > 1) {
    std::string list;
    for (const auto& [run, files] : runs) {
      list += (list.empty() ? "" : ", ") + prefix + "-" + run.first + " (" +
              std::to_string(files.size()) + " of " + std::to_string(run.second) + " shards)";
    }
    throw InputError(folder, "holds the shards of " + std::to_string(runs.size()) +
                                 " different runs: " + list + "; keep one run's");
  }
  const auto& [run, files] = *runs.begin();
  std::vector<ShardFile> shards;
  for (uint32_t k = 0; k < run.second; ++k) {
    const auto it = files.find(k);
    if (it == files.end()) {
      throw InputError(folder / ShardFileName(prefix, run.first, {k, run.second}, suffix),
                       "is missing: shard " + std::to_string(k) + " of " +
                           std::to_string(run.second) + " has not finished (run it again)");
    }
    shards.push_back(it->second);
  }
  return shards;
}

std::vector<nlohmann::json> ReadJsonShards(const fs::path& folder, const std::string& prefix,
                                           const std::string& suffix, const std::string& inner,
                                           const std::string& format, int version,
                                           const std::vector<std::string>& same) {
  std::vector<nlohmann::json> shards;
  for (const ShardFile& f : ShardsOfOneRun(folder, prefix, suffix)) {
    const fs::path file = inner.empty() ? f.path : f.path / inner;
    const std::string kind =
        (std::string("aeiou").find(prefix[0]) == std::string::npos ? "a " : "an ") + prefix +
        " shard";
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(ReadTextFile(file));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file, "is not " + kind + ": " + e.what());
    }
    if (!j.is_object() || j.value("format", "") != format || j.value("version", 0) != version) {
      throw InputError(file, "is not " + kind + " of version " + std::to_string(version));
    }
    bool ours = j.value("run", "") == f.run && j.value("shard", -1) == int64_t{f.index} &&
                j.value("of", -1) == int64_t{f.count};
    for (const std::string& key : same) {
      ours = ours && j.contains(key) && (shards.empty() || j[key] == shards[0][key]);
    }
    if (!ours) {
      throw InputError(file, "is not shard " + std::to_string(f.index) + " of " +
                                 std::to_string(f.count) +
                                 " of the run its name says (other options, other input, or "
                                 "renamed)");
    }
    shards.push_back(std::move(j));
  }
  return shards;
}

}  // namespace tessera
