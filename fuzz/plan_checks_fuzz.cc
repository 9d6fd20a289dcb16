// libFuzzer target: the plan pre-checks of VerifyPlan: a VerifyPlanRequest's
// bytes read by the request checks, then the plan checker (CheckPlan) and
// the physics replay's pre-checks (overlaps, envelope, floating boxes, sizes,
// masses, parameters) with a stop already requested, so that no simulation
// step runs after them.
#include <cstddef>
#include <cstdint>

#include "api/request_checks.h"
#include "fuzz/fuzz_limits.h"
#include "physics/replay.h"
#include "planner/plan_checker.h"
#include "planner/stop_token.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace palletplan;
  v1::VerifyPlanRequest r;
  if (!r.ParseFromArray(data, static_cast<int>(size))) return 0;
  absl::StatusOr<VerifyRequest> in = ReadVerifyRequest(r, fuzz::Limits(), physics::ReplayParams{});
  if (!in.ok()) return 0;
  CheckOptions rules;
  rules.check_support = false;
  rules.counts_at_most = true;
  rules.size_tolerance_mm = 1;
  (void)CheckPlan(in->order, in->plan, rules);
  StopSource stopped;
  stopped.RequestStop();
  (void)physics::Replay(in->plan, in->replay, stopped.token());
  return 0;
}
