// The replay: pre-checks, the build box after box, the final settle and the
// transport test (physics/replay.h). The Bullet world is physics/world.h, the
// settle loop physics/simulation.h, the pre-checks physics/precheck.h.
#include "physics/replay.h"

#include "physics/replay_options.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "physics/precheck.h"
#include "physics/simulation.h"
#include "physics/world.h"
#include "planner/status.h"

namespace palletplan::physics {

namespace {

using namespace internal;  // NOLINT: this file is the replay's own

constexpr int64_t kDeckThicknessMm = 100;

// ---------------------------------------------------------------------------
// The run.

double AutoTimeStep(const Scene& scene, const ReplayParams& p) {
  if (p.time_step_s > 0) return p.time_step_s;
  if (scene.bodies.empty()) return 1.0 / 240;
  int64_t lo = scene.bodies[0].box.z, hi = scene.bodies[0].box.max_z();
  for (const SceneBody& b : scene.bodies) {
    lo = std::min(lo, b.box.z);
    hi = std::max(hi, b.box.max_z());
  }
  return (hi - lo) > kTallLoadMm ? 1.0 / 480 : 1.0 / 240;
}

// Marks in `in_closure` body i and the bodies that carry it, down to `depth`
// levels (depth < 0: all the way to the deck).
void SupportClosure(int i, const std::vector<std::vector<int>>& supporters, int depth,
                    std::vector<char>* in_closure) {
  std::vector<int> level = {i}, next;
  (*in_closure)[i] = 1;
  for (int d = 0; (depth < 0 || d < depth) && !level.empty(); ++d) {
    next.clear();
    for (int k : level) {
      for (int j : supporters[k]) {
        if (!(*in_closure)[j]) {
          (*in_closure)[j] = 1;
          next.push_back(j);
        }
      }
    }
    level.swap(next);
  }
}

// `from`: what the motion is measured from.
std::string MoverText(const Simulation& sim, const Input& in, int i, const ReplayParams& p,
                      const char* from = "its planned pose") {
  return absl::StrFormat("%s moved %.1f mm / %.2f deg from %s (limits %g mm / %g deg)",
                         in.Name(i), sim.max_disp_mm(i), sim.max_rot_deg(i), from,
                         p.max_displacement_mm, p.max_rotation_deg);
}

// The transport test in one direction (dx, dy), in the world the load was
// built in, from its state after the final settle (`settled`: poses and
// contact caches; after an earlier direction every box is put back there).
// The load settles under plain gravity, then the horizontal level is raised
// step by step. Why not a fresh world with every box added at once: its
// contacts start cold, and light cases under heavy loads slip before the
// first level. Why the caches are restored with the poses: their friction
// anchors would pull a box back to where an earlier ramp had pushed it.
// A blow-up leaves the world unusable for the directions after it.
enum class DirectionEnd { kDone, kBlownUp, kStopped };
DirectionEnd TransportDirection(Simulation& sim, const Input& in, const ReplayParams& p, double dt,
                                const Simulation::Snapshot& settled, int dx, int dy,
                                TransportResult* result) {
  result->held_g = 0;
  const PhaseTimer settle_timer(sim.steps());
  sim.Restore(settled);
  sim.SetGravity(btVector3(0, 0, static_cast<btScalar>(-kGravity)));
  SettleOutcome o = sim.Settle(StepsFor(p.final_settle_min_s, dt), StepsFor(p.final_settle_s, dt),
                               /*end_on_move=*/true);
  result->settle_time = settle_timer.Stop(sim.steps(), dt);
  if (o.stopped) {
    result->reason = "stopped while settling before the ramp";
    return DirectionEnd::kStopped;
  }
  if (o.blown_up || o.first_mover >= 0) {
    result->reason = o.blown_up ? o.blowup_reason
                                : "while settling before the ramp: " +
                                      MoverText(sim, in, o.first_mover, p, "its settled pose");
    return o.blown_up ? DirectionEnd::kBlownUp : DirectionEnd::kDone;
  }
  sim.ResetReference();
  const int levels = static_cast<int>(std::floor(p.transport_max_g / p.transport_step_g + 1e-9));
  std::vector<double> ramp;
  for (int k = 1; k <= levels; ++k) ramp.push_back(k * p.transport_step_g);
  if (ramp.empty() || ramp.back() < p.transport_max_g - 1e-9) ramp.push_back(p.transport_max_g);
  result->reason = absl::StrFormat("held the maximum, %g g", p.transport_max_g);
  for (double level : ramp) {
    if (p.on_transport_level) p.on_transport_level(result->direction, level);
    sim.SetGravity(btVector3(static_cast<btScalar>(dx * level * kGravity),
                             static_cast<btScalar>(dy * level * kGravity),
                             static_cast<btScalar>(-kGravity)));
    o = sim.Settle(StepsFor(p.transport_min_hold_s, dt), StepsFor(p.transport_hold_s, dt),
                   /*end_on_move=*/true);
    if (o.stopped) {
      result->reason = absl::StrFormat("stopped at %g g, before the level was held", level);
      return DirectionEnd::kStopped;
    }
    if (o.blown_up || o.first_mover >= 0) {
      result->reason = absl::StrFormat(
          "at %g g: %s", level,
          o.blown_up ? o.blowup_reason
                     : MoverText(sim, in, o.first_mover, p, "its pose when the ramp began"));
      break;
    }
    result->held_g = level;
  }
  return o.blown_up ? DirectionEnd::kBlownUp : DirectionEnd::kDone;
}

// Largest (load carried / own mass) over the bodies, by the planned geometry:
// each body's weight and load go in equal shares to the bodies it stands on.
double LargestLoadRatio(const Scene& scene, const std::vector<std::vector<int>>& supporters) {
  const int n = static_cast<int>(scene.bodies.size());
  std::vector<double> load(n, 0.0);  // carried, kg
  double ratio = 0;
  // A body's supporters come earlier in the loading order: walk it backwards.
  for (int i = n - 1; i >= 0; --i) {
    const double m = scene.bodies[i].mass_kg;
    ratio = std::max(ratio, load[i] / m);
    if (supporters[i].empty()) continue;
    const double share = (m + load[i]) / static_cast<double>(supporters[i].size());
    for (int j : supporters[i]) load[j] += share;
  }
  return ratio;
}

absl::StatusOr<StabilityReport> Run(const Input& in, const ReplayParams& params,
                                    StopToken stop) {
  const auto wall_start = std::chrono::steady_clock::now();
  RETURN_IF_ERROR(ValidateParams(params));
  std::vector<std::vector<int>> supporters;
  RETURN_IF_ERROR(PreCheck(in, params, &supporters));
  ReplayParams p = params;
  if (LargestLoadRatio(in.scene, supporters) > p.heavy_load_ratio) {
    p.solver_iterations = std::max(p.solver_iterations, p.heavy_load_solver_iterations);
    if (p.time_step_s == 0)
      p.time_step_s = std::min(AutoTimeStep(in.scene, p), p.heavy_load_time_step_s);
  }

  const Scene& scene = in.scene;
  const int n = static_cast<int>(scene.bodies.size());
  const double dt = AutoTimeStep(scene, p);
  StabilityReport report;
  report.max_displacement_mm = p.max_displacement_mm;
  report.max_rotation_deg = p.max_rotation_deg;
  report.time_step_s = dt;
  report.solver_iterations = p.solver_iterations;
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  // Why the replay was interrupted (a stop seen by a settle is a cancel when
  // the token no longer says).
  auto stop_reason = [&] {
    const StopReason r = stop.Poll();
    return r == StopReason::kNone ? StopReason::kCancelled : r;
  };

  Simulation sim(in, p, dt, stop);
  bool stopped = false;
  bool blown_up = false;
  std::string phase;
  auto note_mover = [&](const SettleOutcome& o, const std::string& when) {
    if (o.first_mover >= 0 && report.first_moved_index < 0) {
      report.first_moved_index = in.report_index[o.first_mover];
      // The step it passed the limits; MoverText gives its largest motion
      // by the end of that settle.
      report.first_moved_step = o.first_mover_step;
      report.reason = absl::StrFormat("%s; past the limits at step %d (%.3f s), %s",
                                      MoverText(sim, in, o.first_mover, p), o.first_mover_step,
                                      o.first_mover_step * dt, when);
    }
    if (o.blown_up) {
      blown_up = true;
      report.reason = o.blowup_reason + ", " + when +
                      (report.reason.empty() ? "" : "; before that: " + report.reason);
    }
    stopped = stopped || o.stopped;
  };

  // Build: one box at a time in loading order.
  const int min_box = StepsFor(p.settle_min_per_box_s, dt);
  const int max_box = StepsFor(p.settle_per_box_s, dt);
  std::vector<char> keep(n, 0);
  const PhaseTimer build_timer(sim.steps());
  for (int k = 0; k < n && !stopped && !blown_up; ++k) {
    if (p.freeze_settled) {
      std::fill(keep.begin(), keep.end(), 0);
      SupportClosure(k, supporters, p.settle_support_depth, &keep);
      for (int i = 0; i < k; ++i) sim.SetFrozen(i, !(keep[i] || sim.moving(i)));
    }
    sim.Add(k);
    const SettleOutcome o = sim.Settle(std::min(min_box, max_box), max_box,
                                       /*end_on_move=*/p.stop_at_first_move);
    note_mover(o, "settling after " + in.Name(k) + " was placed");
    if (p.on_box) p.on_box(k + 1, n);
    if (report.first_moved_index >= 0) break;
  }
  report.build_steps = sim.steps();
  report.build_time = build_timer.Stop(sim.steps(), dt);
  // Final settle of what was built, everything dynamic.
  const PhaseTimer final_timer(sim.steps());
  if (!stopped && !blown_up && !(p.stop_at_first_move && report.first_moved_index >= 0)) {
    for (int i = 0; i < n; ++i) sim.SetFrozen(i, false);
    const SettleOutcome o =
        sim.Settle(std::min(StepsFor(p.final_settle_min_s, dt), StepsFor(p.final_settle_s, dt)),
                   StepsFor(p.final_settle_s, dt), /*end_on_move=*/p.stop_at_first_move,
                   p.final_rest_steps, p.jitter_is_rest);
    note_mover(o, "in the final settle");
  }
  report.final_settle_time = final_timer.Stop(sim.steps(), dt);

  report.steps = sim.steps();
  report.simulated_s = sim.steps() * dt;
  report.boxes.resize(n);
  for (int i = 0; i < n; ++i) {
    BoxMotion& m = report.boxes[i];
    m.index = in.report_index[i];
    m.id = scene.bodies[i].id;
    m.displacement_mm = sim.max_disp_mm(i);
    m.rotation_deg = sim.max_rot_deg(i);
    m.moved = sim.moved(i);
    m.fell = sim.Fell(i);
  }
  std::sort(report.boxes.begin(), report.boxes.end(),
            [](const BoxMotion& a, const BoxMotion& b) { return a.index < b.index; });
  if (stopped) {  // during the build or the final settle
    report.verdict = Verdict::kNotRun;
    report.stopped = stop_reason();
    report.wall_s = wall();
    return report;
  }
  report.verdict = (blown_up || report.first_moved_index >= 0) ? Verdict::kUnstable
                                                               : Verdict::kStable;

  if (p.transport_test) {
    static constexpr struct {
      const char* name;
      int dx, dy;
    } kDirections[] = {{"+x", 1, 0}, {"-x", -1, 0}, {"+y", 0, 1}, {"-y", 0, -1}};
    const PhaseTimer transport_timer(sim.steps());
    const Simulation::Snapshot settled = sim.Save();
    std::string blown_up_in, stopped_in;
    for (const auto& d : kDirections) {
      TransportResult t;
      t.direction = d.name;
      if (report.verdict != Verdict::kStable) {
        t.reason = "not run: the load is UNSTABLE";
      } else if (!blown_up_in.empty()) {
        t.reason = "not run: the simulation blew up in direction " + blown_up_in;
      } else if (!stopped_in.empty()) {
        t.reason = absl::StrFormat("not run: the replay was stopped (%s) in direction %s",
                                   StopReasonName(report.stopped), stopped_in);
      } else {
        const PhaseTimer direction_timer(sim.steps());
        const DirectionEnd end = TransportDirection(sim, in, p, dt, settled, d.dx, d.dy, &t);
        t.time = direction_timer.Stop(sim.steps(), dt);
        report.transport_simulated_s += t.time.simulated_s;
        if (end == DirectionEnd::kBlownUp) blown_up_in = d.name;
        if (end == DirectionEnd::kStopped) {
          // The build's verdict stands; what the test measured is kept.
          stopped_in = d.name;
          report.stopped = stop_reason();
          t.reason = absl::StrFormat("%s (%s)", t.reason, StopReasonName(report.stopped));
        }
      }
      report.transport.push_back(std::move(t));
    }
    report.transport_time = transport_timer.Stop(sim.steps(), dt);
  }
  report.wall_s = wall();
  return report;
}

}  // namespace

absl::Status ValidateParams(const ReplayParams& p) {
  return ValidateOptions(ReplayOptions(), p, "params.");
}

absl::StatusOr<StabilityReport> ReplayScene(const Scene& scene, const ReplayParams& params,
                                            StopToken stop) {
  Input in{scene, {}};
  in.report_index.resize(scene.bodies.size());
  std::iota(in.report_index.begin(), in.report_index.end(), 0);
  return Run(in, params, std::move(stop));
}

absl::StatusOr<StabilityReport> Replay(const Plan& plan, const ReplayParams& params,
                                       StopToken stop) {
  const Pallet& pallet = plan.pallet;
  if (pallet.length_mm <= 0 || pallet.width_mm <= 0 || pallet.max_load_height_mm < 0 ||
      pallet.length_mm > kMaxBodySizeMm || pallet.width_mm > kMaxBodySizeMm) {
    return absl::InvalidArgumentError(
        absl::StrFormat("replay pre-check: pallet %d x %d mm (max load height %d mm) is not a "
                        "valid deck",
                        pallet.length_mm, pallet.width_mm, pallet.max_load_height_mm));
  }
  // Loading order: by seq; equal seq keeps the placements' order.
  std::vector<int> order(plan.placements.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return plan.placements[a].seq < plan.placements[b].seq;
  });
  Scene scene;
  scene.statics.push_back(Box{0, 0, -kDeckThicknessMm, pallet.length_mm, pallet.width_mm,
                              kDeckThicknessMm});
  const int64_t height = pallet.max_load_height_mm > 0 ? pallet.max_load_height_mm
                                                        : kMaxCoordinateMm;
  scene.envelope = Box{0, 0, 0, pallet.length_mm, pallet.width_mm, height};
  scene.bodies.reserve(order.size());
  for (int i : order) {
    const Placement& pl = plan.placements[i];
    scene.bodies.push_back(SceneBody{pl.sku, pl.box, pl.weight_g / 1000.0});
  }
  Input in{scene, order};
  return Run(in, params, std::move(stop));
}

}  // namespace palletplan::physics
