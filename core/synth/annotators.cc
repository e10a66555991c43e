#include "core/synth/annotators.h"

#include <string_view>

#include "core/util/random.h"

namespace tessera::synth {
namespace {

std::string Vote(int truth, bool ambiguous, const AnnotatorOptions& o, Rng& rng) {
  const double unsure = ambiguous ? o.ambiguous_unsure : o.clear_unsure;
  const double error = ambiguous ? o.ambiguous_error : o.clear_error;
  const double u = rng.Uniform();
  if (u < unsure) return "unsure";
  const bool yes = (truth == 1) != (u < unsure + error);
  return yes ? "yes" : "no";
}

}  // namespace

std::vector<SimulatedVote> SimulateVotes(const std::vector<PersonSpec>& persons,
                                         const AnnotatorOptions& options, uint64_t seed) {
  std::vector<SimulatedVote> votes;
  for (const std::string& annotator : options.names) {
    for (const PersonSpec& person : persons) {
      for (const auto& [attribute, truth] : person.attributes) {
        Rng rng(SeedFor(seed, {Fnv1a(annotator), Fnv1a(person.code), Fnv1a(attribute)}));
        const bool ambiguous = person.ambiguous.count(attribute) > 0;
        votes.push_back({annotator, person.code, attribute, Vote(truth, ambiguous, options, rng)});
      }
    }
  }
  return votes;
}

}  // namespace tessera::synth
