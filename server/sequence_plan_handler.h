// palletplan.v1.SequenceService: SequencePlan, a robot loading sequence for a
// plan from anywhere (planner/sequence/loading_sequence.h does the work).
//
// Thread safety: the service's methods are called concurrently by gRPC; it
// holds only the immutable environment. The handler is reentrant.
#pragma once

#include "absl/status/status.h"
#include "palletplan/v1/sequence.grpc.pb.h"
#include "server/call_context.h"
#include "server/service_env.h"

namespace palletplan {

// Converts and checks the plan, sequences it on the worker pool, fills the
// response (see sequence.proto). A plan no robot of the model can build is OK
// with robot_packable = false and the proof.
// Errors: INVALID_ARGUMENT naming the field ("plan.placements[3].size_x_mm")
// or the overlapping placements; RESOURCE_EXHAUSTED over env.options.max_boxes
// or when the pool is full; DEADLINE_EXCEEDED / CANCELLED.
absl::Status HandleSequencePlan(const ServiceEnv& env, const CallContext& call,
                                const v1::SequencePlanRequest& request,
                                v1::SequencePlanResponse* response, RequestLog* log);

class SequenceService final : public v1::SequenceService::Service {
 public:
  // REQUIRES: `env` outlives the service.
  explicit SequenceService(const ServiceEnv* env) : env_(env) {}
  SequenceService(const SequenceService&) = delete;
  SequenceService& operator=(const SequenceService&) = delete;

  grpc::Status SequencePlan(grpc::ServerContext* context, const v1::SequencePlanRequest* request,
                            v1::SequencePlanResponse* response) override;

 private:
  const ServiceEnv* env_;
};

}  // namespace palletplan
