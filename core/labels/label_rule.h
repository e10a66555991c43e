#pragma once

namespace tessera {

// Label codes everywhere (docs/design.md, Labels).
inline constexpr int kLabelYes = 1;
inline constexpr int kLabelNo = 0;
inline constexpr int kLabelTooFewVotes = -1;
inline constexpr int kLabelTie = -2;

// The majority of the yes/no votes, needing at least `min_votes` of them; `unsure` votes are not
// passed in because they never decide.
inline int MajorityLabel(int yes, int no, int min_votes = 2) {
  if (yes + no < min_votes) return kLabelTooFewVotes;
  if (yes == no) return kLabelTie;
  return yes > no ? kLabelYes : kLabelNo;
}

}  // namespace tessera
