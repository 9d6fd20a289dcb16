#include "server/pipeline.h"

#include "absl/strings/str_cat.h"
#include "planner/sequence/loading_sequence.h"

namespace palletplan {

absl::StatusOr<VerifiedPlan> PlanAndVerify(const Order& order, const PipelineOptions& options,
                                           StopToken stop, const ProgressFn& progress) {
  BeamSearchParams beam = options.beam;
  if (options.robot_constraint) beam.drop_filter = sequence::RobotPackableFilter(options.robot);
  VerifiedPlan out;
  out.plan = PlanPallet(order, beam, stop, progress);

  // The planner's seq is a gravity order; the sequencer turns it into an
  // order the robot model can build, or says why there is none.
  out.plan.robot = options.robot;
  if (absl::Status s = sequence::ApplySequence(out.plan, options.robot); s.ok()) {
    out.plan.robot_packable = true;
  } else {
    out.plan.robot_packable = false;
    out.plan.sequence_note = std::string(s.message());
  }

  if (!options.verify || out.plan.stopped != StopReason::kNone) {
    out.report.stopped = out.plan.stopped;
    return out;
  }
  absl::StatusOr<physics::StabilityReport> report = physics::Replay(out.plan, options.replay, stop);
  if (!report.ok())
    return absl::InternalError(
        absl::StrCat("the planner made a plan the replay rejects: ", report.status().message()));
  out.report = *std::move(report);
  return out;
}

absl::StatusOr<physics::StabilityReport> VerifyPlan(const Order& order, const Plan& plan,
                                                    const physics::ReplayParams& params,
                                                    StopToken stop) {
  (void)order;  // masses are already in the plan's placements (FromProto took them from it)
  return physics::Replay(plan, params, stop);
}

}  // namespace palletplan
