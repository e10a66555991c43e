#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tessera {

// What `tessera dataset info` reports of a dataset file, from its metadata only (no cloud is read).
struct PointCountSummary {
  int64_t samples = 0;
  uint64_t total = 0, min = 0, median = 0, max = 0;
  double mean = 0.0;
};

struct DatasetSummary {
  std::filesystem::path file;
  int schema_version = 0;
  std::string tool_version;
  std::string source_project;
  std::string export_options_json;
  int64_t samples = 0;
  int64_t persons = 0;
  int64_t subjects = 0;
  PointCountSummary points;
  // attribute -> label code (1, 0, -1, -2) -> samples; and the same counted over persons.
  std::vector<std::string> attributes;
  std::map<std::string, std::map<int, int64_t>> sample_labels;
  std::map<std::string, std::map<int, int64_t>> person_labels;
  // "sequence kind / sequence" (e.g. "srl_2 / 2", "home / -") -> samples and points.
  std::map<std::string, PointCountSummary> per_sequence;
  std::map<std::string, PointCountSummary> per_person;
  int64_t from_mask = 0;  // samples cut out by an instance mask
};

// Throws InputError naming the file when it is not a readable Tessera dataset.
DatasetSummary SummariseDataset(const std::filesystem::path& file);

}  // namespace tessera
