// Physics verification: replay a plan in a fresh headless Bullet world, the
// way a robot builds it, and judge it by what the simulation measures.
//
// Contract (issue 3): one world per call, created and torn down inside the
// call; fixed time step; deterministic (same input -> bit-identical report).
// Bullet never appears in this header: callers see plain structs.
//
// Thread safety: Replay() is reentrant; concurrent calls share nothing.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/geometry.h"
#include "planner/plan.h"
#include "planner/stop_token.h"

namespace palletplan::physics {

struct ReplayParams {
  // Contact friction coefficient between two bodies (box-box, box-deck);
  // each body gets sqrt(mu) since Bullet multiplies the two.
  double friction = 0.5;
  // Fixed step in seconds; 0 = automatic (1/240 s, 1/480 s above 2 m).
  double time_step_s = 0;
  int solver_iterations = 20;
  // Settling time after each box is added, and for the finished load.
  double settle_per_box_s = 0.25;
  double final_settle_s = 2.0;
  // Verdict thresholds: a box that moved more than this, or turned more than
  // this, has moved; the load is UNSTABLE.
  double max_displacement_mm = 10.0;
  double max_rotation_deg = 2.0;
  // Transport test (EUMOS 40509 spirit): tilted gravity in +x, -x, +y, -y,
  // raised in steps up to the maximum; reports the largest level held.
  bool transport_test = true;
  double transport_max_g = 0.5;
  double transport_step_g = 0.05;
  double transport_hold_s = 1.0;  // time each level is held
};

enum class Verdict { kNotRun, kStable, kUnstable };
const char* VerdictName(Verdict v);  // "NOT_RUN", "STABLE", "UNSTABLE"

struct BoxMotion {
  int index = 0;            // index in the input order (plan placement / body)
  std::string id;           // sku or part id
  double displacement_mm = 0;
  double rotation_deg = 0;
  bool moved = false;       // past either threshold
  bool fell = false;        // ended lower than its planned base by > half its height
};

struct TransportResult {
  std::string direction;    // "+x", "-x", "+y", "-y"
  double held_g = 0;        // largest acceleration (in g) the load held
};

struct StabilityReport {
  Verdict verdict = Verdict::kNotRun;
  std::string reason;              // why UNSTABLE (first mover, NaN, runaway ...)
  int first_moved_index = -1;      // first body past the threshold, -1 if none
  int first_moved_step = -1;       // at which simulation step
  double max_displacement_mm = 0;  // thresholds used
  double max_rotation_deg = 0;
  double simulated_s = 0;
  double wall_s = 0;
  std::vector<BoxMotion> boxes;
  std::vector<TransportResult> transport;  // empty when the test was off
  StopReason stopped = StopReason::kNone;  // replay interrupted: verdict NOT_RUN
};

// A generic scene: static bodies (deck, bin walls) and dynamic boxes added one
// at a time in `bodies` order. Boxes in mm / grams, the planner's frame.
struct SceneBody {
  std::string id;
  Box box;
  double mass_kg = 0;
};
struct Scene {
  std::vector<Box> statics;       // the deck is one of them
  std::vector<SceneBody> bodies;  // loading order
  // Envelope the bodies must start inside (pre-check), e.g. pallet x height;
  // for open bins with overhang, the caller widens it.
  Box envelope;
};

// Pre-checks (before a single step) reject with INVALID_ARGUMENT naming the
// bodies: overlaps, outside the envelope, floating (nothing under any part of
// the base), non-finite / non-positive / absurd sizes or masses.
// During the run, a NaN transform or runaway velocity ends it as UNSTABLE
// with the reason. A stop request ends it with verdict NOT_RUN, `stopped` set.
absl::StatusOr<StabilityReport> ReplayScene(const Scene& scene, const ReplayParams& params,
                                            StopToken stop = {});

// The pallet plan replayed in its loading order (seq) on a static deck of the
// pallet's size.
absl::StatusOr<StabilityReport> Replay(const Plan& plan, const ReplayParams& params = {},
                                       StopToken stop = {});

}  // namespace palletplan::physics
