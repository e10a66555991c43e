#pragma once

#include <map>
#include <set>
#include <string>

#include "core/synth/primitives.h"

namespace tessera::synth {

enum class Sex { kFemale, kMale };

// Body measurements of one person, metres (drawn per sex from anthropometric tables, population.h).
struct BodyShape {
  double stature = 1.70;         // floor to head top, standing
  double shoulder_width = 0.39;  // biacromial breadth
  double hip_width = 0.35;       // bitrochanteric / hip breadth
  double chest_depth = 0.24;     // front to back at the chest
  double chest_circumference = 0.96;
  double waist_circumference = 0.85;
};

// How a person stands still (a habit of the human, not of the clothes): the heel centres' distance
// and each foot's turn outwards (docs/accuracy.md, Stance).
struct Stance {
  double feet_apart = 0.17;  // metres, heel centre to heel centre
  double toe_out = 0.12;     // radians, each foot
};

enum class HairStyle { kBald, kShort, kMedium, kLong, kPonytail };
enum class LowerGarment { kLongTrousers, kThreeQuarterTrousers, kShorts, kSkirt, kLongSkirt };
enum class OuterLayer { kNone, kJacket, kCardigan };

// How a person is dressed and coloured. Lengths are fractions so they scale with the body.
struct Appearance {
  Material skin;
  Material hair;
  Material top;     // shirt / T-shirt / sweater
  Material bottom;  // trousers, shorts or skirt
  Material outer;   // jacket or cardigan when outer != kNone
  Material shoes;
  HairStyle hair_style = HairStyle::kShort;
  double hair_length = 0.12;   // metres below the head top that the hair reaches at the back
  double sleeve_length = 1.0;  // share of the arm (shoulder to wrist) covered: 1 long, ~0.2 short
  LowerGarment lower = LowerGarment::kLongTrousers;
  double trouser_length = 1.0;  // share of the leg (hip to ankle) covered
  OuterLayer outer_layer = OuterLayer::kNone;
  // A jacket's stand-off from the shirt (fabric and loft, metres) and the half-width of its open
  // front (0: closed).
  double jacket_thickness = 0.035;
  double jacket_opening = 0.045;
  double jacket_hem = 0.44;    // the hem's height, share of the stature
  bool jacket_fitted = false;  // follows the waist in (a blazer) rather than hanging straight
  // How far the top and the trousers stand off the skin (fabric and the garment's ease, metres):
  // tight, regular or loose fits (docs/accuracy.md, Fits).
  double top_ease = 0.015;
  double trouser_ease = 0.015;
  bool glasses = false;
  bool hat = false;
  // Where the skin lies on the Monk Skin Tone scale, 1 (lightest) to 10 (darkest), continuous.
  double skin_tone = 1.0;
};

// One synthetic person: a human (subject) in one set of clothes, as docs/design.md's Persons define
// it.
struct PersonSpec {
  std::string code;     // e.g. "demo_person_001"
  std::string subject;  // the human; persons recorded twice in other clothes share it
  Sex sex = Sex::kFemale;
  int age = 25;
  BodyShape shape;
  Stance stance;
  Appearance appearance;
  // True attributes, docs/design.md names (gender: 1 = male), 0 or 1: the ground truth.
  std::map<std::string, int> attributes;
  // Attributes whose truth a human annotator could reasonably read either way (medium hair, 3/4
  // trousers, cardigan): the simulated annotators disagree mostly here.
  std::set<std::string> ambiguous;
};

}  // namespace tessera::synth
