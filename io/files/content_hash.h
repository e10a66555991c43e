#pragma once

#include <filesystem>
#include <string>

namespace tessera {

// Content hash of a file ("crc32:<8 hex>,bytes:<size>"), for cache keys, shard run names and model
// provenance. Reading a large dataset for it costs as much as a small shard's work
// (docs/scaling.md), so it is computed once per file version: a file whose path, inode, size,
// modification and change times are those of an earlier call is not read again in this process,
// nor in any process that gives the same `memo_dir` (a cache folder, shared by a cluster's
// nodes), where the hash is kept as hash-<hash of that identity>.txt. Any write to the file
// changes its change time, which no program can set back, so a changed file is read again.
std::string FileContentHash(const std::filesystem::path& path,
                            const std::filesystem::path& memo_dir = {});

}  // namespace tessera
