#pragma once

// Private to the export job: cutting the samples out of one frame, and the SRL layout output.

#include <functional>
#include <stop_token>
#include <vector>

#include "app/jobs/export_job.h"
#include "core/labels/label_table.h"
#include "io/dataset/dataset_file.h"

namespace tessera {

// What a dataset file holds beside its samples, and the labels it was made from.
struct ExportFileParts {
  DatasetHeader header;
  std::vector<DatasetPerson> persons;
  std::vector<AttributeAgreement> agreement;
  std::vector<AttributeLabels> labels;
};
// Plans the export (into result.plan and result.persons) and derives the file's parts.
ExportFileParts PrepareExport(const ProjectDatabase& db, const ExportOptions& options,
                              ProgressSink& progress, ExportResult& result);
// The dataset file of the plan's frames, written under a temporary name and renamed to `target`.
void WriteDataset(const std::filesystem::path& target, const ExportFileParts& parts,
                  const ExportOptions& options, const ExportPlan& plan, ProgressSink& progress,
                  std::stop_token stop, ExportResult& result);
// --shard K/N: frames [K F / N, (K + 1) F / N) of the plan into the shard folder
// (export_shards.cc).
ExportResult RunExportShard(const ExportOptions& options, ProgressSink& progress,
                            std::stop_token stop);

// Decodes the frame and cuts out every detection of it (safe to call from several threads).
// A crop recording's frame is its person cloud, already in the crop frame; it has no image crops.
std::vector<DatasetSample> SamplesOfFrame(const ExportFrame& frame, const ExportOptions& options);

// Decodes the plan's frames on the option's threads and passes their non-empty samples to `take`
// in frame order; counts frames and empty cut-outs in `result`.
void DecodeInOrder(const ExportPlan& plan, const ExportOptions& options, ProgressSink& progress,
                   std::stop_token stop, ExportResult& result,
                   const std::function<void(const DatasetSample&)>& take);

// Writes the plan as the SRL Human Attribute layout (kinect2/clouds/person_XXX/..., groundtruth.txt
// from the labels) into a new folder, renamed into place when complete.
void ExportSrlLayout(const ExportOptions& options, const ExportPlan& plan,
                     const std::vector<DatasetPerson>& persons,
                     const std::vector<AttributeLabels>& labels, ProgressSink& progress,
                     std::stop_token stop, ExportResult& result);

}  // namespace tessera
