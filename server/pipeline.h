// The planning pipeline palletd, palletbench and the job runner share:
// plan (beam search) -> loading sequence for the robot model -> physics
// replay. A plan whose replay fails is never reported as stable.
//
// No gRPC here: the RPC handlers convert at the edge and call this.
#pragma once

#include "absl/status/statusor.h"
#include "physics/replay.h"
#include "planner/order.h"
#include "planner/pallet_planner.h"
#include "planner/plan.h"
#include "planner/stop_token.h"

namespace palletplan {

struct PipelineOptions {
  BeamSearchParams beam;
  physics::ReplayParams replay;
  bool verify = true;  // run the physics replay (off: verdict NOT_RUN)
  // The loading sequence is computed for this robot model (Pienkosz 2024).
  RobotModel robot = RobotModel::kOneSided;
  // Robot-packability as a hard constraint on drops (Schuster §III-C): the
  // plan is then always buildable by `robot`. Overrides beam.drop_filter.
  bool robot_constraint = false;
};

struct VerifiedPlan {
  Plan plan;
  physics::StabilityReport report;  // verdict NOT_RUN when verify is off
};

// Plans, sequences and (unless off) replays `order`. Errors only when the
// replay's pre-checks reject the plan (a planner bug: INTERNAL). A stop
// request ends the planning with the best plan so far and skips the replay
// (verdict NOT_RUN, report.stopped set).
absl::StatusOr<VerifiedPlan> PlanAndVerify(const Order& order, const PipelineOptions& options,
                                           StopToken stop = {}, const ProgressFn& progress = {});

// Replays a plan that came from anywhere (VerifyPlan RPC, palletctl verify).
// REQUIRES: `plan` was built against `order` (masses come from it).
absl::StatusOr<physics::StabilityReport> VerifyPlan(const Order& order, const Plan& plan,
                                                    const physics::ReplayParams& params,
                                                    StopToken stop = {});

}  // namespace palletplan
