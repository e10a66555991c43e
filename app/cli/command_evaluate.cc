// evaluate: the first paper's protocol on a dataset file, stored as an experiment.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "app/cli/commands.h"
#include "app/jobs/evaluate_job.h"
#include "core/util/error.h"

namespace tessera::cli {
namespace {

void PrintEvaluate(const EvaluateResult& r) {
  const nlohmann::json results = nlohmann::json::parse(r.results_json);
  std::printf("experiment %lld '%s': %lld predictions in %.0f s\n",
              static_cast<long long>(r.experiment_id), r.name.c_str(),
              static_cast<long long>(r.predictions), r.seconds);
  if (const auto& splits = results["splits"]; splits.is_object()) {
    std::printf(
        "split lists: %lld pairs; %lld of %lld listed samples matched, %lld labels differ "
        "from the dataset's (the lists' are used)\n",
        static_cast<long long>(splits["pairs"].get<int64_t>()),
        static_cast<long long>(splits["matched"].get<int64_t>()),
        static_cast<long long>(splits["listed"].get<int64_t>()),
        static_cast<long long>(splits["label_disagreements"].get<int64_t>()));
  }
  for (const auto& [attribute, a] : results["attributes"].items()) {
    std::printf("%s\n", attribute.c_str());
    for (const auto& [cell, c] : a["cells"].items()) {
      const auto& accuracy = c["summary"]["accuracy"];
      const auto& person = c["summary"]["person_accuracy"];
      if (c["skipped"].is_string()) {
        std::printf("  %-22s skipped: %s\n", cell.c_str(), c["skipped"].get<std::string>().c_str());
        continue;
      }
      if (accuracy.is_null()) {
        std::printf("  %-22s no balanced test set (one class on the test side)\n", cell.c_str());
        continue;
      }
      std::printf("  %-22s %5.1f%% +- %4.1f  (per person %s)\n", cell.c_str(),
                  100.0 * accuracy["mean"].get<double>(), 100.0 * accuracy["std"].get<double>(),
                  person.is_null() ? "-"
                                   : (std::to_string(static_cast<int>(
                                          std::lround(100.0 * person["mean"].get<double>()))) +
                                      "%")
                                         .c_str());
    }
  }
  if (!results["hog_available"].get<bool>()) {
    std::printf("HOG: not applicable (the dataset file has no image crops)\n");
  }
  std::printf("report: tessera report %s\n", r.name.c_str());
}

}  // namespace

void RegisterEvaluate(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "evaluate", "the paper's evaluation protocol on a dataset file, stored as an experiment");
  AddProjectOptions(*cmd, context);
  struct Args {
    EvaluateOptions options;
    std::optional<std::string> box, theta;
  };
  auto args = std::make_shared<Args>();
  EvaluateOptions& o = args->options;
  cmd->add_option("--dataset", o.dataset, "the .h5 dataset file (tessera export)")->required();
  cmd->add_option("--attributes", o.attributes, "attributes, comma-separated (default: all)")
      ->delimiter(',')
      ->allow_extra_args(false);
  auto* rounds =
      cmd->add_option("--rounds", o.protocol.rounds, "rounds of random sub-sampling (default 10)");
  cmd->add_option("--grid", o.grid,
                  "demo (ours with Y'CbCr and HOG on the four subsets) or paper (Fig. 3-5)")
      ->check(CLI::IsMember({"demo", "paper"}));
  cmd->add_option("--name", o.name, "experiment name (default evaluate-<UTC time>)");
  cmd->add_option("--seed", o.protocol.seed, "seed of the splits and balancing (default 1)");
  auto* frame_step = cmd->add_option("--frame-step", o.protocol.frame_step,
                                     "keep every N-th frame of sequences 2-4 (default 5)");
  cmd->add_option("--splits", o.splits,
                  "folder of official SRL split lists (train.txt with val.txt, or "
                  "<name>_train.txt with <name>_test.txt): each pair is one round")
      ->excludes(rounds)
      ->excludes(frame_step);
  cmd->add_option("--weak", o.learner.boost.weak_count, "weak classifiers n_weak (default 100)");
  cmd->add_option("--backend", o.learner.backend, "own (default) or opencv")
      ->check(CLI::IsMember({"own", "opencv"}));
  cmd->add_option("--box", args->box, "parent volume W,D,H in metres (default 0.6,0.6,1.8)");
  cmd->add_option("--theta", args->theta, "protrusion tolerance in metres (default 0.1)");
  cmd->add_option("--cache", o.data.cache_dir,
                  "feature cache folder (default $XDG_CACHE_HOME/tessera/features)");
  cmd->add_option("--threads", o.data.threads, "threads (default: one per core)");
  cmd->callback([&context, args] {
    EvaluateOptions options = args->options;
    options.project = context.ProjectPath();
    options.data.box = ParseTessellationOptions(args->box, args->theta);
    options.learner.boost.threads = options.data.threads;
    const EvaluateResult result = [&] {
      TerminalProgress progress(context);
      return RunEvaluate(options, progress, context.stop.get_token());
    }();
    for (const std::string& w : result.warnings) std::cerr << "tessera: warning: " << w << "\n";
    if (context.json) {
      PrintJson({{"experiment_id", result.experiment_id},
                 {"name", result.name},
                 {"predictions", result.predictions},
                 {"seconds", result.seconds},
                 {"results", nlohmann::json::parse(result.results_json)}});
    } else if (!context.quiet) {
      PrintEvaluate(result);
    }
  });
}

}  // namespace tessera::cli
