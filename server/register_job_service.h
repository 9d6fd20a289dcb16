// Adds palletplan.v1.JobService to palletd: one call in server/services.cc.
#pragma once

#include "absl/status/status.h"
#include "jobs/job_service_options.h"
#include "server/service_env.h"
#include "server/services.h"

namespace palletplan::jobs {

// Opens the job store and starts the job workers (see
// JobServiceImpl::Create), registers the service and its shutdown hooks: at
// the start of a shutdown it refuses new jobs and ends the watches; running
// jobs then get what is left of the one grace period, and are re-queued. Does
// nothing when !options.enabled or options.store_path is empty. Errors: the
// store's (palletd does not start).
// REQUIRES: `env` outlives the registry's services.
absl::Status RegisterJobService(const ServiceEnv* env, const JobServiceOptions& options,
                                ServiceRegistry* registry);

}  // namespace palletplan::jobs
