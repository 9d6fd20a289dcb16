// Plans built by hand for the physics tests: placements in mm and kg on a
// pallet of 1200 x 800 mm (or the size given).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "planner/geometry.h"
#include "planner/plan.h"

namespace palletplan::physics {

inline Placement P(int seq, const std::string& sku, Box box, double kg) {
  Placement p;
  p.seq = seq;
  p.sku = sku;
  p.box = box;
  p.weight_g = static_cast<int64_t>(kg * 1000);
  return p;
}

inline Plan MakePlan(std::vector<Placement> placements, int64_t length = 1200,
                     int64_t width = 800, int64_t height = 3000) {
  Plan plan;
  plan.order_id = "test";
  plan.pallet = Pallet{length, width, height, 0};
  plan.placements = std::move(placements);
  return plan;
}

}  // namespace palletplan::physics
