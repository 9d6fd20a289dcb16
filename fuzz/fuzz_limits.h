// What every fuzz target shares: the server's request limits, smaller than
// palletd's defaults so that one input runs in milliseconds (the code paths
// are the same), and a quiet protobuf.
#pragma once

#include "app/operation.h"
#include "google/protobuf/stubs/logging.h"

namespace palletplan::fuzz {

// protobuf logs each string field with invalid UTF-8 it parses (most
// mutated inputs): silenced, for speed and a readable crash log.
inline const bool kQuietProtobuf = [] {
  google::protobuf::SetLogHandler(nullptr);
  return true;
}();

inline app::Limits Limits() {
  app::Limits l;
  l.order.max_boxes = 200;
  l.order.max_case_types = 50;
  l.max_plan_boxes = 200;
  l.max_truss_parts = 200;
  return l;
}

}  // namespace palletplan::fuzz
