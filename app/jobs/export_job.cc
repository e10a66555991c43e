#include "app/jobs/export_job.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "app/jobs/export_samples.h"
#include "app/jobs/labels_job.h"
#include "core/labels/label_table.h"
#include "core/util/error.h"
#include "core/util/worker_pool.h"
#include "io/dataset/dataset_file.h"
#include "io/files/output_file.h"
#include "io/files/shard_files.h"
#include "tessera/git_commit.h"
#include "tessera/version.h"

namespace tessera {
namespace fs = std::filesystem;

namespace {

bool Contains(const auto& list, const auto& value) {
  return list.empty() || std::find(list.begin(), list.end(), value) != list.end();
}

// The SRL sequence of a frame: the file's own number, else the one in an "srl_N" sequence kind.
int SequenceOf(const RecordingRow& recording, const FrameRow& frame) {
  if (frame.entry.sequence) return *frame.entry.sequence;
  const std::string& kind = recording.sequence_kind;
  if (kind.size() == 5 && kind.rfind("srl_", 0) == 0 && kind[4] >= '1' && kind[4] <= '9')
    return kind[4] - '0';
  return -1;
}

std::vector<std::string> ChosenAttributes(const ProjectDatabase& db,
                                          const std::vector<std::string>& wanted) {
  std::vector<std::string> names;
  for (const AttributeRow& a : db.Attributes()) names.push_back(a.name);
  if (wanted.empty()) return names;
  for (const std::string& name : wanted) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InputError("--attribute", "there is no attribute '" + name + "' in the project");
  }
  return wanted;
}

void AddFramesOf(const ProjectDatabase& db, const ExportOptions& options,
                 const RecordingRow& recording, ExportPlan& plan) {
  FrameFilter filter;
  filter.recording_id = recording.id;
  const int step = options.StepFor(recording.sequence_kind);
  // Every frame counts towards the step, with persons or not, so the step is one of time; frames
  // are counted per SRL sequence, so a step keeps the same share of each.
  std::map<int, int64_t> seen;
  for (FrameRow& frame : db.Frames(filter)) {
    const int sequence = SequenceOf(recording, frame);
    if (!Contains(options.sequences, sequence)) continue;
    if (seen[sequence]++ % step != 0) continue;
    if (frame.persons == 0) continue;
    ExportFrame item{&recording, std::move(frame), {}};
    for (DetectionRow& d : db.Detections(item.frame.id)) {
      ++plan.detections;
      if (!Contains(options.sources, d.source)) {
        ++plan.skipped_source;
      } else if (d.review == DetectionReview::kRejected) {
        ++plan.skipped_rejected;
      } else if (d.person_code.empty()) {
        ++plan.skipped_unassigned;
      } else if (d.observation.distance && *d.observation.distance < options.min_distance) {
        ++plan.skipped_near;
      } else {
        item.detections.push_back(std::move(d));
      }
    }
    if (!item.detections.empty()) plan.frames.push_back(std::move(item));
  }
}

nlohmann::json OptionsJson(const ExportOptions& options, const ExportPlan& plan) {
  nlohmann::json sources = nlohmann::json::array();
  for (DetectionSource s : options.sources) sources.push_back(ToString(s));
  nlohmann::json steps = nlohmann::json::object();
  for (const RecordingRow& r : plan.recordings)
    steps[r.sequence_kind] = options.StepFor(r.sequence_kind);
  return {{"sources", sources},
          {"recordings", options.recordings},
          {"sequence_kinds", options.sequence_kinds},
          {"sequences", options.sequences},
          {"frame_steps", steps},
          {"default_step", options.default_step},
          {"min_distance", options.min_distance},
          {"attributes", plan.attributes},
          {"min_votes", options.min_votes},
          {"blur_faces", options.blur_faces},
          {"floor_margin_m", options.cut_out.floor_margin_m},
          {"region_radius_m", options.cut_out.region_radius_m},
          {"keep_radius_m", options.cut_out.keep_radius_m}};
}

std::vector<DatasetPerson> PersonsOf(const ProjectDatabase& db, const ExportPlan& plan,
                                     const std::vector<AttributeLabels>& labels) {
  std::set<std::string> codes;
  for (const ExportFrame& f : plan.frames)
    for (const DetectionRow& d : f.detections) codes.insert(d.person_code);
  std::vector<DatasetPerson> persons;
  for (const PersonRow& row : db.Persons()) {
    if (!codes.count(row.code)) continue;
    DatasetPerson person{row.code, row.subject, row.dataset, {}, {}, {}, {}};
    for (const AttributeLabels& attribute : labels) {
      const auto it = std::find_if(attribute.persons.begin(), attribute.persons.end(),
                                   [&](const PersonLabel& p) { return p.person == row.code; });
      if (it == attribute.persons.end()) throw std::logic_error("labels miss " + row.code);
      person.labels.push_back(static_cast<int8_t>(it->label));
      person.votes.push_back({static_cast<uint16_t>(it->counts.yes),
                              static_cast<uint16_t>(it->counts.no),
                              static_cast<uint16_t>(it->counts.unsure)});
      person.basis.push_back(static_cast<int8_t>(it->basis));
      person.truth.push_back(static_cast<int8_t>(it->truth.value_or(-1)));
    }
    persons.push_back(std::move(person));
  }
  return persons;
}

}  // namespace

namespace {

DetectionSource ParseSource(const std::string& name) {
  for (DetectionSource s :
       {DetectionSource::kGroundTruth, DetectionSource::kManual, DetectionSource::kDetector}) {
    if (name == ToString(s)) return s;
  }
  throw InputError("--source", "'" + name + "' is not ground_truth, manual or detector");
}

// "KIND=N" sets the step of one sequence kind, a bare "N" the default.
void ParseStep(const std::string& text, ExportOptions& options) {
  const size_t equals = text.find('=');
  const std::string number = equals == std::string::npos ? text : text.substr(equals + 1);
  int64_t step = 0;
  try {
    step = ParseInteger("--frame-step", number);
  } catch (const InputError&) {
    throw InputError("--frame-step", "'" + text + "' is not N or KIND=N");
  }
  if (step < 1 || step > 1000000) throw InputError("--frame-step", "must be 1 or more");
  if (equals == std::string::npos) {
    options.default_step = static_cast<int>(step);
  } else {
    options.frame_steps[text.substr(0, equals)] = static_cast<int>(step);
  }
}

}  // namespace

void DescribeExportOptions(ExportOptions& o, JobOptions& out) {
  out.Path("OUT", o.out, "the .h5 file to write (a new folder for --layout srl); not with --shard",
           OptionKind::kOutputPath);
  out.Add({"--layout",
           OptionKind::kChoice,
           "hdf5 or srl",
           {"hdf5", "srl"},
           false,
           [&o] { return std::string(o.layout == ExportLayout::kSrl ? "srl" : "hdf5"); },
           [&o](const std::string& text) {
             if (text != "hdf5" && text != "srl")
               throw InputError("--layout", "'" + text + "' is not hdf5 or srl");
             o.layout = text == "srl" ? ExportLayout::kSrl : ExportLayout::kHdf5;
           }});
  out.Add({"--source",
           OptionKind::kList,
           "detection sources, repeated or comma-separated: ground_truth, manual, detector",
           {},
           false,
           [&o] {
             std::string text;
             for (const DetectionSource s : o.sources)
               text += (text.empty() ? "" : ",") + std::string(ToString(s));
             return text;
           },
           [&o](const std::string& text) {
             o.sources.clear();
             for (const std::string& s : SplitCommas(text)) o.sources.push_back(ParseSource(s));
           }});
  out.Integers("--recording", o.recordings,
               "recording ids, repeated or comma-separated (default: all)");
  out.Strings("--sequence-kind", o.sequence_kinds, "sequence kinds, e.g. srl_2 home");
  out.Integers("--sequence", o.sequences, "SRL sequence numbers 1-4");
  out.Add({"--frame-step",
           OptionKind::kList,
           "every N-th frame: N for all, KIND=N per sequence kind",
           {},
           false,
           [&o] {
             std::string text = std::to_string(o.default_step);
             for (const auto& [kind, step] : o.frame_steps)
               text += "," + kind + "=" + std::to_string(step);
             return text;
           },
           [&o](const std::string& text) {
             o.default_step = 1;
             o.frame_steps.clear();
             for (const std::string& step : SplitCommas(text)) ParseStep(step, o);
           }});
  out.Number("--min-distance", o.min_distance, "leave out detections nearer (metres)");
  out.Strings("--attribute", o.attributes, "attributes to label (default: all)");
  out.Integer("--min-votes", o.min_votes, "yes/no votes a label needs");
  out.Flag("--blur-faces", o.blur_faces, "blur the head region of RGB crops and colours");
  out.Flag("--force", o.force, "replace an existing file once the new one is complete");
  out.Flag("--discard-partial", o.discard_partial,
           "SRL layout: remove <out>.partial, left by an interrupted run, and start again");
  out.Integer("--threads", o.threads, "frames decoded at once (0: one per core)");
  out.Integer("--gzip", o.gzip_level, "gzip level 0-9");
  out.Text("--shard", o.shard,
           "export only shard K of N (0-based K) of the frames into --shard-dir, reading the "
           "project as an immutable snapshot; `tessera merge export` joins them");
  out.Path("--shard-dir", o.shard_dir, "where shards are written (shared by all of them)",
           OptionKind::kOutputPath);
}

JobRun MakeExportJob(const std::filesystem::path& project) {
  ExportOptions options;
  options.project = project;
  return MakeJobRun("Export", std::move(options), &DescribeExportOptions,
                    [](const ExportOptions& o, ProgressSink& progress, std::stop_token stop) {
                      const ExportResult result = RunExport(o, progress, stop);
                      std::vector<std::string> lines = ExportSummary(result);
                      for (const std::string& w : result.plan.warnings)
                        lines.push_back("warning: " + w);
                      return lines;
                    });
}

std::vector<std::string> ExportSummary(const ExportResult& r) {
  std::vector<std::string> lines;
  char line[512];
  std::snprintf(line, sizeof line,
                "wrote %s: %lld samples of %lld persons, %lld points, from %lld frames",
                r.out.c_str(), static_cast<long long>(r.samples), static_cast<long long>(r.persons),
                static_cast<long long>(r.points), static_cast<long long>(r.frames));
  lines.emplace_back(line);
  const int64_t left_out = r.skipped_empty + r.plan.skipped_unassigned + r.plan.skipped_near +
                           r.plan.skipped_source + r.plan.skipped_rejected;
  if (left_out > 0) {
    std::snprintf(
        line, sizeof line,
        "left out %lld detections: %lld without points, %lld of no person, %lld nearer than "
        "--min-distance, %lld of another source, %lld rejected in review",
        static_cast<long long>(left_out), static_cast<long long>(r.skipped_empty),
        static_cast<long long>(r.plan.skipped_unassigned),
        static_cast<long long>(r.plan.skipped_near), static_cast<long long>(r.plan.skipped_source),
        static_cast<long long>(r.plan.skipped_rejected));
    lines.emplace_back(line);
  }
  return lines;
}

void ExportOptions::Check() const {
  if (project.empty()) throw InputError("--project", "is required");
  CheckShardOptions(shard, shard_dir);
  if (!shard.empty()) {
    if (!out.empty())
      throw InputError("OUT", "is for whole exports: a shard writes into --shard-dir");
    if (layout != ExportLayout::kHdf5) throw InputError("--shard", "is for the HDF5 layout only");
    return;
  }
  if (out.empty()) throw InputError("OUT", "is required");
  if (default_step < 1) throw InputError("--frame-step", "must be 1 or more");
  for (const auto& [kind, step] : frame_steps) {
    if (step < 1) throw InputError("--frame-step", "the step of '" + kind + "' must be 1 or more");
  }
  if (!(min_distance >= 0.0)) throw InputError("--min-distance", "must be 0 or more metres");
  if (min_votes < 1) throw InputError("--min-votes", "must be 1 or more");
  if (threads < 0) throw InputError("--threads", "must be 0 (one per core) or more");
  if (gzip_level < 0 || gzip_level > 9) throw InputError("--gzip", "must be 0 to 9");
  if (sources.empty()) throw InputError("--source", "needs at least one detection source");
  CheckOutputPath(out);
  std::error_code ec;
  if (fs::exists(out, ec) && !force)
    throw InputError(out, "exists already; choose a new name or pass --force");
  if (layout == ExportLayout::kSrl && fs::exists(out, ec))
    throw InputError(out, "exists already; the SRL layout is written to a new folder");
}

int ExportOptions::StepFor(const std::string& sequence_kind) const {
  const auto it = frame_steps.find(sequence_kind);
  return it != frame_steps.end() ? it->second : default_step;
}

ExportPlan PlanExport(const ProjectDatabase& db, const ExportOptions& options) {
  ExportPlan plan;
  plan.attributes = ChosenAttributes(db, options.attributes);
  const std::vector<RecordingRow> all = db.Recordings();
  for (int64_t id : options.recordings) {
    if (std::none_of(all.begin(), all.end(), [&](const RecordingRow& r) { return r.id == id; }))
      throw InputError("--recording", "there is no recording " + std::to_string(id));
  }
  for (const RecordingRow& r : all) {
    if (!Contains(options.recordings, r.id) || !Contains(options.sequence_kinds, r.sequence_kind))
      continue;
    if (!r.frames_are_crops && (!r.camera_to_world || !r.intrinsics)) {
      plan.warnings.push_back("recording " + std::to_string(r.id) +
                              " has no extrinsics or intrinsics: left out");
      continue;
    }
    plan.recordings.push_back(r);
  }
  // Frames point at their recording: fill the list only once it no longer moves.
  for (const RecordingRow& r : plan.recordings) AddFramesOf(db, options, r, plan);
  return plan;
}

ExportFileParts PrepareExport(const ProjectDatabase& db, const ExportOptions& options,
                              ProgressSink& progress, ExportResult& result) {
  result.out = options.out;
  progress.Report("planning", 0, 0);
  result.plan = PlanExport(db, options);
  ExportFileParts parts;
  parts.labels = ComputeLabels(LoadLabelInputs(db, result.plan.attributes, options.min_votes));
  parts.persons = PersonsOf(db, result.plan, parts.labels);
  result.persons = static_cast<int64_t>(parts.persons.size());
  parts.header.attributes = result.plan.attributes;
  parts.header.source_project = fs::absolute(options.project).lexically_normal().string();
  parts.header.tool_version = std::string(TESSERA_VERSION) + " (" + TESSERA_GIT_COMMIT + ")";
  parts.header.export_options_json = OptionsJson(options, result.plan).dump();
  for (const AttributeLabels& a : parts.labels) parts.agreement.push_back(a.agreement);
  return parts;
}

void WriteDataset(const fs::path& target, const ExportFileParts& parts,
                  const ExportOptions& options, const ExportPlan& plan, ProgressSink& progress,
                  std::stop_token stop, ExportResult& result) {
  WriteAtomically(target, [&](const fs::path& temp) {
    // The user knows the file by its name, not by the temporary one.
    try {
      DatasetWriterOptions writer_options;
      writer_options.gzip_level = options.gzip_level;
      writer_options.compression_threads = 1;
      DatasetWriter writer(temp, parts.header, parts.persons, writer_options);
      DecodeInOrder(plan, options, progress, stop, result,
                    [&](const DatasetSample& sample) { writer.Append(sample); });
      writer.Finish(parts.agreement);
      result.samples = writer.samples();
      result.points = writer.points();
    } catch (const InputError& e) {
      if (e.where() != temp.string()) throw;
      throw InputError(target, e.what());
    }
  });
}

ExportResult RunExport(const ExportOptions& options, ProgressSink& progress, std::stop_token stop) {
  options.Check();
  if (!options.shard.empty()) return RunExportShard(options, progress, stop);
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  ExportResult result;
  const ExportFileParts parts = PrepareExport(db, options, progress, result);
  if (options.layout == ExportLayout::kSrl) {
    ExportSrlLayout(options, result.plan, parts.persons, parts.labels, progress, stop, result);
  } else {
    WriteDataset(options.out, parts, options, result.plan, progress, stop, result);
  }
  return result;
}

void DecodeInOrder(const ExportPlan& plan, const ExportOptions& options, ProgressSink& progress,
                   std::stop_token stop, ExportResult& result,
                   const std::function<void(const DatasetSample&)>& take) {
  OrderedWork<std::vector<DatasetSample>> decoder(
      plan.frames.size(), WorkerThreads(options.threads, plan.frames.size()),
      [&](size_t i) { return SamplesOfFrame(plan.frames[i], options); }, stop);
  for (size_t i = 0; i < plan.frames.size(); ++i) {
    for (const DatasetSample& sample : decoder.Take(i)) {
      if (sample.cloud.size() == 0) {
        ++result.skipped_empty;
        continue;
      }
      take(sample);
    }
    ++result.frames;
    progress.Report("exporting frames", result.frames, static_cast<int64_t>(plan.frames.size()));
    ThrowIfStopped(stop);
  }
}

}  // namespace tessera
