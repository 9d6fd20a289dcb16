#include "server/call_runner.h"

#include <algorithm>

#include "planner/status.h"

namespace palletplan {

absl::Status RunStoppable(WorkerPool& pool, const CallContext& call, const RunLimits& limits,
                          const std::function<void(StopToken)>& work) {
  using Clock = CallContext::Clock;
  // The stop deadline is the earlier of the call's and the time limit.
  std::optional<Clock::time_point> stop_at = call.deadline();
  if (limits.time_limit) {
    const Clock::time_point t = Clock::now() + *limits.time_limit;
    stop_at = stop_at ? std::min(*stop_at, t) : t;
  }
  StopSource source = stop_at ? StopSource(*stop_at) : StopSource();
  const StopToken token = source.token();

  // Do not wait for a slot past the call's deadline.
  std::chrono::milliseconds wait = limits.queue_wait;
  if (const auto d = call.deadline()) {
    wait = std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(*d - Clock::now()),
                      std::chrono::milliseconds(0), wait);
  }
  ASSIGN_OR_RETURN(std::future<void> done, pool.Submit([&work, token] { work(token); }, wait));

  // A call past its deadline also reads as cancelled; the token's own
  // deadline (no later than the call's) stops that work as kDeadline, so
  // only a real cancel is passed on.
  auto past_deadline = [&] { return call.deadline() && Clock::now() >= *call.deadline(); };
  bool stop_requested = false;
  while (done.wait_for(limits.poll) != std::future_status::ready) {
    if (!stop_requested && call.IsCancelled() && !past_deadline()) {
      source.RequestStop();
      stop_requested = true;
    }
  }
  done.get();  // rethrows what the work threw (a bug: let it surface)

  if (past_deadline()) return absl::DeadlineExceededError("deadline exceeded, planning stopped");
  if (stop_requested || call.IsCancelled()) {
    return absl::CancelledError("call cancelled, planning stopped");
  }
  return absl::OkStatus();
}

}  // namespace palletplan
