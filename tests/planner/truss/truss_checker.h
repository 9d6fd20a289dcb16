// Independent checker of a truss plan: recomputes every rule of Azam §3.3 /
// §3.5 from the job and the plan's boxes alone, with its own arithmetic (the
// stability factor by 1 mm strip integration, not the placer's closed form).
#pragma once

#include <string>
#include <vector>

#include "planner/truss/truss_placer.h"

namespace palletplan::truss::testing {

// One line per violation; empty = the plan keeps every rule. Checks: one
// entry per part; in-bin parts in the bin of their truss (one truss per bin),
// with the part's own extents, inside their side's half and the bin's width,
// at least min_inside_fraction of the length inside [0, L]; no two parts of a
// bin interpenetrate, parts in the same layer keep the gap in x or y; every
// part rests on the floor or on parts whose top is its base (placed before
// it), at most max_layers high; stability factor >= threshold in both
// quadrants along the length (and across when lateral_stability); seq is
// 1..n without repeats; parts not in a bin have a reason, and a part longer
// than L / min_inside_fraction is NOT_PLACED.
std::vector<std::string> CheckTrussPlan(const TrussJob& job, const TrussPlan& plan);

// Percentage stability factor (min over the two quadrants) of `part` along x
// resting on `supports` (boxes whose top is part.z) or the floor [0, L] x
// [0, W] when part.z == 0, by strip integration.
double StripStabilityX(const Box& part, const std::vector<Box>& supports, int64_t bin_length,
                       int64_t bin_width);
double StripStabilityY(const Box& part, const std::vector<Box>& supports, int64_t bin_length,
                       int64_t bin_width);

}  // namespace palletplan::truss::testing
