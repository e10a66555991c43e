// merge: the shards of a sharded job joined into what one machine would have produced
// (docs/scaling.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/detect_job.h"
#include "app/jobs/evaluate_shards.h"
#include "app/jobs/export_job.h"
#include "app/jobs/features_cache_job.h"
#include "app/jobs/synth_job.h"

namespace tessera::cli {

void RegisterMergeCommands(CLI::App& app, Context& context) {
  auto* merge = app.add_subcommand("merge", "join the shards of a sharded job");
  merge->require_subcommand(1);

  auto* synth = merge->add_subcommand(
      "synth", "join the shard folders of synth --shard into the folder synth --out writes");
  auto synth_args = std::make_shared<MergeSynthOptions>();
  synth->add_option("--shard-dir", synth_args->shard_dir, "the folder the shards were written into")
      ->required();
  synth->add_option("--out", synth_args->out, "folder to create (must not exist)")->required();
  synth->add_flag("--discard-partial", synth_args->discard_partial,
                  "remove <out>.partial, left by an interrupted merge, and start again");
  synth->add_flag("--json", context.json, "print the result as JSON");
  synth->add_flag("-q,--quiet", context.quiet, "print nothing but errors");
  synth->callback([&context, synth_args] {
    const SynthResult result = [&] {
      TerminalProgress progress(context);
      return RunMergeSynth(*synth_args, progress);
    }();
    PrintSynthResult(result, context);
  });

  auto* exported = merge->add_subcommand(
      "export", "join the shard files of export --shard into the dataset file export writes");
  auto export_args = std::make_shared<DescribedCommand<MergeExportOptions>>(
      *exported, &DescribeMergeExportOptions);
  exported->add_flag("-q,--quiet", context.quiet, "print nothing but errors");
  exported->callback([&context, export_args] {
    const ExportResult result = [&] {
      TerminalProgress progress(context);
      return RunMergeExport(export_args->Parsed(), progress, context.stop.get_token());
    }();
    if (!context.quiet)
      for (const std::string& line : ExportSummary(result)) std::cout << line << "\n";
  });

  auto* features = merge->add_subcommand(
      "features-cache", "join the shards of features-cache --shard into the cache file");
  auto cache_args = std::make_shared<DescribedCommand<MergeFeaturesCacheOptions>>(
      *features, &DescribeMergeFeaturesCacheOptions);
  features->callback(
      [cache_args] { std::printf("%s\n", RunMergeFeaturesCache(cache_args->Parsed()).c_str()); });

  auto* detect = merge->add_subcommand(
      "detect", "track and store the shards of detect --shard in the project, as detect does");
  AddProjectOptions(*detect, context);
  auto detect_args =
      std::make_shared<DescribedCommand<MergeDetectOptions>>(*detect, &DescribeMergeDetectOptions);
  detect->callback([&context, detect_args] {
    MergeDetectOptions options = detect_args->Parsed();
    options.project = context.ProjectPath();
    const DetectResult result = [&] {
      TerminalProgress progress(context);
      return RunMergeDetect(options, progress);
    }();
    if (!context.quiet)
      for (const std::string& line : DetectSummary(result)) std::cout << line << "\n";
  });

  auto* evaluate = merge->add_subcommand(
      "evaluate", "join the shards of evaluate --shard into one experiment of the project");
  AddProjectOptions(*evaluate, context);
  auto evaluate_args = std::make_shared<DescribedCommand<MergeEvaluateOptions>>(
      *evaluate, &DescribeMergeEvaluateOptions);
  evaluate->callback([&context, evaluate_args] {
    MergeEvaluateOptions options = evaluate_args->Parsed();
    options.project = context.ProjectPath();
    const EvaluateResult result = [&] {
      TerminalProgress progress(context);
      return RunMergeEvaluate(options, progress);
    }();
    if (context.json) {
      PrintJson({{"experiment_id", result.experiment_id},
                 {"name", result.name},
                 {"predictions", result.predictions},
                 {"seconds", result.seconds}});
    } else if (!context.quiet) {
      for (const std::string& line : EvaluateSummary(result)) std::cout << line << "\n";
    }
  });
}

}  // namespace tessera::cli
