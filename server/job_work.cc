#include "server/job_work.h"

#include "absl/strings/str_cat.h"
#include "api/convert.h"
#include "api/plan_files.h"
#include "api/request_checks.h"
#include "app/operations.h"
#include "planner/status.h"
#include "planner/truss/truss_json.h"

namespace palletplan::jobs {
namespace {

constexpr char kPallet[] = "job.pallet.";
constexpr char kOrder[] = "job.order.";
constexpr char kTruss[] = "job.truss.";

absl::StatusOr<TrussRequest> ReadTrussJob(const v1::TrussJobSpec& spec, const JobWorkEnv& env) {
  const bool has_json = !spec.job_json().empty();
  if (has_json == spec.has_request()) {
    return absl::InvalidArgumentError(
        "job.truss: exactly one of job_json or request (docs/FORMATS.md truss job)");
  }
  v1::PlanTrussRequest request;
  if (has_json) {
    absl::Status parsed = ParseJson(spec.job_json(), "job_json", &request);
    if (!parsed.ok()) return WithFieldPrefix(parsed, kTruss);
  }
  return ReadTrussRequest(has_json ? request : spec.request(), env.limits, kTruss);
}

absl::StatusOr<std::string> RunPallet(const v1::PlanPalletRequest& request, const JobWorkEnv& env,
                                      StopToken stop, const ProgressSink& progress) {
  ASSIGN_OR_RETURN(const PalletRequest in,
                   ReadPalletRequest(request, env.limits, env.pipeline_defaults, kPallet));
  ASSIGN_OR_RETURN(const VerifiedPlan verified,
                   app::PlanPallet(in.order, in.options, std::move(stop), progress));
  v1::JobResult result;
  *result.mutable_pallet()->mutable_plan() = ToProto(verified);
  return result.SerializeAsString();
}

absl::StatusOr<std::string> RunOrder(const v1::PlanOrderRequest& request, const JobWorkEnv& env,
                                     StopToken stop, const ProgressSink& progress) {
  ASSIGN_OR_RETURN(const OrderRequest in,
                   ReadPlanOrderRequest(request, env.limits, env.pipeline_defaults, kOrder));
  ASSIGN_OR_RETURN(const app::VerifiedOrder order,
                   app::PlanOrder(in.order, in.options, in.max_pallets, std::move(stop), progress));
  v1::JobResult result;
  *result.mutable_order() = ToProto(order);
  return result.SerializeAsString();
}

absl::StatusOr<std::string> RunTruss(const v1::TrussJobSpec& spec, const JobWorkEnv& env,
                                     StopToken stop, const ProgressSink& progress) {
  ASSIGN_OR_RETURN(const TrussRequest in, ReadTrussJob(spec, env));
  ASSIGN_OR_RETURN(const truss::TrussPlan plan,
                   app::PlanTruss(in.job, in.replay, std::move(stop), progress));
  v1::JobResult result;
  result.mutable_truss()->set_plan_json(truss::TrussPlanToJson(in.job, plan, /*pretty=*/false));
  return result.SerializeAsString();
}

}  // namespace

absl::StatusOr<JobKind> ValidateJobRequest(const v1::JobRequest& request, const JobWorkEnv& env) {
  switch (request.payload_case()) {
    case v1::JobRequest::kPallet:
      RETURN_IF_ERROR(
          ReadPalletRequest(request.pallet(), env.limits, env.pipeline_defaults, kPallet).status());
      return JobKind::kPallet;
    case v1::JobRequest::kOrder:
      RETURN_IF_ERROR(
          ReadPlanOrderRequest(request.order(), env.limits, env.pipeline_defaults, kOrder)
              .status());
      return JobKind::kOrder;
    case v1::JobRequest::kTruss:
      RETURN_IF_ERROR(ReadTrussJob(request.truss(), env).status());
      return JobKind::kTruss;
    case v1::JobRequest::PAYLOAD_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError(
      "job: required, one of job.order, job.pallet or job.truss");
}

WorkFn MakeJobWork(JobWorkEnv env) {
  return [env = std::move(env)](const Job& job, StopToken stop,
                                const ProgressSink& progress) -> absl::StatusOr<std::string> {
    v1::JobRequest request;
    if (!request.ParseFromString(job.request)) {
      return absl::DataLossError(absl::StrCat("job ", job.id, ": stored request does not parse"));
    }
    switch (request.payload_case()) {
      case v1::JobRequest::kPallet: return RunPallet(request.pallet(), env, stop, progress);
      case v1::JobRequest::kOrder: return RunOrder(request.order(), env, stop, progress);
      case v1::JobRequest::kTruss: return RunTruss(request.truss(), env, stop, progress);
      case v1::JobRequest::PAYLOAD_NOT_SET: break;
    }
    return absl::InvalidArgumentError("job: no payload");
  };
}

}  // namespace palletplan::jobs
