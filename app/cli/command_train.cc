// train (one attribute classifier from a dataset file) and classify (person clouds with models).
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/classify_job.h"
#include "app/jobs/train_job.h"
#include "core/util/error.h"

namespace tessera::cli {
namespace {

nlohmann::json TrainJson(const TrainJobOptions& o, const TrainJobResult& r) {
  return {{"out", o.out.string()},
          {"attribute", o.attribute},
          {"feature_set", o.feature_set},
          {"backend", o.learner.backend},
          {"boost", BoostKindName(o.learner.boost.kind)},
          {"samples", r.samples},
          {"positives", r.positives},
          {"negatives", r.negatives},
          {"left_out",
           {{"too_few_votes", r.too_few_votes},
            {"ties", r.ties},
            {"outside_sequences", r.outside_sequences}}},
          {"voxels", r.voxels_total},
          {"voxels_kept", r.voxels_kept},
          {"columns", r.columns},
          {"stumps", r.model.stumps.size()},
          {"model_voxels", r.model.voxels.size()},
          {"feature_seconds", r.feature_seconds},
          {"training_seconds", r.training_seconds},
          {"cache_built", r.cache_built},
          {"cache_file", r.cache_file.string()}};
}

void RegisterTrainCommand(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("train", "train an attribute classifier on a dataset file");
  auto args = std::make_shared<DescribedCommand<TrainJobOptions>>(*cmd, &DescribeTrainOptions);
  cmd->add_flag("--json", context.json, "machine-readable output on stdout");
  cmd->add_flag("-q,--quiet", context.quiet, "print nothing but errors and results");
  cmd->callback([&context, args] {
    const TrainJobOptions options = args->Parsed();
    const TrainJobResult result = [&] {
      TerminalProgress progress(context);
      return RunTrain(options, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson(TrainJson(options, result));
    } else if (!context.quiet) {
      for (const std::string& line : TrainSummary(options, result))
        std::printf("%s\n", line.c_str());
    }
  });
}

nlohmann::json ClassifyJson(const ClassifyOptions& o, const ClassifyResult& r) {
  nlohmann::json clouds = nlohmann::json::array();
  for (const ClassifiedCloud& c : r.clouds) {
    nlohmann::json results = nlohmann::json::array();
    for (size_t m = 0; m < c.results.size(); ++m) {
      nlohmann::json one = {{"attribute", r.attributes[m]},
                            {"score", c.results[m].score},
                            {"label", c.results[m].label}};
      if (c.truth[m] >= -2) one["dataset_label"] = c.truth[m];
      if (!c.tree_values.empty()) {
        nlohmann::json trees = nlohmann::json::array();
        for (const double v : c.tree_values[m])  // null: missing
          trees.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
        one["trees"] = trees;
      }
      results.push_back(one);
    }
    nlohmann::json cloud = {{"source", c.source}, {"results", results}};
    if (!c.person.empty()) cloud["person"] = c.person;
    clouds.push_back(cloud);
  }
  return {{"models", r.attributes},
          {"clouds", clouds},
          {"repeat", o.repeat},
          {"threads", o.threads},
          {"seconds", r.seconds},
          {"classifications", r.classifications},
          {"clouds_per_second", r.clouds_per_second}};
}

void PrintClassify(const ClassifyOptions& o, const ClassifyResult& r) {
  std::vector<std::array<int64_t, 2>> right(r.attributes.size(), {0, 0});
  for (const ClassifiedCloud& c : r.clouds) {
    std::printf("%s", c.source.c_str());
    for (size_t m = 0; m < c.results.size(); ++m) {
      std::printf("  %s %+.4f %s", r.attributes[m].c_str(), c.results[m].score,
                  c.results[m].label == 1 ? "yes" : "no");
      if (c.truth[m] == 0 || c.truth[m] == 1) {
        ++right[m][c.truth[m] == c.results[m].label ? 0 : 1];
        std::printf(" (label %s)", c.truth[m] == 1 ? "yes" : "no");
      }
    }
    std::printf("\n");
  }
  for (size_t m = 0; m < right.size(); ++m) {
    const int64_t n = right[m][0] + right[m][1];
    if (n == 0) continue;
    std::printf("%s: %lld of %lld labelled samples right (%.1f%%)\n", r.attributes[m].c_str(),
                static_cast<long long>(right[m][0]), static_cast<long long>(n),
                100.0 * static_cast<double>(right[m][0]) / static_cast<double>(n));
  }
  std::printf("%zu clouds x %zu models x %d repeats in %.3f s: %.0f clouds_per_second (%d %s)\n",
              r.clouds.size(), r.attributes.size(), o.repeat, r.seconds, r.clouds_per_second,
              o.threads, o.threads == 1 ? "thread" : "threads");
}

void RegisterClassifyCommand(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "classify", "classify person clouds (PCD files, SRL folders, dataset files) with models");
  auto options = std::make_shared<ClassifyOptions>();
  cmd->add_option("--model", options->models, "model files (repeat for several attributes)")
      ->required()
      ->allow_extra_args(false);
  cmd->add_option("INPUT", options->inputs,
                  "PCD files, folders of them (an SRL layout) or .h5 dataset files")
      ->required();
  cmd->add_option("--repeat", options->repeat,
                  "classify each cloud N times, recomputing everything (for timing)");
  cmd->add_option("--threads", options->threads, "classification threads (default 1)");
  cmd->add_flag("--trees", options->trees,
                "with --json, each tree's feature value (SRL reference models only)");
  cmd->add_flag("--json", context.json, "machine-readable output on stdout");
  cmd->add_flag("-q,--quiet", context.quiet, "print nothing but errors and results");
  cmd->callback([&context, options] {
    const ClassifyResult result = [&] {
      TerminalProgress progress(context);
      return RunClassify(*options, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson(ClassifyJson(*options, result));
    } else if (!context.quiet) {
      PrintClassify(*options, result);
    }
  });
}

void RegisterConvertModelCommand(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "convert-model",
      "write a model file (e.g. an SRL reference implementation YAML) as a Tessera model file");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("IN", *in, "model file: Tessera JSON or SRL reference YAML")->required();
  cmd->add_option("OUT", *out, "Tessera model file to write (.json)")->required();
  cmd->add_flag("-q,--quiet", context.quiet, "print nothing but errors");
  cmd->callback([&context, in, out] {
    const ConvertedModel c = ConvertModel(*in, *out);
    if (context.quiet) return;
    std::printf("%s: %s, %zu %s, %zu %s%s\n", out->c_str(), c.attribute.c_str(), c.volumes,
                c.reference ? "volumes" : "voxels", c.weak, c.reference ? "trees" : "stumps",
                c.reference ? " (the SRL reference's semantics)" : "");
  });
}

}  // namespace

void RegisterTrain(CLI::App& app, Context& context) {
  RegisterTrainCommand(app, context);
  RegisterClassifyCommand(app, context);
  RegisterConvertModelCommand(app, context);
}

}  // namespace tessera::cli
