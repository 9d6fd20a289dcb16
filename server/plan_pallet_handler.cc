#include "server/plan_pallet_handler.h"

#include <optional>

#include "planner/order.h"
#include "planner/status.h"
#include "server/call_runner.h"
#include "server/convert.h"
#include "server/pipeline.h"
#include "server/request_checks.h"

namespace palletplan {

absl::Status HandlePlanPallet(const ServiceEnv& env, const CallContext& call,
                              const v1::PlanPalletRequest& request,
                              v1::PlanPalletResponse* response, RequestLog* log) {
  log->order_id = request.order_id().substr(0, kMaxIdLength);
  RETURN_IF_ERROR(CheckOrderRequest(request, ""));
  ASSIGN_OR_RETURN(const Order order, BuildOrder(FromProto(request), env.options.order_limits()));
  log->boxes = order.total_boxes();
  ASSIGN_OR_RETURN(const RequestOptions options,
                   FromProto(request.options(), env.options.pipeline_defaults));

  RunLimits limits;
  limits.queue_wait = std::chrono::milliseconds(env.options.queue_wait_ms);
  limits.time_limit = options.time_limit;
  std::optional<absl::StatusOr<VerifiedPlan>> result;
  RETURN_IF_ERROR(RunStoppable(*env.pool, call, limits, [&](StopToken stop) {
    result = PlanAndVerify(order, options.pipeline, stop);
  }));
  if (!result->ok()) return result->status();

  const VerifiedPlan& verified = **result;
  log->stacked = verified.plan.metrics.boxes_stacked;
  log->density = verified.plan.metrics.stack_density;
  log->verdict = physics::VerdictName(verified.report.verdict);
  if (verified.plan.stopped != StopReason::kNone) {
    log->stopped = StopReasonName(verified.plan.stopped);
  }
  *response->mutable_plan() = ToProto(verified);
  return absl::OkStatus();
}

}  // namespace palletplan
