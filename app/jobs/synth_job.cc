#include "app/jobs/synth_job.h"

#include <algorithm>
#include <atomic>
#include <nlohmann/json.hpp>
#include <set>

#include "app/jobs/synth_shard_file.h"
#include "core/geometry/person_sample.h"
#include "core/synth/population.h"
#include "core/synth/synth_recording.h"
#include "core/util/error.h"
#include "core/util/worker_pool.h"
#include "io/files/output_file.h"
#include "io/files/shard_files.h"
#include "io/files/temporary_files.h"
#include "io/synth/synth_config_json.h"
#include "io/synth/synth_output.h"
#include "io/writers/tessera_recording_writer.h"
#include "tessera/git_commit.h"
#include "tessera/version.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

// Top-level seed paths: each part of the output has its own stream.
constexpr uint64_t kPopulationSeed = 1;
constexpr uint64_t kVotesSeed = 2;
constexpr uint64_t kRecordingsSeed = 3;
// SRL crops keep what the dataset's segmentation kept (docs/accuracy.md, Realism): an arm's reach
// around the person, nothing below the floor, no mixed pixels.
CutOutParams SrlCutOut() {
  CutOutParams p;
  p.floor_margin_m = 0.0;
  p.keep_radius_m = 0.9;
  return p;
}

void CheckOutputFolder(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out, ec)) throw InputError(out, "exists already; choose a new folder");
  const fs::path parent = fs::absolute(out).parent_path();
  if (!fs::is_directory(parent, ec)) throw InputError(out, "its folder does not exist");
}

TesseraRecordingHeader HeaderOf(const synth::RecordingScene& scene,
                                const synth::SynthConfig& config) {
  TesseraRecordingHeader header;
  header.dataset = config.dataset;
  header.name = scene.Plan().name;
  header.sensor = "synthetic_" + scene.Sensor().name;
  header.intrinsics = scene.Sensor().intrinsics;
  header.camera_to_world = scene.CameraPose();
  header.sequence_kind = scene.Plan().sequence_kind;
  header.objects = synth::SceneObjectsOf(scene.Layout());
  for (size_t slot = 0; slot < scene.Plan().persons.size(); ++slot) {
    const synth::PersonSpec& p = scene.Person(slot);
    header.persons.push_back({p.code, p.subject, p.attributes});
  }
  return header;
}

// The SRL pose file of a crop: where the person is, how fast it moves, which way it faces.
CropPose PoseOf(const PersonObservation& seen, const synth::RecordingScene& scene, int frame,
                const Eigen::Vector2d& median) {
  CropPose pose;
  pose.position_x = median.x();
  pose.position_y = median.y();
  if (scene.Frames() > 1 && scene.Plan().srl_sequence != 1) {
    const int a = std::max(0, frame - 1);
    const int b = std::min(scene.Frames() - 1, std::max(frame, 1));
    const Eigen::Vector2d delta = scene.Pose(0, b).position - scene.Pose(0, a).position;
    pose.velocity_x = delta.x() / ((b - a) * scene.Plan().timing.interval_s);
    pose.velocity_y = delta.y() / ((b - a) * scene.Plan().timing.interval_s);
  }
  pose.theta_deg = seen.orientation_deg;
  pose.sensor_distance = seen.distance;
  return pose;
}

struct RenderContext {
  const synth::SynthConfig& config;
  const std::vector<synth::PersonSpec>& population;
  const std::optional<SrlLayoutWriter>& srl;
  fs::path recordings_folder;
  std::atomic<int64_t> frames_done{0};
  std::atomic<int64_t> srl_clouds{0};
};

void WriteSrlCrop(const synth::RecordingScene& scene, const synth::SynthFrame& frame,
                  RenderContext& context) {
  if (!context.srl || scene.Plan().srl_sequence == 0 || frame.persons.empty()) return;
  PersonRegion region;
  region.mask_value = 1;
  const PersonCutOut cut = CutOutPerson(frame.depth, frame.rgb, frame.mask, region,
                                        scene.Sensor().intrinsics, scene.CameraPose(), SrlCutOut());
  if (cut.crop.size() == 0) return;
  const int number = scene.Plan().persons[0] + 1;
  context.srl->AddCrop(number, scene.Plan().srl_sequence, static_cast<int>(frame.index) + 1,
                       cut.crop,
                       PoseOf(frame.persons[0], scene, static_cast<int>(frame.index), cut.axis));
  ++context.srl_clouds;
}

SynthRecordingSummary RenderRecording(const synth::RecordingPlan& plan, RenderContext& context,
                                      const std::stop_token& stop) {
  const synth::RecordingScene scene(plan, context.population, context.config);
  TesseraRecordingWriter writer(context.recordings_folder / plan.name,
                                HeaderOf(scene, context.config));
  SynthRecordingSummary summary{plan.name, plan.sequence_kind, {}, scene.Frames()};
  for (size_t slot = 0; slot < plan.persons.size(); ++slot) {
    summary.persons.push_back(scene.Person(slot).code);
  }
  for (int i = 0; i < scene.Frames(); ++i) {
    ThrowIfStopped(stop);
    const synth::SynthFrame frame = scene.Render(i);
    writer.AddFrame(frame.index, frame.timestamp, frame.rgb, frame.depth, frame.mask,
                    frame.persons);
    WriteSrlCrop(scene, frame, context);
    ++context.frames_done;
  }
  writer.Finish();
  return summary;
}

// Recordings are the unit of work: each is rendered from its own seed, so the files do not depend
// on which thread renders which. Progress is reported from the calling thread only (sinks need not
// be thread-safe).
std::vector<SynthRecordingSummary> RenderAll(const std::vector<synth::RecordingPlan>& plans,
                                             RenderContext& context, int threads,
                                             ProgressSink& progress, const std::stop_token& stop) {
  int64_t total = 0;
  for (const auto& plan : plans) total += plan.timing.frames;
  std::vector<SynthRecordingSummary> summaries(plans.size());
  ParallelFor(plans.size(),
              {threads, stop, [&] { progress.Report("rendering", context.frames_done, total); }},
              [&](size_t i, int, std::stop_token recording_stop) {
                summaries[i] = RenderRecording(plans[i], context, recording_stop);
              });
  return summaries;
}

nlohmann::json RecordingsJson(const std::vector<SynthRecordingSummary>& summaries) {
  nlohmann::json recordings = nlohmann::json::array();
  for (const SynthRecordingSummary& r : summaries) {
    recordings.push_back({{"name", r.name},
                          {"sequence_kind", r.sequence_kind},
                          {"persons", r.persons},
                          {"frames", r.frames}});
  }
  return recordings;
}

// synth.json (schemas/synth_output.md); a merge of shards writes it from their parts.
nlohmann::json Manifest(const SynthOptions& options, const synth::SynthConfig& config,
                        const SynthResult& result) {
  return {{"format", "tessera_synth"},
          {"format_version", 1},
          {"tool", std::string("tessera ") + TESSERA_VERSION + " (" + TESSERA_GIT_COMMIT + ")"},
          {"config", options.config.filename().string()},
          {"dataset", config.dataset},
          {"seed", result.seed},
          {"sensor", config.sensor.name},
          {"persons", result.persons},
          {"subjects", result.subjects},
          {"votes", result.votes},
          {"frames", result.frames},
          {"srl_layout", config.srl_layout},
          {"srl_clouds", result.srl_clouds},
          {"persons_only", options.persons_only},
          {"recordings", RecordingsJson(result.recordings)}};
}

int64_t CountSubjects(const std::vector<synth::PersonSpec>& population) {
  std::set<std::string> subjects;
  for (const auto& p : population) subjects.insert(p.subject);
  return static_cast<int64_t>(subjects.size());
}

}  // namespace

void SynthOptions::Check() const {
  if (config.empty()) throw InputError("--config", "is required");
  CheckShardOptions(shard, shard_dir);
  if (out.empty() && shard.empty()) throw InputError("--out", "is required");
  if (!out.empty() && !shard.empty())
    throw InputError("--out", "is for whole runs: a shard writes into --shard-dir");
  if (threads < 0) throw InputError("--threads", "must be 0 (one per core) or more");
}

namespace {

// The population, its votes and the recordings' plans: drawn alike by every shard.
struct Drawn {
  std::vector<synth::PersonSpec> population;
  std::vector<synth::SimulatedVote> votes;
  std::vector<synth::RecordingPlan> plans;
};

Drawn Draw(const SynthOptions& options, const synth::SynthConfig& config, SynthResult& result) {
  result.seed = options.seed.value_or(config.seed);
  Drawn drawn;
  drawn.population =
      synth::DrawPopulation(config.population, SeedFor(result.seed, {kPopulationSeed}));
  drawn.votes =
      synth::SimulateVotes(drawn.population, config.annotators, SeedFor(result.seed, {kVotesSeed}));
  result.persons = static_cast<int64_t>(drawn.population.size());
  result.subjects = CountSubjects(drawn.population);
  result.votes = static_cast<int64_t>(drawn.votes.size());
  if (!options.persons_only) {
    drawn.plans =
        synth::PlanRecordings(config, drawn.population, SeedFor(result.seed, {kRecordingsSeed}));
  }
  return drawn;
}

// Writes into `folder` the population files (when `population_files`) and the recordings of
// `plans`, with their SRL crops.
void Generate(const fs::path& folder, const SynthOptions& options, const synth::SynthConfig& config,
              const Drawn& drawn, const std::vector<synth::RecordingPlan>& plans,
              bool population_files, ProgressSink& progress, const std::stop_token& stop,
              SynthResult& result) {
  MakeFolders(folder / "recordings");
  std::optional<SrlLayoutWriter> srl;
  if (config.srl_layout || options.persons_only) srl.emplace(folder / "srl");
  if (population_files) {
    WritePersonsJson(folder / "persons.json", drawn.population);
    WriteVotesCsv(folder / "votes.csv", drawn.votes);
    if (srl) srl->WriteGroundtruth(drawn.population, MajorityLabels(drawn.population, drawn.votes));
  }
  RenderContext context{config, drawn.population, srl, folder / "recordings"};
  result.recordings = RenderAll(plans, context, options.threads, progress, stop);
  result.frames = context.frames_done;
  result.srl_clouds = context.srl_clouds;
}

// The name of a sharded run: what its files follow from (the tool too, since the files say it).
std::string SynthRunName(const SynthOptions& options, const SynthResult& result, size_t plans) {
  return RunNameOf(nlohmann::json{{"config", ReadTextFile(options.config)},
                                  {"seed", result.seed},
                                  {"persons_only", options.persons_only},
                                  {"recordings", plans},
                                  {"tool", std::string(TESSERA_VERSION) + TESSERA_GIT_COMMIT}}
                       .dump());
}

// Shard K of N: recordings K, K + N, ... into <shard_dir>/synth-<run>.shard-K-of-N/, with
// shard.json saying which; a rerun replaces the folder.
SynthResult RunSynthShard(const SynthOptions& options, const synth::SynthConfig& config,
                          ProgressSink& progress, const std::stop_token& stop) {
  const Shard shard = ParseShard("--shard", options.shard);
  SynthResult result;
  progress.Report("drawing the population", 0, 0);
  const Drawn drawn = Draw(options, config, result);
  std::vector<synth::RecordingPlan> mine;
  std::vector<size_t> indices;
  for (size_t i = shard.index; i < drawn.plans.size(); i += shard.count) {
    mine.push_back(drawn.plans[i]);
    indices.push_back(i);
  }
  const std::string run = SynthRunName(options, result, drawn.plans.size());
  MakeFolders(options.shard_dir);
  result.out =
      options.shard_dir / ShardFileName(synth_shard::kPrefix, run, shard, synth_shard::kSuffix);
  const fs::path partial = ClaimPartialFolder(result.out, true, "");
  std::error_code ec;
  try {
    Generate(partial, options, config, drawn, mine, shard.index == 0, progress, stop, result);
    SynthResult whole = result;
    whole.recordings.clear();
    whole.frames = whole.srl_clouds = 0;
    const nlohmann::json file = {{"format", synth_shard::kFormat},
                                 {"version", synth_shard::kVersion},
                                 {"run", run},
                                 {"shard", shard.index},
                                 {"of", shard.count},
                                 {"total", drawn.plans.size()},
                                 {"manifest", Manifest(options, config, whole)},
                                 {"indices", indices},
                                 {"recordings", RecordingsJson(result.recordings)},
                                 {"frames", result.frames},
                                 {"srl_clouds", result.srl_clouds}};
    WriteTextFile(partial / synth_shard::kInner, file.dump(1) + "\n");
    fs::remove(partial / ".writer", ec);
    ReplaceWith(partial, result.out);
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  return result;
}

}  // namespace

SynthResult RunSynth(const SynthOptions& options, ProgressSink& progress, std::stop_token stop) {
  options.Check();
  const synth::SynthConfig config = ReadSynthConfig(options.config);
  if (!options.shard.empty()) return RunSynthShard(options, config, progress, stop);
  CheckOutputFolder(options.out);
  SynthResult result;
  result.out = options.out;
  progress.Report("drawing the population", 0, 0);
  const Drawn drawn = Draw(options, config, result);
  const fs::path partial =
      ClaimPartialFolder(options.out, options.discard_partial, "--discard-partial");
  std::error_code ec;
  try {
    Generate(partial, options, config, drawn, drawn.plans, true, progress, stop, result);
    WriteTextFile(partial / "synth.json", Manifest(options, config, result).dump(2) + "\n");
    // rename() would replace an empty folder that appeared meanwhile: look again first.
    if (fs::exists(options.out, ec)) throw InputError(options.out, "appeared while generating");
    FinishPartialFolder(partial, options.out);
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  return result;
}

}  // namespace tessera
