// Physics verification: replay a plan in a fresh headless Bullet world, the
// way a robot builds it, and judge it by what the simulation measures.
//
// Contract: one world per call, created and torn down inside the call; fixed
// time step; deterministic (same input -> bit-identical report).
// Bullet never appears in this header: callers see plain structs.
//
// Thread safety: Replay() is reentrant; concurrent calls share no state of
// their own (Bullet keeps a few global statistics counters, e.g. gNumManifold,
// that concurrent worlds update without locks; they do not affect results).
//
// Cost: see docs/BENCHMARKS.md ("Physics replay"); the transport test costs
// several times the final settle (four directions, every box dynamic).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/geometry.h"
#include "planner/plan.h"
#include "planner/stop_token.h"
#include "planner/verdict.h"

namespace palletplan::physics {

// Every field's range, unit and help is in the option table
// (physics/replay_options.h, docs/OPTIONS.md); ValidateParams checks them.
struct ReplayParams {
  // Contact friction coefficient between two bodies (box-box, box-deck);
  // each body gets sqrt(mu) since Bullet multiplies the two.
  double friction = 0.5;
  // Fixed step in seconds; 0 = automatic (1/240 s, 1/480 s above 2 m).
  double time_step_s = 0;
  int solver_iterations = 20;
  // Heavy loads: when some box carries more than heavy_load_ratio times its
  // own mass (by the planned geometry: each box's weight and load shared
  // equally among the boxes it stands on), the whole replay uses
  // heavy_load_solver_iterations instead of solver_iterations and (when
  // time_step_s is automatic) a step of at most heavy_load_time_step_s.
  // Why these values: docs/PHYSICS-INVESTIGATION.md, "Replay parameters".
  double heavy_load_ratio = 15;
  int heavy_load_solver_iterations = 60;
  double heavy_load_time_step_s = 1.0 / 480;
  // Settling time after each box is added, and for the finished load. These
  // are the longest settles: a settle ends early at the end of the first rest
  // window (rest_steps steps) after its minimum (settle_min_per_box_s /
  // final_settle_min_s) in which every simulated box was at rest. A box that
  // is tipping or sliding is never at rest, so it runs the whole time.
  double settle_per_box_s = 0.25;
  double final_settle_s = 2.0;
  double settle_min_per_box_s = 0.05;
  double final_settle_min_s = 0.25;
  // At rest: over the window every simulated box moved and turned slower than
  // these on average (mm/s, degrees/s). A window mean, not one step's
  // velocity: Bullet's resting contacts jitter at several mm/s.
  double rest_linear_mm_s = 2.0;
  double rest_angular_deg_s = 0.5;
  int rest_steps = 6;
  // The rest window of the final settle (everything dynamic), steps; longer
  // than rest_steps (docs/PHYSICS-INVESTIGATION.md, "Replay parameters").
  int final_rest_steps = 48;
  // In the final settle a box also counts as at rest over a window in which
  // it came no farther from its planned pose (displacement or rotation) than
  // it had already been, by more than the window's rest motion: it jitters
  // inside the reach it already had, while a box that creeps or tips goes
  // farther each window. The verdict thresholds are the same. false = at
  // rest only below the rest speeds (docs/PHYSICS-INVESTIGATION.md).
  bool jitter_is_rest = true;
  // Build speed-up: while box k settles, only box k, the boxes that carry it
  // (from the planned geometry, settle_support_depth levels down) and boxes
  // not yet at rest are simulated; the other, settled boxes are frozen in place
  // as static bodies. Everything is dynamic again for the final settle and the
  // transport test. false = every box placed so far is simulated every step.
  bool freeze_settled = true;
  // How many levels of carrying boxes are simulated with box k (1 = the boxes
  // it stands on, 2 = also theirs, ...; -1 = all the way down to the deck).
  // Deeper boxes stay frozen while k settles; the final settle moves them all.
  int settle_support_depth = 1;
  // After the first box moved past a threshold the build stops (no further
  // boxes are added) and the boxes placed so far run the final settle, so the
  // report shows what fell. true = end at once, at the first mover.
  bool stop_at_first_move = false;
  // A box faster than this (m/s) ends the replay as UNSTABLE (numerical
  // blow-up; a box falling off a 3 m load reaches about 8 m/s).
  double runaway_speed_m_s = 20.0;
  // Pre-check: a box is supported when the top of the deck or of an earlier
  // box lies at most this far below its base (and under part of its base).
  double support_gap_mm = 2.0;
  // Each dynamic box is simulated this much narrower in x and in y (half on
  // either side; its height is exact), so that neighbours planned exactly
  // side by side do not touch (such contacts carry no load but make the
  // solver jitter). It moves a support edge by a quarter of a millimetre.
  double side_clearance_mm = 0.5;
  // Verdict thresholds: a box that moved more than this, or turned more than
  // this, has moved; the load is UNSTABLE.
  double max_displacement_mm = 10.0;
  double max_rotation_deg = 2.0;
  // Transport test (EUMOS 40509 spirit): tilted gravity in +x, -x, +y, -y,
  // raised in steps up to the maximum; reports the largest level held. "+x"
  // = the load is pushed toward +x by a horizontal a = level * g. A level is
  // lost when a box moves past the verdict thresholds (measured from its pose
  // at the start of the ramp).
  bool transport_test = true;
  double transport_max_g = 0.5;
  double transport_step_g = 0.05;
  double transport_hold_s = 1.0;  // time each level is held (at most)
  // A level is held once it has run this long and the load is at rest
  // (rest_*); a load that is moving runs the whole transport_hold_s.
  double transport_min_hold_s = 0.1;

  // Progress of the build, for job watchers: called in the replaying thread
  // after each box has settled, with (boxes built so far, boxes in all).
  // Must be cheap. Empty = none.
  std::function<void(int done, int total)> on_box;
  // Progress of the transport test, likewise: called as each level of a
  // direction begins, with the direction ("+x" ...) and the level (g).
  std::function<void(const std::string& direction, double level_g)> on_transport_level;
};

// Checks the parameters: INVALID_ARGUMENT naming the field ("params.friction:
// must be finite and >= 0, got nan") or OK.
absl::Status ValidateParams(const ReplayParams& params);

// The domain's verdict (planner/verdict.h), under its physics name.
using palletplan::Verdict;
using palletplan::VerdictName;

struct BoxMotion {
  int index = 0;            // index in the input order (plan placement / body)
  std::string id;           // sku or part id
  // Largest displacement of the centre from its planned position, and
  // largest rotation from its planned orientation, seen during the build and
  // the final settle (not the transport test).
  double displacement_mm = 0;
  double rotation_deg = 0;
  bool moved = false;       // past either threshold
  bool fell = false;        // ended lower than its planned base by > half its height
};

// Where a part of the replay spent its time. simulated_s and steps are part
// of the determinism contract; wall_s and cpu_s (CPU time of the thread that
// ran it) are measurements.
struct PhaseTime {
  double simulated_s = 0;
  int steps = 0;
  double wall_s = 0;
  double cpu_s = 0;
};

struct TransportResult {
  std::string direction;    // "+x", "-x", "+y", "-y"
  double held_g = 0;        // largest acceleration (in g) the load held
  // What ended the ramp: the first box that moved at the next level, or that
  // the maximum was held.
  std::string reason;
  PhaseTime time;           // the whole direction
  PhaseTime settle_time;    // of which the settle before the ramp
};

struct StabilityReport {
  Verdict verdict = Verdict::kNotRun;
  std::string reason;              // why UNSTABLE (first mover, NaN, runaway ...)
  int first_moved_index = -1;      // first body past the threshold, -1 if none
  int first_moved_step = -1;       // simulation step at which it passed them
  double max_displacement_mm = 0;  // thresholds used
  double max_rotation_deg = 0;
  double simulated_s = 0;  // build + final settle (transport not included)
  int steps = 0;           // simulation steps of build + final settle
  int build_steps = 0;     // of which the build (before the final settle)
  double time_step_s = 0;  // step used
  int solver_iterations = 0;  // solver iterations used (see heavy_load_ratio)
  double transport_simulated_s = 0;  // all directions together
  double wall_s = 0;       // whole call, transport included
  // Where the time went: the build (box after box), the final settle, and the
  // transport test (every direction; each one's own: TransportResult::time).
  PhaseTime build_time, final_settle_time, transport_time;
  std::vector<BoxMotion> boxes;
  // Empty when the test was off. Run only on a STABLE build, in the world it
  // was built in: before each direction the world is put back in its state
  // after the final settle (every box's pose and the contact caches) and
  // settled under plain gravity, so directions do not influence one another;
  // an UNSTABLE load gets held_g = 0 in every direction.
  std::vector<TransportResult> transport;
  // Set when a stop request interrupted the replay. During the build or the
  // final settle the verdict is then NOT_RUN. During the transport test the
  // build's verdict stands: the directions finished keep their results, the
  // one interrupted reports the level it held so far (a lower bound) and the
  // rest say they were not run.
  StopReason stopped = StopReason::kNone;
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
  // An envelope with a zero extent means "no envelope check".
  Box envelope;
};

// Pre-checks (before a single step) reject with INVALID_ARGUMENT naming the
// bodies (index and id): overlaps (interiors intersect by > 0 mm), outside the
// envelope, floating (nothing under any part of the base: no static and no
// body EARLIER in the loading order within support_gap_mm below it), sizes
// outside [5 mm, 100 m], masses not finite or outside [1 g, 100 t], and bad
// parameters (ValidateParams). A box that rests on only a sliver of support
// (a corner) passes the pre-checks; the simulation decides it.
// During the run, a NaN transform or runaway velocity ends it as UNSTABLE
// with the reason. A stop request ends it with verdict NOT_RUN, `stopped` set.
absl::StatusOr<StabilityReport> ReplayScene(const Scene& scene, const ReplayParams& params,
                                            StopToken stop = {});

// The pallet plan replayed in its loading order (seq) on a static deck of the
// pallet's size.
absl::StatusOr<StabilityReport> Replay(const Plan& plan, const ReplayParams& params = {},
                                       StopToken stop = {});

}  // namespace palletplan::physics
