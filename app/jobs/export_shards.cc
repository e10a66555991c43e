// The export as shards and their merge (docs/scaling.md, export): each shard writes a dataset
// file of a contiguous share of the plan's frames, its export options carrying which share of
// which run; the merge appends their samples, in shard order, to one file written as the
// unsharded export writes it.
#include <nlohmann/json.hpp>

#include "app/jobs/export_samples.h"
#include "core/util/error.h"
#include "io/features/feature_cache.h"
#include "io/files/output_file.h"
#include "io/files/shard_files.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kExportPrefix = "export";
constexpr const char* kExportSuffix = ".h5";
constexpr const char* kShardMember = "shard";  // of the shard file's export options
constexpr size_t kMergeBlock = 64;             // samples read at once by the merge

size_t ShardFirstFrame(size_t frames, Shard shard) { return frames * shard.index / shard.count; }

// A shard file, opened and checked against its name and the first shard.
struct OpenExportShard {
  DatasetReader reader;
  json options;  // the export options without the shard member
  json shard;
};

OpenExportShard OpenExportShardFile(const ShardFile& file, const OpenExportShard* first) {
  OpenExportShard s{DatasetReader::Open(file.path), {}, {}};
  const DatasetHeader& header = s.reader.contents().header;
  try {
    s.options = json::parse(header.export_options_json);
    s.shard = s.options.at(kShardMember);
    s.options.erase(kShardMember);
  } catch (const json::exception&) {
    throw InputError(file.path, "is a dataset file, not an export shard");
  }
  const auto not_ours = [&] {
    return InputError(file.path, "is not shard " + std::to_string(file.index) + " of " +
                                     std::to_string(file.count) +
                                     " of the run its name says (other options, another project, "
                                     "or renamed)");
  };
  if (s.shard.value("run", "") != file.run || s.shard.value("shard", -1) != int64_t{file.index} ||
      s.shard.value("of", -1) != int64_t{file.count}) {
    throw not_ours();
  }
  const size_t total = s.shard.value("total_frames", size_t{0});
  const json range = {ShardFirstFrame(total, {file.index, file.count}),
                      ShardFirstFrame(total, {file.index + 1, file.count})};
  if (s.shard.value("frames", json()) != range) throw not_ours();
  if (first != nullptr) {
    const DatasetHeader& h = first->reader.contents().header;
    if (s.options != first->options || s.shard["total_frames"] != first->shard["total_frames"] ||
        s.shard["project_hash"] != first->shard["project_hash"] ||
        header.attributes != h.attributes || header.source_project != h.source_project ||
        header.tool_version != h.tool_version) {
      throw not_ours();
    }
  }
  return s;
}

}  // namespace

ExportResult RunExportShard(const ExportOptions& options, ProgressSink& progress,
                            std::stop_token stop) {
  const Shard shard = ParseShard("--shard", options.shard);
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kSnapshot);
  ExportResult result;
  ExportFileParts parts = PrepareExport(db, options, progress, result);
  const size_t total = result.plan.frames.size();
  const size_t first = ShardFirstFrame(total, shard);
  const size_t last = ShardFirstFrame(total, {shard.index + 1, shard.count});
  ExportPlan mine;
  mine.frames.assign(result.plan.frames.begin() + static_cast<std::ptrdiff_t>(first),
                     result.plan.frames.begin() + static_cast<std::ptrdiff_t>(last));
  const std::string project_hash = FileContentHash(options.project);
  const std::string run = RunNameOf(json{
      {"options", parts.header.export_options_json},
      {"project", project_hash},
      {"source", parts.header.source_project},
      {"frames", total},
      {"gzip", options.gzip_level},
      {"tool",
       parts.header.tool_version}}.dump());
  json described = json::parse(parts.header.export_options_json);
  described[kShardMember] = {{"run", run},
                             {"shard", shard.index},
                             {"of", shard.count},
                             {"frames", {first, last}},
                             {"total_frames", total},
                             {"project_hash", project_hash},
                             {"gzip", options.gzip_level}};
  parts.header.export_options_json = described.dump();
  MakeFolders(options.shard_dir);
  result.out = options.shard_dir / ShardFileName(kExportPrefix, run, shard, kExportSuffix);
  WriteDataset(result.out, parts, options, mine, progress, stop, result);
  return result;
}

void DescribeMergeExportOptions(MergeExportOptions& o, JobOptions& out) {
  out.Path("--shard-dir", o.shard_dir, "the folder the shards were written into",
           OptionKind::kInputPath, true);
  out.Path("OUT", o.out, "the .h5 file to write", OptionKind::kOutputPath, true);
  out.Flag("--force", o.force, "replace an existing file once the new one is complete");
}

ExportResult RunMergeExport(const MergeExportOptions& options, ProgressSink& progress,
                            std::stop_token stop) {
  if (options.shard_dir.empty()) throw InputError("--shard-dir", "is required");
  if (options.out.empty()) throw InputError("OUT", "is required");
  CheckOutputPath(options.out);
  std::error_code ec;
  if (fs::exists(options.out, ec) && !options.force)
    throw InputError(options.out, "exists already; choose a new name or pass --force");
  std::vector<OpenExportShard> shards;
  for (const ShardFile& f : ShardsOfOneRun(options.shard_dir, kExportPrefix, kExportSuffix))
    shards.push_back(OpenExportShardFile(f, shards.empty() ? nullptr : &shards[0]));

  const DatasetContents& first = shards[0].reader.contents();
  DatasetHeader header = first.header;
  header.export_options_json = shards[0].options.dump();
  ExportResult result;
  result.out = options.out;
  result.persons = static_cast<int64_t>(first.persons.size());
  result.frames = shards[0].shard["total_frames"].get<int64_t>();
  int64_t total = 0;
  for (const OpenExportShard& s : shards) total += static_cast<int64_t>(s.reader.size());
  WriteAtomically(options.out, [&](const fs::path& temp) {
    DatasetWriterOptions writer_options;
    writer_options.gzip_level = shards[0].shard.value("gzip", 1);
    DatasetWriter writer(temp, header, first.persons, writer_options);
    for (const OpenExportShard& s : shards) {
      for (size_t at = 0; at < s.reader.size(); at += kMergeBlock) {
        const size_t count = std::min(kMergeBlock, s.reader.size() - at);
        std::vector<PointCloud> clouds = s.reader.Clouds(at, count);
        for (size_t i = 0; i < count; ++i) {
          DatasetSample sample = s.reader.WithCrops(at + i);
          sample.cloud = std::move(clouds[i]);
          writer.Append(sample);
        }
        progress.Report("joining shards", writer.samples(), total);
        ThrowIfStopped(stop);
      }
    }
    writer.Finish(first.agreement);
    result.samples = writer.samples();
    result.points = writer.points();
  });
  return result;
}

}  // namespace tessera
