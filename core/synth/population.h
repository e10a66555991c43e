#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/synth/person.h"

namespace tessera::synth {

// Joint distribution of the binary attributes: one weight per combination that occurs (the counts
// of the real SRL labels, docs/design.md's names). `pattern` has one '0'/'1' per attribute, in
// order.
struct AttributeTable {
  std::vector<std::string>
      attributes;  // e.g. gender, long_hair, long_sleeves, long_trousers, jacket
  struct Cell {
    std::string pattern;
    double weight = 0.0;
  };
  std::vector<Cell> cells;
};

// Normal distribution of one body measurement, metres.
struct Measure {
  double mean = 0.0;
  double sd = 0.0;
};

// Per sex. Measurements other than stature are drawn correlated with it (coefficient
// `stature_correlation`), so that a tall person is broad on average, as real bodies are.
struct Anthropometry {
  Measure stature, shoulder_width, hip_width, chest_depth, chest_circumference, waist_circumference;
  double stature_correlation = 0.4;
};

// How often the cases that annotators read either way occur (per person with the attribute drawn
// either way): medium-length hair, 3/4 trousers, 3/4 or pushed-up sleeves, a cardigan instead of a
// jacket.
struct Ambiguity {
  double medium_hair = 0.12;
  double three_quarter_trousers = 0.08;
  // Sleeves ending between the elbow and the wrist: 3/4 sleeves or long ones rolled or pushed up
  // (label 1, 0.6-0.8 of the arm), elbow-length ones (label 0, 0.45-0.6).
  double three_quarter_sleeves = 0.10;
  double cardigan = 0.10;
  // Added: share of women without long trousers who wear an ankle-length skirt (label 0, legs
  // covered like the positive class).
  double long_skirt = 0.05;
};

struct PopulationOptions {
  int persons = 40;
  int subjects = 40;  // persons - subjects humans are recorded a second time in other clothes
  std::string code_prefix = "person_";  // codes are prefix + 3-digit number: person_001
  AttributeTable table;
  Anthropometry male, female;
  Ambiguity ambiguity;
  std::vector<int> age_values;  // empirical age histogram
  std::vector<double> age_weights;
  std::array<double, 2> glasses{0.07, 0.41};  // P(glasses) for female, male
  std::array<double, 2> hat{0.0, 0.044};
  // Weights of the ten Monk Skin Tone swatches, lightest first; empty: all equally likely.
  std::vector<double> skin_tones;
  double black_hair = 0.45;         // share of persons with black hair
  double skin_like_clothes = 0.08;  // share of bottoms/tops in skin-like tones
};

// Draws the persons: attributes jointly from the table, body shape from the sex's anthropometry,
// appearance (hair, clothes, colours, skin tone across the human range) consistent with the
// attributes. Persons of a shared subject keep sex, body, skin and hair and change clothes.
// Deterministic for the seed.
std::vector<PersonSpec> DrawPopulation(const PopulationOptions& options, uint64_t seed);

}  // namespace tessera::synth
