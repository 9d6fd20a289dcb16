#include "server/register_job_service.h"

#include "planner/status.h"
#include "server/job_service.h"

namespace palletplan::jobs {

absl::Status RegisterJobService(const ServiceEnv* env, const JobServiceOptions& options,
                                ServiceRegistry* registry) {
  if (!options.enabled || options.store_path.empty()) return absl::OkStatus();
  JobWorkEnv work_env;
  work_env.pipeline_defaults = env->options.pipeline_defaults;
  work_env.limits = env->limits();
  ASSIGN_OR_RETURN(std::unique_ptr<JobServiceImpl> service,
                   JobServiceImpl::Create(options, std::move(work_env), env));
  JobServiceImpl* raw = service.get();
  registry->OnShutdownBegin([raw] { raw->BeginShutdown(); });
  registry->OnShutdown([raw](ServiceRegistry::Deadline deadline) { raw->Shutdown(deadline); });
  registry->Add(std::move(service), "palletplan.v1.JobService");
  return absl::OkStatus();
}

}  // namespace palletplan::jobs
