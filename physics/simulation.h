// Internal to physics/: one replay's world with its bookkeeping (which
// bodies are in it, their reference poses, how far they moved) and the settle
// loop every phase of the replay runs.
#pragma once

#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "physics/replay.h"
#include "physics/world.h"
#include "planner/stop_token.h"

namespace palletplan::physics::internal {

inline constexpr double kTallLoadMm = 2000;  // above this the step halves
inline constexpr int kStopPollEverySteps = 4;

// ---------------------------------------------------------------------------
// The scene with the names the report uses: body i of the scene is reported as
// box report_index[i].
struct Input {
  const Scene& scene;
  std::vector<int> report_index;
  std::string Name(int i) const {
    return absl::StrFormat("box %d '%s'", report_index[i], scene.bodies[i].id);
  }
};

// CPU time of the calling thread, seconds.
inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// Measures a phase from construction to Stop(): its simulation steps (of a
// step counter the caller passes both times), wall time and this thread's CPU
// time. Not thread-safe; one per phase.
class PhaseTimer {
 public:
  PhaseTimer(int steps_now)
      : steps0_(steps_now), wall0_(std::chrono::steady_clock::now()), cpu0_(ThreadCpuSeconds()) {}
  PhaseTime Stop(int steps_now, double dt) const {
    PhaseTime t;
    t.steps = steps_now - steps0_;
    t.simulated_s = t.steps * dt;
    t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    t.cpu_s = ThreadCpuSeconds() - cpu0_;
    return t;
  }

 private:
  int steps0_;
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_;
};

inline int StepsFor(double seconds, double dt) {
  if (seconds <= 0) return 0;
  return std::max(1, static_cast<int>(std::ceil(seconds / dt - 1e-9)));
}

// What a settle ended with.
struct SettleOutcome {
  bool stopped = false;      // stop token fired
  bool blown_up = false;     // NaN transform or runaway velocity
  std::string blowup_reason;
  int first_mover = -1;      // body that passed a threshold in this settle
  int first_mover_step = -1;  // the run's step count when it did
  bool at_rest = false;      // ended because everything was at rest
};

// A world with the scene's statics and the bookkeeping of one run: which
// bodies are in it, their reference poses, how far they moved.
class Simulation {
 public:
  Simulation(const Input& in, const ReplayParams& p, double dt, StopToken stop)
      : in_(in),
        p_(p),
        dt_(dt),
        stop_(std::move(stop)),
        world_(p, dt),
        n_(static_cast<int>(in.scene.bodies.size())),
        handle_(n_, -1),
        gone_(n_, false),
        moving_(n_, false),
        reference_(n_),
        window_pose_(n_),
        window_disp_mm_(n_, 0.0),
        window_rot_deg_(n_, 0.0),
        max_disp_mm_(n_, 0.0),
        max_rot_deg_(n_, 0.0),
        moved_(n_, false) {
    int64_t lowest = 0;
    bool first = true;
    for (const Box& s : in.scene.statics) {
      world_.AddStatic(s);
      lowest = first ? s.z : std::min(lowest, s.z);
      first = false;
    }
    for (const SceneBody& b : in.scene.bodies) {
      lowest = first ? b.box.z : std::min(lowest, b.box.z);
      first = false;
    }
    out_of_world_z_m_ = lowest * kMmToM - 0.5;
    for (int i = 0; i < n_; ++i) {
      reference_[i] = btTransform(btQuaternion::getIdentity(), CentreM(in.scene.bodies[i].box));
    }
  }

  // Adds body i, dynamic, at its planned pose.
  void Add(int i) {
    const SceneBody& b = in_.scene.bodies[i];
    handle_[i] = world_.AddBody(b.box, b.mass_kg, reference_[i]);
    window_pose_[i] = reference_[i];
    active_dirty_ = true;
  }
  bool added(int i) const { return handle_[i] >= 0; }
  bool gone(int i) const { return gone_[i]; }
  bool moving(int i) const { return moving_[i]; }
  bool frozen(int i) const { return added(i) && world_.frozen(handle_[i]); }

  void SetFrozen(int i, bool frozen) {
    if (!added(i) || gone_[i] || world_.frozen(handle_[i]) == frozen) return;
    world_.SetFrozen(handle_[i], frozen);
    moving_[i] = false;
    window_pose_[i] = world_.body(handle_[i]).getWorldTransform();
    active_dirty_ = true;
  }

  void SetGravity(const btVector3& g) { world_.SetGravity(g); }

  // From now on displacements are measured from the present poses.
  void ResetReference() {
    for (int i = 0; i < n_; ++i) {
      if (added(i) && !gone_[i]) reference_[i] = world_.body(handle_[i]).getWorldTransform();
      max_disp_mm_[i] = max_rot_deg_[i] = 0;
      moved_[i] = false;
    }
  }

  // The state of the world to come back to: every body's pose and the
  // contact caches.
  struct Snapshot {
    std::vector<btTransform> poses;  // identity for a body not added
    std::vector<World::SavedManifold> contacts;
  };
  Snapshot Save() const {
    Snapshot out{std::vector<btTransform>(n_, btTransform::getIdentity()), world_.SaveContacts()};
    for (int i = 0; i < n_; ++i)
      if (added(i)) out.poses[i] = world_.body(handle_[i]).getWorldTransform();
    return out;
  }

  // Puts every body back at its saved pose, at rest, with the saved contact
  // caches, and measures from there on (ResetReference). No body has left
  // the world on a STABLE load, and a transport ramp ends at the first box
  // past the limits, long before one could fall out of it.
  void Restore(const Snapshot& snapshot) {
    for (int i = 0; i < n_; ++i) {
      if (!added(i) || gone_[i]) continue;
      world_.SetPose(handle_[i], snapshot.poses[i]);
      window_pose_[i] = snapshot.poses[i];
      moving_[i] = false;
    }
    world_.RestoreContacts(snapshot.contacts);
    ResetReference();
  }

  // Steps at least min_steps and at most max_steps. Rest is judged over
  // windows of rest_steps steps (Bullet's resting contacts jitter, so the
  // mean velocity over a window is used, not the velocity of one step): the
  // settle ends at the end of the first window, after min_steps, in which
  // every simulated body moved less than rest_linear_mm_s and turned less
  // than rest_angular_deg_s on average. With `end_on_move` it also ends at the
  // first body past a threshold.
  // With `jitter_is_rest` a body also counts as at rest over a window in
  // which it came no farther from its reference than it had already been,
  // by more than the window's rest motion (ReplayParams::jitter_is_rest).
  SettleOutcome Settle(int min_steps, int max_steps, bool end_on_move) {
    return Settle(min_steps, max_steps, end_on_move, p_.rest_steps, false);
  }
  SettleOutcome Settle(int min_steps, int max_steps, bool end_on_move, int rest_steps,
                       bool jitter_is_rest) {
    SettleOutcome out;
    RefreshActive();
    auto start_window = [&](int i, const btTransform& t) {
      window_pose_[i] = t;
      window_disp_mm_[i] = max_disp_mm_[i];
      window_rot_deg_[i] = max_rot_deg_[i];
    };
    for (int i : active_) start_window(i, world_.body(handle_[i]).getWorldTransform());
    const double window_s = rest_steps * dt_;
    const double max_window_mm = p_.rest_linear_mm_s * window_s;
    const double max_window_deg = p_.rest_angular_deg_s * window_s;
    for (int s = 0; s < max_steps; ++s) {
      if (steps_ % kStopPollEverySteps == 0 && stop_.stop_requested()) {
        out.stopped = true;
        return out;
      }
      RefreshActive();
      world_.Step();
      ++steps_;
      for (int i : active_) {
        if (!Check(i, &out)) return out;
      }
      if (out.first_mover >= 0 && end_on_move) return out;
      if ((s + 1) % rest_steps != 0) continue;
      bool at_rest = true;
      for (int i : active_) {
        if (gone_[i]) continue;
        const btTransform& t = world_.body(handle_[i]).getWorldTransform();
        const double mm = double((t.getOrigin() - window_pose_[i].getOrigin()).length()) / kMmToM;
        const double deg =
            RotationAngle(window_pose_[i].getRotation().inverse() * t.getRotation()) * kRadToDeg;
        const bool went_farther = max_disp_mm_[i] - window_disp_mm_[i] > max_window_mm ||
                                  max_rot_deg_[i] - window_rot_deg_[i] > max_window_deg;
        moving_[i] = (mm > max_window_mm || deg > max_window_deg) &&
                     (!jitter_is_rest || went_farther);
        at_rest = at_rest && !moving_[i];
        start_window(i, t);
      }
      if (at_rest && s + 1 >= min_steps) {
        out.at_rest = true;
        return out;
      }
    }
    return out;
  }

  int steps() const { return steps_; }
  double max_disp_mm(int i) const { return max_disp_mm_[i]; }
  double max_rot_deg(int i) const { return max_rot_deg_[i]; }
  bool moved(int i) const { return moved_[i]; }

  // Ended lower than its planned base by more than half its height (a body
  // that dropped out of the world counts).
  bool Fell(int i) const {
    if (!added(i)) return false;
    if (gone_[i]) return true;
    const double z = world_.body(handle_[i]).getWorldTransform().getOrigin().z();
    const Box& b = in_.scene.bodies[i].box;
    return z < (b.z + b.size_z / 2.0) * kMmToM - b.size_z * 0.5 * kMmToM;
  }

 private:
  // Checks body i after a step. False when the run must end (blow-up).
  bool Check(int i, SettleOutcome* out) {
    const btRigidBody& body = world_.body(handle_[i]);
    const btTransform& t = body.getWorldTransform();
    const btQuaternion q = t.getRotation();
    if (!Finite(t.getOrigin()) || !std::isfinite(q.x()) || !std::isfinite(q.y()) ||
        !std::isfinite(q.z()) || !std::isfinite(q.w())) {
      out->blown_up = true;
      out->blowup_reason =
          absl::StrFormat("%s: non-finite transform at step %d", in_.Name(i), steps_);
      return false;
    }
    const btVector3& v = body.getLinearVelocity();
    const btVector3& w = body.getAngularVelocity();
    if (!Finite(v) || !Finite(w) || v.length() > p_.runaway_speed_m_s) {
      out->blown_up = true;
      out->blowup_reason = absl::StrFormat("%s: runaway velocity %.3g m/s at step %d",
                                           in_.Name(i), double(v.length()), steps_);
      return false;
    }
    const double disp_mm = double((t.getOrigin() - reference_[i].getOrigin()).length()) / kMmToM;
    const double rot_deg =
        RotationAngle(reference_[i].getRotation().inverse() * q) * kRadToDeg;
    max_disp_mm_[i] = std::max(max_disp_mm_[i], disp_mm);
    max_rot_deg_[i] = std::max(max_rot_deg_[i], rot_deg);
    if (!moved_[i] && (disp_mm > p_.max_displacement_mm || rot_deg > p_.max_rotation_deg)) {
      moved_[i] = true;
      if (out->first_mover < 0) {
        out->first_mover = i;
        out->first_mover_step = steps_;
      }
    }
    if (t.getOrigin().z() < out_of_world_z_m_) {
      world_.Remove(handle_[i]);
      gone_[i] = true;
      moving_[i] = false;
      active_dirty_ = true;
    }
    return true;
  }

  void RefreshActive() {
    if (!active_dirty_) return;
    active_.clear();
    for (int i = 0; i < n_; ++i) {
      if (added(i) && !gone_[i] && !world_.frozen(handle_[i])) active_.push_back(i);
    }
    active_dirty_ = false;
  }

  const Input& in_;
  const ReplayParams& p_;
  const double dt_;
  const StopToken stop_;
  World world_;
  const int n_;
  std::vector<int> handle_;
  std::vector<bool> gone_;
  std::vector<bool> moving_;
  std::vector<btTransform> reference_;
  std::vector<btTransform> window_pose_;  // pose at the start of the rest window
  // max_disp_mm_ / max_rot_deg_ at the start of the rest window
  std::vector<double> window_disp_mm_, window_rot_deg_;
  std::vector<double> max_disp_mm_, max_rot_deg_;
  std::vector<bool> moved_;
  std::vector<int> active_;
  bool active_dirty_ = true;
  int steps_ = 0;
  double out_of_world_z_m_ = -1;
};

}  // namespace palletplan::physics::internal
