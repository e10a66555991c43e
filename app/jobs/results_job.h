#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/jobs/report_job.h"
#include "core/render/cloud_scene.h"
#include "io/db/project_database.h"

namespace tessera {

// The researcher's Results in the Studio (docs/studio.md, Results): what `tessera report`
// computes for an experiment, read without writing anything, and the 3D views of which voxels
// its models use.

// The tables and checks come from ExperimentReport (report_job.h).

// A person as the classifier sees them with the voxels of a model (or of all of a cell's models).
struct VoxelView {
  std::string caption;
  PointCloud person;  // crop frame, scaled to the parent volume's height as the classifier does
  LineSet voxels;     // the voxels' edges, from yellow (few stumps) to red (the most)
  std::vector<std::pair<int64_t, int64_t>> used;  // (voxel index, stumps), most stumps first
};

// Fig. 5 in 3D: the `count` voxels the models of `attribute`'s main cell (ours with Y'CbCr on the
// widest subset, as the report) split on most, summed over the rounds, drawn over the dataset's
// first sample of a person labelled yes. Without the dataset file there is no person.
VoxelView FeatureUsageView(const ProjectDatabase& db, const std::string& experiment,
                           const std::string& attribute, size_t count = 20);

// One of Fig. 6's failures: the RGB and depth crops with the caption (empty without image crops)
// and the sample's cloud with the voxels of the round's model that scored it.
struct FailureView {
  cv::Mat tile;  // CV_8UC3, R, G, B
  VoxelView cloud;
};
FailureView LoadFailure(const ProjectDatabase& db, const std::string& experiment,
                        const FailureCase& failure);

}  // namespace tessera
