// The handlers of palletd's unary RPCs, one file each (<rpc>_handler.cc).
// Each reads its request with the api/request_checks.h reader of that
// request (on the gRPC thread) and returns the work that runs the app/ use
// case under the call's stop and fills the response (on the worker pool);
// Serve (unary_call.h) runs them. They are reentrant.
//
// Errors of every handler: INVALID_ARGUMENT naming the field and the rule
// ("items[3].length_mm: must be > 0, got -5"); RESOURCE_EXHAUSTED over a
// limit of ServerOptions or when no pool slot frees within the queue wait;
// DEADLINE_EXCEEDED / CANCELLED (the work is stopped within 100 ms).
#pragma once

#include <chrono>

#include "absl/status/statusor.h"
#include "palletplan/v1/pallet.pb.h"
#include "palletplan/v1/sequence.pb.h"
#include "palletplan/v1/truss.pb.h"
#include "server/call_context.h"
#include "server/service_env.h"
#include "server/unary_call.h"

namespace palletplan {

// The form of every handler (a function type; UnaryHandler in unary_call.h is
// its pointer): reads `request` and returns the work that fills `response`.
template <typename Request, typename Response>
using Handler = absl::StatusOr<UnaryCall::Work>(const ServiceEnv& env, const CallContext& call,
                                                const Request& request, Response* response,
                                                RequestLog* log);

// PalletService.PlanPallet: app::PlanPallet. Also INTERNAL when the replay
// rejects the planner's own plan.
Handler<v1::PlanPalletRequest, v1::PlanPalletResponse> HandlePlanPallet;

// PalletService.PlanOrder: app::PlanOrder, a whole order on pallets. Also
// INTERNAL when the replay rejects the planner's own plan.
Handler<v1::PlanOrderRequest, v1::PlanOrderResponse> HandlePlanOrder;

// The time limit of a call's options (PlanOptions.time_limit_s, s; 0 =
// none) counts from the end of validation, the wait for a worker included:
// what is left of it at `validated` + the wait (at least 1 ms).
double TimeLimitLeft(double time_limit_s, std::chrono::steady_clock::time_point validated);

// PalletService.VerifyPlan: app::VerifyPlan, a plan from anywhere against its
// order. Also INVALID_ARGUMENT for the replay's pre-checks ("plan: ...":
// overlaps, floating boxes).
Handler<v1::VerifyPlanRequest, v1::VerifyPlanResponse> HandleVerifyPlan;

// SequenceService.SequencePlan: app::SequencePlan of a plan from anywhere (see
// sequence.proto). A plan no robot of the model can build is OK with
// robot_packable = false and the proof.
Handler<v1::SequencePlanRequest, v1::SequencePlanResponse> HandleSequencePlan;

// TrussService.PlanTruss: app::PlanTruss, the placer and (unless
// options.skip_replay) the replay of every bin.
Handler<v1::PlanTrussRequest, v1::PlanTrussResponse> HandlePlanTruss;

}  // namespace palletplan
