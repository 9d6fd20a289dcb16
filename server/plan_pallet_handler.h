// PlanPallet: convert, validate (BuildOrder + server limits), plan and verify
// on the worker pool under the call's deadline, convert back.
#pragma once

#include "absl/status/status.h"
#include "palletplan/v1/pallet.pb.h"
#include "server/call_context.h"
#include "server/service_env.h"

namespace palletplan {

// Errors: INVALID_ARGUMENT naming the field; RESOURCE_EXHAUSTED over a limit
// or when no plan slot frees within the queue wait; DEADLINE_EXCEEDED /
// CANCELLED; INTERNAL when the replay rejects the planner's own plan.
absl::Status HandlePlanPallet(const ServiceEnv& env, const CallContext& call,
                              const v1::PlanPalletRequest& request,
                              v1::PlanPalletResponse* response, RequestLog* log);

}  // namespace palletplan
