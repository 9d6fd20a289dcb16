#include <chrono>
#include <memory>

#include "absl/strings/str_cat.h"
#include "api/convert.h"
#include "api/request_checks.h"
#include "app/operations.h"
#include "planner/status.h"
#include "server/handlers.h"

namespace palletplan {

absl::StatusOr<UnaryCall::Work> HandlePlanOrder(const ServiceEnv& env, const CallContext& call,
                                                const v1::PlanOrderRequest& request,
                                                v1::PlanOrderResponse* response,
                                                RequestLog* log) {
  log->order_id = request.order_id().substr(0, kMaxIdLength);
  ASSIGN_OR_RETURN(OrderRequest in,
                   ReadPlanOrderRequest(request, env.limits(), env.options.pipeline_defaults));
  log->boxes = in.order.total_boxes();
  auto input = std::make_shared<OrderRequest>(std::move(in));
  const auto validated = std::chrono::steady_clock::now();
  return [input, validated, &call, response, log]() -> absl::Status {
    input->options.time_limit_s = TimeLimitLeft(input->options.time_limit_s, validated);
    ASSIGN_OR_RETURN(const app::VerifiedOrder order,
                     app::PlanOrder(input->order, input->options, input->max_pallets,
                                    call.stop()));
    log->stacked = order.cases_placed();
    log->verdict = VerdictName(order.verdict());
    if (order.stopped != StopReason::kNone) log->stopped = StopReasonName(order.stopped);
    absl::StrAppend(&log->fields, " pallets=", order.pallets.size(),
                    " lower_bound=", order.lower_bound, " stable_pallets=",
                    order.stable_pallets());
    *response = ToProto(order);
    return absl::OkStatus();
  };
}

}  // namespace palletplan
