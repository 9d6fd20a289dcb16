// What every RPC handler of palletd shares: the sanitized server options and
// the worker pool, plus the per-request log record.
#pragma once

#include <string>

#include "server/server_options.h"
#include "server/worker_pool.h"

namespace palletplan {

// REQUIRES: `pool` outlives every handler call.
struct ServiceEnv {
  ServerOptions options;
  WorkerPool* pool = nullptr;
  app::Limits limits() const { return options.limits(); }
};

// The fields of the one structured log line per request; a handler fills
// what it knows, the service prints it with the status and the time.
struct RequestLog {
  std::string order_id;
  long long boxes = -1;    // boxes in the order / plan, -1 = unknown
  long long stacked = -1;  // boxes placed
  double density = -1;     // stack density
  std::string verdict;     // replay verdict name
  std::string stopped;     // planner stop reason when stopped early
  std::string fields;      // more " key=value" pairs (the job RPCs'), printed as they are
};

// Prints the one log line format of every RPC of palletd:
// "rpc=<rpc> status=<CODE> ms=<ms> [order_id=...] [boxes=...] ... [fields] peer=..."
// (info for OK, warn otherwise, with the error message).
void LogRequest(const char* rpc, const RequestLog& log, int code, const std::string& message,
                double ms, const std::string& peer);

}  // namespace palletplan
