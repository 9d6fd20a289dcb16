// The pallet plan: where every case goes and in which order a robot puts it
// down. Produced by PlanPallet() (pallet_planner.h); plain data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "planner/geometry.h"
#include "planner/order.h"
#include "planner/stop_token.h"

namespace palletplan {

struct Placement {
  int seq = 0;             // loading order, from 1; boxes under it come first
  int case_type = 0;       // index into Order::case_types
  std::string sku;
  Box box;                 // position and extents as placed, mm
  Side up = Side::kHeight; // which of the case's own sides points up
  bool turned = false;     // turned 90° about the vertical
  int64_t weight_g = 0;
};

struct Unplaced {
  std::string sku;
  int64_t quantity = 0;
  std::string reason;
};

// The evaluation metrics of Schuster et al. §IV-B (and §III-H).
struct PlanMetrics {
  int64_t boxes_ordered = 0;
  int64_t boxes_stacked = 0;
  double stack_density = 0;      // volume of boxes / volume of their bounding box
  double avg_box_support = 0;    // mean number of boxes each box stands on
  double avg_face_contacts = 0;  // mean number of boxes each box touches
  double runtime_s = 0;
};

struct Plan {
  std::string order_id;
  Pallet pallet;
  std::vector<Placement> placements;  // sorted by seq
  std::vector<Unplaced> unplaced;
  PlanMetrics metrics;
  // Set when the search was stopped before it finished: the plan is the best
  // found until then.
  StopReason stopped = StopReason::kNone;
  int best_k = 0;  // k of the sweep that gave this plan
};

}  // namespace palletplan
