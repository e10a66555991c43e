#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"
#include "core/geometry/person_sample.h"
#include "core/types/ground_truth.h"
#include "core/util/progress.h"
#include "io/db/project_database.h"

namespace tessera {

enum class ExportLayout { kHdf5, kSrl };

struct ExportOptions {
  std::filesystem::path project;
  std::filesystem::path out;  // the .h5 file, or the folder of the SRL layout
  ExportLayout layout = ExportLayout::kHdf5;
  std::vector<DetectionSource> sources = {DetectionSource::kGroundTruth};
  std::vector<int64_t> recordings;          // empty: all
  std::vector<std::string> sequence_kinds;  // empty: all
  std::vector<int> sequences;               // SRL sequence numbers; empty: all
  // Every step-th frame of each recording (and SRL sequence) is exported; per sequence kind, else
  // default_step. Recorded in the file so later subsampling knows what it starts from.
  std::map<std::string, int> frame_steps;
  int default_step = 1;
  double min_distance = 0.0;            // metres; detections nearer are left out (unknown: kept)
  std::vector<std::string> attributes;  // empty: all of the project
  int min_votes = 2;
  bool blur_faces = false;
  bool force = false;            // replace an existing output (only once the new one is complete)
  bool discard_partial = false;  // SRL layout: remove `<out>.partial` left by a killed run
  int threads = 0;               // frames decoded at once; 0 = one per core
  int gzip_level = 1;
  CutOutParams cut_out;
  // Shard K of N (docs/scaling.md, export): a contiguous share of the frames into a file of
  // `shard_dir`, instead of `out`; `tessera merge export` joins the N.
  std::string shard;  // "K/N"; empty: the whole export into `out`
  std::filesystem::path shard_dir;

  // Throws InputError naming the option or path that is wrong.
  void Check() const;
  int StepFor(const std::string& sequence_kind) const;
};

// The export's options as both the CLI and the Studio's dialog offer them (job_options.h), bound
// to `options`; the project comes from the caller.
void DescribeExportOptions(ExportOptions& options, JobOptions& out);

// The export as a Studio dialog runs it: the described options over a new ExportOptions of
// `project`; the run checks them, exports, and returns ExportSummary's lines and the warnings.
JobRun MakeExportJob(const std::filesystem::path& project);

// One frame to decode and the detections to cut out of it.
struct ExportFrame {
  const RecordingRow* recording = nullptr;
  FrameRow frame;
  std::vector<DetectionRow> detections;
};

// What the export reads, decided from the project alone (before any pixel is decoded).
struct ExportPlan {
  std::vector<RecordingRow> recordings;
  std::vector<ExportFrame> frames;
  std::vector<std::string> attributes;
  int64_t detections = 0;
  int64_t skipped_unassigned = 0;  // detections of no person
  int64_t skipped_near = 0;        // nearer than min_distance
  int64_t skipped_source = 0;      // of another detection source
  int64_t skipped_rejected = 0;    // rejected by a curator (docs/studio.md, Review)
  std::vector<std::string> warnings;
};
ExportPlan PlanExport(const ProjectDatabase& db, const ExportOptions& options);

struct ExportResult {
  std::filesystem::path out;
  int64_t samples = 0;
  int64_t persons = 0;
  int64_t points = 0;
  int64_t frames = 0;
  int64_t skipped_empty = 0;       // detections whose cut-out had no point
  int64_t skipped_unlabelled = 0;  // not used: samples keep codes -1/-2 (docs/design.md)
  ExportPlan plan;
};

// Exports the project's person detections as a dataset: the HDF5 file of docs/design.md (Dataset
// file; schemas/dataset_file.md) or the SRL layout. Frames are decoded and cut out on `threads`
// threads while the file is written in frame order, so the output is the same whatever the thread
// count. Everything is written under a temporary name and renamed when complete; on any failure or
// stop nothing is left behind and an existing output is unchanged. What an export did, as the CLI
// prints it and the Studio shows it: the file written and what was left out, one line each.
std::vector<std::string> ExportSummary(const ExportResult& result);

ExportResult RunExport(const ExportOptions& options, ProgressSink& progress,
                       std::stop_token stop = {});

// `tessera merge export`: the N shard files of one export joined into `out`, a dataset file with
// the contents the unsharded export writes. A missing, foreign, duplicated or incomplete shard is
// refused with InputError and `out` is left as it was.
struct MergeExportOptions {
  std::filesystem::path shard_dir;
  std::filesystem::path out;
  bool force = false;  // replace an existing `out` once the merged file is complete
};
void DescribeMergeExportOptions(MergeExportOptions& options, JobOptions& out);
ExportResult RunMergeExport(const MergeExportOptions& options, ProgressSink& progress,
                            std::stop_token stop = {});

}  // namespace tessera
