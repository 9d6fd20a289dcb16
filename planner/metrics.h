// The evaluation metrics of Schuster et al. §IV-B, computed from the placed
// boxes alone (used for the plan output and by the independent checker).
#pragma once

#include <vector>

#include "planner/geometry.h"
#include "planner/plan.h"

namespace palletplan {

// boxes_stacked, stack_density (box volume / volume of their bounding box),
// avg_box_support (boxes each box stands on; a box on the deck counts the
// deck as one support), avg_face_contacts (boxes each box touches over a
// positive area on any face). runtime_s is left 0.
PlanMetrics ComputeMetrics(const std::vector<Box>& boxes, int64_t boxes_ordered);

// Volume utilisation: the placed boxes' volume over the pallet's load space
// (length x width x max load height). Unlike stack density it falls when
// fewer boxes are stacked.
double Utilisation(const Plan& plan);

}  // namespace palletplan
