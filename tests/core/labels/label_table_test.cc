#include "core/labels/label_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/labels/label_rule.h"

namespace tessera {
namespace {

constexpr int Y = kVoteYes, N = kVoteNo, U = kVoteUnsure;

// One attribute "a" over persons p1..p5, plus whatever a test adds.
LabelInputs Inputs(const std::vector<LabelVote>& votes) {
  LabelInputs inputs;
  inputs.persons = {"p1", "p2", "p3", "p4", "p5"};
  inputs.attributes = {"a"};
  inputs.votes = votes;
  return inputs;
}

const PersonLabel& Person(const AttributeLabels& labels, const std::string& code) {
  for (const auto& p : labels.persons) {
    if (p.person == code) return p;
  }
  throw std::logic_error("no person " + code);
}

TEST(LabelTable, UnsureIsCountedButNeverDecides) {
  const auto labels = ComputeLabels(Inputs({{"p1", "a", "x", Y},
                                            {"p1", "a", "y", U},
                                            {"p1", "a", "z", U},
                                            {"p2", "a", "x", Y},
                                            {"p2", "a", "y", Y},
                                            {"p2", "a", "z", N},
                                            {"p2", "a", "w", U},
                                            {"p3", "a", "x", U},
                                            {"p3", "a", "y", U}}));
  ASSERT_EQ(labels.size(), 1u);
  const auto& p1 = Person(labels[0], "p1");
  EXPECT_EQ(p1.label, kLabelTooFewVotes);  // one yes/no vote; the two unsure do not help
  EXPECT_EQ(p1.counts.yes, 1);
  EXPECT_EQ(p1.counts.unsure, 2);
  EXPECT_FALSE(p1.conflict);
  const auto& p2 = Person(labels[0], "p2");
  EXPECT_EQ(p2.label, kLabelYes);
  EXPECT_EQ(p2.counts.Total(), 4);
  EXPECT_TRUE(p2.conflict);
  EXPECT_EQ(p2.basis, LabelBasis::kVotes);
  EXPECT_EQ(Person(labels[0], "p3").label, kLabelTooFewVotes);
  // An annotator with only unsure votes is not a rater of the attribute.
  const std::vector<std::string> raters = {"x", "y", "z"};
  EXPECT_EQ(labels[0].agreement.annotators, raters);
}

TEST(LabelTable, MinVotesIsConfigurable) {
  LabelInputs inputs = Inputs({{"p1", "a", "x", Y}, {"p2", "a", "x", N}, {"p2", "a", "y", N}});
  EXPECT_EQ(Person(ComputeLabels(inputs)[0], "p1").label, kLabelTooFewVotes);
  EXPECT_EQ(Person(ComputeLabels(inputs)[0], "p2").label, kLabelNo);
  inputs.min_votes = 1;
  EXPECT_EQ(Person(ComputeLabels(inputs)[0], "p1").label, kLabelYes);
  inputs.min_votes = 3;
  EXPECT_EQ(Person(ComputeLabels(inputs)[0], "p2").label, kLabelTooFewVotes);
  inputs.min_votes = 0;
  EXPECT_THROW(ComputeLabels(inputs), std::invalid_argument);
}

TEST(LabelTable, TieAndTooFewVotesAreCodedApart) {
  const auto labels =
      ComputeLabels(Inputs({{"p1", "a", "x", Y}, {"p1", "a", "y", N}, {"p2", "a", "x", N}}));
  const auto& tie = Person(labels[0], "p1");
  EXPECT_EQ(tie.label, kLabelTie);
  EXPECT_TRUE(tie.tie);
  EXPECT_TRUE(tie.conflict);
  EXPECT_DOUBLE_EQ(tie.entropy, 1.0);
  const auto& few = Person(labels[0], "p2");
  EXPECT_EQ(few.label, kLabelTooFewVotes);
  EXPECT_FALSE(few.tie);
  EXPECT_DOUBLE_EQ(few.entropy, 0.0);
  const auto& none = Person(labels[0], "p3");
  EXPECT_EQ(none.label, kLabelTooFewVotes);
  EXPECT_EQ(none.counts.Total(), 0);
  EXPECT_EQ(labels[0].Count(kLabelTie), 1);
  EXPECT_EQ(labels[0].Count(kLabelTooFewVotes), 4);
}

TEST(LabelTable, AdjudicationOverridesVotesAndReferenceLabels) {
  LabelInputs inputs = Inputs({{"p1", "a", "x", Y},
                               {"p1", "a", "y", N},  // tie
                               {"p2", "a", "x", Y},
                               {"p2", "a", "y", Y},  // yes
                               {"p3", "a", "x", N},
                               {"p3", "a", "y", N}});  // no, but referenced
  inputs.adjudications = {
      {"p1", "a", 1, "judge"}, {"p2", "a", 0, "judge"}, {"p3", "a", 0, "judge"}};
  inputs.reference_labels = {{"p3", "a", 1, "srl"}, {"p4", "a", 1, "srl"}};
  const auto labels = ComputeLabels(inputs);
  const auto& p1 = Person(labels[0], "p1");
  EXPECT_EQ(p1.label, kLabelYes);
  EXPECT_EQ(p1.vote_label, kLabelTie);
  EXPECT_EQ(p1.basis, LabelBasis::kAdjudication);
  EXPECT_EQ(p1.decided_by, "judge");
  EXPECT_TRUE(p1.tie);  // the votes still tie; the adjudication decided
  EXPECT_EQ(Person(labels[0], "p2").label, kLabelNo);
  EXPECT_EQ(Person(labels[0], "p3").label, kLabelNo);  // adjudication beats the reference label
  EXPECT_EQ(Person(labels[0], "p3").basis, LabelBasis::kAdjudication);
  const auto& p4 = Person(labels[0], "p4");  // no votes: the reference label stands
  EXPECT_EQ(p4.label, kLabelYes);
  EXPECT_EQ(p4.basis, LabelBasis::kReference);
  EXPECT_EQ(p4.decided_by, "srl");
  EXPECT_EQ(p4.vote_label, kLabelTooFewVotes);
  EXPECT_TRUE(ConflictQueue(labels).empty());  // decided ones leave the queue
  EXPECT_STREQ(ToString(LabelBasis::kReference), "reference");
  EXPECT_STREQ(ToString(LabelBasis::kAdjudication), "adjudication");
  EXPECT_STREQ(ToString(LabelBasis::kVotes), "votes");
}

TEST(LabelTable, ReferenceLabelStandsAgainstTheVotes) {
  LabelInputs inputs = Inputs({{"p1", "a", "x", Y}, {"p1", "a", "y", Y}});
  inputs.reference_labels = {{"p1", "a", 0, "srl"}, {"p1", "a", 1, "other"}};  // first listed
  const auto labels = ComputeLabels(inputs);
  const auto& p1 = Person(labels[0], "p1");
  EXPECT_EQ(p1.label, kLabelNo);
  EXPECT_EQ(p1.vote_label, kLabelYes);
  EXPECT_EQ(p1.decided_by, "srl");
}

TEST(LabelTable, GroundTruthIsKeptBesideAndNeverCounted) {
  LabelInputs inputs = Inputs({{"p1", "a", "x", Y}});
  inputs.ground_truth = {{"p1", "a", 1, ""}, {"p2", "a", 0, ""}};
  const auto labels = ComputeLabels(inputs);
  const auto& p1 = Person(labels[0], "p1");
  EXPECT_EQ(p1.label, kLabelTooFewVotes);  // truth is not a vote
  EXPECT_EQ(p1.counts.Total(), 1);
  EXPECT_EQ(p1.truth, 1);
  EXPECT_EQ(p1.basis, LabelBasis::kVotes);
  EXPECT_EQ(Person(labels[0], "p2").truth, 0);
  EXPECT_EQ(Person(labels[0], "p2").label, kLabelTooFewVotes);
  EXPECT_FALSE(Person(labels[0], "p3").truth);
  EXPECT_TRUE(labels[0].agreement.annotators.size() == 1u);
}

TEST(LabelTable, TheControlAttributeIsASeededCoinWhateverTheVotes) {
  LabelInputs inputs = Inputs({{"p1", "a", "x", Y}, {"p1", "a", "y", Y}});
  inputs.control_attribute = "a";
  for (int i = 0; i < 200; ++i) inputs.persons.push_back("q" + std::to_string(i));
  const auto labels = ComputeLabels(inputs);
  int yes = 0;
  for (const PersonLabel& p : labels[0].persons) {
    EXPECT_EQ(p.basis, LabelBasis::kControl);
    EXPECT_EQ(p.label, ControlCoin(p.person, 0));
    yes += p.label;
  }
  EXPECT_EQ(Person(labels[0], "p1").counts.yes, 2);  // votes are still counted, never decide
  EXPECT_NEAR(yes, 101.5, 3 * 7.1);                  // a fair coin: 203 persons, sd 7.1
  inputs.control_seed = 1;
  int changed = 0;
  const auto reseeded = ComputeLabels(inputs);  // kept: a range over a temporary's member dangles
  for (const PersonLabel& p : reseeded[0].persons) changed += p.label != ControlCoin(p.person, 0);
  EXPECT_GT(changed, 60);  // another seed, another coin
  EXPECT_TRUE(ConflictQueue(labels).empty());
}

// Three annotators on five persons (y yes, n no, u unsure, . none):
//        x  y  z    truth   reference
//   p1   y  y  y    1
//   p2   n  n  y    0
//   p3   y  n  .    1
//   p4   n  n  n            1 (still counts in agreement)
//   p5   y  .  u    0
LabelInputs ThreeAnnotators() {
  LabelInputs inputs = Inputs({{"p1", "a", "x", Y},
                               {"p1", "a", "y", Y},
                               {"p1", "a", "z", Y},
                               {"p2", "a", "x", N},
                               {"p2", "a", "y", N},
                               {"p2", "a", "z", Y},
                               {"p3", "a", "x", Y},
                               {"p3", "a", "y", N},
                               {"p4", "a", "x", N},
                               {"p4", "a", "y", N},
                               {"p4", "a", "z", N},
                               {"p5", "a", "x", Y},
                               {"p5", "a", "z", U}});
  inputs.ground_truth = {
      {"p1", "a", 1, ""}, {"p2", "a", 0, ""}, {"p3", "a", 1, ""}, {"p5", "a", 0, ""}};
  inputs.reference_labels = {{"p4", "a", 1, "srl"}};
  return inputs;
}

TEST(LabelTable, FleissOverThePersonsEveryAnnotatorRated) {
  const auto labels = ComputeLabels(ThreeAnnotators());
  const auto& g = labels[0].agreement;
  // p1, p2, p4: rows [no, yes] = [0,3] [2,1] [3,0]. P = (1 + 1/3 + 1) / 3 = 7/9;
  // p(no) = 5/9, p(yes) = 4/9, Pe = 41/81; kappa = (7/9 - 41/81) / (40/81) = 22/40.
  EXPECT_EQ(g.fleiss_persons, 3);
  ASSERT_TRUE(g.fleiss_kappa);
  EXPECT_NEAR(*g.fleiss_kappa, 0.55, 1e-12);
  const std::vector<std::string> annotators = {"x", "y", "z"};
  EXPECT_EQ(g.annotators, annotators);
  EXPECT_EQ(Person(labels[0], "p4").label, kLabelYes);  // the reference label stands
}

TEST(LabelTable, KrippendorffOverAllYesNoVotes) {
  const auto labels = ComputeLabels(ThreeAnnotators());
  const auto& g = labels[0].agreement;
  // Pairable: p1 (3), p2 (3), p3 (2), p4 (3); p5 has one yes/no vote. Coincidences o_yy = 3,
  // o_nn = 4, o_yn = o_ny = 2; n = 11, n_y = 5, n_n = 6. alpha = 1 - (4/11) / (60/110) = 1/3.
  EXPECT_EQ(g.alpha_votes, 11);
  ASSERT_TRUE(g.krippendorff_alpha);
  EXPECT_NEAR(*g.krippendorff_alpha, 1.0 / 3.0, 1e-12);
}

TEST(LabelTable, CohenPerAnnotatorPair) {
  const auto labels = ComputeLabels(ThreeAnnotators());
  const auto& g = labels[0].agreement;
  ASSERT_EQ(g.cohen_kappa.size(), 3u);
  // x-y: p1..p4, Po = 3/4; x yes 1/2, y yes 1/4: Pe = 1/8 + 3/8 = 1/2; kappa = 1/2.
  EXPECT_EQ(g.cohen_kappa[0].annotator_a, "x");
  EXPECT_EQ(g.cohen_kappa[0].annotator_b, "y");
  EXPECT_EQ(g.cohen_kappa[0].persons, 4);
  EXPECT_NEAR(*g.cohen_kappa[0].kappa, 0.5, 1e-12);
  // x-z: p1, p2, p4 (z's unsure on p5 does not pair), Po = 2/3, Pe = 4/9: kappa = 2/5.
  EXPECT_EQ(g.cohen_kappa[1].annotator_a, "x");
  EXPECT_EQ(g.cohen_kappa[1].annotator_b, "z");
  EXPECT_EQ(g.cohen_kappa[1].persons, 3);
  EXPECT_NEAR(*g.cohen_kappa[1].kappa, 0.4, 1e-12);
  EXPECT_EQ(g.cohen_kappa[2].annotator_a, "y");
  EXPECT_EQ(g.cohen_kappa[2].annotator_b, "z");
  EXPECT_NEAR(*g.cohen_kappa[2].kappa, 0.4, 1e-12);
}

TEST(LabelTable, AgreementIsUndefinedWithOneAnnotator) {
  const auto labels = ComputeLabels(Inputs({{"p1", "a", "x", Y}, {"p2", "a", "x", N}}));
  const auto& g = labels[0].agreement;
  EXPECT_FALSE(g.fleiss_kappa);
  EXPECT_FALSE(g.krippendorff_alpha);
  EXPECT_EQ(g.alpha_votes, 0);
  EXPECT_TRUE(g.cohen_kappa.empty());
}

TEST(LabelTable, AnnotationErrorAgainstTheTruth) {
  const auto labels = ComputeLabels(ThreeAnnotators());
  const auto& e = labels[0].errors;
  ASSERT_EQ(e.size(), 3u);
  // x: p1 p2 p3 right, p5 wrong. y: p3 wrong. z: p2 wrong, p5 unsure. p4 has no truth.
  EXPECT_EQ(e[0].annotator, "x");
  EXPECT_EQ(e[0].rated, 4);
  EXPECT_EQ(e[0].wrong, 1);
  EXPECT_DOUBLE_EQ(e[0].Rate(), 0.25);
  EXPECT_EQ(e[1].annotator, "y");
  EXPECT_EQ(e[1].rated, 3);
  EXPECT_EQ(e[1].wrong, 1);
  EXPECT_EQ(e[2].annotator, "z");
  EXPECT_EQ(e[2].rated, 2);
  EXPECT_EQ(e[2].wrong, 1);
  EXPECT_EQ(e[2].unsure, 1);
  // Without any truth there are no error figures.
  EXPECT_TRUE(ComputeLabels(Inputs({{"p1", "a", "x", Y}}))[0].errors.empty());
}

TEST(LabelTable, ConflictQueueIsOrderedByEntropy) {
  LabelInputs inputs = ThreeAnnotators();
  inputs.attributes.push_back("b");
  for (const auto& v : std::vector<LabelVote>{{"p1", "b", "x", Y},
                                              {"p1", "b", "y", N},
                                              {"p1", "b", "z", U},  // entropy log2(3)
                                              {"p2", "b", "x", Y},
                                              {"p2", "b", "y", N}}) {  // tie, adjudicated
    inputs.votes.push_back(v);
  }
  inputs.adjudications = {{"p2", "b", 1, "judge"}};
  const auto queue = ConflictQueue(ComputeLabels(inputs));
  // a: p2 (1 yes 2 no, 0.918 bits), p3 (tie, 1 bit), p5 (too few with votes, 1 bit); p1 agrees,
  // p4 has a reference label. b: p1 (1.585 bits); p2 is adjudicated.
  ASSERT_EQ(queue.size(), 4u);
  EXPECT_EQ(queue[0].person, "p1");
  EXPECT_EQ(queue[0].attribute, "b");
  EXPECT_NEAR(queue[0].entropy, std::log2(3.0), 1e-12);
  EXPECT_EQ(queue[1].person, "p3");
  EXPECT_EQ(queue[1].label, kLabelTie);
  EXPECT_EQ(queue[2].person, "p5");
  EXPECT_EQ(queue[2].label, kLabelTooFewVotes);
  EXPECT_EQ(queue[2].counts.unsure, 1);
  EXPECT_EQ(queue[3].person, "p2");
  EXPECT_EQ(queue[3].attribute, "a");
  EXPECT_NEAR(queue[3].entropy, 0.9182958340544896, 1e-12);
}

TEST(LabelTable, BadInputsAreRefused) {
  EXPECT_THROW(ComputeLabels(Inputs({{"nobody", "a", "x", Y}})), std::invalid_argument);
  EXPECT_THROW(ComputeLabels(Inputs({{"p1", "b", "x", Y}})), std::invalid_argument);
  EXPECT_THROW(ComputeLabels(Inputs({{"p1", "a", "x", 3}})), std::invalid_argument);
  EXPECT_THROW(ComputeLabels(Inputs({{"p1", "a", "x", Y}, {"p1", "a", "x", N}})),
               std::invalid_argument);
  LabelInputs inputs = Inputs({});
  inputs.adjudications = {{"p1", "a", 2, "judge"}};
  EXPECT_THROW(ComputeLabels(inputs), std::invalid_argument);
  inputs.adjudications = {{"p1", "a", 1, "judge"}, {"p1", "a", 0, "other"}};
  EXPECT_THROW(ComputeLabels(inputs), std::invalid_argument);
  inputs.adjudications = {};
  inputs.ground_truth = {{"p9", "a", 1, ""}};
  EXPECT_THROW(ComputeLabels(inputs), std::invalid_argument);
}

}  // namespace
}  // namespace tessera
