#include "core/synth/population.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "core/util/random.h"

namespace tessera::synth {
namespace {

// Independent streams of SeedFor(seed, {stream, index}), so that a subject's body does not change
// when the clothes of one of its persons are drawn differently, and vice versa.
enum Stream : uint64_t {
  kSubjectStream = 1,
  kPersonStream = 2,
  kRepeatStream = 3,
  kPatternStream = 4,
  kStanceStream = 5,
};

// The attributes that belong to the human rather than to the clothes: a second recording keeps
// them.
constexpr const char* kSubjectAttributes[] = {"gender", "long_hair"};

using Truth = std::map<std::string, int>;

// ---------------------------------------------------------------------------------------------
// Attribute table

int DrawWeighted(const std::vector<double>& weights, Rng& rng) {
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  double u = rng.Uniform() * total;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (u < weights[i]) return static_cast<int>(i);
    u -= weights[i];
  }
  // Rounding can leave u just above the last weight: take the last cell that can occur.
  for (size_t i = weights.size(); i-- > 0;) {
    if (weights[i] > 0.0) return static_cast<int>(i);
  }
  return 0;
}

Truth TruthOf(const AttributeTable& table, const std::string& pattern) {
  Truth truth;
  for (size_t i = 0; i < table.attributes.size(); ++i)
    truth[table.attributes[i]] = pattern[i] - '0';
  return truth;
}

bool Agrees(const Truth& cell, const Truth& fixed) {
  for (const auto& [name, value] : fixed) {
    const auto found = cell.find(name);
    if (found != cell.end() && found->second != value) return false;
  }
  return true;
}

// Draws one cell, among those that agree with `fixed` (all cells when it is empty), so that a
// second recording's clothes follow the table conditioned on the human's sex and hair.
Truth DrawTruth(const AttributeTable& table, const Truth& fixed, Rng& rng) {
  std::vector<double> weights;
  weights.reserve(table.cells.size());
  for (const auto& cell : table.cells) {
    weights.push_back(Agrees(TruthOf(table, cell.pattern), fixed) ? cell.weight : 0.0);
  }
  return TruthOf(table, table.cells[static_cast<size_t>(DrawWeighted(weights, rng))].pattern);
}

// The truth of `name`, or a coin with probability `fallback` when the table does not have it
// (a lab's table without, say, jacket still needs a person who wears something).
int ValueOr(const Truth& truth, const std::string& name, double fallback, Rng& rng) {
  const auto found = truth.find(name);
  if (found != truth.end()) return found->second;
  return rng.Bernoulli(fallback) ? 1 : 0;
}

// ---------------------------------------------------------------------------------------------
// Colours

float SrgbToLinear(int value) {
  const double c = value / 255.0;
  return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

struct Swatch {
  int r, g, b;           // sRGB 0..255, as colours are usually written down
  float ir_lo, ir_hi;    // ir_reflectance range at the depth sensor's wavelength
  float tex_lo, tex_hi;  // texture amplitude range
  float spec_lo = 0.0f, spec_hi = 0.0f;
};

float UniformF(Rng& rng, float lo, float hi) {
  return static_cast<float>(rng.Uniform(static_cast<double>(lo), static_cast<double>(hi)));
}

// Slight per-person variation so that two persons in "navy" are not identical.
Material FromSwatch(const Swatch& s, Rng& rng) {
  Material m;
  const float shade = UniformF(rng, 0.88f, 1.12f);
  m.albedo = Eigen::Vector3f(SrgbToLinear(s.r), SrgbToLinear(s.g), SrgbToLinear(s.b)) * shade;
  m.albedo = m.albedo.cwiseMin(1.0f);
  m.ir_reflectance = UniformF(rng, s.ir_lo, s.ir_hi);
  m.texture = UniformF(rng, s.tex_lo, s.tex_hi);
  m.specular = UniformF(rng, s.spec_lo, s.spec_hi);
  return m;
}

template <size_t N>
Material DrawSwatch(const Swatch (&palette)[N], Rng& rng) {
  return FromSwatch(palette[static_cast<size_t>(rng.Index(static_cast<int>(N)))], rng);
}

// Carbon-black dyes absorb near infrared as well, so black clothes lose depth on real Kinects
// (first seed paper, Sec. V-C); most other dyes are nearly transparent in the NIR, so coloured
// cloth reflects it well whatever its visible colour.
constexpr Swatch kBlackCloth{22, 22, 24, 0.04f, 0.12f, 0.02f, 0.10f};

constexpr Swatch kTopPalette[] = {
    {245, 245, 240, 0.55f, 0.75f, 0.02f, 0.10f},  // white
    {190, 190, 190, 0.45f, 0.65f, 0.02f, 0.12f},  // light grey
    {125, 125, 128, 0.35f, 0.55f, 0.02f, 0.12f},  // grey
    {62, 62, 66, 0.20f, 0.40f, 0.02f, 0.12f},     // charcoal
    kBlackCloth,
    kBlackCloth,
    {30, 40, 80, 0.25f, 0.50f, 0.02f, 0.12f},     // navy
    {50, 90, 170, 0.35f, 0.60f, 0.02f, 0.10f},    // blue
    {150, 180, 215, 0.45f, 0.65f, 0.02f, 0.10f},  // light blue
    {180, 30, 40, 0.40f, 0.65f, 0.02f, 0.10f},    // red
    {110, 30, 45, 0.35f, 0.60f, 0.02f, 0.10f},    // maroon
    {40, 110, 60, 0.35f, 0.60f, 0.02f, 0.10f},    // green
    {110, 110, 60, 0.35f, 0.55f, 0.02f, 0.10f},   // olive
    {230, 200, 60, 0.45f, 0.70f, 0.02f, 0.10f},   // yellow
    {230, 120, 40, 0.45f, 0.70f, 0.02f, 0.10f},   // orange
    {230, 150, 170, 0.45f, 0.70f, 0.02f, 0.10f},  // pink
    {100, 60, 130, 0.35f, 0.60f, 0.02f, 0.10f},   // purple
    {30, 120, 120, 0.35f, 0.60f, 0.02f, 0.10f},   // teal
    {110, 75, 50, 0.30f, 0.55f, 0.02f, 0.12f},    // brown
    {150, 170, 150, 0.40f, 0.60f, 0.30f, 0.50f},  // sage knit sweater
    {200, 185, 160, 0.45f, 0.65f, 0.30f, 0.50f},  // oatmeal knit sweater
};

// Denim carries a visible twill: a texture amplitude the colour features can pick up.
constexpr Swatch kTrouserPalette[] = {
    {60, 80, 120, 0.30f, 0.50f, 0.30f, 0.45f},    // mid denim
    {60, 80, 120, 0.30f, 0.50f, 0.30f, 0.45f},    // mid denim (most common)
    {35, 45, 70, 0.25f, 0.45f, 0.30f, 0.45f},     // dark denim
    {110, 140, 180, 0.35f, 0.55f, 0.30f, 0.45f},  // light denim
    kBlackCloth,
    kBlackCloth,
    {95, 95, 100, 0.30f, 0.50f, 0.05f, 0.15f},    // grey
    {170, 150, 110, 0.40f, 0.60f, 0.05f, 0.15f},  // khaki
    {30, 40, 80, 0.25f, 0.45f, 0.05f, 0.15f},     // navy chinos
    {95, 65, 45, 0.30f, 0.50f, 0.05f, 0.15f},     // brown corduroy
    {210, 190, 160, 0.45f, 0.65f, 0.05f, 0.15f},  // beige
};

constexpr Swatch kJacketPalette[] = {
    {25, 22, 20, 0.10f, 0.25f, 0.02f, 0.08f, 0.45f, 0.70f},  // black leather
    {90, 55, 35, 0.20f, 0.35f, 0.02f, 0.08f, 0.40f, 0.65f},  // brown leather
    kBlackCloth,
    {30, 40, 80, 0.25f, 0.45f, 0.05f, 0.15f, 0.05f, 0.25f},    // navy nylon
    {80, 85, 60, 0.30f, 0.50f, 0.05f, 0.15f, 0.05f, 0.20f},    // olive parka
    {95, 95, 100, 0.30f, 0.50f, 0.05f, 0.15f, 0.05f, 0.20f},   // grey
    {180, 160, 120, 0.40f, 0.60f, 0.05f, 0.15f, 0.0f, 0.10f},  // beige trench
    {160, 35, 40, 0.40f, 0.60f, 0.05f, 0.15f, 0.10f, 0.30f},   // red windbreaker
    {60, 80, 120, 0.30f, 0.50f, 0.30f, 0.45f},                 // denim jacket
};

// Knit: the strongest texture of all garments, which is part of why a cardigan is not a jacket.
constexpr Swatch kCardiganPalette[] = {
    {120, 120, 125, 0.35f, 0.55f, 0.40f, 0.60f},  // grey
    {200, 185, 160, 0.45f, 0.65f, 0.40f, 0.60f},  // beige
    {30, 40, 80, 0.25f, 0.45f, 0.40f, 0.60f},     // navy
    {110, 30, 45, 0.35f, 0.55f, 0.40f, 0.60f},    // burgundy
    {40, 80, 50, 0.30f, 0.50f, 0.40f, 0.60f},     // bottle green
    {235, 230, 215, 0.55f, 0.75f, 0.40f, 0.60f},  // cream
    {22, 22, 24, 0.04f, 0.12f, 0.40f, 0.60f},     // black
};

constexpr Swatch kShoePalette[] = {
    {20, 20, 20, 0.05f, 0.20f, 0.02f, 0.10f, 0.20f, 0.50f},     // black leather
    {240, 240, 240, 0.55f, 0.75f, 0.02f, 0.10f, 0.05f, 0.20f},  // white trainers
    {90, 60, 40, 0.20f, 0.40f, 0.02f, 0.10f, 0.20f, 0.45f},     // brown leather
    {110, 110, 115, 0.30f, 0.50f, 0.05f, 0.15f, 0.05f, 0.15f},  // grey trainers
    {30, 40, 80, 0.25f, 0.45f, 0.05f, 0.15f, 0.05f, 0.15f},     // navy canvas
};

// Monk Skin Tone scale (Monk 2019), tones 1-10, sRGB swatches as published. The swatches are
// display colours, brighter than skin's reflectance, so they are scaled down. Skin reflects near
// infrared well for every tone (melanin absorbs little there), decreasing slowly with the tone.
constexpr int kMonkTones[10][3] = {
    {246, 237, 228}, {243, 231, 219}, {247, 234, 208}, {234, 218, 186}, {215, 189, 150},
    {160, 126, 86},  {130, 92, 67},   {96, 65, 52},    {58, 49, 42},    {41, 36, 32}};
constexpr float kSkinReflectanceScale = 0.8f;

Material DrawSkin(const std::vector<double>& tone_weights, Rng& rng, double& monk_tone) {
  const int tone = tone_weights.empty() ? rng.Index(10) : DrawWeighted(tone_weights, rng);
  // A continuous tone between two anchors: real skin is not ten discrete colours.
  const int next = std::min(tone + 1, 9);
  const float t = UniformF(rng, 0.0f, 1.0f);
  Material skin;
  for (int c = 0; c < 3; ++c) {
    const float a = SrgbToLinear(kMonkTones[tone][c]);
    const float b = SrgbToLinear(kMonkTones[next][c]);
    skin.albedo[c] = kSkinReflectanceScale * (a + t * (b - a));
  }
  monk_tone = 1.0 + std::min(static_cast<double>(tone) + static_cast<double>(t), 9.0);
  const float position = (static_cast<float>(tone) + t) / 9.0f;  // 0 lightest .. 1 darkest
  skin.ir_reflectance = 0.6f - 0.2f * std::min(position, 1.0f) + UniformF(rng, -0.02f, 0.02f);
  skin.specular = UniformF(rng, 0.05f, 0.15f);
  skin.texture = UniformF(rng, 0.02f, 0.06f);
  return skin;
}

// Fabric dyed to look like skin: a T-shirt or shorts near the wearer's own tone, the hard case for
// the skin-colour cues that reveal short sleeves and shorts.
Material SkinLike(const Material& skin, Rng& rng) {
  Material m;
  for (int c = 0; c < 3; ++c) m.albedo[c] = skin.albedo[c] * UniformF(rng, 0.92f, 1.08f);
  m.albedo = m.albedo.cwiseMin(1.0f);
  m.ir_reflectance = UniformF(rng, 0.40f, 0.60f);
  m.texture = UniformF(rng, 0.02f, 0.10f);
  return m;
}

// Black hair reflects almost no near infrared, so real Kinects lose it in depth: the head then
// looks bald in the point cloud.
constexpr Swatch kBlackHair{22, 18, 16, 0.03f, 0.06f, 0.20f, 0.40f, 0.10f, 0.25f};
constexpr Swatch kHairPalette[] = {
    {60, 40, 30, 0.08f, 0.14f, 0.20f, 0.40f, 0.10f, 0.25f},     // dark brown
    {60, 40, 30, 0.08f, 0.14f, 0.20f, 0.40f, 0.10f, 0.25f},     // dark brown (most common)
    {105, 70, 45, 0.15f, 0.25f, 0.20f, 0.40f, 0.10f, 0.25f},    // brown
    {105, 70, 45, 0.15f, 0.25f, 0.20f, 0.40f, 0.10f, 0.25f},    // brown
    {190, 155, 100, 0.30f, 0.45f, 0.20f, 0.40f, 0.10f, 0.25f},  // blond
    {140, 60, 30, 0.25f, 0.35f, 0.20f, 0.40f, 0.10f, 0.25f},    // red
};
constexpr Swatch kGreyHair{175, 172, 165, 0.40f, 0.55f, 0.20f, 0.40f, 0.10f, 0.25f};

Material DrawHairColour(int age, double black_hair, Rng& rng) {
  // Greying is an age effect; before fifty it is rare enough to leave out.
  if (age >= 50 && rng.Bernoulli(0.6)) return FromSwatch(kGreyHair, rng);
  if (rng.Bernoulli(black_hair)) return FromSwatch(kBlackHair, rng);
  return DrawSwatch(kHairPalette, rng);
}

// ---------------------------------------------------------------------------------------------
// Body

// Stature of a child as a share of the adult's (CDC 2000 growth charts, 50th percentile, rounded
// as remembered): the SRL ages include a 4- and a 13-year-old.
double GrowthFactor(int age, Sex sex) {
  static constexpr double kMale[] = {0.50, 0.58, 0.66, 0.73, 0.80, 0.86, 0.93, 0.98, 1.0};
  static constexpr double kFemale[] = {0.53, 0.62, 0.71, 0.79, 0.86, 0.93, 0.98, 1.0, 1.0};
  const double* curve = sex == Sex::kMale ? kMale : kFemale;
  const double x = std::clamp((age - 2) / 2.0, 0.0, 8.0);  // anchors at ages 2, 4, ..., 18
  const int i = std::min(static_cast<int>(x), 7);
  return curve[i] + (x - i) * (curve[i + 1] - curve[i]);
}

double DrawMeasure(const Measure& m, double z_stature, double rho, Rng& rng) {
  // Clamped at 3 sd: the far tails of a normal would give bodies nobody has.
  const double z =
      std::clamp(rho * z_stature + std::sqrt(1.0 - rho * rho) * rng.Normal(), -3.0, 3.0);
  return m.mean + m.sd * z;
}

BodyShape DrawShape(const Anthropometry& a, int age, Sex sex, Rng& rng) {
  const double z0 = std::clamp(rng.Normal(), -3.0, 3.0);
  const double rho = std::clamp(a.stature_correlation, -1.0, 1.0);
  BodyShape s;
  s.stature = a.stature.mean + a.stature.sd * z0;
  s.shoulder_width = DrawMeasure(a.shoulder_width, z0, rho, rng);
  s.hip_width = DrawMeasure(a.hip_width, z0, rho, rng);
  s.chest_depth = DrawMeasure(a.chest_depth, z0, rho, rng);
  s.chest_circumference = DrawMeasure(a.chest_circumference, z0, rho, rng);
  s.waist_circumference = DrawMeasure(a.waist_circumference, z0, rho, rng);
  const double g = GrowthFactor(age, sex);
  for (double* v : {&s.stature, &s.shoulder_width, &s.hip_width, &s.chest_depth,
                    &s.chest_circumference, &s.waist_circumference}) {
    *v = std::max(*v * g, 0.01);
  }
  return s;
}

// Adults standing at ease place their heel centres 17 cm apart and turn their feet 14 degrees
// apart (McIlroy and Maki 1997); the spreads over persons are estimates (docs/accuracy.md,
// Stance). Children's stances shrink with their bodies.
Stance DrawStance(int age, Sex sex, Rng& rng) {
  Stance s;
  const double apart = rng.Normal(0.17, 0.04);
  s.feet_apart = std::clamp(apart, 0.05, 0.35) * GrowthFactor(age, sex);
  const double toe_out = rng.Normal(7.0, 4.0);
  s.toe_out = std::clamp(toe_out, -5.0, 20.0) * std::numbers::pi / 180.0;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Hair: lengths are metres below the head top at the back; the shoulders are ~0.28 m down.

struct Hair {
  HairStyle style = HairStyle::kShort;
  double length = 0.12;
};

Hair DrawHair(int long_hair, bool medium, Sex sex, int age, Rng& rng) {
  if (medium) {
    // Chin to shoulder: annotators read it either way. The truth still shifts the length a little
    // so that it is not pure noise for a classifier.
    return {HairStyle::kMedium, long_hair ? rng.Uniform(0.235, 0.27) : rng.Uniform(0.20, 0.235)};
  }
  if (long_hair) {
    if (rng.Bernoulli(0.3)) return {HairStyle::kPonytail, rng.Uniform(0.30, 0.45)};
    return {HairStyle::kLong, rng.Uniform(0.30, 0.55)};
  }
  const double bald = age >= 35 ? 0.08 : 0.01;
  if (sex == Sex::kMale && rng.Bernoulli(bald)) return {HairStyle::kBald, 0.0};
  return {HairStyle::kShort, rng.Uniform(0.06, 0.16)};
}

// ---------------------------------------------------------------------------------------------
// Subjects and persons

struct Subject {
  std::string name;
  Sex sex = Sex::kFemale;
  int age = 25;
  BodyShape shape;
  Stance stance;
  Material skin, hair;
  double skin_tone = 1.0;
  Hair hair_style;
  bool medium_hair = false;
  bool glasses = false;
  Truth first_truth;  // the attributes of the subject's first recording
};

std::string Numbered(const std::string& prefix, int number) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%03d", number);
  return prefix + digits;
}

// "person_" -> "subject_", "demo_person_" -> "demo_subject_", anything else gets "subject_" added.
std::string SubjectPrefix(const std::string& code_prefix) {
  const std::string person = "person_";
  if (code_prefix.ends_with(person)) {
    return code_prefix.substr(0, code_prefix.size() - person.size()) + "subject_";
  }
  return code_prefix + "subject_";
}

int DrawAge(const PopulationOptions& o, Rng& rng) {
  if (o.age_values.empty()) return 30;
  return o.age_values[static_cast<size_t>(DrawWeighted(o.age_weights, rng))];
}

Subject DrawSubject(const PopulationOptions& o, int number, uint64_t seed) {
  Rng rng(SeedFor(seed, {kSubjectStream, static_cast<uint64_t>(number)}));
  Subject s;
  s.name = Numbered(SubjectPrefix(o.code_prefix), number);
  s.first_truth = DrawTruth(o.table, {}, rng);
  s.sex = ValueOr(s.first_truth, "gender", 0.5, rng) ? Sex::kMale : Sex::kFemale;
  const bool male = s.sex == Sex::kMale;
  s.age = DrawAge(o, rng);
  s.shape = DrawShape(male ? o.male : o.female, s.age, s.sex, rng);
  s.skin = DrawSkin(o.skin_tones, rng, s.skin_tone);
  // Without long_hair in the table, the SRL rates by sex (4 of 68 men, 66 of 69 women) stand in.
  const int long_hair = ValueOr(s.first_truth, "long_hair", male ? 0.06 : 0.95, rng);
  s.first_truth.emplace("long_hair", long_hair);  // no-op when the table has it
  s.medium_hair = rng.Bernoulli(o.ambiguity.medium_hair);
  s.hair_style = DrawHair(long_hair, s.medium_hair, s.sex, s.age, rng);
  s.hair = DrawHairColour(s.age, o.black_hair, rng);
  s.glasses = rng.Bernoulli(o.glasses[male ? 1 : 0]);
  // A stream of its own, so that the draws above stay those of populations drawn before stances.
  Rng stance_rng(SeedFor(seed, {kStanceStream, static_cast<uint64_t>(number)}));
  s.stance = DrawStance(s.age, s.sex, stance_rng);
  return s;
}

// Which subjects are recorded a second time (distinct, in subject order).
std::vector<int> RepeatedSubjects(int subjects, int repeats, uint64_t seed) {
  std::vector<int> order(static_cast<size_t>(subjects));
  std::iota(order.begin(), order.end(), 0);
  Rng rng(SeedFor(seed, {kRepeatStream}));
  for (int i = 0; i < repeats; ++i) {
    const int j = i + rng.Index(subjects - i);
    std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(j)]);
  }
  order.resize(static_cast<size_t>(repeats));
  std::sort(order.begin(), order.end());
  return order;
}

void DressLegs(Appearance& a, int long_trousers, Sex sex, const Ambiguity& amb,
               std::set<std::string>& ambiguous, Rng& rng) {
  if (rng.Bernoulli(amb.three_quarter_trousers)) {
    a.lower = LowerGarment::kThreeQuarterTrousers;
    a.trouser_length = long_trousers ? rng.Uniform(0.75, 0.82) : rng.Uniform(0.65, 0.75);
    ambiguous.insert("long_trousers");
  } else if (long_trousers) {
    a.lower = LowerGarment::kLongTrousers;
    a.trouser_length = 1.0;
  } else if (sex == Sex::kFemale && rng.Bernoulli(amb.long_skirt)) {
    // Not trousers (label 0) but the legs are covered: looks like the positive class.
    a.lower = LowerGarment::kLongSkirt;
    a.trouser_length = rng.Uniform(0.85, 0.95);
    ambiguous.insert("long_trousers");
  } else if (sex == Sex::kFemale && rng.Bernoulli(0.5)) {
    a.lower = LowerGarment::kSkirt;
    a.trouser_length = rng.Uniform(0.35, 0.55);
  } else {
    a.lower = LowerGarment::kShorts;
    a.trouser_length = rng.Uniform(0.25, 0.45);
  }
}

// Jackets range from a blazer or rain jacket barely thicker than a shirt to a padded parka, and are
// worn open as often as closed (docs/accuracy.md, The jacket and the fits). Kinds and shares: light
// 50% (0.5-1.5 cm, hem at 0.44-0.50 of the stature, half of them cut to the waist), medium 35%
// (denim, leather, fleece: 1-2 cm, hem 0.46-0.51, a third cut to the waist), padded 15% (2.5-4 cm,
// hem 0.40-0.46, straight); 55% open, by 4-12 cm each side.
void DrawJacketCut(Appearance& a, Rng& rng) {
  struct Kind {
    double share, thin, thick, hem_low, hem_high, fitted;
  };
  static constexpr Kind kKinds[] = {{0.5, 0.005, 0.015, 0.44, 0.50, 0.5},
                                    {0.35, 0.01, 0.02, 0.46, 0.51, 1.0 / 3.0},
                                    {0.15, 0.025, 0.04, 0.40, 0.46, 0.0}};
  std::vector<double> shares;
  for (const Kind& k : kKinds) shares.push_back(k.share);
  const Kind& kind = kKinds[static_cast<size_t>(DrawWeighted(shares, rng))];
  a.jacket_thickness = rng.Uniform(kind.thin, kind.thick);
  a.jacket_opening = rng.Bernoulli(0.55) ? rng.Uniform(0.04, 0.12) : 0.0;
  a.jacket_hem = rng.Uniform(kind.hem_low, kind.hem_high);
  a.jacket_fitted = rng.Bernoulli(kind.fitted);
}

// Fits: a quarter tight, half regular, a quarter loose (a sweater or hoodie over the torso, wide
// trousers), in metres off the skin (docs/accuracy.md, Fits).
void DrawFits(Appearance& a, Rng& rng) {
  static constexpr double kShares[] = {0.25, 0.5, 0.25};
  static constexpr double kTop[][2] = {{0.005, 0.01}, {0.012, 0.02}, {0.025, 0.04}};
  static constexpr double kTrousers[][2] = {{0.004, 0.008}, {0.012, 0.02}, {0.025, 0.04}};
  const std::vector<double> shares(std::begin(kShares), std::end(kShares));
  const int top = DrawWeighted(shares, rng);
  a.top_ease = rng.Uniform(kTop[top][0], kTop[top][1]);
  const int trousers = DrawWeighted(shares, rng);
  a.trouser_ease = rng.Uniform(kTrousers[trousers][0], kTrousers[trousers][1]);
}

void DressLayers(Appearance& a, int long_sleeves, int jacket, const Ambiguity& amb,
                 std::set<std::string>& ambiguous, Rng& rng) {
  // A jacket without long sleeves (two SRL persons) is a gilet or one with the sleeves pushed up:
  // sleeve_length applies to the outermost layer. Where sleeves end between elbow and wrist the
  // forearm shows either way (docs/accuracy.md, Sleeves between elbow and wrist).
  if (rng.Bernoulli(amb.three_quarter_sleeves)) {
    a.sleeve_length = long_sleeves ? rng.Uniform(0.6, 0.8) : rng.Uniform(0.45, 0.6);
    ambiguous.insert("long_sleeves");
  } else {
    a.sleeve_length = long_sleeves ? 1.0 : rng.Uniform(0.15, 0.35);
  }
  if (jacket) {
    a.outer_layer = OuterLayer::kJacket;
    DrawJacketCut(a, rng);
  } else if (long_sleeves && rng.Bernoulli(amb.cardigan)) {
    a.outer_layer = OuterLayer::kCardigan;
    ambiguous.insert("jacket");
  } else {
    a.outer_layer = OuterLayer::kNone;
  }
}

void ColourClothes(Appearance& a, double skin_like, Rng& rng) {
  a.top = rng.Bernoulli(skin_like) ? SkinLike(a.skin, rng) : DrawSwatch(kTopPalette, rng);
  if (rng.Bernoulli(skin_like)) {
    a.bottom = SkinLike(a.skin, rng);
  } else if (a.lower == LowerGarment::kLongTrousers ||
             a.lower == LowerGarment::kThreeQuarterTrousers || rng.Bernoulli(0.5)) {
    a.bottom = DrawSwatch(kTrouserPalette, rng);
  } else {
    a.bottom = DrawSwatch(kTopPalette, rng);  // summer shorts and skirts come in any colour
  }
  if (a.outer_layer == OuterLayer::kJacket) a.outer = DrawSwatch(kJacketPalette, rng);
  if (a.outer_layer == OuterLayer::kCardigan) a.outer = DrawSwatch(kCardiganPalette, rng);
  a.shoes = DrawSwatch(kShoePalette, rng);
}

// ---------------------------------------------------------------------------------------------
// Garment patterns (docs/accuracy.md, Garment patterns)

// Shares of pedestrians' upper and lower clothing labelled striped, with a logo, plaid or spliced
// (colour-blocked), and with striped or patterned lower garments, in PA-100K's train and
// validation images (Liu et al. 2017; the positive ratios its users weight their losses with).
// The labels may overlap; each garment here carries one pattern at most.
constexpr double kUpperStripes = 0.0495, kUpperPrint = 0.1510, kUpperChecks = 0.1078;
constexpr double kUpperBlocks = 0.0419;
constexpr double kLowerStripes = 0.0047, kLowerChecks = 0.0169;

// A second colour from the palette, other than the garment's own.
template <size_t N>
Eigen::Vector3f SecondColour(const Swatch (&palette)[N], const Material& base, Rng& rng) {
  for (;;) {
    const Material m = DrawSwatch(palette, rng);
    if ((m.albedo - base.albedo).cwiseAbs().maxCoeff() > 0.1f) return m.albedo;
  }
}

// Sizes are typical of the garments, not measured: stripes repeat every 1-4 cm (a Breton
// shirt's every 2-3 cm), checks every 3-10 cm, a chest print spans 10-24 cm across and 10-20 cm
// up from about two thirds of the stature, a colour block's seam lies across the chest.
GarmentPattern DrawUpperPattern(const Material& base, double stature, Rng& rng) {
  GarmentPattern g;
  const std::vector<double> shares = {
      1.0 - kUpperStripes - kUpperPrint - kUpperChecks - kUpperBlocks, kUpperStripes, kUpperPrint,
      kUpperChecks, kUpperBlocks};
  static constexpr Pattern kKinds[] = {Pattern::kPlain, Pattern::kHorizontalStripes,
                                       Pattern::kPrint, Pattern::kChecks, Pattern::kBlocks};
  g.kind = kKinds[static_cast<size_t>(DrawWeighted(shares, rng))];
  if (g.kind == Pattern::kPlain) return g;
  g.albedo = SecondColour(kTopPalette, base, rng);
  const auto scale = static_cast<float>(stature / 1.7);
  switch (g.kind) {
    case Pattern::kHorizontalStripes:
      g.period = UniformF(rng, 0.01f, 0.04f);
      g.duty = UniformF(rng, 0.3f, 0.5f);
      break;
    case Pattern::kChecks:
      g.period = UniformF(rng, 0.03f, 0.10f);
      g.duty = UniformF(rng, 0.3f, 0.5f);
      break;
    case Pattern::kPrint:
      g.half_width = scale * UniformF(rng, 0.05f, 0.12f);
      g.bottom = static_cast<float>(stature) * UniformF(rng, 0.62f, 0.67f);
      g.top = g.bottom + scale * UniformF(rng, 0.10f, 0.20f);
      break;
    default:  // blocks
      g.bottom = static_cast<float>(stature) * UniformF(rng, 0.68f, 0.78f);
  }
  return g;
}

// Lower garments: pinstripes every 1-4 cm, checks as on the upper body.
GarmentPattern DrawLowerPattern(const Material& base, Rng& rng) {
  GarmentPattern g;
  const std::vector<double> shares = {1.0 - kLowerStripes - kLowerChecks, kLowerStripes,
                                      kLowerChecks};
  const int kind = DrawWeighted(shares, rng);
  if (kind == 0) return g;
  g.kind = kind == 1 ? Pattern::kVerticalStripes : Pattern::kChecks;
  g.albedo = SecondColour(kTrouserPalette, base, rng);
  g.period = kind == 1 ? UniformF(rng, 0.01f, 0.04f) : UniformF(rng, 0.03f, 0.10f);
  g.duty = kind == 1 ? UniformF(rng, 0.1f, 0.2f) : UniformF(rng, 0.3f, 0.5f);
  return g;
}

// From a stream of its own, so that the rest of every person is what it was without patterns.
void DrawPatterns(Appearance& a, double stature, uint64_t seed, int number) {
  Rng rng(SeedFor(seed, {kPatternStream, static_cast<uint64_t>(number)}));
  a.top.pattern = DrawUpperPattern(a.top, stature, rng);
  a.bottom.pattern = DrawLowerPattern(a.bottom, rng);
  if (a.outer_layer != OuterLayer::kNone) a.outer.pattern = DrawUpperPattern(a.outer, stature, rng);
}

std::set<std::string> OnlyTableAttributes(const std::set<std::string>& names, const Truth& truth) {
  std::set<std::string> kept;
  for (const auto& name : names) {
    if (truth.count(name)) kept.insert(name);
  }
  return kept;
}

PersonSpec DrawPerson(const PopulationOptions& o, const Subject& s, bool repeat, int number,
                      uint64_t seed) {
  Rng rng(SeedFor(seed, {kPersonStream, static_cast<uint64_t>(number)}));
  Truth truth = s.first_truth;
  if (repeat) {
    Truth fixed;
    for (const char* name : kSubjectAttributes) {
      if (const auto found = s.first_truth.find(name); found != s.first_truth.end()) {
        fixed[name] = found->second;
      }
    }
    truth = DrawTruth(o.table, fixed, rng);
  }
  PersonSpec p;
  p.code = Numbered(o.code_prefix, number);
  p.subject = s.name;
  p.sex = s.sex;
  p.age = s.age;
  p.shape = s.shape;
  p.stance = s.stance;
  Appearance& a = p.appearance;
  a.skin = s.skin;
  a.skin_tone = s.skin_tone;
  a.hair = s.hair;
  a.hair_style = s.hair_style.style;
  a.hair_length = s.hair_style.length;
  a.glasses = s.glasses;
  a.hat = rng.Bernoulli(o.hat[s.sex == Sex::kMale ? 1 : 0]);
  std::set<std::string> ambiguous;
  if (s.medium_hair) ambiguous.insert("long_hair");
  DressLayers(a, ValueOr(truth, "long_sleeves", 0.45, rng), ValueOr(truth, "jacket", 0.15, rng),
              o.ambiguity, ambiguous, rng);
  DressLegs(a, ValueOr(truth, "long_trousers", 0.8, rng), s.sex, o.ambiguity, ambiguous, rng);
  ColourClothes(a, o.skin_like_clothes, rng);
  DrawFits(a, rng);
  DrawPatterns(a, p.shape.stature, seed, number);
  for (const auto& name : o.table.attributes) p.attributes[name] = truth.at(name);
  p.ambiguous = OnlyTableAttributes(ambiguous, p.attributes);
  return p;
}

void Check(const PopulationOptions& o) {
  if (o.persons < 1) throw std::invalid_argument("population: persons must be at least 1");
  if (o.subjects < 1 || o.subjects > o.persons || 2 * o.subjects < o.persons) {
    throw std::invalid_argument("population: subjects must be in [persons / 2, persons]");
  }
  double total = 0.0;
  for (const auto& cell : o.table.cells) {
    if (cell.pattern.size() != o.table.attributes.size() ||
        cell.pattern.find_first_not_of("01") != std::string::npos || cell.weight < 0.0) {
      throw std::invalid_argument("population: bad attribute table cell '" + cell.pattern + "'");
    }
    total += cell.weight;
  }
  if (!(total > 0.0)) throw std::invalid_argument("population: attribute table has no weight");
  if (!o.skin_tones.empty() && o.skin_tones.size() != 10) {
    throw std::invalid_argument("population: skin_tones needs one weight per Monk tone (10)");
  }
  if (o.age_values.size() != o.age_weights.size()) {
    throw std::invalid_argument("population: age values and weights differ in length");
  }
}

}  // namespace

std::vector<PersonSpec> DrawPopulation(const PopulationOptions& options, uint64_t seed) {
  Check(options);
  std::vector<Subject> subjects;
  subjects.reserve(static_cast<size_t>(options.subjects));
  for (int i = 0; i < options.subjects; ++i) subjects.push_back(DrawSubject(options, i + 1, seed));

  std::vector<PersonSpec> persons;
  persons.reserve(static_cast<size_t>(options.persons));
  for (const Subject& s : subjects) {
    persons.push_back(DrawPerson(options, s, false, static_cast<int>(persons.size()) + 1, seed));
  }
  // Second recordings come after all first ones, as a later recording day would.
  for (int i : RepeatedSubjects(options.subjects, options.persons - options.subjects, seed)) {
    persons.push_back(DrawPerson(options, subjects[static_cast<size_t>(i)], true,
                                 static_cast<int>(persons.size()) + 1, seed));
  }
  return persons;
}

}  // namespace tessera::synth
