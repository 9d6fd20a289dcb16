// The small valid order the JobService tests and bench/jobs_bench submit: 2
// case types, 10 boxes, one k (k_fixed 1), so a real job plans and replays in
// well under a second.
#pragma once

#include <string>

#include "palletplan/v1/pallet.pb.h"

namespace palletplan::jobs::testing {

inline v1::PlanPalletRequest SmallOrder(const std::string& id) {
  v1::PlanPalletRequest r;
  r.set_order_id(id);
  r.mutable_pallet()->set_length_mm(1200);
  r.mutable_pallet()->set_width_mm(800);
  r.mutable_pallet()->set_max_load_height_mm(1200);
  auto* a = r.add_items();
  a->set_sku("A");
  a->set_length_mm(400);
  a->set_width_mm(300);
  a->set_height_mm(250);
  a->set_weight_kg(8.5);
  a->set_quantity(6);
  auto* b = r.add_items();
  b->set_sku("B");
  b->set_length_mm(300);
  b->set_width_mm(200);
  b->set_height_mm(200);
  b->set_weight_kg(4);
  b->set_quantity(4);
  r.mutable_options()->set_k_fixed(1);
  return r;
}

}  // namespace palletplan::jobs::testing
