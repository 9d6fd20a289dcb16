#include "server/handlers.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "api/convert.h"
#include "api/request_checks.h"
#include "app/operations.h"
#include "planner/status.h"

namespace palletplan {

double TimeLimitLeft(double time_limit_s, std::chrono::steady_clock::time_point validated) {
  if (time_limit_s <= 0) return time_limit_s;
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - validated).count();
  return std::max(1e-3, time_limit_s - waited);
}

absl::StatusOr<UnaryCall::Work> HandlePlanPallet(const ServiceEnv& env, const CallContext& call,
                                                 const v1::PlanPalletRequest& request,
                                                 v1::PlanPalletResponse* response,
                                                 RequestLog* log) {
  log->order_id = request.order_id().substr(0, kMaxIdLength);
  ASSIGN_OR_RETURN(PalletRequest in,
                   ReadPalletRequest(request, env.limits(), env.options.pipeline_defaults));
  log->boxes = in.order.total_boxes();
  auto input = std::make_shared<PalletRequest>(std::move(in));
  const auto validated = std::chrono::steady_clock::now();
  return [input, validated, &call, response, log]() -> absl::Status {
    input->options.time_limit_s = TimeLimitLeft(input->options.time_limit_s, validated);
    ASSIGN_OR_RETURN(const VerifiedPlan verified,
                     app::PlanPallet(input->order, input->options, call.stop()));
    log->stacked = verified.plan.metrics.boxes_stacked;
    log->density = verified.plan.metrics.stack_density;
    log->verdict = VerdictName(verified.report.verdict);
    if (verified.plan.stopped != StopReason::kNone) {
      log->stopped = StopReasonName(verified.plan.stopped);
    }
    *response->mutable_plan() = ToProto(verified);
    return absl::OkStatus();
  };
}

}  // namespace palletplan
