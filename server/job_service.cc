#include "server/job_service.h"

#include <filesystem>
#include <functional>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "planner/status.h"
#include "api/job_proto.h"
#include "jobs/sqlite_job_store.h"
#include "server/call_context.h"
#include "server/service_env.h"
#include "spdlog/spdlog.h"

namespace palletplan::jobs {
namespace {

constexpr size_t kMaxKeyLength = 256;

// "ipv4:127.0.0.1:41234" -> "ipv4:127.0.0.1": one client per host.
std::string ClientFromPeer(const std::string& peer) {
  const size_t colon = peer.rfind(':');
  const size_t first = peer.find(':');
  if (colon == std::string::npos || colon == first) return peer.empty() ? "anonymous" : peer;
  return peer.substr(0, colon);
}

// The request's log line (LogRequest, the one format of palletd's RPCs).
class RequestLine {
 public:
  RequestLine(const char* rpc, grpc::ServerContextBase* context)
      : rpc_(rpc), context_(context), start_(std::chrono::steady_clock::now()) {}
  std::string& fields() { return log_.fields; }
  grpc::Status Done(const absl::Status& status) {
    const double ms = std::chrono::duration<double, std::milli>(
                          std::chrono::steady_clock::now() - start_)
                          .count();
    LogRequest(rpc_, log_, static_cast<int>(status.code()), std::string(status.message()), ms,
               context_->peer());
    return ToGrpcStatus(status);
  }

 private:
  const char* rpc_;
  grpc::ServerContextBase* context_;
  std::chrono::steady_clock::time_point start_;
  RequestLog log_;
};

absl::Status CheckJobId(const std::string& id) {
  if (id.empty()) return absl::InvalidArgumentError("job_id: required");
  if (id.size() > 64) return absl::InvalidArgumentError("job_id: not a job id (too long)");
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<JobServiceImpl>> JobServiceImpl::Create(
    const JobServiceOptions& options, JobWorkEnv env) {
  SqliteStoreOptions store_options;
  store_options.path = options.store_path.empty() ? DefaultStorePath() : options.store_path;
  store_options.full_integrity_check = options.full_integrity_check;
  const std::filesystem::path dir = std::filesystem::path(store_options.path).parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      return absl::FailedPreconditionError(absl::StrCat(
          "job store ", store_options.path, ": cannot create its directory: ", ec.message()));
    }
  }
  ASSIGN_OR_RETURN(std::unique_ptr<SqliteJobStore> store, SqliteJobStore::Open(store_options));
  spdlog::info("jobs: store {} ({} job workers)", store_options.path, options.workers);

  JobRunnerOptions runner;
  runner.workers = options.workers;
  runner.max_queued_total = options.max_queued;
  runner.max_queued_per_client = options.max_queued_per_client;
  runner.retention_ms = options.retention_s * 1000;
  runner.max_attempts = options.max_attempts;
  WorkFn work = MakeJobWork(env);
  return Create(std::move(store), std::move(work), runner, std::move(env));
}

absl::StatusOr<std::unique_ptr<JobServiceImpl>> JobServiceImpl::Create(
    std::unique_ptr<JobStore> store, WorkFn work, JobRunnerOptions runner_options,
    JobWorkEnv env) {
  std::unique_ptr<JobServiceImpl> service(new JobServiceImpl(std::move(store), std::move(env)));
  service->runner_ =
      std::make_unique<JobRunner>(service->store_.get(), std::move(work), runner_options);
  RETURN_IF_ERROR(service->runner_->Start());
  return service;
}

JobServiceImpl::JobServiceImpl(std::unique_ptr<JobStore> store, JobWorkEnv env)
    : store_(std::move(store)), env_(std::move(env)) {}

JobServiceImpl::~JobServiceImpl() {
  if (runner_) runner_->Shutdown(absl::ZeroDuration());
}

void JobServiceImpl::Shutdown(std::chrono::milliseconds grace) {
  shutting_down_ = true;
  // Every watch pumps: those not writing end now (UNAVAILABLE), the others
  // after their write.
  runner_->NotifySubscribers();
  runner_->Shutdown(absl::FromChrono(grace));
}

grpc::Status JobServiceImpl::SubmitJob(grpc::ServerContext* context,
                                       const v1::SubmitJobRequest* request,
                                       v1::SubmitJobResponse* response) {
  RequestLine line("SubmitJob", context);
  auto run = [&]() -> absl::Status {
    if (!request->has_job()) return absl::InvalidArgumentError("job: required");
    if (request->idempotency_key().size() > kMaxKeyLength) {
      return absl::InvalidArgumentError(absl::StrCat("idempotency_key: at most ", kMaxKeyLength,
                                                     " bytes, got ",
                                                     request->idempotency_key().size()));
    }
    if (request->client_id().size() > kMaxKeyLength) {
      return absl::InvalidArgumentError(
          absl::StrCat("client_id: at most ", kMaxKeyLength, " bytes"));
    }
    if (request->job().has_pallet() || request->job().has_order()) {
      absl::StrAppend(&line.fields(), " order_id=",
                      request->job().has_order() ? request->job().order().order_id()
                                                 : request->job().pallet().order_id());
    }
    ASSIGN_OR_RETURN(const JobKind kind, ValidateJobRequest(request->job(), env_));
    NewJob job;
    job.kind = kind;
    job.idempotency_key = request->idempotency_key();
    job.client_id =
        request->client_id().empty() ? ClientFromPeer(context->peer()) : request->client_id();
    job.request = SerializeDeterministic(request->job());
    ASSIGN_OR_RETURN(SubmitOutcome out, runner_->Submit(job));
    absl::StrAppend(&line.fields(), " job_id=", out.job.id, " kind=", JobKindName(kind),
                    " created=", out.created ? "true" : "false", " client=", job.client_id);
    *response->mutable_job() = ToProto(out.job);
    response->set_created(out.created);
    return absl::OkStatus();
  };
  const absl::Status status = run();
  if (!status.ok()) response->Clear();
  return line.Done(status);
}

// GetJob and CancelJob: the job `id` as `op` leaves it, with its state logged.
static grpc::Status AnswerJob(const char* rpc, grpc::ServerContext* context, const std::string& id,
                              const std::function<absl::StatusOr<Job>()>& op,
                              v1::Job* response) {
  RequestLine line(rpc, context);
  absl::StrAppend(&line.fields(), " job_id=", id);
  auto run = [&]() -> absl::Status {
    RETURN_IF_ERROR(CheckJobId(id));
    ASSIGN_OR_RETURN(const Job job, op());
    *response = ToProto(job);
    absl::StrAppend(&line.fields(), " state=", JobStateName(job.state));
    return absl::OkStatus();
  };
  const absl::Status status = run();
  if (!status.ok()) response->Clear();
  return line.Done(status);
}

grpc::Status JobServiceImpl::GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                                    v1::Job* response) {
  return AnswerJob("GetJob", context, request->job_id(), [&] {
    return runner_->Get(request->job_id(), request->include_result());
  }, response);
}

// One WatchJob stream on the callback API: no thread waits for it. Pump()
// (on the gRPC thread at the start, after each write, and when the runner
// notifies an update or ticks) writes the job's newest update when it
// differs from the last one written; the stream ends after the terminal
// state, when the client leaves, or (UNAVAILABLE) when palletd shuts down.
class JobServiceImpl::WatchCall final : public grpc::ServerWriteReactor<v1::JobEvent> {
 public:
  WatchCall(JobServiceImpl* service, grpc::CallbackServerContext* context, std::string id)
      : service_(service), line_("WatchJob", context), id_(std::move(id)) {
    absl::StrAppend(&line_.fields(), " job_id=", id_);
  }

  void Start() {
    if (absl::Status s = CheckJobId(id_); !s.ok()) return End(s);
    {
      // Under mu_, so a notification cannot end the call (and OnDone read
      // subscription_) before the id is stored.
      absl::MutexLock l(&mu_);
      subscription_ = service_->runner_->Subscribe([this] { Pump(); });
    }
    Pump();
  }

  void Pump() {
    absl::MutexLock l(&mu_);
    if (writing_ || ended_) return;
    absl::StatusOr<JobUpdate> update = service_->runner_->Snapshot(id_);
    if (!update.ok()) return EndLocked(update.status());
    if (sent_ && SameUpdate(*update, last_)) {
      if (service_->shutting_down_) {
        EndLocked(absl::UnavailableError("palletd is shutting down; watch again after the restart"));
      }
      return;
    }
    last_ = *update;
    sent_ = true;
    ++events_;
    event_ = ToProto(id_, last_);
    writing_ = true;
    StartWrite(&event_);
  }

  void OnWriteDone(bool ok) override {
    {
      absl::MutexLock l(&mu_);
      writing_ = false;
      if (!ok || cancelled_) return EndLocked(absl::CancelledError("watcher left"));
      if (IsTerminal(last_.state)) return EndLocked(absl::OkStatus());
    }
    Pump();
  }

  void OnCancel() override {
    absl::MutexLock l(&mu_);
    cancelled_ = true;
    if (!writing_) EndLocked(absl::CancelledError("watcher left"));
  }

  // gRPC calls it after Finish, from its own thread, never inside Finish.
  void OnDone() override {
    uint64_t subscription = 0;
    {
      absl::MutexLock l(&mu_);
      subscription = subscription_;
    }
    // After this no notification runs Pump on this object.
    if (subscription) service_->runner_->Unsubscribe(subscription);
    delete this;
  }

 private:
  static bool SameUpdate(const JobUpdate& a, const JobUpdate& b) {
    return a.state == b.state && a.progress == b.progress && a.error == b.error;
  }
  void End(const absl::Status& status) {
    absl::MutexLock l(&mu_);
    EndLocked(status);
  }
  void EndLocked(const absl::Status& status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (ended_) return;
    ended_ = true;
    if (status.ok() || events_ > 0) {
      absl::StrAppend(&line_.fields(), " events=", events_, " last=", JobStateName(last_.state));
    }
    Finish(line_.Done(status));
  }

  JobServiceImpl* service_;
  RequestLine line_;
  const std::string id_;
  absl::Mutex mu_;
  uint64_t subscription_ ABSL_GUARDED_BY(mu_) = 0;
  bool writing_ ABSL_GUARDED_BY(mu_) = false;
  bool ended_ ABSL_GUARDED_BY(mu_) = false;
  bool cancelled_ ABSL_GUARDED_BY(mu_) = false;
  bool sent_ ABSL_GUARDED_BY(mu_) = false;
  int events_ ABSL_GUARDED_BY(mu_) = 0;
  JobUpdate last_ ABSL_GUARDED_BY(mu_);
  v1::JobEvent event_ ABSL_GUARDED_BY(mu_);
};

grpc::ServerWriteReactor<v1::JobEvent>* JobServiceImpl::WatchJob(
    grpc::CallbackServerContext* context, const v1::WatchJobRequest* request) {
  auto* call = new WatchCall(this, context, request->job_id());
  call->Start();
  return call;
}

grpc::Status JobServiceImpl::CancelJob(grpc::ServerContext* context,
                                       const v1::CancelJobRequest* request, v1::Job* response) {
  return AnswerJob("CancelJob", context, request->job_id(),
                   [&] { return runner_->Cancel(request->job_id()); }, response);
}

grpc::Status JobServiceImpl::ListJobs(grpc::ServerContext* context,
                                      const v1::ListJobsRequest* request,
                                      v1::ListJobsResponse* response) {
  RequestLine line("ListJobs", context);
  auto run = [&]() -> absl::Status {
    ListFilter filter;
    for (int i = 0; i < request->states_size(); ++i) {
      const std::optional<JobState> s = JobStateFromProto(request->states(i));
      if (!s) {
        return absl::InvalidArgumentError(
            absl::StrCat("states[", i, "]: not a job state, got ", request->states(i)));
      }
      filter.states.push_back(*s);
    }
    filter.client_id = request->client_id();
    ASSIGN_OR_RETURN(const ListPage page,
                     runner_->List(filter, request->page_size(), request->page_token()));
    for (const Job& job : page.jobs) *response->add_jobs() = ToProto(job);
    response->set_next_page_token(page.next_page_token);
    absl::StrAppend(&line.fields(), " jobs=", page.jobs.size());
    return absl::OkStatus();
  };
  const absl::Status status = run();
  if (!status.ok()) response->Clear();
  return line.Done(status);
}

}  // namespace palletplan::jobs
