// palletplan.v1.TrussService: PlanTruss, the truss bin placer (Azam) with the
// physics replay of every bin (planner/truss/truss_placer.h,
// physics/truss_replay.h do the work; this file converts at the edge).
//
// Thread safety: the service's methods are called concurrently by gRPC; it
// holds only the immutable environment. The handler is reentrant.
#pragma once

#include "absl/status/status.h"
#include "palletplan/v1/truss.grpc.pb.h"
#include "planner/truss/truss_placer.h"
#include "server/call_context.h"
#include "server/service_env.h"

namespace palletplan {

// 1:1 copy of the job fields (no validation: BuildTrussJob does it); an
// UNSPECIFIED or unknown side / role becomes std::nullopt so the builder
// names the part.
truss::RawTrussJob FromProto(const v1::PlanTrussRequest& request);
// Options over the thesis defaults. Errors: INVALID_ARGUMENT
// "options.chord_lane_mm: ..." for out-of-range values.
absl::StatusOr<truss::TrussParams> FromProto(const v1::TrussOptions& options);
// The FORMATS.md truss plan.
v1::TrussPlan ToProto(const truss::TrussJob& job, const truss::TrussPlan& plan);

// Validates the job, places it and (unless options.skip_replay) replays the
// bins on the worker pool. Errors: INVALID_ARGUMENT naming the part and field;
// RESOURCE_EXHAUSTED over env.options.max_boxes parts or when the pool is
// full; DEADLINE_EXCEEDED / CANCELLED (the replay is stopped).
absl::Status HandlePlanTruss(const ServiceEnv& env, const CallContext& call,
                             const v1::PlanTrussRequest& request,
                             v1::PlanTrussResponse* response, RequestLog* log);

class TrussService final : public v1::TrussService::Service {
 public:
  // REQUIRES: `env` outlives the service.
  explicit TrussService(const ServiceEnv* env) : env_(env) {}
  TrussService(const TrussService&) = delete;
  TrussService& operator=(const TrussService&) = delete;

  grpc::Status PlanTruss(grpc::ServerContext* context, const v1::PlanTrussRequest* request,
                         v1::PlanTrussResponse* response) override;

 private:
  const ServiceEnv* env_;
};

}  // namespace palletplan
