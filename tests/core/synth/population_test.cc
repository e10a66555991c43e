#include "core/synth/population.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tessera::synth {
namespace {

// The real SRL joint table (scripts/derive_srl_attribute_table.py; sample_data/*.json).
AttributeTable SrlTable() {
  AttributeTable t;
  t.attributes = {"gender", "long_hair", "long_sleeves", "long_trousers", "jacket"};
  const std::map<std::string, double> counts = {
      {"00010", 1},  {"00101", 1}, {"00110", 1},  {"01000", 12}, {"01010", 26}, {"01011", 1},
      {"01100", 1},  {"01101", 1}, {"01110", 17}, {"01111", 8},  {"10000", 9},  {"10010", 26},
      {"10110", 20}, {"10111", 9}, {"11000", 1},  {"11010", 1},  {"11100", 1},  {"11110", 1}};
  for (const auto& [pattern, count] : counts) t.cells.push_back({pattern, count});
  return t;
}

PopulationOptions SrlOptions(int persons, int subjects) {
  PopulationOptions o;
  o.persons = persons;
  o.subjects = subjects;
  o.table = SrlTable();
  o.male = {{1.756, 0.069},
            {0.416, 0.019},
            {0.345, 0.022},
            {0.255, 0.021},
            {1.03, 0.078},
            {0.94, 0.11},
            0.4};
  o.female = {{1.628, 0.064},
              {0.366, 0.018},
              {0.357, 0.025},
              {0.240, 0.022},
              {0.922, 0.076},
              {0.83, 0.10},
              0.4};
  o.age_values = {4,  13, 17, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29,
                  30, 31, 32, 34, 35, 36, 42, 45, 52, 54, 58, 62, 66};
  o.age_weights = {1, 1, 1, 2, 2, 8, 13, 14, 17, 13, 12, 15, 7, 5,
                   1, 4, 1, 6, 3, 1, 2,  2,  2,  1,  1,  1,  1};
  o.glasses = {5.0 / 69, 28.0 / 68};
  o.hat = {0.0, 3.0 / 68};
  return o;
}

// Mean of attribute `a` (and of a*b) under the table, and in a drawn population.
struct Moments {
  std::map<std::string, double> mean;
  std::map<std::pair<std::string, std::string>, double> cross;
};

Moments TableMoments(const AttributeTable& t) {
  Moments m;
  double total = 0.0;
  for (const auto& c : t.cells) total += c.weight;
  for (const auto& c : t.cells) {
    for (size_t i = 0; i < t.attributes.size(); ++i) {
      const double xi = c.pattern[i] - '0';
      m.mean[t.attributes[i]] += xi * c.weight / total;
      for (size_t j = 0; j < t.attributes.size(); ++j) {
        m.cross[{t.attributes[i], t.attributes[j]}] += xi * (c.pattern[j] - '0') * c.weight / total;
      }
    }
  }
  return m;
}

Moments SampleMoments(const std::vector<PersonSpec>& persons) {
  Moments m;
  const double n = static_cast<double>(persons.size());
  for (const auto& p : persons) {
    for (const auto& [a, va] : p.attributes) {
      m.mean[a] += va / n;
      for (const auto& [b, vb] : p.attributes) m.cross[{a, b}] += va * vb / n;
    }
  }
  return m;
}

double Correlation(const Moments& m, const std::string& a, const std::string& b) {
  const double pa = m.mean.at(a), pb = m.mean.at(b);
  return (m.cross.at({a, b}) - pa * pb) / std::sqrt(pa * (1 - pa) * pb * (1 - pb));
}

const std::vector<std::string> kNames = {"gender", "long_hair", "long_sleeves", "long_trousers",
                                         "jacket"};

// `slack` standard errors: 1 for independent persons, more when second recordings cluster them.
void ExpectMatchesTable(const std::vector<PersonSpec>& persons, double slack) {
  const Moments want = TableMoments(SrlTable());
  const Moments got = SampleMoments(persons);
  const double n = static_cast<double>(persons.size());
  for (const auto& a : kNames) {
    const double p = want.mean.at(a);
    EXPECT_NEAR(got.mean.at(a), p, 3.0 * slack * std::sqrt(p * (1 - p) / n)) << a;
  }
  for (size_t i = 0; i < kNames.size(); ++i) {
    for (size_t j = i + 1; j < kNames.size(); ++j) {
      const double r = Correlation(want, kNames[i], kNames[j]);
      // Large-sample standard error of a correlation coefficient.
      const double se = (1 - r * r) / std::sqrt(n) + 0.002;
      EXPECT_NEAR(Correlation(got, kNames[i], kNames[j]), r, 3.0 * slack * se)
          << kNames[i] << "-" << kNames[j];
    }
  }
}

TEST(Population, FrequenciesAndCorrelationsMatchTheTable) {
  const auto persons = DrawPopulation(SrlOptions(5000, 5000), 7);
  ASSERT_EQ(persons.size(), 5000u);
  ExpectMatchesTable(persons, 1.0);
  EXPECT_LT(Correlation(SampleMoments(persons), "gender", "long_hair"), -0.85);
}

TEST(Population, SecondRecordingsKeepTheTable) {
  // Each repeat is conditioned on its subject's sex and hair, so the joint table still holds;
  // pairs are correlated, hence the wider bound.
  ExpectMatchesTable(DrawPopulation(SrlOptions(4000, 2000), 11), 1.5);
}

TEST(Population, CodesAndSubjects) {
  auto o = SrlOptions(40, 30);
  o.code_prefix = "demo_person_";
  const auto persons = DrawPopulation(o, 3);
  ASSERT_EQ(persons.size(), 40u);
  EXPECT_EQ(persons[0].code, "demo_person_001");
  EXPECT_EQ(persons[39].code, "demo_person_040");
  EXPECT_EQ(persons[0].subject, "demo_subject_001");
  std::map<std::string, std::vector<const PersonSpec*>> by_subject;
  std::set<std::string> codes;
  for (const auto& p : persons) {
    by_subject[p.subject].push_back(&p);
    codes.insert(p.code);
  }
  EXPECT_EQ(codes.size(), 40u);
  EXPECT_EQ(by_subject.size(), 30u);
  int twice = 0;
  for (const auto& [subject, recordings] : by_subject) {
    ASSERT_LE(recordings.size(), 2u) << subject;
    if (recordings.size() == 2) ++twice;
  }
  EXPECT_EQ(twice, 10);
}

TEST(Population, SubjectRecordedTwiceKeepsBodyAndHair) {
  const auto persons = DrawPopulation(SrlOptions(200, 100), 5);
  std::map<std::string, const PersonSpec*> first;
  int pairs = 0, clothes_changed = 0;
  for (const auto& p : persons) {
    const auto [it, inserted] = first.emplace(p.subject, &p);
    if (inserted) continue;
    const PersonSpec& a = *it->second;
    ++pairs;
    EXPECT_EQ(a.sex, p.sex);
    EXPECT_EQ(a.age, p.age);
    EXPECT_EQ(a.shape.stature, p.shape.stature);
    EXPECT_EQ(a.shape.hip_width, p.shape.hip_width);
    EXPECT_EQ(a.stance.feet_apart, p.stance.feet_apart);
    EXPECT_EQ(a.stance.toe_out, p.stance.toe_out);
    EXPECT_EQ(a.appearance.skin.albedo, p.appearance.skin.albedo);
    EXPECT_EQ(a.appearance.hair.albedo, p.appearance.hair.albedo);
    EXPECT_EQ(a.appearance.hair_style, p.appearance.hair_style);
    EXPECT_EQ(a.appearance.hair_length, p.appearance.hair_length);
    EXPECT_EQ(a.appearance.glasses, p.appearance.glasses);
    EXPECT_EQ(a.attributes.at("gender"), p.attributes.at("gender"));
    EXPECT_EQ(a.attributes.at("long_hair"), p.attributes.at("long_hair"));
    EXPECT_EQ(a.ambiguous.count("long_hair"), p.ambiguous.count("long_hair"));
    if (a.appearance.top.albedo != p.appearance.top.albedo) ++clothes_changed;
  }
  EXPECT_EQ(pairs, 100);
  EXPECT_GT(clothes_changed, 90);
}

TEST(Population, StatureBySexOverlapsAndDiffersAsConfigured) {
  const auto persons = DrawPopulation(SrlOptions(6000, 6000), 13);
  std::vector<double> male, female;
  for (const auto& p : persons) {
    if (p.age < 18) continue;  // children are scaled by the growth curve
    (p.sex == Sex::kMale ? male : female).push_back(p.shape.stature);
  }
  auto mean_sd = [](const std::vector<double>& v) {
    double m = 0.0, s = 0.0;
    for (double x : v) m += x / static_cast<double>(v.size());
    for (double x : v) s += (x - m) * (x - m) / static_cast<double>(v.size() - 1);
    return std::pair{m, std::sqrt(s)};
  };
  const auto [mm, ms] = mean_sd(male);
  const auto [fm, fs] = mean_sd(female);
  EXPECT_NEAR(mm, 1.756, 3 * 0.069 / std::sqrt(male.size()) + 0.001);
  EXPECT_NEAR(fm, 1.628, 3 * 0.064 / std::sqrt(female.size()) + 0.001);
  EXPECT_NEAR(ms, 0.069, 0.005);
  EXPECT_NEAR(fs, 0.064, 0.005);
  // Overlap: a good share of women are taller than the shortest quarter of men.
  int tall_women = 0;
  for (double s : female) tall_women += s > mm - 0.05 ? 1 : 0;
  EXPECT_GT(tall_women, static_cast<int>(female.size()) / 10);
}

TEST(Population, MeasurementsCorrelateWithStature) {
  const auto persons = DrawPopulation(SrlOptions(5000, 5000), 17);
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (const auto& p : persons) {
    if (p.sex != Sex::kMale || p.age < 18) continue;
    const double x = p.shape.stature, y = p.shape.shoulder_width;
    n += 1, sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
  }
  const double r = (sxy - sx * sy / n) / std::sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
  EXPECT_NEAR(r, 0.4, 0.08);
}

TEST(Population, ChildrenAreSmaller) {
  auto o = SrlOptions(300, 300);
  o.age_values = {4};
  o.age_weights = {1};
  for (const auto& p : DrawPopulation(o, 1)) EXPECT_LT(p.shape.stature, 1.25) << p.code;
}

void ExpectHairMatches(const PersonSpec& p) {
  const Appearance& a = p.appearance;
  const bool ambiguous = p.ambiguous.count("long_hair") > 0;
  EXPECT_EQ(ambiguous, a.hair_style == HairStyle::kMedium) << p.code;
  if (ambiguous) {
    EXPECT_GE(a.hair_length, 0.20);
    EXPECT_LE(a.hair_length, 0.27);
  } else if (p.attributes.at("long_hair")) {
    EXPECT_TRUE(a.hair_style == HairStyle::kLong || a.hair_style == HairStyle::kPonytail);
    EXPECT_GE(a.hair_length, 0.28);
  } else {
    EXPECT_TRUE(a.hair_style == HairStyle::kShort || a.hair_style == HairStyle::kBald);
    EXPECT_LT(a.hair_length, 0.2);
    if (a.hair_style == HairStyle::kBald) {
      EXPECT_EQ(p.sex, Sex::kMale);
    }
  }
}

void ExpectClothesMatch(const PersonSpec& p) {
  const Appearance& a = p.appearance;
  // Sleeves ending between elbow and wrist are the ambiguous ones, on either side of 0.6 by label.
  const bool sleeves_ambiguous = p.ambiguous.count("long_sleeves") > 0;
  EXPECT_EQ(sleeves_ambiguous, a.sleeve_length >= 0.45 && a.sleeve_length < 1.0) << p.code;
  if (p.attributes.at("long_sleeves")) {
    EXPECT_GE(a.sleeve_length, 0.6) << p.code;
  } else {
    EXPECT_LE(a.sleeve_length, 0.6) << p.code;
  }
  const bool trousers_ambiguous = p.ambiguous.count("long_trousers") > 0;
  switch (a.lower) {
    case LowerGarment::kLongTrousers:
      EXPECT_EQ(p.attributes.at("long_trousers"), 1);
      EXPECT_EQ(a.trouser_length, 1.0);
      EXPECT_FALSE(trousers_ambiguous);
      break;
    case LowerGarment::kThreeQuarterTrousers:
      EXPECT_TRUE(trousers_ambiguous);
      EXPECT_GE(a.trouser_length, 0.65);
      EXPECT_LE(a.trouser_length, 0.82);
      break;
    case LowerGarment::kLongSkirt:
      EXPECT_TRUE(trousers_ambiguous);
      EXPECT_EQ(p.attributes.at("long_trousers"), 0);
      EXPECT_EQ(p.sex, Sex::kFemale);
      break;
    case LowerGarment::kShorts:
    case LowerGarment::kSkirt:
      EXPECT_EQ(p.attributes.at("long_trousers"), 0);
      EXPECT_FALSE(trousers_ambiguous);
      EXPECT_LT(a.trouser_length, 0.6);
      break;
  }
  if (a.lower == LowerGarment::kSkirt) {
    EXPECT_EQ(p.sex, Sex::kFemale);
  }
  EXPECT_EQ(p.attributes.at("jacket") == 1, a.outer_layer == OuterLayer::kJacket);
  EXPECT_EQ(p.ambiguous.count("jacket") > 0, a.outer_layer == OuterLayer::kCardigan);
  if (a.outer_layer == OuterLayer::kCardigan) {
    EXPECT_EQ(p.attributes.at("long_sleeves"), 1);
  }
}

TEST(Population, AppearanceMatchesTheTruth) {
  const auto persons = DrawPopulation(SrlOptions(3000, 2000), 19);
  for (const auto& p : persons) {
    ASSERT_EQ(p.attributes.size(), 5u);
    EXPECT_EQ(p.attributes.at("gender") == 1, p.sex == Sex::kMale);
    ExpectHairMatches(p);
    ExpectClothesMatch(p);
  }
}

TEST(Population, AmbiguousCasesOccurAtTheConfiguredRates) {
  const auto persons = DrawPopulation(SrlOptions(8000, 8000), 23);
  const double n = static_cast<double>(persons.size());
  double medium = 0, three_quarter = 0, sleeves = 0, cardigan = 0, eligible = 0;
  for (const auto& p : persons) {
    medium += p.appearance.hair_style == HairStyle::kMedium;
    three_quarter += p.appearance.lower == LowerGarment::kThreeQuarterTrousers;
    sleeves += p.ambiguous.count("long_sleeves") > 0;
    if (!p.attributes.at("jacket") && p.attributes.at("long_sleeves")) {
      ++eligible;
      cardigan += p.appearance.outer_layer == OuterLayer::kCardigan;
    }
  }
  EXPECT_NEAR(medium / n, 0.12, 3 * std::sqrt(0.12 * 0.88 / n));
  EXPECT_NEAR(three_quarter / n, 0.08, 3 * std::sqrt(0.08 * 0.92 / n));
  EXPECT_NEAR(sleeves / n, 0.10, 3 * std::sqrt(0.10 * 0.90 / n));
  EXPECT_NEAR(cardigan / eligible, 0.10, 3 * std::sqrt(0.10 * 0.90 / eligible));
}

TEST(Population, GlassesHatAndAgeFollowTheOptions) {
  const auto persons = DrawPopulation(SrlOptions(8000, 8000), 29);
  double men = 0, women = 0, glasses_m = 0, glasses_f = 0, hat_m = 0, hat_f = 0, age = 0;
  for (const auto& p : persons) {
    const bool male = p.sex == Sex::kMale;
    (male ? men : women) += 1;
    (male ? glasses_m : glasses_f) += p.appearance.glasses;
    (male ? hat_m : hat_f) += p.appearance.hat;
    age += p.age;
  }
  EXPECT_NEAR(glasses_m / men, 28.0 / 68, 0.03);
  EXPECT_NEAR(glasses_f / women, 5.0 / 69, 0.015);
  EXPECT_NEAR(hat_m / men, 3.0 / 68, 0.012);
  EXPECT_EQ(hat_f, 0);
  // Histogram mean of the SRL ages: 27.2 years.
  EXPECT_NEAR(age / static_cast<double>(persons.size()), 27.2, 0.4);
}

TEST(Population, ColoursAreLinearReflectancesAcrossTheRange) {
  const auto persons = DrawPopulation(SrlOptions(2000, 2000), 31);
  double darkest_skin = 1, lightest_skin = 0, black_hair = 0, young = 0;
  for (const auto& p : persons) {
    const Appearance& a = p.appearance;
    for (const Material* m : {&a.skin, &a.hair, &a.top, &a.bottom, &a.shoes}) {
      EXPECT_GE(m->albedo.minCoeff(), 0.0f);
      EXPECT_LE(m->albedo.maxCoeff(), 1.0f);
      EXPECT_GE(m->ir_reflectance, 0.0f);
      EXPECT_LE(m->ir_reflectance, 1.0f);
    }
    EXPECT_GE(a.skin.ir_reflectance, 0.37f);
    EXPECT_LE(a.skin.ir_reflectance, 0.63f);
    darkest_skin = std::min(darkest_skin, static_cast<double>(a.skin.albedo.mean()));
    lightest_skin = std::max(lightest_skin, static_cast<double>(a.skin.albedo.mean()));
    if (p.age < 50) {
      ++young;
      black_hair += a.hair.ir_reflectance < 0.07f;
    }
  }
  EXPECT_LT(darkest_skin, 0.03);
  EXPECT_GT(lightest_skin, 0.6);
  EXPECT_NEAR(black_hair / young, 0.45, 0.05);
}

// The tone is drawn by weight and interpolated towards the next darker swatch, so a weight on
// tone k puts the person between k and k + 1.
TEST(Population, SkinTonesFollowTheirWeights) {
  PopulationOptions o = SrlOptions(3000, 3000);
  o.skin_tones = {0, 3, 0, 1, 0, 0, 0, 0, 0, 0};
  int tone2 = 0, tone4 = 0;
  for (const auto& p : DrawPopulation(o, 5)) {
    const double t = p.appearance.skin_tone;
    ASSERT_TRUE((t >= 2.0 && t <= 3.0) || (t >= 4.0 && t <= 5.0)) << t;
    ++(t < 3.5 ? tone2 : tone4);
  }
  EXPECT_NEAR(tone2 / 3000.0, 0.75, 0.025);
  // Without weights every swatch is as likely; tone 10 has no darker neighbour.
  o.skin_tones.clear();
  std::array<int, 10> counts{};
  for (const auto& p : DrawPopulation(o, 5)) {
    ++counts[std::min<size_t>(static_cast<size_t>(p.appearance.skin_tone) - 1, 9)];
  }
  for (int c : counts) EXPECT_NEAR(c / 3000.0, 0.1, 0.02);
  o.skin_tones = {1, 1};
  EXPECT_THROW(DrawPopulation(o, 5), std::invalid_argument);
}

// Jacket kinds: light (0.5-1.5 cm) half of them, padded (2.5-4 cm) 15%; 55% worn open.
TEST(Population, JacketsComeLightMediumAndPaddedOpenOrClosed) {
  const auto persons = DrawPopulation(SrlOptions(6000, 6000), 17);
  int jackets = 0, light = 0, padded = 0, open = 0, fitted = 0;
  for (const auto& p : persons) {
    const Appearance& a = p.appearance;
    if (a.outer_layer != OuterLayer::kJacket) continue;
    ++jackets;
    ASSERT_GE(a.jacket_thickness, 0.005);
    ASSERT_LE(a.jacket_thickness, 0.04);
    light += a.jacket_thickness < 0.01;
    padded += a.jacket_thickness > 0.02;
    open += a.jacket_opening > 0.0;
    fitted += a.jacket_fitted;
    // Padded jackets hang straight and reach lowest.
    if (a.jacket_thickness > 0.02) {
      EXPECT_FALSE(a.jacket_fitted);
      EXPECT_LE(a.jacket_hem, 0.46);
    }
    EXPECT_GE(a.jacket_hem, 0.40);
    EXPECT_LE(a.jacket_hem, 0.51);
    if (a.jacket_opening > 0.0) {
      EXPECT_GE(a.jacket_opening, 0.04);
    }
  }
  ASSERT_GT(jackets, 500);
  // Below 1 cm: all light jackets under 1 cm (half of 0.5-1.5) and none of the medium (1-2 cm).
  EXPECT_NEAR(light / static_cast<double>(jackets), 0.25, 0.03);
  EXPECT_NEAR(padded / static_cast<double>(jackets), 0.15, 0.03);
  EXPECT_NEAR(open / static_cast<double>(jackets), 0.55, 0.04);
  // Half of the light, a third of the medium: 0.5 * 0.5 + 0.35 / 3.
  EXPECT_NEAR(fitted / static_cast<double>(jackets), 0.25 + 0.35 / 3.0, 0.04);
}

// Fits: a quarter tight, half regular, a quarter loose, for the top and the trousers apart.
TEST(Population, TopsAndTrousersComeTightRegularAndLoose) {
  const auto persons = DrawPopulation(SrlOptions(4000, 4000), 23);
  int tight_top = 0, loose_top = 0, tight_trousers = 0, loose_trousers = 0, both_loose = 0;
  for (const auto& p : persons) {
    const Appearance& a = p.appearance;
    ASSERT_GE(a.top_ease, 0.005);
    ASSERT_LE(a.top_ease, 0.04);
    ASSERT_GE(a.trouser_ease, 0.004);
    ASSERT_LE(a.trouser_ease, 0.04);
    tight_top += a.top_ease <= 0.01;
    loose_top += a.top_ease >= 0.025;
    tight_trousers += a.trouser_ease <= 0.008;
    loose_trousers += a.trouser_ease >= 0.025;
    both_loose += a.top_ease >= 0.025 && a.trouser_ease >= 0.025;
  }
  const double n = static_cast<double>(persons.size());
  EXPECT_NEAR(tight_top / n, 0.25, 0.02);
  EXPECT_NEAR(loose_top / n, 0.25, 0.02);
  EXPECT_NEAR(tight_trousers / n, 0.25, 0.02);
  EXPECT_NEAR(loose_trousers / n, 0.25, 0.02);
  EXPECT_NEAR(both_loose / n, 0.0625, 0.012);  // drawn apart
}

// Heel centres 17 cm apart (sd 4 cm) and each foot turned out 7 degrees (sd 4) at ease, for adults
// (docs/accuracy.md, Stance).
TEST(Population, StancesFollowQuietStanding) {
  const auto persons = DrawPopulation(SrlOptions(4000, 4000), 29);
  std::vector<double> apart, toe_out;
  for (const auto& p : persons) {
    ASSERT_GT(p.stance.feet_apart, 0.0);
    ASSERT_LE(p.stance.feet_apart, 0.35);
    if (p.age < 18) continue;
    apart.push_back(p.stance.feet_apart);
    toe_out.push_back(p.stance.toe_out * 180.0 / std::numbers::pi);
  }
  const auto mean_sd = [](const std::vector<double>& v) {
    double m = 0.0, q = 0.0;
    for (const double x : v) m += x / static_cast<double>(v.size());
    for (const double x : v) q += (x - m) * (x - m) / static_cast<double>(v.size() - 1);
    return std::pair(m, std::sqrt(q));
  };
  ASSERT_GT(apart.size(), 3500u);
  const auto [apart_mean, apart_sd] = mean_sd(apart);
  EXPECT_NEAR(apart_mean, 0.17, 0.003);
  EXPECT_NEAR(apart_sd, 0.04, 0.003);
  const auto [toe_mean, toe_sd] = mean_sd(toe_out);
  EXPECT_NEAR(toe_mean, 7.0, 0.3);
  EXPECT_NEAR(toe_sd, 4.0, 0.3);
}

bool SamePopulation(const std::vector<PersonSpec>& a, const std::vector<PersonSpec>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].code != b[i].code || a[i].subject != b[i].subject ||
        a[i].attributes != b[i].attributes || a[i].ambiguous != b[i].ambiguous ||
        a[i].shape.stature != b[i].shape.stature ||
        a[i].appearance.top.albedo != b[i].appearance.top.albedo ||
        a[i].appearance.hair_length != b[i].appearance.hair_length) {
      return false;
    }
  }
  return true;
}

// Upper garments: stripes 4.95%, a print 15.1%, checks 10.78%, colour blocks 4.19%; lower ones
// pinstripes 0.47%, checks 1.69% (PA-100K; docs/accuracy.md, Garment patterns). Bounds of four
// binomial standard deviations.
TEST(Population, GarmentPatternsFollowPedestriansShares) {
  const int n = 8000;
  const auto persons = DrawPopulation(SrlOptions(n, n), 29);
  std::map<Pattern, int> tops, bottoms;
  int outers = 0, patterned_outers = 0;
  for (const auto& p : persons) {
    const Appearance& a = p.appearance;
    ++tops[a.top.pattern.kind];
    ++bottoms[a.bottom.pattern.kind];
    if (a.outer_layer == OuterLayer::kNone) {
      EXPECT_EQ(a.outer.pattern.kind, Pattern::kPlain);
    } else {
      ++outers;
      patterned_outers += a.outer.pattern.kind != Pattern::kPlain;
    }
    for (const Material* m : {&a.top, &a.bottom, &a.outer}) {
      const GarmentPattern& g = m->pattern;
      if (g.kind == Pattern::kPlain) continue;
      EXPECT_GT((g.albedo - m->albedo).cwiseAbs().maxCoeff(), 0.1f);
      if (g.kind == Pattern::kPrint) {
        EXPECT_GT(g.bottom, 0.6 * p.shape.stature);
        EXPECT_GT(g.top, g.bottom);
        EXPECT_LT(g.top, 0.9 * p.shape.stature);
      }
      if (g.kind == Pattern::kHorizontalStripes || g.kind == Pattern::kChecks) {
        EXPECT_GE(g.period, 0.01f);
        EXPECT_LE(g.period, 0.10f);
      }
    }
  }
  const auto expect_share = [](int count, double share, const char* what) {
    EXPECT_NEAR(count / static_cast<double>(n), share, 4.0 * std::sqrt(share * (1 - share) / n))
        << what;
  };
  expect_share(tops[Pattern::kHorizontalStripes], 0.0495, "top stripes");
  expect_share(tops[Pattern::kPrint], 0.1510, "top print");
  expect_share(tops[Pattern::kChecks], 0.1078, "top checks");
  expect_share(tops[Pattern::kBlocks], 0.0419, "top blocks");
  expect_share(bottoms[Pattern::kVerticalStripes], 0.0047, "bottom pinstripes");
  expect_share(bottoms[Pattern::kChecks], 0.0169, "bottom checks");
  EXPECT_EQ(tops[Pattern::kVerticalStripes] + bottoms[Pattern::kPrint], 0);
  ASSERT_GT(outers, 1000);
  EXPECT_NEAR(patterned_outers / static_cast<double>(outers), 0.3502, 0.05);
}

TEST(Population, SameSeedSameOutputOtherSeedOther) {
  const auto o = SrlOptions(60, 50);
  EXPECT_TRUE(SamePopulation(DrawPopulation(o, 42), DrawPopulation(o, 42)));
  EXPECT_FALSE(SamePopulation(DrawPopulation(o, 42), DrawPopulation(o, 43)));
}

TEST(Population, TableWithOtherAttributes) {
  auto o = SrlOptions(200, 200);
  o.table.attributes = {"jacket", "backpack"};
  o.table.cells = {{"00", 3}, {"01", 1}, {"10", 1}};
  for (const auto& p : DrawPopulation(o, 1)) {
    ASSERT_EQ(p.attributes.size(), 2u);
    EXPECT_FALSE(p.attributes.at("jacket") && p.attributes.at("backpack"));
    EXPECT_EQ(p.attributes.at("jacket") == 1, p.appearance.outer_layer == OuterLayer::kJacket);
    EXPECT_EQ(p.ambiguous.count("long_hair"), 0u);  // not an attribute of this table
  }
}

TEST(Population, RefusesBadOptions) {
  auto o = SrlOptions(10, 4);  // a subject is recorded at most twice
  EXPECT_THROW(DrawPopulation(o, 1), std::invalid_argument);
  o = SrlOptions(10, 11);
  EXPECT_THROW(DrawPopulation(o, 1), std::invalid_argument);
  o = SrlOptions(10, 10);
  o.table.cells = {{"0101", 1}};
  EXPECT_THROW(DrawPopulation(o, 1), std::invalid_argument);
  o.table.cells = {{"01010", 0}};
  EXPECT_THROW(DrawPopulation(o, 1), std::invalid_argument);
}

}  // namespace
}  // namespace tessera::synth
