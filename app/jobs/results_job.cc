#include "app/jobs/results_job.h"

#include <algorithm>
#include <map>

#include "app/jobs/report_parts.h"
#include "core/features/preprocess.h"
#include "core/tessellation/tessellation.h"
#include "core/util/error.h"

namespace tessera {
namespace {

using nlohmann::json;

// The experiment's parent volume and tolerance (its options), as its models' voxels were cut.
TessellationOptions BoxOf(const ExperimentRow& row) {
  TessellationOptions box;
  const json options = json::parse(row.options_json, nullptr, false);
  if (options.is_object() && options.contains("box") && options["box"].size() == 3) {
    box.box_width = options["box"][0].get<double>();
    box.box_depth = options["box"][1].get<double>();
    box.box_height = options["box"][2].get<double>();
  }
  if (options.is_object() && options.contains("theta")) box.theta = options["theta"].get<double>();
  return box;
}

// Adds one round's `voxels` object (evaluate_results.cc, CellRoundJson) to `sum`.
void AddVoxels(const json& round, std::map<int64_t, int64_t>& sum) {
  const json* voxels = report::Member(&round, "voxels");
  if (voxels == nullptr) return;
  for (const auto& [index, stumps] : voxels->items())
    sum[std::stoll(index)] += stumps.get<int64_t>();
}

VoxelView Draw(const std::map<int64_t, int64_t>& stumps, const TessellationOptions& box,
               size_t count) {
  VoxelView view;
  view.used.assign(stumps.begin(), stumps.end());
  std::sort(view.used.begin(), view.used.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  if (view.used.size() > count) view.used.resize(count);
  if (view.used.empty()) return view;
  const TessellationSet set = GenerateTessellations(box);
  const auto most = static_cast<double>(view.used.front().second);
  for (const auto& [index, n] : view.used) {
    if (index < 0 || static_cast<size_t>(index) >= set.voxels.size()) continue;
    const Voxel& v = set.voxels[static_cast<size_t>(index)];
    const double t = most > 0 ? static_cast<double>(n) / most : 1.0;
    view.voxels.Append(BoxEdges(Eigen::Vector3d(v.x0, v.y0, v.z0).cast<float>(),
                                Eigen::Vector3d(v.x1, v.y1, v.z1).cast<float>(),
                                cv::Scalar(255, 255.0 * (1.0 - t), 0)));
  }
  return view;
}

// The sample's cloud as the classifier sees it: scaled to B's height.
PointCloud SeenByTheClassifier(const DatasetReader& reader, size_t sample,
                               const TessellationOptions& box) {
  return ScaleToHeight(reader.Cloud(sample), box.box_height);
}

}  // namespace

VoxelView FeatureUsageView(const ProjectDatabase& db, const std::string& experiment,
                           const std::string& attribute, size_t count) {
  const report::Experiment e = report::LoadExperiment(db, experiment);
  const std::string key = report::MainCell(e, attribute);
  const json* cell = e.Cell(attribute, key);
  if (cell == nullptr) throw InputError(e.row.name, "has no results for '" + attribute + "'");
  std::map<int64_t, int64_t> stumps;
  if (const json* rounds = report::Member(cell, "rounds"); rounds != nullptr)
    for (const json& round : *rounds) AddVoxels(round, stumps);
  const TessellationOptions box = BoxOf(e.row);
  VoxelView view = Draw(stumps, box, count);
  view.caption = attribute + " · " + key + " · " +
                 (view.used.empty() ? std::string("the experiment keeps no voxels of its models "
                                                  "(evaluated before 2026-12-23: evaluate again)")
                                    : "the " + std::to_string(view.used.size()) +
                                          " voxels used most over all rounds");
  const report::Dataset dataset = report::OpenDataset(e);
  if (!dataset.reader) {
    view.caption += " (" + dataset.note + ")";
    return view;
  }
  const DatasetContents& contents = dataset.reader->contents();
  const auto& names = contents.header.attributes;
  const auto column =
      static_cast<size_t>(std::find(names.begin(), names.end(), attribute) - names.begin());
  if (column >= contents.sample_labels.size()) return view;
  for (size_t s = 0; s < contents.samples.size(); ++s) {
    if (contents.sample_labels[column][s] != 1) continue;
    view.person = SeenByTheClassifier(*dataset.reader, s, box);
    view.caption += ", over " + contents.samples[s].person + " (sample " + std::to_string(s) + ")";
    break;
  }
  return view;
}

FailureView LoadFailure(const ProjectDatabase& db, const std::string& experiment,
                        const FailureCase& failure) {
  const report::Experiment e = report::LoadExperiment(db, experiment);
  FailureView out;
  std::map<int64_t, int64_t> stumps;
  if (const json* rounds = report::Member(e.Cell(failure.attribute, failure.cell), "rounds")) {
    for (const json& round : *rounds)
      if (round.value("round", -1) == failure.run) AddVoxels(round, stumps);
  }
  const TessellationOptions box = BoxOf(e.row);
  out.cloud = Draw(stumps, box, stumps.size());
  out.cloud.caption =
      failure.attribute + " · " + failure.cell + " · round " + std::to_string(failure.run) + ": " +
      (out.cloud.used.empty() ? std::string("no voxels kept for this round's model (HOG, or "
                                            "evaluated before 2026-12-23)")
                              : "the " + std::to_string(out.cloud.used.size()) +
                                    " voxels of the model that scored it");
  const report::Dataset dataset = report::OpenDataset(e);
  if (!dataset.reader) {
    out.cloud.caption += " (" + dataset.note + ")";
    return out;
  }
  const auto sample = static_cast<size_t>(failure.sample);
  if (sample >= dataset.reader->size())
    throw InputError(e.row.dataset_file, "has no sample " + std::to_string(sample));
  out.cloud.person = SeenByTheClassifier(*dataset.reader, sample, box);
  if (e.results.value("hog_available", false))
    out.tile = report::FailureTile(dataset.reader->WithCrops(sample), failure);
  return out;
}

}  // namespace tessera
