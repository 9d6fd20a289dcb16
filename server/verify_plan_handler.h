// VerifyPlan: replay a plan from anywhere against its order.
#pragma once

#include "absl/status/status.h"
#include "palletplan/v1/pallet.pb.h"
#include "server/call_context.h"
#include "server/service_env.h"

namespace palletplan {

// Errors: INVALID_ARGUMENT naming the field ("order.items[0].weight_kg",
// "plan.placements[3].sku") or the replay's pre-check (overlaps, floating
// boxes); RESOURCE_EXHAUSTED over a limit; DEADLINE_EXCEEDED / CANCELLED.
absl::Status HandleVerifyPlan(const ServiceEnv& env, const CallContext& call,
                              const v1::VerifyPlanRequest& request,
                              v1::VerifyPlanResponse* response, RequestLog* log);

}  // namespace palletplan
