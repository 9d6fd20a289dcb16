// palletplan.v1.JobService on gRPC's synchronous API, over a JobRunner and its
// JobStore. Thin methods: convert, validate, hand to the runner, convert back;
// one log line per request.
//
// Thread safety: methods are called concurrently by gRPC; the runner and the
// store are thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <set>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "palletplan/v1/jobs.grpc.pb.h"
#include "jobs/job_runner.h"
#include "jobs/job_store.h"
#include "jobs/job_service_options.h"
#include "server/job_work.h"

namespace palletplan::jobs {

class JobServiceImpl final
    : public v1::JobService::WithCallbackMethod_WatchJob<v1::JobService::Service> {
 public:
  // Opens (or creates) the SQLite store at options.store_path (empty =
  // DefaultStorePath(); its directory is created if missing), re-queues the jobs
  // a crash left RUNNING and starts options.workers job workers running
  // MakeJobWork(env). Errors: the store's, naming the path (not a database,
  // read-only, in use, failed integrity check).
  static absl::StatusOr<std::unique_ptr<JobServiceImpl>> Create(const JobServiceOptions& options,
                                                                JobWorkEnv env);
  // For tests: any store and work function. `store` must outlive nothing
  // else; the service owns both.
  static absl::StatusOr<std::unique_ptr<JobServiceImpl>> Create(std::unique_ptr<JobStore> store,
                                                                WorkFn work,
                                                                JobRunnerOptions runner_options,
                                                                JobWorkEnv env);
  ~JobServiceImpl() override;
  JobServiceImpl(const JobServiceImpl&) = delete;
  JobServiceImpl& operator=(const JobServiceImpl&) = delete;

  grpc::Status SubmitJob(grpc::ServerContext* context, const v1::SubmitJobRequest* request,
                         v1::SubmitJobResponse* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                      v1::Job* response) override;
  // On the callback API: a stream that no thread waits for (WatchCall).
  grpc::ServerWriteReactor<v1::JobEvent>* WatchJob(grpc::CallbackServerContext* context,
                                                   const v1::WatchJobRequest* request) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;

  // Ends the watches, lets running jobs finish for up to `grace`, then stops
  // them and gives them back to the queue (they run again at the next start).
  void Shutdown(std::chrono::milliseconds grace);

  JobRunner& runner() { return *runner_; }

 private:
  JobServiceImpl(std::unique_ptr<JobStore> store, JobWorkEnv env);

  std::unique_ptr<JobStore> store_;
  std::unique_ptr<JobRunner> runner_;
  JobWorkEnv env_;
  std::atomic<bool> shutting_down_{false};
  class WatchCall;
};

}  // namespace palletplan::jobs
