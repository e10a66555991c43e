#pragma once

// Private to the evaluate job: the steps RunEvaluate takes one after another, which a sharded run
// takes apart (docs/scaling.md): the plan from the options and the dataset, the items of the
// plan, and storing the experiment.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/jobs/evaluate_job.h"
#include "app/jobs/evaluate_results.h"
#include "app/jobs/evaluate_rounds.h"
#include "app/jobs/evaluate_splits.h"

namespace tessera {

// Everything of a run that follows from its options and dataset before any model is trained.
struct EvaluatePlan {
  std::vector<std::string> attributes;
  std::vector<SplitRound> splits;
  std::vector<AttributeRun> runs;              // one per attribute, nothing measured yet
  std::vector<std::vector<EvalRound>> rounds;  // per attribute
  std::vector<EvalCell> cells;
  std::vector<std::string> warnings;
};

void CheckEvaluateOptions(const EvaluateOptions& options);  // InputError
std::string DefaultExperimentName();
// InputError naming the project when it has an experiment of this name already.
void RequireNewName(const std::filesystem::path& project, const std::string& name);
std::unique_ptr<TrainingData> OpenEvaluationData(const EvaluateOptions& options);
EvaluatePlan PlanEvaluation(const EvaluateOptions& options, TrainingData& data);
// The experiment with its predictions, in one transaction; `seconds` is left to the caller.
EvaluateResult StoreExperiment(const EvaluateOptions& options, const std::string& name,
                               const EvaluatePlan& plan, TrainingData& data, bool hog_available,
                               const std::vector<PredictionRow>& predictions);

}  // namespace tessera
