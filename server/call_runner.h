// Runs a handler's long work (plan, replay) on the worker pool while the
// calling (gRPC) thread watches the call: a cancel or the call's deadline
// requests a stop on the StopToken the work polls, so the planner and the
// replay end within their 100 ms stop contract.
#pragma once

#include <chrono>
#include <functional>
#include <optional>

#include "absl/status/status.h"
#include "planner/stop_token.h"
#include "server/call_context.h"
#include "server/worker_pool.h"

namespace palletplan {

struct RunLimits {
  // Wait for a pool slot at most this long (then RESOURCE_EXHAUSTED).
  std::chrono::milliseconds queue_wait{100};
  // An extra wall-clock limit of the work (request time_limit_s); reaching it
  // stops the work but is not an error (the result says it was stopped).
  std::optional<std::chrono::milliseconds> time_limit;
  // How often the watcher polls the call.
  std::chrono::milliseconds poll{5};
};

// Runs `work(stop)` on `pool` and waits for it. Returns:
//  - RESOURCE_EXHAUSTED / UNAVAILABLE when the pool refuses it;
//  - DEADLINE_EXCEEDED or CANCELLED when the call ended before the work did
//    (the work was stopped; its result must be discarded);
//  - OK otherwise (the work ran to its end, or to the time limit).
// The work always finishes before this returns, so it may reference the
// caller's locals.
absl::Status RunStoppable(WorkerPool& pool, const CallContext& call, const RunLimits& limits,
                          const std::function<void(StopToken)>& work);

}  // namespace palletplan
