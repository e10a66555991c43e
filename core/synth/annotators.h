#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/synth/person.h"

namespace tessera::synth {

// Simulated human annotators: nearly always right on clear cases, split on ambiguous ones (the
// first seed paper, Sec. IV: 3/4 trousers, medium-length hair; cardigans, Sec. V).
struct AnnotatorOptions {
  std::vector<std::string> names{"annotator_1", "annotator_2", "annotator_3"};
  double clear_error = 0.01;       // wrong vote on a clear case
  double clear_unsure = 0.005;     // "unsure" on a clear case
  double ambiguous_error = 0.35;   // vote against the truth on an ambiguous case
  double ambiguous_unsure = 0.15;  // "unsure" on an ambiguous case
};

struct SimulatedVote {
  std::string annotator;
  std::string person;     // code
  std::string attribute;  // docs/design.md name
  std::string value;      // "yes", "no" or "unsure"
};

// One vote per annotator, person and attribute of the persons' `attributes`, in that order.
std::vector<SimulatedVote> SimulateVotes(const std::vector<PersonSpec>& persons,
                                         const AnnotatorOptions& options, uint64_t seed);

}  // namespace tessera::synth
