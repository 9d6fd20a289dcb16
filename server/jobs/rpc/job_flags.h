// palletd's job flags (--store, --job-workers, ...), added to its CLI11 app
// by one call in server/main.cc.
#pragma once

#include "CLI/CLI.hpp"
#include "server/jobs/rpc/job_service_options.h"

namespace palletplan::jobs {

// REQUIRES: `options` outlives the parse.
inline void AddJobFlags(CLI::App& app, JobServiceOptions* options) {
  if (options->store_path.empty()) options->store_path = DefaultStorePath();
  app.add_option("--store", options->store_path,
                 "job store (SQLite file, created on first start); default "
                 "$XDG_STATE_HOME/palletplan/palletd-jobs.db, else ./palletd-jobs.db")
      ->capture_default_str();
  app.add_flag("!--no-jobs", options->enabled, "do not serve palletplan.v1.JobService");
  app.add_option("--job-workers", options->workers, "jobs planned at the same time")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--max-queued-jobs", options->max_queued,
                 "queued jobs in the store before SubmitJob is refused (0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-queued-jobs-per-client", options->max_queued_per_client,
                 "queued + running jobs of one client (0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--job-retention-s", options->retention_s,
                 "finished jobs and their results are pruned this long after they end, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--job-max-attempts", options->max_attempts,
                 "a job whose worker died this many times fails (0 = retry forever)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

}  // namespace palletplan::jobs
