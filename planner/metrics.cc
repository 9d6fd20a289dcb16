#include "planner/metrics.h"

namespace palletplan {
namespace {

// Area over which two boxes touch face to face (0 when they do not touch).
int64_t ContactArea(const Box& a, const Box& b) {
  const int64_t ox = OverlapLength(a.x, a.max_x(), b.x, b.max_x());
  const int64_t oy = OverlapLength(a.y, a.max_y(), b.y, b.max_y());
  const int64_t oz = OverlapLength(a.z, a.max_z(), b.z, b.max_z());
  if ((a.max_z() == b.z || b.max_z() == a.z)) return ox * oy;
  if ((a.max_x() == b.x || b.max_x() == a.x)) return oy * oz;
  if ((a.max_y() == b.y || b.max_y() == a.y)) return ox * oz;
  return 0;
}

}  // namespace

PlanMetrics ComputeMetrics(const std::vector<Box>& boxes, int64_t boxes_ordered) {
  PlanMetrics m;
  m.boxes_ordered = boxes_ordered;
  m.boxes_stacked = static_cast<int64_t>(boxes.size());
  if (boxes.empty()) return m;
  Box bounds = boxes[0];
  double volume = 0;
  int64_t supports = 0, contacts = 0;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Box& a = boxes[i];
    bounds = BoundingBox(bounds, a);
    volume += static_cast<double>(a.volume());
    if (a.z == 0) ++supports;
    for (size_t j = 0; j < boxes.size(); ++j) {
      if (i == j) continue;
      const Box& b = boxes[j];
      if (ContactArea(a, b) > 0) ++contacts;
      if (b.max_z() == a.z && FootprintOverlap(a, b) > 0) ++supports;
    }
  }
  const double n = static_cast<double>(boxes.size());
  m.stack_density = volume / static_cast<double>(bounds.volume());
  m.avg_box_support = supports / n;
  m.avg_face_contacts = contacts / n;
  return m;
}

double Utilisation(const Plan& plan) {
  double volume = 0;
  for (const Placement& p : plan.placements) volume += static_cast<double>(p.box.volume());
  return volume / (static_cast<double>(plan.pallet.length_mm) * plan.pallet.width_mm *
                   plan.pallet.max_load_height_mm);
}

}  // namespace palletplan
