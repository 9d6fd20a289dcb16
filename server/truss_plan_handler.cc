#include "server/handlers.h"

#include <memory>

#include "api/truss_convert.h"
#include "api/request_checks.h"
#include "app/operations.h"
#include "planner/status.h"

namespace palletplan {

absl::StatusOr<UnaryCall::Work> HandlePlanTruss(const ServiceEnv& env, const CallContext& call,
                                                const v1::PlanTrussRequest& request,
                                                v1::PlanTrussResponse* response,
                                                RequestLog* log) {
  log->order_id = request.job_id().substr(0, kMaxIdLength);
  log->boxes = request.parts_size();
  ASSIGN_OR_RETURN(TrussRequest in, ReadTrussRequest(request, env.limits()));
  auto input = std::make_shared<TrussRequest>(std::move(in));
  return [input, &call, response, log]() -> absl::Status {
    ASSIGN_OR_RETURN(const truss::TrussPlan plan,
                     app::PlanTruss(input->job, input->replay, call.stop()));
    *response->mutable_plan() = ToProto(input->job, plan);
    long long in_bin = 0;
    for (const truss::PartPlacement& p : plan.parts) in_bin += p.status == truss::PartStatus::kInBin;
    log->stacked = in_bin;
    Verdict verdict = Verdict::kStable;
    for (const truss::TrussBin& b : plan.bins) {
      if (b.verification.verdict == Verdict::kUnstable) verdict = Verdict::kUnstable;
      if (b.verification.verdict == Verdict::kNotRun && verdict == Verdict::kStable)
        verdict = Verdict::kNotRun;
    }
    log->verdict = VerdictName(verdict);
    return absl::OkStatus();
  };
}

}  // namespace palletplan
