#include "server/handlers.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "api/convert.h"
#include "api/request_checks.h"
#include "app/operations.h"
#include "planner/status.h"

namespace palletplan {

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
    // The time limit counts from the end of validation, the wait for a
    // worker included (PlanOptions.time_limit_s).
    if (input->options.time_limit_s > 0) {
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - validated).count();
      input->options.time_limit_s = std::max(1e-3, input->options.time_limit_s - waited);
    }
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
