// What each box of a pallet stands on, for the box details of a picture.
#pragma once

#include <string>
#include <vector>

#include "planner/plan.h"

namespace palletplan::render {

struct Support {
  double fraction = 0;   // share of the base area resting on something, [0, 1]
  int boxes = 0;         // boxes it stands on
  bool on_deck = false;  // its base is on the deck
};

// Per placement: the share of its base that lies on the deck (base z within
// kSupportGapMm of 0) or on the tops of other boxes within kSupportGapMm of
// its base, and on how many boxes. Overlaps are summed (boxes do not
// overlap in a valid plan). O(n log n + contacts).
inline constexpr int64_t kSupportGapMm = 1;
std::vector<Support> ComputeSupport(const std::vector<Placement>& placements);

// "100 % on the deck", "83 % on 2 boxes", "0 % (floating)".
std::string SupportText(const Support& s);

}  // namespace palletplan::render
