#include "server/services.h"

#include "planner/status.h"
#include "server/jobs/rpc/register_job_service.h"
#include "server/pallet_service.h"
#include "server/sequence_plan_handler.h"
#include "server/truss_plan_handler.h"

namespace palletplan {

absl::Status RegisterServices(const ServiceEnv* env, ServiceRegistry* registry) {
  // palletplan.v1.PalletService: PlanPallet, VerifyPlan.
  registry->Add(std::make_unique<PalletService>(env), "palletplan.v1.PalletService");

  // palletplan.v1.JobService: durable jobs (SQLite store, job workers).
  RETURN_IF_ERROR(jobs::RegisterJobService(env, env->options.jobs, registry));

  // palletplan.v1.TrussService: PlanTruss (truss bin placer + bin replay).
  registry->Add(std::make_unique<TrussService>(env), "palletplan.v1.TrussService");

  // palletplan.v1.SequenceService: SequencePlan (robot loading sequence of a
  // plan from anywhere, Pienkosz).
  registry->Add(std::make_unique<SequenceService>(env), "palletplan.v1.SequenceService");

  // Other services of palletplan.v1 go here, one block each.

  return absl::OkStatus();
}

}  // namespace palletplan
