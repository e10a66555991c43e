#include "core/synth/annotators.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace tessera::synth {
namespace {

// Persons with the five attributes; every fourth has all of them ambiguous.
std::vector<PersonSpec> Persons(int n) {
  std::vector<PersonSpec> persons;
  for (int i = 0; i < n; ++i) {
    PersonSpec p;
    p.code = "person_" + std::to_string(i + 1);
    int bit = 0;
    for (const char* name : {"gender", "long_hair", "long_sleeves", "long_trousers", "jacket"}) {
      p.attributes[name] = ((i >> bit++) & 1) ^ (i % 3 == 0);
      if (i % 4 == 0) p.ambiguous.insert(name);
    }
    persons.push_back(p);
  }
  return persons;
}

using Key = std::pair<std::string, std::string>;  // person, attribute

std::map<Key, std::vector<std::string>> ByItem(const std::vector<SimulatedVote>& votes) {
  std::map<Key, std::vector<std::string>> items;
  for (const auto& v : votes) items[{v.person, v.attribute}].push_back(v.value);
  return items;
}

TEST(Annotators, OneVotePerAnnotatorPersonAndAttributeInOrder) {
  const auto persons = Persons(7);
  const AnnotatorOptions options;
  const auto votes = SimulateVotes(persons, options, 1);
  ASSERT_EQ(votes.size(), 3u * 7u * 5u);
  size_t i = 0;
  for (const auto& annotator : options.names) {
    for (const auto& p : persons) {
      for (const auto& [attribute, truth] : p.attributes) {
        const auto& v = votes[i++];
        EXPECT_EQ(v.annotator, annotator);
        EXPECT_EQ(v.person, p.code);
        EXPECT_EQ(v.attribute, attribute);
        EXPECT_TRUE(v.value == "yes" || v.value == "no" || v.value == "unsure") << v.value;
      }
    }
  }
}

TEST(Annotators, AgreeOnClearCasesAndSplitOnAmbiguousOnes) {
  const auto persons = Persons(4000);
  const auto votes = SimulateVotes(persons, AnnotatorOptions{}, 3);
  std::map<std::string, const PersonSpec*> by_code;
  for (const auto& p : persons) by_code[p.code] = &p;
  double clear = 0, clear_agree = 0, clear_right = 0, ambiguous = 0, ambiguous_agree = 0;
  double disagreements = 0, ambiguous_disagreements = 0;
  for (const auto& [key, values] : ByItem(votes)) {
    ASSERT_EQ(values.size(), 3u);
    const PersonSpec& p = *by_code.at(key.first);
    const bool is_ambiguous = p.ambiguous.count(key.second) > 0;
    const bool agree = values[0] == values[1] && values[1] == values[2];
    const std::string truth = p.attributes.at(key.second) ? "yes" : "no";
    int right = 0;
    for (const auto& v : values) right += v == truth;
    if (!agree) {
      ++disagreements;
      ambiguous_disagreements += is_ambiguous;
    }
    if (is_ambiguous) {
      ++ambiguous;
      ambiguous_agree += agree;
    } else {
      ++clear;
      clear_agree += agree;
      clear_right += right >= 2;
    }
  }
  // Three independent annotators right 98.5% of the time each: ~95.6% unanimous.
  EXPECT_GT(clear_agree / clear, 0.94);
  EXPECT_GT(clear_right / clear, 0.995);  // the majority is nearly always the truth
  EXPECT_LT(ambiguous_agree / ambiguous, 0.3);
  // A quarter of the items are ambiguous, but most disagreements are among them.
  EXPECT_GT(ambiguous_disagreements / disagreements, 0.75);
}

TEST(Annotators, VotesDependOnlyOnTheirOwnKeyAndTheSeed) {
  const auto few = Persons(10);
  const auto many = Persons(50);
  AnnotatorOptions options;
  const auto a = SimulateVotes(few, options, 5);
  const auto b = SimulateVotes(many, options, 5);
  std::map<std::tuple<std::string, std::string, std::string>, std::string> in_b;
  for (const auto& v : b) in_b[{v.annotator, v.person, v.attribute}] = v.value;
  for (const auto& v : a) EXPECT_EQ(v.value, (in_b[{v.annotator, v.person, v.attribute}]));

  const auto again = SimulateVotes(many, options, 5);
  const auto other = SimulateVotes(many, options, 6);
  int differ = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b[i].value, again[i].value);
    differ += b[i].value != other[i].value;
  }
  EXPECT_GT(differ, 0);
}

TEST(Annotators, PerfectAnnotatorsVoteTheTruth) {
  AnnotatorOptions options;
  options.names = {"ann"};
  options.clear_error = options.clear_unsure = options.ambiguous_error = options.ambiguous_unsure =
      0.0;
  const auto persons = Persons(20);
  for (const auto& v : SimulateVotes(persons, options, 1)) {
    for (const auto& p : persons) {
      if (p.code == v.person) {
        EXPECT_EQ(v.value, p.attributes.at(v.attribute) ? "yes" : "no");
      }
    }
  }
}

}  // namespace
}  // namespace tessera::synth
