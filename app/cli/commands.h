#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "app/cli/cli_context.h"
#include "app/jobs/synth_job.h"
#include "core/tessellation/tessellation.h"

namespace tessera::cli {

// Each adds its subcommand(s) to `app`; the callback runs the command and throws on error.
void RegisterInit(CLI::App& app, Context& context);
void RegisterImport(CLI::App& app, Context& context);
void RegisterInfo(CLI::App& app, Context& context);
void RegisterFrames(CLI::App& app, Context& context);
void RegisterRenderFrame(CLI::App& app, Context& context);
void RegisterRelink(CLI::App& app, Context& context);
void RegisterWriteFixtures(CLI::App& app, Context& context);
void RegisterSynth(CLI::App& app, Context& context);
void PrintSynthResult(const SynthResult& result, const Context& context);  // synth, merge synth
void RegisterAttributes(CLI::App& app, Context& context);                  // attributes add|list
void RegisterPersons(CLI::App& app, Context& context);  // persons list|assign|rename|merge|subject
void RegisterTrackCommands(CLI::App& app, Context& context);  // tracks ..., detections ...
void RegisterVote(CLI::App& app, Context& context);           // vote
void RegisterVotes(CLI::App& app, Context& context);          // votes import|export
void RegisterLabels(CLI::App& app, Context& context);         // labels, conflicts, adjudicate
void RegisterExport(CLI::App& app, Context& context);         // export
void RegisterDataset(CLI::App& app, Context& context);        // dataset info
void RegisterFeatures(CLI::App& app, Context& context);       // features
void RegisterFeaturesCache(CLI::App& app, Context& context);  // features-cache
void RegisterMergeCommands(CLI::App& app, Context& context);  // merge synth|export|...
void RegisterTessellations(CLI::App& app, Context& context);  // tessellations
void RegisterTrain(CLI::App& app, Context& context);          // train, classify
void RegisterEvaluate(CLI::App& app, Context& context);       // evaluate
void RegisterReport(CLI::App& app, Context& context);         // report, failures, experiments
void RegisterDetection(CLI::App& app,
                       Context& context);  // train-detector, detect, evaluate-detector
void RegisterEvaluateDetector(CLI::App& app, Context& context);
void RegisterHelp(CLI::App& app, Context& context);

// --box W,D,H and --theta T as given (either may be absent); InputError naming the option.
TessellationOptions ParseTessellationOptions(const std::optional<std::string>& box,
                                             const std::optional<std::string>& theta);

}  // namespace tessera::cli
