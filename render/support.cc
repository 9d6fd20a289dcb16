#include "render/support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace palletplan::render {

std::vector<Support> ComputeSupport(const std::vector<Placement>& placements) {
  std::multimap<int64_t, int> by_top;  // top z -> placement
  for (int i = 0; i < static_cast<int>(placements.size()); ++i) {
    by_top.emplace(placements[i].box.max_z(), i);
  }
  std::vector<Support> out(placements.size());
  for (int i = 0; i < static_cast<int>(placements.size()); ++i) {
    const Box& b = placements[i].box;
    Support& s = out[i];
    if (std::abs(b.z) <= kSupportGapMm) {
      s.on_deck = true;
      s.fraction = 1;
      continue;
    }
    int64_t area = 0;
    for (auto it = by_top.lower_bound(b.z - kSupportGapMm);
         it != by_top.end() && it->first <= b.z + kSupportGapMm; ++it) {
      if (it->second == i) continue;
      const int64_t overlap = FootprintOverlap(b, placements[it->second].box);
      if (overlap > 0) {
        area += overlap;
        ++s.boxes;
      }
    }
    s.fraction = b.base_area() > 0 ? std::min(1.0, static_cast<double>(area) / b.base_area()) : 0;
  }
  return out;
}

std::string SupportText(const Support& s) {
  if (s.on_deck) return "100 % on the deck";
  char buf[64];
  if (s.boxes == 0) return "0 % (floating)";
  std::snprintf(buf, sizeof buf, "%.0f %% on %d box%s", 100 * s.fraction, s.boxes,
                s.boxes == 1 ? "" : "es");
  return buf;
}

}  // namespace palletplan::render
