#include "app/jobs/dataset_info_job.h"

#include <algorithm>
#include <set>

#include "io/dataset/dataset_file.h"

namespace tessera {
namespace {

PointCountSummary Summarise(std::vector<uint64_t> counts) {
  PointCountSummary s;
  s.samples = static_cast<int64_t>(counts.size());
  if (counts.empty()) return s;
  std::sort(counts.begin(), counts.end());
  for (uint64_t c : counts) s.total += c;
  s.min = counts.front();
  s.max = counts.back();
  s.median = counts[counts.size() / 2];
  s.mean = static_cast<double>(s.total) / static_cast<double>(counts.size());
  return s;
}

std::string SequenceKey(const DatasetSample& sample) {
  const std::string kind = sample.sequence_kind.empty() ? "-" : sample.sequence_kind;
  return kind + " / " + (sample.sequence >= 0 ? std::to_string(sample.sequence) : "-");
}

}  // namespace

DatasetSummary SummariseDataset(const std::filesystem::path& file) {
  const DatasetReader reader = DatasetReader::Open(file);
  const DatasetContents& c = reader.contents();
  DatasetSummary summary;
  summary.file = file;
  summary.schema_version = c.schema_version;
  summary.tool_version = c.header.tool_version;
  summary.source_project = c.header.source_project;
  summary.export_options_json = c.header.export_options_json;
  summary.samples = static_cast<int64_t>(c.samples.size());
  summary.persons = static_cast<int64_t>(c.persons.size());
  summary.attributes = c.header.attributes;
  std::set<std::string> subjects;
  for (const DatasetPerson& p : c.persons) subjects.insert(p.subject);
  summary.subjects = static_cast<int64_t>(subjects.size());

  std::vector<uint64_t> all;
  std::map<std::string, std::vector<uint64_t>> by_sequence, by_person;
  for (size_t i = 0; i < c.samples.size(); ++i) {
    const uint64_t n = c.offsets[i + 1] - c.offsets[i];
    all.push_back(n);
    by_sequence[SequenceKey(c.samples[i])].push_back(n);
    by_person[c.samples[i].person].push_back(n);
    if (c.samples[i].from_mask) ++summary.from_mask;
  }
  summary.points = Summarise(std::move(all));
  for (auto& [key, counts] : by_sequence) summary.per_sequence[key] = Summarise(std::move(counts));
  for (auto& [key, counts] : by_person) summary.per_person[key] = Summarise(std::move(counts));

  for (size_t a = 0; a < c.header.attributes.size(); ++a) {
    const std::string& name = c.header.attributes[a];
    auto& samples = summary.sample_labels[name];
    auto& persons = summary.person_labels[name];
    for (int code : {1, 0, -1, -2}) samples[code] = persons[code] = 0;
    for (int8_t label : c.sample_labels[a]) ++samples[label];
    for (const DatasetPerson& p : c.persons) ++persons[p.labels[a]];
  }
  return summary;
}

}  // namespace tessera
