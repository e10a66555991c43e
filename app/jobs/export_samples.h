#pragma once

// Private to the export job: cutting the samples out of one frame, and the SRL layout output.

#include <functional>
#include <stop_token>
#include <vector>

#include "app/jobs/export_job.h"
#include "core/labels/label_table.h"
#include "io/dataset/dataset_file.h"

namespace tessera {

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
