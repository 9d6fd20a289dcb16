// Adds palletplan.v1.JobService to palletd: one call in server/services.cc.
#pragma once

#include "absl/status/status.h"
#include "jobs/job_service_options.h"
#include "server/service_env.h"
#include "server/services.h"

namespace palletplan::jobs {

// Opens the job store and starts the job workers (see
// JobServiceImpl::Create), registers the service and a shutdown hook that
// gives running jobs env->options.grace_period, then re-queues them. Does
// nothing when !options.enabled or options.store_path is empty. Errors: the
// store's (palletd does not start).
// REQUIRES: `env` outlives the registry's services.
absl::Status RegisterJobService(const ServiceEnv* env, const JobServiceOptions& options,
                                ServiceRegistry* registry);

}  // namespace palletplan::jobs
