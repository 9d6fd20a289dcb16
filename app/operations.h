// The use cases (app/operation.h): one function per operation. Each takes
// validated domain input (api/ builds it from the wire), a stop token (the
// caller's cancel and deadline; a time limit of the options is chained onto
// it) and a progress sink, and returns a domain result. No proto, no gRPC.
//
// Thread safety: reentrant; concurrent calls share nothing.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "app/operation.h"
#include "app/pipeline.h"
#include "physics/replay.h"
#include "planner/order.h"
#include "planner/plan.h"
#include "planner/sequence/loading_sequence.h"
#include "planner/stop_token.h"
#include "planner/truss/truss_placer.h"

namespace palletplan::app {

// Plan a pallet: PlanAndVerify (plan -> loading sequence -> replay, the
// safety net) of `order`, stopped by `stop` or at options.time_limit_s
// (then the best plan so far, marked stopped, and no replay). Progress:
// PLANNING (k, iteration, boxes placed, best score, runs of the sweep), then
// VERIFYING (boxes replayed, transport direction and level, directions
// ended). The sink is called from the planner's and the replay's threads,
// one call at a time. Errors as
// PlanAndVerify's (INTERNAL when the replay rejects the planner's plan).
absl::StatusOr<VerifiedPlan> PlanPallet(const Order& order, const PipelineOptions& options,
                                        StopToken stop, const ProgressSink& progress = {});

// Verify a plan from anywhere against its order: the replay's report and the
// order's limits the plan breaks (pallet weight, load on top, orientations,
// more boxes than ordered). Progress: VERIFYING (boxes replayed, transport
// direction and level, directions ended), one call at a time. Errors: the
// replay's pre-checks (INVALID_ARGUMENT naming the boxes).
struct VerifyResult {
  physics::StabilityReport report;
  std::vector<std::string> violations;
};
absl::StatusOr<VerifyResult> VerifyPlan(const Order& order, const Plan& plan,
                                        const physics::ReplayParams& params, StopToken stop,
                                        const ProgressSink& progress = {});

// Sequence a plan: a loading order of `boxes` (given in loading-position
// order) for `robot`, or the proof that there is none (Pienkosz Algorithm 1).
sequence::SequenceResult SequencePlan(const std::vector<Box>& boxes, RobotModel robot);

// Plan a truss job: the placer, then (unless !replay) the physics replay of
// every bin, one thread; a stop leaves the bins not yet replayed NOT_RUN.
// Progress: PLACING, then VERIFYING. Errors: INTERNAL when the replay's
// pre-checks refuse a bin the placer made (a placer bug).
absl::StatusOr<truss::TrussPlan> PlanTruss(const truss::TrussJob& job, bool replay,
                                           StopToken stop, const ProgressSink& progress = {});

}  // namespace palletplan::app
