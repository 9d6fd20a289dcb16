#include "server/jobs/rpc/job_work.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "planner/status.h"
#include "physics/truss_replay.h"
#include "planner/truss/truss_json.h"
#include "planner/truss/truss_placer.h"
#include "server/convert.h"
#include "server/request_checks.h"

namespace palletplan::jobs {
namespace {

struct PalletInput {
  Order order;
  RequestOptions options;
};

absl::StatusOr<PalletInput> BuildPallet(const v1::PlanPalletRequest& request,
                                        const JobWorkEnv& env) {
  constexpr const char* kPrefix = "job.pallet.";
  RETURN_IF_ERROR(CheckOrderRequest(request, kPrefix));
  absl::StatusOr<Order> order = BuildOrder(FromProto(request), env.order_limits);
  if (!order.ok()) return WithFieldPrefix(order.status(), kPrefix);
  absl::StatusOr<RequestOptions> options = FromProto(request.options(), env.pipeline_defaults);
  if (!options.ok()) return WithFieldPrefix(options.status(), kPrefix);
  return PalletInput{*std::move(order), *std::move(options)};
}

absl::StatusOr<truss::TrussJob> BuildTruss(const v1::TrussJobSpec& spec) {
  if (spec.job_json().empty()) {
    return absl::InvalidArgumentError("job.truss.job_json: required (FORMATS.md truss job)");
  }
  absl::StatusOr<truss::RawTrussJob> raw = truss::ParseTrussJobJson(spec.job_json(), "job_json");
  if (!raw.ok()) return WithFieldPrefix(raw.status(), "job.truss.");
  absl::StatusOr<truss::TrussJob> job = truss::BuildTrussJob(*raw);
  if (!job.ok()) return WithFieldPrefix(job.status(), "job.truss.");
  return job;
}

// A stop source that fires when `outer` stops or at `deadline`, whichever
// comes first (PlanAndVerify polls one token).
class LinkedStop {
 public:
  LinkedStop(StopToken outer, std::optional<std::chrono::steady_clock::time_point> deadline)
      : source_(deadline ? StopSource(*deadline) : StopSource()) {
    forward_ = std::thread([this, outer] {
      while (!done_.load()) {
        if (outer.stop_requested()) {
          source_.RequestStop();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
  }
  ~LinkedStop() {
    done_ = true;
    forward_.join();
  }
  StopToken token() const { return source_.token(); }

 private:
  StopSource source_;
  std::atomic<bool> done_{false};
  std::thread forward_;
};

absl::StatusOr<std::string> RunPallet(const v1::PlanPalletRequest& request, const JobWorkEnv& env,
                                      StopToken stop, const ProgressSink& progress) {
  ASSIGN_OR_RETURN(PalletInput in, BuildPallet(request, env));
  JobProgress base;
  base.boxes_total = static_cast<int>(in.order.total_boxes());
  base.phase = "PLANNING";
  progress(base);

  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (in.options.time_limit) deadline = std::chrono::steady_clock::now() + *in.options.time_limit;
  LinkedStop linked(stop, deadline);
  JobProgress last = base;  // the planner's last report, for the replay's
  const ProgressFn on_plan = [&](const PlanProgress& p) {
    JobProgress jp = base;
    jp.k = p.k;
    jp.iteration = p.iteration;
    jp.boxes_placed = p.boxes_placed;
    jp.best_score = p.best_score;
    jp.runs_done = p.runs_done;
    jp.runs_total = p.runs_total;
    if (p.runs_total > 0 && p.runs_done >= p.runs_total) {
      jp.phase = "VERIFYING";  // the sweep is over: sequence and replay follow
      jp.replay_total = in.options.pipeline.verify ? p.boxes_placed : 0;
    }
    last = jp;
    progress(jp);
  };
  in.options.pipeline.replay.on_box = [&](int done, int total) {
    JobProgress jp = last;
    jp.phase = "VERIFYING";
    jp.replay_done = done;
    jp.replay_total = total;
    last = jp;
    progress(jp);
  };
  in.options.pipeline.replay.on_transport_level = [&](const std::string& direction, double g) {
    JobProgress jp = last;
    jp.transport_direction = direction;
    jp.transport_g = g;
    progress(jp);
  };
  ASSIGN_OR_RETURN(VerifiedPlan verified,
                   PlanAndVerify(in.order, in.options.pipeline, linked.token(), on_plan));
  v1::JobResult result;
  *result.mutable_pallet()->mutable_plan() = ToProto(verified);
  return result.SerializeAsString();
}

absl::StatusOr<std::string> RunTruss(const v1::TrussJobSpec& spec, StopToken stop,
                                     const ProgressSink& progress) {
  ASSIGN_OR_RETURN(truss::TrussJob job, BuildTruss(spec));
  JobProgress p;
  p.phase = "PLACING";
  p.boxes_total = static_cast<int>(job.parts.size());
  progress(p);
  truss::TrussPlan plan = truss::PlanTruss(job);
  // The bins' physics replay, as PlanTruss does it: a stop leaves the bins
  // not yet replayed NOT_RUN; a pre-check refusal is a placer bug.
  p.phase = "VERIFYING";
  p.boxes_placed = static_cast<int>(std::count_if(
      plan.parts.begin(), plan.parts.end(),
      [](const truss::PartPlacement& part) { return part.status == truss::PartStatus::kInBin; }));
  progress(p);
  physics::TrussReplayParams replay;
  replay.threads = 1;  // one job, one worker thread
  if (absl::Status s = physics::VerifyTrussPlan(job, &plan, replay, stop); !s.ok())
    return absl::InternalError(absl::StrCat("truss replay: ", s.message()));
  v1::JobResult result;
  result.mutable_truss()->set_plan_json(truss::TrussPlanToJson(job, plan, /*pretty=*/false));
  return result.SerializeAsString();
}

}  // namespace

absl::StatusOr<JobKind> ValidateJobRequest(const v1::JobRequest& request, const JobWorkEnv& env) {
  switch (request.payload_case()) {
    case v1::JobRequest::kPallet:
      RETURN_IF_ERROR(BuildPallet(request.pallet(), env).status());
      return JobKind::kPallet;
    case v1::JobRequest::kTruss:
      RETURN_IF_ERROR(BuildTruss(request.truss()).status());
      return JobKind::kTruss;
    case v1::JobRequest::PAYLOAD_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("job: required, one of job.pallet or job.truss");
}

WorkFn MakeJobWork(JobWorkEnv env) {
  return [env = std::move(env)](const Job& job, StopToken stop,
                                const ProgressSink& progress) -> absl::StatusOr<std::string> {
    v1::JobRequest request;
    if (!request.ParseFromString(job.request)) {
      return absl::DataLossError(absl::StrCat("job ", job.id, ": stored request does not parse"));
    }
    switch (request.payload_case()) {
      case v1::JobRequest::kPallet: return RunPallet(request.pallet(), env, stop, progress);
      case v1::JobRequest::kTruss: return RunTruss(request.truss(), stop, progress);
      case v1::JobRequest::PAYLOAD_NOT_SET: break;
    }
    return absl::InvalidArgumentError("job: no payload");
  };
}

}  // namespace palletplan::jobs
