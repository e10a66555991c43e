#include <iostream>

#include "app/cli/commands.h"
#include "app/jobs/synth_job.h"

namespace tessera::cli {
namespace {

nlohmann::json SynthJson(const SynthResult& result) {
  nlohmann::json recordings = nlohmann::json::array();
  for (const auto& r : result.recordings) {
    recordings.push_back({{"name", r.name},
                          {"sequence_kind", r.sequence_kind},
                          {"persons", r.persons},
                          {"frames", r.frames}});
  }
  return {{"out", result.out.string()},      {"seed", result.seed},     {"persons", result.persons},
          {"subjects", result.subjects},     {"votes", result.votes},   {"frames", result.frames},
          {"srl_clouds", result.srl_clouds}, {"recordings", recordings}};
}

void PrintSummary(const SynthResult& result) {
  std::cout << "wrote " << result.out.string() << ": " << result.persons << " persons of "
            << result.subjects << " subjects, " << result.votes << " votes, "
            << result.recordings.size() << " recordings with " << result.frames << " frames";
  if (result.srl_clouds > 0) std::cout << ", " << result.srl_clouds << " SRL clouds";
  std::cout << " (seed " << result.seed << ")\n";
}

}  // namespace

void PrintSynthResult(const SynthResult& result, const Context& context) {
  if (context.json) {
    PrintJson(SynthJson(result));
  } else if (!context.quiet) {
    PrintSummary(result);
  }
}

void RegisterSynth(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "synth", "generate synthetic RGB-D recordings of people with ground truth and votes");
  struct Args {
    std::string config, out, shard, shard_dir;
    std::optional<uint64_t> seed;
    bool persons_only = false;
    bool discard_partial = false;
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--config", args->config, "generator config, e.g. sample_data/demo.json")
      ->required();
  cmd->add_option("--out", args->out, "folder to create (must not exist; not with --shard)");
  cmd->add_option("--seed", args->seed, "seed (default: the config's)");
  cmd->add_flag("--persons-only", args->persons_only,
                "write the population, votes and groundtruth.txt without rendering");
  cmd->add_option("--threads", args->threads,
                  "recordings rendered at once (default: one per core)");
  cmd->add_flag("--discard-partial", args->discard_partial,
                "remove <out>.partial, left by an interrupted run, and start again");
  cmd->add_option("--shard", args->shard,
                  "K/N: render recordings K, K+N, ... only, into --shard-dir (merge synth joins "
                  "them)");
  cmd->add_option("--shard-dir", args->shard_dir, "the folder shards are written into");
  cmd->add_flag("--json", context.json, "print the result as JSON");
  cmd->add_flag("-q,--quiet", context.quiet, "print nothing but errors");
  cmd->callback([&context, args] {
    SynthOptions options;
    options.config = args->config;
    options.out = args->out;
    options.seed = args->seed;
    options.persons_only = args->persons_only;
    options.threads = args->threads;
    options.discard_partial = args->discard_partial;
    options.shard = args->shard;
    options.shard_dir = args->shard_dir;
    const SynthResult result = [&] {
      TerminalProgress progress(context);
      return RunSynth(options, progress, context.stop.get_token());
    }();
    PrintSynthResult(result, context);
  });
}

}  // namespace tessera::cli
