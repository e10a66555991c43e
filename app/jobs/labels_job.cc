#include "app/jobs/labels_job.h"

#include <algorithm>
#include <unordered_set>

#include "core/util/error.h"

namespace tessera {
namespace {

int VoteCode(VoteValue value) {
  switch (value) {
    case VoteValue::kYes:
      return kVoteYes;
    case VoteValue::kNo:
      return kVoteNo;
    case VoteValue::kUnsure:
      return kVoteUnsure;
  }
  return kVoteUnsure;
}

// The decisions on the chosen attributes.
std::vector<LabelDecision> Decisions(const std::vector<Decision>& rows,
                                     const std::unordered_set<std::string>& attributes) {
  std::vector<LabelDecision> decisions;
  for (const Decision& d : rows) {
    if (attributes.count(d.attribute) == 0) continue;
    decisions.push_back({d.person_code, d.attribute, d.value, d.source});
  }
  return decisions;
}

LabelInputs ReadLabelInputs(const ProjectDatabase& db, const std::vector<std::string>& attributes,
                            int min_votes) {
  if (min_votes < 1) {
    throw InputError(std::string("--min-votes"),
                     "a label needs at least 1 vote, not " + std::to_string(min_votes));
  }
  LabelInputs inputs;
  inputs.min_votes = min_votes;
  std::vector<std::string> known;
  for (const AttributeRow& a : db.Attributes()) known.push_back(a.name);
  if (attributes.empty()) {
    inputs.attributes = known;
  } else {
    for (const std::string& name : attributes) {
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        throw InputError(std::string("--attribute"),
                         "there is no attribute '" + name + "' in the project");
      }
      if (std::find(inputs.attributes.begin(), inputs.attributes.end(), name) ==
          inputs.attributes.end()) {
        inputs.attributes.push_back(name);
      }
    }
  }
  const std::unordered_set<std::string> chosen(inputs.attributes.begin(), inputs.attributes.end());
  for (const PersonRow& p : db.Persons()) inputs.persons.push_back(p.code);
  for (const VoteRow& v : db.Votes()) {
    if (chosen.count(v.attribute) == 0) continue;
    inputs.votes.push_back({v.person_code, v.attribute, v.annotator, VoteCode(v.value)});
  }
  inputs.adjudications = Decisions(db.Adjudications(), chosen);
  inputs.reference_labels = Decisions(db.ReferenceLabels(), chosen);
  inputs.ground_truth = Decisions(db.GroundTruthAttributes(), chosen);
  return inputs;
}

}  // namespace

LabelInputs LoadLabelInputs(const ProjectDatabase& db, const std::vector<std::string>& attributes,
                            int min_votes) {
  // Attributes, persons, votes and decisions from one snapshot: a vote committed between two of
  // the reads would otherwise name a person the list does not hold (docs/RELIABILITY.md).
  LabelInputs inputs;
  db.ReadSnapshot([&] { inputs = ReadLabelInputs(db, attributes, min_votes); });
  return inputs;
}

std::vector<AttributeLabels> ComputeProjectLabels(const ProjectDatabase& db,
                                                  const std::vector<std::string>& attributes,
                                                  int min_votes) {
  return ComputeLabels(LoadLabelInputs(db, attributes, min_votes));
}

}  // namespace tessera
