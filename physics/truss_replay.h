// Physics replay of truss bins (Azam's open sorting bins) on
// physics::ReplayScene: each bin is a static floor of the bin's inner size and
// two side walls along its length; its ends are open (x < 0 and x > length),
// so overhanging parts stick out over nothing, as in the thesis' Unity cell.
// The bin's parts are dropped in placement order (seq), each with its mass,
// overhangs included; the verdict is ReplayScene's (default 10 mm / 2°).
//
// Thread safety: reentrant; VerifyTrussPlan replays bins on up to `threads`
// threads, each bin in its own world (the result does not depend on it).
#pragma once

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "physics/replay.h"
#include "planner/stop_token.h"
#include "planner/truss/truss_placer.h"

namespace palletplan::physics {

struct TrussReplayParams {
  // The scene replay's settings. Differences from the pallet defaults: no
  // transport test (a sorting bin is moved by hand or cart; ±x tilts would
  // slide parts out of the open ends, which is not what the verdict asks).
  ReplayParams replay = [] {
    ReplayParams p;
    p.transport_test = false;
    return p;
  }();
  int64_t floor_thickness_mm = 20;
  // Side walls along the bin's length at y < 0 and y > width; 0 = no walls.
  int64_t wall_height_mm = 150;
  int64_t wall_thickness_mm = 20;
  // Bins replayed at the same time (0 = hardware concurrency).
  int threads = 0;
};

// The scene of bin `bin` of `plan`: statics (floor, walls) and the bin's parts
// in seq order, ids = part ids, masses from the job. Envelope: x in
// [-length/2, 3 length/2] (a part with 2/3 inside overhangs at most half the
// bin), y in [0, width], z in [0, 10 m].
// REQUIRES: plan was made by PlanTruss(job); 0 <= bin < plan.bins.size().
Scene TrussBinScene(const truss::TrussJob& job, const truss::TrussPlan& plan, int bin,
                    const TrussReplayParams& params = {});

// Replays one bin. Errors: ReplayScene's (INVALID_ARGUMENT from the
// pre-checks: overlapping or floating parts, bad sizes).
absl::StatusOr<StabilityReport> ReplayTrussBin(const truss::TrussJob& job,
                                               const truss::TrussPlan& plan, int bin,
                                               const TrussReplayParams& params = {},
                                               StopToken stop = {});

// Replays every bin and writes each verdict into plan->bins[i].verification.
// An empty bin is STABLE with nothing to replay. A pre-check error fails the
// call (a placer bug: the bins' verifications are left NOT_RUN). A stop
// request leaves the bins not yet replayed NOT_RUN.
absl::Status VerifyTrussPlan(const truss::TrussJob& job, truss::TrussPlan* plan,
                             const TrussReplayParams& params = {}, StopToken stop = {});

// The per-bin summary stored in a TrussPlan from a full report.
truss::BinVerification ToBinVerification(const StabilityReport& report);

}  // namespace palletplan::physics
