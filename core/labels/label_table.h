#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tessera {

// Labels derived from votes (docs/design.md, Labels), with the agreement figures and the
// disagreement queue. In memory only: the project database supplies the inputs
// (app/jobs/labels_job).

inline constexpr int kVoteNo = 0;
inline constexpr int kVoteYes = 1;
inline constexpr int kVoteUnsure = 2;

struct LabelVote {
  std::string person;
  std::string attribute;
  std::string annotator;
  int value = kVoteUnsure;  // kVoteYes, kVoteNo or kVoteUnsure
};

// A decided value: an adjudication or a reference label (they override the votes), or a
// synthetic person's ground truth (only compared with, never counted).
struct LabelDecision {
  std::string person;
  std::string attribute;
  int value = 0;       // 1 yes, 0 no
  std::string source;  // who decided: adjudicator name, or the reference labels' source
};

struct LabelInputs {
  std::vector<std::string> persons;     // every person code, in the order output should follow
  std::vector<std::string> attributes;  // attributes to label, in output order
  std::vector<LabelVote> votes;
  std::vector<LabelDecision> adjudications;
  std::vector<LabelDecision> reference_labels;
  std::vector<LabelDecision> ground_truth;
  int min_votes = 2;  // yes/no votes a majority needs
  // The control attribute (docs/design.md, Attributes): its label is a seeded per-person coin flip,
  // whatever the votes, so an evaluation that learns it shows a leak. Empty: none.
  std::string control_attribute = "random_label";
  uint64_t control_seed = 0;
};

// The control attribute's label of a person: 1 or 0, from the person code and the seed alone.
int ControlCoin(const std::string& person, uint64_t seed);

struct VoteCounts {
  int yes = 0, no = 0, unsure = 0;
  int Total() const { return yes + no + unsure; }
};

// How a person's label was reached.
enum class LabelBasis { kVotes, kAdjudication, kReference, kControl };
const char* ToString(LabelBasis basis);  // "votes", "adjudication", "reference", "control"

struct PersonLabel {
  std::string person;
  int label = -1;       // final code: 1, 0, -1 too few votes, -2 tie
  int vote_label = -1;  // the majority of the votes alone (same codes)
  LabelBasis basis = LabelBasis::kVotes;
  std::string decided_by;  // adjudicator or reference source when basis is not kVotes
  VoteCounts counts;
  bool tie = false;          // yes == no with at least min_votes of them
  bool conflict = false;     // the yes/no votes disagree (both > 0), whatever decided the label
  double entropy = 0.0;      // of the yes/no/unsure counts, bits; 0 without votes
  std::optional<int> truth;  // synthetic ground truth, when known
};

struct PairKappa {
  std::string annotator_a, annotator_b;  // a < b
  std::optional<double> kappa;
  int persons = 0;  // rated yes or no by both
};

// One annotator's votes against the ground truth (persons with a known truth only).
struct AnnotationError {
  std::string annotator;
  int rated = 0;   // yes/no votes on persons with a truth
  int wrong = 0;   // of them, against the truth
  int unsure = 0;  // unsure votes on persons with a truth
  double Rate() const { return rated > 0 ? static_cast<double>(wrong) / rated : 0.0; }
};

// Agreement of the annotators of one attribute. Reference labels and ground truth never count.
struct AttributeAgreement {
  std::vector<std::string> annotators;  // who voted yes or no on this attribute, sorted
  // Fleiss' kappa over the persons that every annotator of the attribute rated yes or no.
  std::optional<double> fleiss_kappa;
  int fleiss_persons = 0;
  // Krippendorff's alpha (nominal) over all yes/no votes; units with one vote drop out.
  std::optional<double> krippendorff_alpha;
  int alpha_votes = 0;                 // pairable yes/no votes
  std::vector<PairKappa> cohen_kappa;  // every annotator pair, sorted by name
};

struct AttributeLabels {
  std::string attribute;
  std::vector<PersonLabel> persons;  // LabelInputs::persons order
  AttributeAgreement agreement;
  std::vector<AnnotationError> errors;  // empty when no person has a ground truth
  int Count(int label) const;           // persons whose final label is `label`
};

// Labels every person for every attribute. Throws std::invalid_argument for a vote or decision of
// a person or attribute not in the inputs, or a value out of range.
std::vector<AttributeLabels> ComputeLabels(const LabelInputs& inputs);

// One entry of the disagreement queue: a person and attribute whose yes/no votes disagree or tie,
// or that has too few votes while some annotator voted, and that no adjudication or reference label
// has decided.
struct Conflict {
  std::string person;
  std::string attribute;
  VoteCounts counts;
  int label = -1;
  double entropy = 0.0;
};

// The queue ordered by vote entropy (highest first), then attribute, then person, both in the order
// of `labels` (LabelInputs order).
std::vector<Conflict> ConflictQueue(const std::vector<AttributeLabels>& labels);

}  // namespace tessera
