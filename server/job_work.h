// What a job does in palletd: the WorkFn of each job kind, a short adapter
// over app/ (the same use case and request checks as the RPC of that kind),
// and the validation SubmitJob runs before it accepts a job.
#pragma once

#include "absl/status/statusor.h"
#include "app/operation.h"
#include "app/pipeline.h"
#include "jobs/job.h"
#include "jobs/job_runner.h"
#include "palletplan/v1/jobs.pb.h"

namespace palletplan::jobs {

struct JobWorkEnv {
  PipelineOptions pipeline_defaults;  // the server's defaults under each request's options
  app::Limits limits;                 // the server's limits, as for the RPCs
};

// Checks a submitted job as the RPC of its kind checks its request:
// INVALID_ARGUMENT naming the field under "job.order." / "job.pallet." /
// "job.truss." ("job.pallet.items[3].length_mm: must be > 0, got -5"), RESOURCE_EXHAUSTED
// over the limits. Returns the job's kind.
absl::StatusOr<JobKind> ValidateJobRequest(const v1::JobRequest& request, const JobWorkEnv& env);

// The work of a job whose request bytes are a serialized v1::JobRequest; the
// result bytes are a serialized v1::JobResult (the PlanOrderResponse of a
// whole order, the PlanPalletResponse of a pallet order, or the truss plan).
// An order job runs app::PlanOrder, a pallet job app::PlanPallet, a truss job
// app::PlanTruss, with the job's stop and progress sink (see
// app/operations.h for the phases). The stop ends planning with the best
// plan so far; options.time_limit_s also stops the planning, which then
// succeeds with the stopped plan.
WorkFn MakeJobWork(JobWorkEnv env);

}  // namespace palletplan::jobs
