// What every fuzz target shares: the server's request limits, smaller than
// palletd's defaults so that one input runs in milliseconds (the code paths
// are the same).
#pragma once

#include "app/operation.h"

namespace palletplan::fuzz {

inline app::Limits Limits() {
  app::Limits l;
  l.order.max_boxes = 200;
  l.order.max_case_types = 50;
  l.max_plan_boxes = 200;
  l.max_truss_parts = 200;
  return l;
}

}  // namespace palletplan::fuzz
