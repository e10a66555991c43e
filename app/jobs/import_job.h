#pragma once

#include <filesystem>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"
#include "core/geometry/floor_fit.h"
#include "core/util/progress.h"
#include "io/readers/recording.h"

namespace tessera {

struct ImportOptions {
  std::filesystem::path project;
  std::vector<std::filesystem::path> paths;  // recording folders or files
  std::optional<RecordingFormat> format;     // detected per path when absent
  ReaderOptions reader;
  std::string person_prefix;  // prepended to every person code (to import a colliding dataset)
  bool check_files = true;    // read every image header before writing (size, bit depth)
  int check_threads = 4;      // header reads in flight (they wait on the disk, not the CPU)
  FloorFitOptions floor_fit;
  int floor_fit_frames = 3;  // frames tried for the floor fit, spread over the recording

  // Throws InputError naming the option that is wrong.
  void Check() const;
};

struct ImportedRecording {
  std::filesystem::path path;
  RecordingFormat format = RecordingFormat::kTessera;
  int64_t recording_id = 0;
  bool already_imported = false;  // the same content is in the project: nothing was written
  int64_t frames = 0;
  int64_t persons = 0;
  std::string extrinsics_source;
  std::vector<std::string> warnings;
};

struct ImportResult {
  std::vector<ImportedRecording> recordings;
};

// Imports every path into the project. All paths are indexed and validated first (file headers,
// extrinsics) and only then written, all in one transaction: bad input leaves the project as it
// was. Re-importing the same content is a no-op that the result reports.
ImportResult RunImport(const ImportOptions& options, ProgressSink& progress,
                       std::stop_token stop = {});

// The import's options as the CLI and the Studio's dialog offer them (job_options.h); the project
// comes from the caller.
void DescribeImportOptions(ImportOptions& options, JobOptions& out);
// What an import did, one line per recording (warnings first), as the CLI prints it.
std::vector<std::string> ImportSummary(const ImportResult& result);
// The import as a Studio dialog runs it, over a new ImportOptions of `project`.
JobRun MakeImportJob(const std::filesystem::path& project);

}  // namespace tessera
