#pragma once

// A benchmark's data set: a sample config generated into `root`, imported into a project there,
// and whatever `finish` adds (votes, a trained detector); made once per machine and kept between
// runs (a `complete` file marks it done).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>

#include "app/jobs/import_job.h"
#include "app/jobs/synth_job.h"
#include "io/db/project_database.h"

namespace tessera::bench {

inline std::filesystem::path GeneratedProject(
    const std::filesystem::path& root, const std::string& config, std::optional<uint64_t> seed,
    const std::function<void(const std::filesystem::path& project)>& finish) {
  namespace fs = std::filesystem;
  const fs::path project = root / "project.db";
  if (fs::exists(root / "complete")) return project;
  fs::remove_all(root);
  fs::create_directories(root);
  NullProgress progress;
  SynthOptions synth;
  synth.config = fs::path(TESSERA_SOURCE_DIR) / "sample_data" / config;
  synth.out = root / "synth";
  synth.seed = seed;
  RunSynth(synth, progress);
  ProjectDatabase::Create(project);
  ImportOptions import;
  import.project = project;
  for (const auto& entry : fs::directory_iterator(root / "synth/recordings"))
    import.paths.push_back(entry.path());
  std::sort(import.paths.begin(), import.paths.end());
  RunImport(import, progress);
  finish(project);
  std::ofstream(root / "complete").put('\n');
  return project;
}

}  // namespace tessera::bench
