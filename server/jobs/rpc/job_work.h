// What a job does in palletd: the WorkFn that plans a pallet order with
// PlanAndVerify (plan -> loading sequence -> physics replay) or places a truss
// job with the truss placer, and the validation SubmitJob runs before it
// accepts a job.
#pragma once

#include "absl/status/statusor.h"
#include "palletplan/v1/jobs.pb.h"
#include "planner/order.h"
#include "server/jobs/job.h"
#include "server/jobs/job_runner.h"
#include "server/pipeline.h"

namespace palletplan::jobs {

struct JobWorkEnv {
  PipelineOptions pipeline_defaults;  // the server's defaults under each request's options
  OrderLimits order_limits;
};

// Checks a submitted job as PlanPallet checks an order: INVALID_ARGUMENT
// naming the field under "job." ("job.pallet.items[3].length_mm: must be > 0,
// got -5", "job.truss.job_json: ..."), RESOURCE_EXHAUSTED over the order
// limits. Returns the job's kind.
absl::StatusOr<JobKind> ValidateJobRequest(const v1::JobRequest& request, const JobWorkEnv& env);

// The work of a job whose request bytes are a serialized v1::JobRequest; the
// result bytes are a serialized v1::JobResult (the PlanPalletResponse of the
// order, or the truss plan). Progress: STARTING, PLANNING (k, iteration,
// boxes placed, best score, runs of the sweep), VERIFYING (sequence and
// replay, after the sweep's last run: boxes replayed, then the transport
// test's direction and level), PLACING then VERIFYING (truss: the
// placer, then the physics replay of every bin, as PlanTruss does). The stop
// token ends planning with the best plan so far (kept as a partial result);
// the request's options.time_limit_s also stops the planning, which then
// succeeds with the stopped plan. A truss job's placer takes no stop (it is
// fast); its replay does, leaving the bins not yet replayed NOT_RUN.
WorkFn MakeJobWork(JobWorkEnv env);

}  // namespace palletplan::jobs
