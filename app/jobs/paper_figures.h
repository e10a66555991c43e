#pragma once

#include <optional>
#include <string>

namespace tessera::report {

enum class PaperFigure { kFig3, kFig4 };

// The accuracy the first paper prints for an attribute in a cell of its Fig. 3 or Fig. 4 (a
// share, 0.913 for 91.3%), or nothing where it prints none (other attributes, other cells). The
// two figures differ for the same sequence-1 cells: Fig. 3 ablates the features on sequence 1,
// Fig. 4 is a separate run of 10 rounds (docs/evaluation.md, The paper's figures beside ours).
std::optional<double> PaperAccuracy(PaperFigure figure, const std::string& attribute,
                                    const std::string& cell_key);

}  // namespace tessera::report
