#include "server/verify_plan_handler.h"

#include <optional>

#include "absl/strings/str_cat.h"
#include "physics/replay.h"
#include "planner/order.h"
#include "planner/plan_checker.h"
#include "planner/status.h"
#include "server/call_runner.h"
#include "server/convert.h"
#include "server/pipeline.h"
#include "server/request_checks.h"

namespace palletplan {

absl::Status HandleVerifyPlan(const ServiceEnv& env, const CallContext& call,
                              const v1::VerifyPlanRequest& request,
                              v1::VerifyPlanResponse* response, RequestLog* log) {
  log->order_id = request.order().order_id().substr(0, kMaxIdLength);
  log->boxes = request.plan().placements_size();
  if (!request.has_order()) {
    return absl::InvalidArgumentError("order: required (masses and limits come from it)");
  }
  if (request.plan().placements_size() == 0) {
    return absl::InvalidArgumentError("plan.placements: must not be empty");
  }
  if (request.plan().placements_size() > env.options.max_boxes) {
    return absl::ResourceExhaustedError(
        absl::StrCat("plan.placements: at most ", env.options.max_boxes, " boxes per plan, got ",
                     request.plan().placements_size()));
  }
  RETURN_IF_ERROR(CheckOrderRequest(request.order(), "order."));
  absl::StatusOr<Order> order =
      BuildOrder(FromProto(request.order()), env.options.order_limits());
  if (!order.ok()) return WithFieldPrefix(order.status(), "order.");
  ASSIGN_OR_RETURN(const Plan plan, FromProto(request.plan(), *order, "plan."));
  ASSIGN_OR_RETURN(const physics::ReplayParams params,
                   FromProto(request.replay(), env.options.pipeline_defaults.replay, "replay"));

  RunLimits limits;
  limits.queue_wait = std::chrono::milliseconds(env.options.queue_wait_ms);
  std::optional<absl::StatusOr<physics::StabilityReport>> result;
  RETURN_IF_ERROR(RunStoppable(*env.pool, call, limits, [&](StopToken stop) {
    result = physics::Replay(plan, params, stop);  // masses: FromProto took them from the order
  }));
  if (!result->ok()) return WithFieldPrefix(result->status(), "plan: ");

  log->stacked = static_cast<long long>(plan.placements.size());
  log->verdict = physics::VerdictName((*result)->verdict);
  *response->mutable_verification() = ToProto(**result);
  CheckOptions rules;
  rules.check_support = false;  // the replay's to judge
  rules.counts_at_most = true;  // the plan need not list what it left off
  rules.size_tolerance_mm = 1;  // as FromProto read the extents
  for (std::string& v : CheckPlan(*order, plan, rules)) response->add_violations(std::move(v));
  return absl::OkStatus();
}

}  // namespace palletplan
