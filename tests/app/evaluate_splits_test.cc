// `evaluate --splits`: the SRL names of a dataset's samples and the matching of split lists to
// them, on a hand-made dataset.
#include "app/jobs/evaluate_splits.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/util/error.h"

namespace tessera {
namespace {

SplitEntry Entry(int person, int sequence, int frame, int label) {
  SplitEntry e;
  char code[32];
  std::snprintf(code, sizeof code, "person_%03d", person);
  e.person_code = code;
  e.sequence = sequence;
  e.frame = frame;
  e.label = label;
  e.file_name = SrlFileName({person, sequence, frame});
  return e;
}

SrlSplitPair Pair(const std::string& key, std::vector<SplitEntry> train,
                  std::vector<SplitEntry> test, std::vector<int> sequences = {1}) {
  SrlSplitPair p;
  p.key = key;
  p.category = "gender";
  p.sequences = std::move(sequences);
  p.train_file = key + "_train.txt";
  p.test_file = key + "_test.txt";
  p.train.category = p.test.category = "gender";
  p.train.entries = std::move(train);
  p.test.entries = std::move(test);
  return p;
}

// Persons a, b, c (b and c one subject); each with samples of sequences given per person.
struct Fixture {
  DatasetContents contents;
  std::vector<EvalSample> samples;

  explicit Fixture(const std::vector<std::string>& codes = {"alice", "bob", "carol"}) {
    contents.header.attributes = {"gender"};
    const std::vector<std::string> subjects = {"s1", "s2", "s2"};
    for (size_t p = 0; p < codes.size(); ++p) {
      DatasetPerson person;
      person.code = codes[p];
      person.subject = subjects[p];
      contents.persons.push_back(person);
    }
    contents.sample_labels.resize(1);
    // alice: a home frame (no sequence), then 3 frames of sequence 1 and 2 of sequence 2;
    // bob: 2 of sequence 1; carol: 2 of sequence 1.
    Add(0, -1, 1);
    for (int k = 0; k < 3; ++k) Add(0, 1, 1);
    for (int k = 0; k < 2; ++k) Add(0, 2, 1);
    for (int k = 0; k < 2; ++k) Add(1, 1, 0);
    for (int k = 0; k < 2; ++k) Add(2, 1, 0);
  }
  void Add(int person, int sequence, int8_t label) {
    DatasetSample s;
    s.person = contents.persons[static_cast<size_t>(person)].code;
    s.sequence = sequence;
    contents.samples.push_back(s);
    contents.sample_labels[0].push_back(label);
    EvalSample e;
    e.person = person;
    e.subject = person == 0 ? 0 : 1;
    e.sequence = sequence;
    samples.push_back(e);
  }
};

TEST(SrlNamesOf, NamesSamplesAsTheSrlLayoutExportDoes) {
  const Fixture f;
  const std::vector<SrlName> names = SrlNamesOf(f.contents);
  ASSERT_EQ(names.size(), 10u);
  // The person's row in /persons from 1; a sample without a sequence is sequence 1; frames count
  // the person's samples of the sequence in file order.
  EXPECT_EQ(names[0], SrlName(1, 1, 1));
  EXPECT_EQ(names[1], SrlName(1, 1, 2));
  EXPECT_EQ(names[3], SrlName(1, 1, 4));
  EXPECT_EQ(names[4], SrlName(1, 2, 1));
  EXPECT_EQ(names[5], SrlName(1, 2, 2));
  EXPECT_EQ(names[6], SrlName(2, 1, 1));
  EXPECT_EQ(names[9], SrlName(3, 1, 2));
  EXPECT_EQ(SrlFileName(names[9]), "person_003_1_2_cloud.pcd");
}

TEST(SrlNamesOf, SrlPersonCodesKeepTheirNumbers) {
  const Fixture f({"person_007", "person_093", "person_710"});
  const std::vector<SrlName> names = SrlNamesOf(f.contents);
  EXPECT_EQ(names[1], SrlName(7, 1, 2));
  EXPECT_EQ(names[6], SrlName(93, 1, 1));
  EXPECT_EQ(names[9], SrlName(710, 1, 2));
  // One code of another kind and every person is numbered by its row.
  const Fixture mixed({"person_007", "person_093", "visitor"});
  EXPECT_EQ(SrlNamesOf(mixed.contents)[9], SrlName(3, 1, 2));
}

TEST(MatchSplitPairs, ListedSamplesWithTheListsLabelsAndCounts) {
  const Fixture f;
  // Train: alice's frames 2 and 4 of sequence 1 (label 1), one not in the dataset; test: bob's
  // two frames, one labelled against the dataset, and one listed twice.
  std::vector<SrlSplitPair> pairs = {
      Pair("b", {Entry(1, 1, 4, 1), Entry(1, 1, 2, 1), Entry(9, 1, 1, 0)},
           {Entry(2, 1, 1, 0), Entry(2, 1, 2, 1), Entry(2, 1, 1, 0)}),
      Pair("a", {Entry(1, 1, 1, 1)}, {Entry(3, 1, 1, 0)}, {1, 2, 3})};
  std::swap(pairs[0], pairs[1]);  // sorted by key as ReadSrlSplitFolder gives them
  const std::vector<SplitRound> rounds =
      MatchSplitPairs(pairs, {"gender"}, f.contents, f.samples, "d.h5");
  ASSERT_EQ(rounds.size(), 2u);
  EXPECT_EQ(rounds[0].subset, Subset::kSequences1To3);
  EXPECT_EQ(rounds[0].round, 0);
  const SplitRound& r = rounds[1];
  EXPECT_EQ(r.subset, Subset::kSequence1);
  EXPECT_EQ(r.round, 0);  // the first pair of its subset
  EXPECT_EQ(r.train, (std::vector<uint32_t>{1, 3}));
  EXPECT_EQ(r.test, (std::vector<uint32_t>{6, 7}));
  EXPECT_EQ(r.train_match.listed, 3);
  EXPECT_EQ(r.train_match.matched, 2);
  EXPECT_EQ(r.train_match.unmatched, 1);
  EXPECT_EQ(r.train_match.unmatched_names, std::vector<std::string>{"person_009_1_1_cloud.pcd"});
  EXPECT_EQ(r.test_match.listed, 2);
  EXPECT_EQ(r.test_match.label_disagreements, 1);
  EXPECT_EQ(r.labels[7], 1);   // the list's label, not the dataset's 0
  EXPECT_EQ(r.labels[0], -1);  // not listed
  const std::vector<std::string> warnings = SplitWarnings(rounds);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("b_train.txt: 1 of 3 listed samples are not in the dataset"),
            std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[1].find("b_test.txt: 1 of 2"), std::string::npos) << warnings[1];
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.where() + ": " + e.what();
  }
  return "no error";
}

TEST(MatchSplitPairs, RefusesSharedSubjectsEmptyMatchesAndOtherSubsets) {
  const Fixture f;
  // bob and carol are one subject.
  const std::string shared = ErrorOf([&] {
    MatchSplitPairs({Pair("x", {Entry(2, 1, 1, 0)}, {Entry(3, 1, 1, 0)})}, {"gender"}, f.contents,
                    f.samples, "d.h5");
  });
  EXPECT_EQ(shared.rfind("x_train.txt: and x_test.txt put subject 's2' on both sides", 0), 0u)
      << shared;
  EXPECT_NE(shared.find("persons bob and carol"), std::string::npos) << shared;
  const std::string none = ErrorOf([&] {
    MatchSplitPairs({Pair("x", {Entry(1, 1, 1, 0)}, {Entry(5, 1, 1, 0)})}, {"gender"}, f.contents,
                    f.samples, "d.h5");
  });
  EXPECT_EQ(none.rfind("x_test.txt: none of its 1 samples is in d.h5", 0), 0u) << none;
  const std::string subset = ErrorOf([&] {
    MatchSplitPairs({Pair("x", {Entry(1, 2, 1, 0)}, {Entry(2, 2, 1, 0)}, {2})}, {"gender"},
                    f.contents, f.samples, "d.h5");
  });
  EXPECT_EQ(subset.rfind("x_train.txt: its active sequences [2] are not a subset", 0), 0u)
      << subset;
  // A pair of an attribute not evaluated is left alone.
  EXPECT_TRUE(MatchSplitPairs({Pair("x", {Entry(2, 1, 1, 0)}, {Entry(3, 1, 1, 0)})}, {"jacket"},
                              f.contents, f.samples, "d.h5")
                  .empty());
}

TEST(SplitAttributes, CategoriesMustBeAttributesOfTheDataset) {
  const Fixture f;
  const std::vector<SrlSplitPair> pairs = {Pair("x", {Entry(1, 1, 1, 0)}, {Entry(2, 1, 1, 0)})};
  EXPECT_EQ(SplitAttributes(pairs, f.contents, {}, "lists", "d.h5"),
            std::vector<std::string>{"gender"});
  EXPECT_EQ(ErrorOf([&] { SplitAttributes(pairs, f.contents, {"jacket"}, "lists", "d.h5"); }),
            "lists: has no split lists of category 'jacket'");
  std::vector<SrlSplitPair> other = pairs;
  other[0].category = "hat";
  EXPECT_EQ(ErrorOf([&] { SplitAttributes(other, f.contents, {}, "lists", "d.h5"); }),
            "x_train.txt: its category 'hat' is not an attribute of d.h5 (it has gender)");
}

}  // namespace
}  // namespace tessera
