#include "app/operations.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "physics/truss_replay.h"
#include "planner/plan_checker.h"

namespace palletplan::app {

StopSource TimeLimited(const StopToken& stop, double time_limit_s) {
  std::optional<StopToken::Clock::time_point> deadline;
  if (time_limit_s > 0) {
    deadline = StopToken::Clock::now() +
               std::chrono::milliseconds(std::max<int64_t>(
                   1, static_cast<int64_t>(std::llround(time_limit_s * 1000))));
  }
  return StopSource::Linked(stop, deadline);
}

absl::StatusOr<VerifiedPlan> PlanPallet(const Order& order, const PipelineOptions& options,
                                        StopToken stop, const ProgressSink& progress) {
  const StopSource limited = TimeLimited(stop, options.time_limit_s);
  if (!progress) return PlanAndVerify(order, options, limited.token());

  Progress base;
  base.boxes_total = static_cast<int>(order.total_boxes());
  base.phase = "PLANNING";
  progress(base);
  Progress last = base;  // the planner's last report, for the replay's
  PipelineOptions with_progress = options;
  const ProgressFn on_plan = [&](const PlanProgress& p) {
    Progress jp = base;
    jp.k = p.k;
    jp.iteration = p.iteration;
    jp.boxes_placed = p.boxes_placed;
    jp.best_score = p.best_score;
    jp.runs_done = p.runs_done;
    jp.runs_total = p.runs_total;
    if (p.runs_total > 0 && p.runs_done >= p.runs_total) {
      jp.phase = "VERIFYING";  // the sweep is over: sequence and replay follow
      jp.replay_total = options.verify ? p.boxes_placed : 0;
    }
    last = jp;
    progress(jp);
  };
  with_progress.replay.on_box = [&](int done, int total) {
    Progress jp = last;
    jp.phase = "VERIFYING";
    jp.replay_done = done;
    jp.replay_total = total;
    last = jp;
    progress(jp);
  };
  with_progress.replay.on_transport_level = [&](const std::string& direction, double g) {
    Progress jp = last;
    jp.transport_direction = direction;
    jp.transport_g = g;
    progress(jp);
  };
  return PlanAndVerify(order, with_progress, limited.token(), on_plan);
}

absl::StatusOr<VerifyResult> VerifyPlan(const Order& order, const Plan& plan,
                                        const physics::ReplayParams& params, StopToken stop,
                                        const ProgressSink& progress) {
  physics::ReplayParams p = params;
  if (progress) {
    p.on_box = [&](int done, int total) {
      Progress jp;
      jp.phase = "VERIFYING";
      jp.replay_done = done;
      jp.replay_total = total;
      progress(jp);
    };
  }
  VerifyResult out;
  absl::StatusOr<physics::StabilityReport> report = physics::Replay(plan, p, std::move(stop));
  if (!report.ok()) return report.status();
  out.report = *std::move(report);
  CheckOptions rules;
  rules.check_support = false;  // the replay's to judge
  rules.counts_at_most = true;  // the plan need not list what it left off
  rules.size_tolerance_mm = 1;  // as the plan reader rounds the extents
  out.violations = CheckPlan(order, plan, rules);
  return out;
}

sequence::SequenceResult SequencePlan(const std::vector<Box>& boxes, RobotModel robot) {
  return sequence::Sequence(boxes, robot);
}

absl::StatusOr<truss::TrussPlan> PlanTruss(const truss::TrussJob& job, bool replay,
                                           StopToken stop, const ProgressSink& progress) {
  Progress p;
  p.phase = "PLACING";
  p.boxes_total = static_cast<int>(job.parts.size());
  if (progress) progress(p);
  truss::TrussPlan plan = truss::PlanTruss(job);
  if (!replay) return plan;
  p.phase = "VERIFYING";
  p.boxes_placed = static_cast<int>(std::count_if(
      plan.parts.begin(), plan.parts.end(),
      [](const truss::PartPlacement& part) { return part.status == truss::PartStatus::kInBin; }));
  if (progress) progress(p);
  physics::TrussReplayParams params;
  params.threads = 1;  // one operation, one thread: callers bound the concurrency
  if (absl::Status s = physics::VerifyTrussPlan(job, &plan, params, std::move(stop)); !s.ok()) {
    return absl::InternalError(absl::StrCat("truss replay: ", s.message()));
  }
  return plan;
}

}  // namespace palletplan::app
