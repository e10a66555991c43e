#pragma once

#include <string>
#include <vector>

#include "core/labels/label_table.h"
#include "io/db/project_database.h"

namespace tessera {

// The inputs of the label table from an open project (docs/design.md, Labels): every person, the
// attributes asked for (all of the project's, in their order, when `attributes` is empty), the
// current votes on them, adjudications, reference labels and synthetic ground truth. InputError
// for an attribute the project does not have or `min_votes` below 1.
LabelInputs LoadLabelInputs(const ProjectDatabase& db, const std::vector<std::string>& attributes,
                            int min_votes = 2);

// ComputeLabels(LoadLabelInputs(...)): per attribute, every person's label with its vote counts,
// the agreement figures and, where ground truth exists, the annotation error per annotator.
std::vector<AttributeLabels> ComputeProjectLabels(const ProjectDatabase& db,
                                                  const std::vector<std::string>& attributes,
                                                  int min_votes = 2);

}  // namespace tessera
