// Whole orders for the service and CLI tests: three pallets' worth of two
// case types whose layers (300 and 150 mm) fill the 600 mm load height
// exactly, so every pallet can be full, with a small search budget; and the
// same order with one case larger than the pallet.
#pragma once

#include <tuple>

#include "palletplan/v1/pallet.pb.h"

namespace palletplan::testing {

inline v1::PlanOrderRequest ThreePalletOrder() {
  v1::PlanOrderRequest r;
  r.set_order_id("three");
  r.mutable_pallet()->set_length_mm(800);
  r.mutable_pallet()->set_width_mm(600);
  r.mutable_pallet()->set_max_load_height_mm(600);
  r.mutable_pallet()->set_max_load_weight_kg(300);
  for (auto [sku, height, kg] : {std::tuple{"A", 300.0, 10.0}, std::tuple{"B", 150.0, 5.0}}) {
    v1::Item* it = r.add_items();
    it->set_sku(sku);
    it->set_length_mm(400);
    it->set_width_mm(300);
    it->set_height_mm(height);
    it->set_weight_kg(kg);
    it->set_quantity(16);
  }
  r.mutable_options()->set_search_effort_m(5);
  return r;
}

// ThreePalletOrder plus items[2], "BIG": 1251 x 1035 x 1061 mm, on no pallet.
inline v1::PlanOrderRequest OversizeOrder() {
  v1::PlanOrderRequest r = ThreePalletOrder();
  r.set_order_id("oversize");
  v1::Item* big = r.add_items();
  big->set_sku("BIG");
  big->set_length_mm(1251);
  big->set_width_mm(1035);
  big->set_height_mm(1061);
  big->set_weight_kg(30);
  big->set_quantity(1);
  return r;
}

}  // namespace palletplan::testing
