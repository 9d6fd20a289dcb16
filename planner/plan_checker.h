// Independent checker of a pallet plan: recomputes everything from the
// placements alone (no planner state), for tests and for plans from anywhere.
#pragma once

#include <string>
#include <vector>

#include "planner/order.h"
#include "planner/plan.h"

namespace palletplan {

struct CheckOptions {
  // Each box's centre of mass must lie inside the bounding rectangle of its
  // support contacts by at least this fraction of the box side (0 = on edge ok).
  double com_margin_fraction = 0.0;
  bool check_counts = true;  // placed + unplaced == ordered, per sku
};

// Returns one human-readable line per violation; empty = plan is valid.
// Checks: extents > 0; inside the pallet (x, y) and under max height; no two
// boxes interpenetrate; every box rests on the deck or on boxes whose top is
// at its base height, with its centre of mass over the support; orientation
// is one the case type allows; seq is 1..n and gravity-ordered (every
// supporter comes before what it supports); weight limits (pallet, and load
// on top of each box as the planner's uniform-distribution model puts it);
// counts match the order.
std::vector<std::string> CheckPlan(const Order& order, const Plan& plan,
                                   const CheckOptions& options = {});

// The §IV-B metrics recomputed from the boxes alone (runtime left 0).
// Supports / contacts count boxes touching over a positive area.
PlanMetrics ComputeMetrics(const std::vector<Box>& boxes, int64_t boxes_ordered);

}  // namespace palletplan
