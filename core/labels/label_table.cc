#include "core/labels/label_table.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "core/labels/agreement.h"
#include "core/labels/label_rule.h"

namespace tessera {
namespace {

// Entropy in bits of the yes/no/unsure counts.
double VoteEntropy(const VoteCounts& c) {
  const int total = c.Total();
  if (total <= 0) return 0.0;
  double h = 0.0;
  for (const int n : {c.yes, c.no, c.unsure}) {
    if (n <= 0) continue;
    const double p = static_cast<double>(n) / total;
    h -= p * std::log2(p);
  }
  return h;
}

// Index of each name in `names`; std::invalid_argument for a repeated one.
std::unordered_map<std::string, size_t> IndexOf(const std::vector<std::string>& names,
                                                const char* what) {
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!index.emplace(names[i], i).second) {
      throw std::invalid_argument(std::string("ComputeLabels: ") + what + " '" + names[i] +
                                  "' listed twice");
    }
  }
  return index;
}

struct Indexes {
  std::unordered_map<std::string, size_t> person, attribute;

  std::pair<size_t, size_t> Find(const std::string& person_code, const std::string& attribute_name,
                                 const char* what) const {
    const auto p = person.find(person_code);
    if (p == person.end()) {
      throw std::invalid_argument(std::string("ComputeLabels: ") + what + " of unknown person '" +
                                  person_code + "'");
    }
    const auto a = attribute.find(attribute_name);
    if (a == attribute.end()) {
      throw std::invalid_argument(std::string("ComputeLabels: ") + what +
                                  " of unknown attribute '" + attribute_name + "'");
    }
    return {p->second, a->second};
  }
};

void CheckBinary(int value, const char* what) {
  if (value != 0 && value != 1) {
    throw std::invalid_argument(std::string("ComputeLabels: ") + what + " value " +
                                std::to_string(value) + " is neither 0 nor 1");
  }
}

// The agreement figures of one attribute. `ratings[p]` maps annotator index to a yes/no vote
// (1 or 0) of person p; unsure votes are not in it.
AttributeAgreement Agreement(const std::vector<std::string>& annotators,
                             const std::vector<std::map<size_t, int>>& ratings) {
  AttributeAgreement agreement;
  agreement.annotators = annotators;
  const size_t n = annotators.size();

  // Fleiss: the persons every annotator rated yes or no.
  std::vector<std::vector<int>> fleiss;
  for (const auto& person : ratings) {
    if (n == 0 || person.size() != n) continue;
    std::vector<int> counts(2, 0);
    for (const auto& [annotator, value] : person) ++counts[static_cast<size_t>(value)];
    fleiss.push_back(std::move(counts));
  }
  agreement.fleiss_persons = static_cast<int>(fleiss.size());
  if (n >= 2) agreement.fleiss_kappa = FleissKappa(fleiss);

  // Krippendorff: every yes/no vote; persons with a single vote are not pairable.
  std::vector<std::vector<int>> units;
  for (const auto& person : ratings) {
    if (person.size() < 2) continue;
    std::vector<int> unit(n, kMissing);
    for (const auto& [annotator, value] : person) unit[annotator] = value;
    agreement.alpha_votes += static_cast<int>(person.size());
    units.push_back(std::move(unit));
  }
  agreement.krippendorff_alpha = KrippendorffAlphaNominal(units);

  // Cohen: each pair over the persons both rated yes or no.
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      std::vector<int> a, b;
      for (const auto& person : ratings) {
        const auto x = person.find(i);
        const auto y = person.find(j);
        if (x == person.end() || y == person.end()) continue;
        a.push_back(x->second);
        b.push_back(y->second);
      }
      PairKappa pair;
      pair.annotator_a = annotators[i];
      pair.annotator_b = annotators[j];
      pair.persons = static_cast<int>(a.size());
      if (!a.empty()) pair.kappa = CohenKappa(a, b);
      agreement.cohen_kappa.push_back(std::move(pair));
    }
  }
  return agreement;
}

}  // namespace

int ControlCoin(const std::string& person, uint64_t seed) {
  // FNV-1a of the code, then SplitMix64's finaliser: stable across platforms and runs.
  uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : person) h = (h ^ static_cast<uint8_t>(c)) * 0x100000001b3ull;
  uint64_t z = h ^ (seed + 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<int>((z ^ (z >> 31)) & 1u);
}

const char* ToString(LabelBasis basis) {
  switch (basis) {
    case LabelBasis::kVotes:
      return "votes";
    case LabelBasis::kAdjudication:
      return "adjudication";
    case LabelBasis::kReference:
      return "reference";
    case LabelBasis::kControl:
      return "control";
  }
  return "votes";
}

int AttributeLabels::Count(int label) const {
  return static_cast<int>(std::count_if(
      persons.begin(), persons.end(), [label](const PersonLabel& p) { return p.label == label; }));
}

std::vector<AttributeLabels> ComputeLabels(const LabelInputs& inputs) {
  if (inputs.min_votes < 1) {
    throw std::invalid_argument("ComputeLabels: min_votes must be at least 1");
  }
  const Indexes index{IndexOf(inputs.persons, "person"), IndexOf(inputs.attributes, "attribute")};
  const size_t persons = inputs.persons.size();
  const size_t attributes = inputs.attributes.size();

  // Per attribute: per person the votes by annotator name (sorted, so output is deterministic).
  std::vector<std::vector<std::map<std::string, int>>> votes(
      attributes, std::vector<std::map<std::string, int>>(persons));
  for (const LabelVote& v : inputs.votes) {
    const auto [p, a] = index.Find(v.person, v.attribute, "vote");
    if (v.value != kVoteYes && v.value != kVoteNo && v.value != kVoteUnsure) {
      throw std::invalid_argument("ComputeLabels: vote value " + std::to_string(v.value) +
                                  " is not yes, no or unsure");
    }
    if (!votes[a][p].emplace(v.annotator, v.value).second) {
      throw std::invalid_argument("ComputeLabels: two votes of '" + v.annotator + "' on " +
                                  v.person + " / " + v.attribute);
    }
  }

  using DecisionTable = std::vector<std::vector<const LabelDecision*>>;
  const auto table = [&](const std::vector<LabelDecision>& decisions, const char* what,
                         bool first_wins) {
    DecisionTable t(attributes, std::vector<const LabelDecision*>(persons, nullptr));
    for (const LabelDecision& d : decisions) {
      const auto [p, a] = index.Find(d.person, d.attribute, what);
      CheckBinary(d.value, what);
      if (t[a][p] != nullptr) {
        if (first_wins) continue;
        throw std::invalid_argument(std::string("ComputeLabels: two ") + what + "s of " + d.person +
                                    " / " + d.attribute);
      }
      t[a][p] = &d;
    }
    return t;
  };
  const DecisionTable adjudication = table(inputs.adjudications, "adjudication", false);
  // Several sources may label a person; the first listed stands.
  const DecisionTable reference = table(inputs.reference_labels, "reference label", true);
  const DecisionTable truth = table(inputs.ground_truth, "ground truth", false);

  std::vector<AttributeLabels> result(attributes);
  for (size_t a = 0; a < attributes; ++a) {
    AttributeLabels& out = result[a];
    out.attribute = inputs.attributes[a];

    std::set<std::string> annotator_set;
    std::set<std::string> truth_annotators;
    for (size_t p = 0; p < persons; ++p) {
      for (const auto& [annotator, value] : votes[a][p]) {
        if (value != kVoteUnsure) annotator_set.insert(annotator);
        if (truth[a][p] != nullptr) truth_annotators.insert(annotator);
      }
    }
    const std::vector<std::string> annotators(annotator_set.begin(), annotator_set.end());
    std::unordered_map<std::string, size_t> annotator_index;
    for (size_t i = 0; i < annotators.size(); ++i) annotator_index[annotators[i]] = i;

    std::map<std::string, AnnotationError> errors;
    for (const std::string& name : truth_annotators) errors[name].annotator = name;

    std::vector<std::map<size_t, int>> ratings(persons);
    out.persons.resize(persons);
    for (size_t p = 0; p < persons; ++p) {
      PersonLabel& label = out.persons[p];
      label.person = inputs.persons[p];
      for (const auto& [annotator, value] : votes[a][p]) {
        if (value == kVoteYes) ++label.counts.yes;
        if (value == kVoteNo) ++label.counts.no;
        if (value == kVoteUnsure) ++label.counts.unsure;
        if (value != kVoteUnsure) ratings[p][annotator_index.at(annotator)] = value;
        if (truth[a][p] != nullptr) {
          AnnotationError& e = errors[annotator];
          if (value == kVoteUnsure) {
            ++e.unsure;
          } else {
            ++e.rated;
            if (value != truth[a][p]->value) ++e.wrong;
          }
        }
      }
      label.vote_label = MajorityLabel(label.counts.yes, label.counts.no, inputs.min_votes);
      label.tie = label.vote_label == kLabelTie;
      label.conflict = label.counts.yes > 0 && label.counts.no > 0;
      label.entropy = VoteEntropy(label.counts);
      label.label = label.vote_label;
      if (inputs.attributes[a] == inputs.control_attribute) {
        label.label = ControlCoin(label.person, inputs.control_seed);
        label.basis = LabelBasis::kControl;
        label.decided_by = "coin";
      } else if (const LabelDecision* d = adjudication[a][p]) {
        label.label = d->value;
        label.basis = LabelBasis::kAdjudication;
        label.decided_by = d->source;
      } else if (const LabelDecision* r = reference[a][p]) {
        label.label = r->value;
        label.basis = LabelBasis::kReference;
        label.decided_by = r->source;
      }
      if (truth[a][p] != nullptr) label.truth = truth[a][p]->value;
    }
    out.agreement = Agreement(annotators, ratings);
    for (auto& [name, e] : errors) out.errors.push_back(e);
  }
  return result;
}

std::vector<Conflict> ConflictQueue(const std::vector<AttributeLabels>& labels) {
  std::vector<Conflict> queue;
  for (const AttributeLabels& attribute : labels) {
    for (const PersonLabel& p : attribute.persons) {
      if (p.basis != LabelBasis::kVotes) continue;
      const bool too_few = p.label == kLabelTooFewVotes && p.counts.Total() > 0;
      if (!p.conflict && !p.tie && !too_few) continue;
      queue.push_back({p.person, attribute.attribute, p.counts, p.label, p.entropy});
    }
  }
  // Stable: equal entropies keep the attribute order, then the person order, of the labels.
  std::stable_sort(queue.begin(), queue.end(),
                   [](const Conflict& x, const Conflict& y) { return x.entropy > y.entropy; });
  return queue;
}

}  // namespace tessera
