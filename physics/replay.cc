// Physics replay on Bullet 3.24 (single precision). The settings are those of
// docs/DEPENDENCIES.md ("Bullet") that gave right verdicts: friction sqrt(mu) per body,
// friction anchors, fixed step 1/240 s (1/480 s above 2 m), 20 solver
// iterations, two friction directions, no sleeping, restitution 0, rolling
// and spinning friction 0, a static box as the deck, one fresh world per
// run. Bullet objects are owned by World (RAII) and nothing else.
//
// Over 600 lines because it is the one file that includes Bullet: the world,
// the build, the settles, the transport test and the pre-checks share the
// World owner and its bodies; splitting it would spread Bullet types over
// several files (physics/ keeps Bullet behind its own types).
#include "physics/replay.h"

#include "physics/replay_options.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "btBulletDynamicsCommon.h"
#include "planner/status.h"

namespace palletplan::physics {

namespace {

constexpr double kGravity = 9.81;          // m/s²
constexpr double kMmToM = 1e-3;
constexpr int64_t kMinBodySizeMm = 5;      // below this Bullet's contacts fail
constexpr int64_t kMaxBodySizeMm = 100000;  // 100 m
constexpr int64_t kMaxStaticSizeMm = 1000000;
constexpr int64_t kMaxCoordinateMm = 1000000;  // 1 km from the origin
constexpr double kMinMassKg = 1e-3;
constexpr double kMaxMassKg = 1e5;
constexpr int64_t kDeckThicknessMm = 100;
constexpr double kTallLoadMm = 2000;  // above this the step halves
constexpr int kStopPollEverySteps = 4;
constexpr int kMaxProblemsListed = 12;
// Collision margin: at most this, and at most a fifth of the smallest
// half-extent (Bullet's default 4 cm would round off a 38 mm board).
constexpr double kMaxMarginM = 0.004;

btVector3 CentreM(const Box& b) {
  return btVector3(static_cast<btScalar>((b.x + b.size_x / 2.0) * kMmToM),
                   static_cast<btScalar>((b.y + b.size_y / 2.0) * kMmToM),
                   static_cast<btScalar>((b.z + b.size_z / 2.0) * kMmToM));
}

btVector3 HalfExtentsM(const Box& b) {
  return btVector3(static_cast<btScalar>(b.size_x * 0.5 * kMmToM),
                   static_cast<btScalar>(b.size_y * 0.5 * kMmToM),
                   static_cast<btScalar>(b.size_z * 0.5 * kMmToM));
}

bool Finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Angle (radians) of a rotation given as a unit quaternion.
double RotationAngle(const btQuaternion& q) {
  const double xyz = std::sqrt(double(q.x()) * q.x() + double(q.y()) * q.y() +
                               double(q.z()) * q.z());
  return 2.0 * std::atan2(xyz, std::fabs(double(q.w())));
}

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// ---------------------------------------------------------------------------
// World: owns one Bullet world and every object in it. Bodies are addressed by
// the handle AddBody returned. Not copyable; not thread-safe (one per run).
class World {
 public:
  World(const ReplayParams& params, double time_step_s)
      : time_step_(static_cast<btScalar>(time_step_s)),
        body_friction_(static_cast<btScalar>(std::sqrt(params.friction))),
        side_clearance_mm_(params.side_clearance_mm),
        config_(std::make_unique<btDefaultCollisionConfiguration>()),
        dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
        broadphase_(std::make_unique<btDbvtBroadphase>()),
        solver_(std::make_unique<btSequentialImpulseConstraintSolver>()),
        world_(std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                         solver_.get(), config_.get())) {
    world_->setGravity(btVector3(0, 0, static_cast<btScalar>(-kGravity)));
    // Only active bodies update their bounding boxes: with Bullet's default
    // (all) every frozen or static box re-enters the broadphase's dynamic set
    // every step, and the step costs O(all boxes) instead of O(simulated).
    world_->setForceUpdateAllAabbs(false);
    btContactSolverInfo& info = world_->getSolverInfo();
    info.m_numIterations = params.solver_iterations;
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
    info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
    // Penetration recovery: Bullet's default, written out. Contacts that
    // penetrate by less than 4 cm are pushed apart in the velocity solve
    // (Baumgarte, erp 0.2), where friction acts on the same velocities; only
    // deeper ones (a blow-up) use the split impulse. Split impulse for every
    // penetration (threshold 0, used before) made tall columns creep: its
    // push velocities are solved for the contact normals alone, without
    // friction, so each step's correction along a slightly tilted normal
    // moved the boxes sideways unresisted (s1-07: a 1.44 m column of 1.2 kg
    // cases crept 38 mm in 2 s, 75 mm in 6 s, although statics holds it with
    // 0.09 g to spare; with this setting its top box moves 6.0 mm and no
    // further in a 6 s final settle, 5.4 mm with freezing off).
    info.m_splitImpulse = 1;
    info.m_splitImpulsePenetrationThreshold = static_cast<btScalar>(-0.04);
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  ~World() {
    // Bodies leave the world before anything is deleted; the members then go
    // in reverse order: entries (bodies, shapes), world, solver, ...
    for (Entry& e : statics_) world_->removeRigidBody(e.body.get());
    for (Entry& e : bodies_) {
      if (e.in_world) world_->removeRigidBody(e.body.get());
    }
  }

  void AddStatic(const Box& box_mm) {
    Entry e = MakeEntry(box_mm, 0.0, btTransform(btQuaternion::getIdentity(), CentreM(box_mm)));
    world_->addRigidBody(e.body.get());
    e.in_world = true;
    statics_.push_back(std::move(e));
  }

  // A dynamic box of `mass_kg` at `pose` (centre, orientation). Returns its
  // handle (0, 1, ... in call order).
  int AddBody(const Box& box_mm, double mass_kg, const btTransform& pose) {
    Entry e = MakeEntry(box_mm, mass_kg, pose);
    e.body->setActivationState(DISABLE_DEACTIVATION);
    world_->addRigidBody(e.body.get());
    e.in_world = true;
    bodies_.push_back(std::move(e));
    return static_cast<int>(bodies_.size()) - 1;
  }

  // Freezing turns a resting body into a static one where it stands (its
  // velocity is dropped); thawing makes it dynamic again. Bullet needs the
  // body out of the world while its mass and collision group change.
  void SetFrozen(int h, bool frozen) {
    Entry& e = bodies_[h];
    if (!e.in_world || e.frozen == frozen) return;
    btRigidBody* b = e.body.get();
    world_->removeRigidBody(b);
    b->setLinearVelocity(btVector3(0, 0, 0));
    b->setAngularVelocity(btVector3(0, 0, 0));
    b->clearForces();
    if (frozen) {
      b->setMassProps(0, btVector3(0, 0, 0));
      b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    } else {
      b->setMassProps(static_cast<btScalar>(e.mass_kg), e.inertia);
      b->setCollisionFlags(b->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT);
    }
    b->updateInertiaTensor();
    world_->addRigidBody(b);
    b->forceActivationState(frozen ? ISLAND_SLEEPING : DISABLE_DEACTIVATION);
    e.frozen = frozen;
  }

  void Remove(int h) {
    Entry& e = bodies_[h];
    if (!e.in_world) return;
    world_->removeRigidBody(e.body.get());
    e.in_world = false;
  }

  // Puts a body at `pose`, at rest (its contacts: RestoreContacts).
  void SetPose(int h, const btTransform& pose) {
    btRigidBody* b = bodies_[h].body.get();
    b->setWorldTransform(pose);
    b->setInterpolationWorldTransform(pose);
    b->setLinearVelocity(btVector3(0, 0, 0));
    b->setAngularVelocity(btVector3(0, 0, 0));
    b->setInterpolationLinearVelocity(btVector3(0, 0, 0));
    b->setInterpolationAngularVelocity(btVector3(0, 0, 0));
    b->clearForces();
  }

  // The contact caches: every manifold's points, impulses and friction
  // anchors included. Put back with RestoreContacts once the bodies are at
  // the poses they had when these were saved.
  struct SavedManifold {
    const btCollisionObject* a;
    const btCollisionObject* b;
    std::vector<btManifoldPoint> points;
  };
  std::vector<SavedManifold> SaveContacts() const {
    std::vector<SavedManifold> out;
    btDispatcher* d = world_->getDispatcher();
    for (int m = 0; m < d->getNumManifolds(); ++m) {
      const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
      SavedManifold sm{pm->getBody0(), pm->getBody1(), {}};
      for (int c = 0; c < pm->getNumContacts(); ++c) sm.points.push_back(pm->getContactPoint(c));
      out.push_back(std::move(sm));
    }
    return out;
  }
  // Replaces the points of every manifold by the saved ones of its pair; a
  // pair with none saved starts empty (cold).
  void RestoreContacts(const std::vector<SavedManifold>& saved) {
    std::map<std::pair<const void*, const void*>, const SavedManifold*> by_pair;
    for (const SavedManifold& sm : saved) by_pair[{sm.a, sm.b}] = &sm;
    btDispatcher* d = world_->getDispatcher();
    for (int m = 0; m < d->getNumManifolds(); ++m) {
      btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
      pm->clearManifold();
      auto it = by_pair.find({pm->getBody0(), pm->getBody1()});
      if (it == by_pair.end()) continue;
      for (const btManifoldPoint& pt : it->second->points) pm->addManifoldPoint(pt);
    }
  }

  bool in_world(int h) const { return bodies_[h].in_world; }
  bool frozen(int h) const { return bodies_[h].frozen; }
  const btRigidBody& body(int h) const { return *bodies_[h].body; }

  void SetGravity(const btVector3& g) { world_->setGravity(g); }

  // One fixed step (maxSubSteps = 0: the step is taken as given).
  void Step() { world_->stepSimulation(time_step_, 0, time_step_); }

 private:
  struct Entry {
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btRigidBody> body;
    double mass_kg = 0;
    btVector3 inertia{0, 0, 0};
    bool in_world = false;
    bool frozen = false;
  };

  Entry MakeEntry(const Box& box_mm, double mass_kg, const btTransform& pose) const {
    Entry e;
    btVector3 half = HalfExtentsM(box_mm);
    if (mass_kg > 0) {
      // Side clearance: neighbours placed exactly side by side do not touch
      // (their side contacts carry no load but make the solver jitter).
      const btScalar d = static_cast<btScalar>(side_clearance_mm_ * 0.5 * kMmToM);
      half.setX(std::max(half.x() - d, half.x() * 0.5f));
      half.setY(std::max(half.y() - d, half.y() * 0.5f));
    }
    e.shape = std::make_unique<btBoxShape>(half);
    const btScalar min_half = std::min(half.x(), std::min(half.y(), half.z()));
    e.shape->setMargin(std::min(static_cast<btScalar>(kMaxMarginM), min_half * 0.2f));
    e.mass_kg = mass_kg;
    if (mass_kg > 0) e.shape->calculateLocalInertia(static_cast<btScalar>(mass_kg), e.inertia);
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass_kg), nullptr,
                                                  e.shape.get(), e.inertia);
    info.m_startWorldTransform = pose;
    info.m_friction = body_friction_;
    info.m_restitution = 0;
    info.m_rollingFriction = 0;
    info.m_spinningFriction = 0;
    info.m_linearDamping = 0;
    info.m_angularDamping = 0;
    e.body = std::make_unique<btRigidBody>(info);
    e.body->setCollisionFlags(e.body->getCollisionFlags() |
                              btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    return e;
  }

  const btScalar time_step_;
  const btScalar body_friction_;
  const double side_clearance_mm_;
  // Declaration order = construction order; destruction runs backwards, so
  // the entries (bodies) go first, then the world, then its helpers.
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<Entry> statics_;
  std::vector<Entry> bodies_;
};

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

int StepsFor(double seconds, double dt) {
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

// ---------------------------------------------------------------------------
// Pre-checks.

absl::Status Reject(std::vector<std::string> problems) {
  const size_t total = problems.size();
  if (total > kMaxProblemsListed) {
    problems.resize(kMaxProblemsListed);
    problems.push_back(absl::StrFormat("and %d more", total - kMaxProblemsListed));
  }
  return absl::InvalidArgumentError("replay pre-check: " + absl::StrJoin(problems, "; "));
}

bool Supports(const Box& under, const Box& box, int64_t gap_mm) {
  const int64_t dz = box.z - under.max_z();
  return dz >= 0 && dz <= gap_mm && FootprintOverlap(under, box) > 0;
}

bool InsideBox(const Box& outer, const Box& b) {
  return b.x >= outer.x && b.y >= outer.y && b.z >= outer.z && b.max_x() <= outer.max_x() &&
         b.max_y() <= outer.max_y() && b.max_z() <= outer.max_z();
}

std::string BoxText(const Box& b) {
  return absl::StrFormat("[%d,%d,%d]+[%d,%d,%d] mm", b.x, b.y, b.z, b.size_x, b.size_y,
                         b.size_z);
}

// On success fills supporters[i]: the bodies before i (loading order) that
// carry i by the planned geometry.
absl::Status PreCheck(const Input& in, const ReplayParams& p,
                      std::vector<std::vector<int>>* supporters) {
  const Scene& scene = in.scene;
  const int n = static_cast<int>(scene.bodies.size());
  std::vector<std::string> problems;
  auto coord_ok = [](const Box& b) {
    return std::abs(b.x) <= kMaxCoordinateMm && std::abs(b.y) <= kMaxCoordinateMm &&
           std::abs(b.z) <= kMaxCoordinateMm;
  };
  for (size_t s = 0; s < scene.statics.size(); ++s) {
    const Box& b = scene.statics[s];
    for (int64_t e : {b.size_x, b.size_y, b.size_z}) {
      if (e <= 0 || e > kMaxStaticSizeMm) {
        problems.push_back(absl::StrFormat("static %d: size %s out of (0, %d] mm", s,
                                           BoxText(b), kMaxStaticSizeMm));
        break;
      }
    }
    if (!coord_ok(b)) problems.push_back(absl::StrFormat("static %d: absurd position", s));
  }
  if (scene.statics.empty()) problems.push_back("scene has no static body (deck)");
  std::vector<bool> sane(n, true);
  for (int i = 0; i < n; ++i) {
    const SceneBody& b = scene.bodies[i];
    for (int64_t e : {b.box.size_x, b.box.size_y, b.box.size_z}) {
      if (e < kMinBodySizeMm || e > kMaxBodySizeMm) {
        problems.push_back(absl::StrFormat("%s: size %d x %d x %d mm, each side must be in [%d, %d]",
                                           in.Name(i), b.box.size_x, b.box.size_y, b.box.size_z,
                                           kMinBodySizeMm, kMaxBodySizeMm));
        sane[i] = false;
        break;
      }
    }
    if (!coord_ok(b.box)) {
      problems.push_back(absl::StrFormat("%s: absurd position %s", in.Name(i), BoxText(b.box)));
      sane[i] = false;
    }
    if (!std::isfinite(b.mass_kg) || b.mass_kg < kMinMassKg || b.mass_kg > kMaxMassKg) {
      problems.push_back(absl::StrFormat("%s: mass %g kg, must be finite and in [%g, %g]",
                                         in.Name(i), b.mass_kg, kMinMassKg, kMaxMassKg));
      sane[i] = false;
    }
  }
  if (!problems.empty()) return Reject(std::move(problems));

  const Box& env = scene.envelope;
  if (env.size_x > 0 && env.size_y > 0 && env.size_z > 0) {
    for (int i = 0; i < n; ++i) {
      if (!InsideBox(env, scene.bodies[i].box)) {
        problems.push_back(absl::StrFormat("%s: %s outside the envelope %s", in.Name(i),
                                           BoxText(scene.bodies[i].box), BoxText(env)));
      }
    }
  }
  // Overlaps: sweep along x.
  std::vector<int> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0);
  std::stable_sort(by_x.begin(), by_x.end(), [&](int a, int b) {
    return scene.bodies[a].box.x < scene.bodies[b].box.x;
  });
  std::vector<std::pair<int, int>> overlaps;
  for (int a = 0; a < n; ++a) {
    const Box& ba = scene.bodies[by_x[a]].box;
    for (int b = a + 1; b < n && scene.bodies[by_x[b]].box.x < ba.max_x(); ++b) {
      if (Interpenetrate(ba, scene.bodies[by_x[b]].box)) {
        overlaps.emplace_back(std::min(by_x[a], by_x[b]), std::max(by_x[a], by_x[b]));
      }
    }
  }
  std::sort(overlaps.begin(), overlaps.end());
  for (const auto& [i, j] : overlaps) {
    const Box& a = scene.bodies[i].box;
    const Box& b = scene.bodies[j].box;
    problems.push_back(absl::StrFormat(
        "%s and %s overlap by %d x %d x %d mm", in.Name(i), in.Name(j),
        OverlapLength(a.x, a.max_x(), b.x, b.max_x()), OverlapLength(a.y, a.max_y(), b.y, b.max_y()),
        OverlapLength(a.z, a.max_z(), b.z, b.max_z())));
  }
  for (int i = 0; i < n; ++i) {
    for (size_t s = 0; s < scene.statics.size(); ++s) {
      if (Interpenetrate(scene.bodies[i].box, scene.statics[s])) {
        problems.push_back(absl::StrFormat("%s overlaps static %d (deck/wall) %s", in.Name(i), s,
                                           BoxText(scene.statics[s])));
      }
    }
  }
  // Floating: nothing under the base at the box's turn in the loading order.
  const int64_t gap = static_cast<int64_t>(std::floor(p.support_gap_mm));
  supporters->assign(n, {});
  for (int i = 0; i < n; ++i) {
    const Box& box = scene.bodies[i].box;
    bool on_static = false;
    for (const Box& s : scene.statics) on_static = on_static || Supports(s, box, gap);
    std::vector<int> later;
    for (int j = 0; j < n; ++j) {
      if (j == i || !Supports(scene.bodies[j].box, box, gap)) continue;
      if (j < i) {
        (*supporters)[i].push_back(j);
      } else {
        later.push_back(j);
      }
    }
    if (on_static || !(*supporters)[i].empty()) continue;
    if (later.empty()) {
      problems.push_back(absl::StrFormat("%s at %s is floating: nothing under its base",
                                         in.Name(i), BoxText(box)));
    } else {
      std::vector<std::string> names;
      for (int j : later) names.push_back(in.Name(j));
      problems.push_back(absl::StrFormat(
          "%s is floating at its turn in the loading order: what carries it (%s) comes later",
          in.Name(i), absl::StrJoin(names, ", ")));
    }
  }
  if (!problems.empty()) return Reject(std::move(problems));
  return absl::OkStatus();
}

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
  sim.Restore(settled);
  sim.SetGravity(btVector3(0, 0, static_cast<btScalar>(-kGravity)));
  SettleOutcome o = sim.Settle(StepsFor(p.final_settle_min_s, dt), StepsFor(p.final_settle_s, dt),
                               /*end_on_move=*/true);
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
  // Final settle of what was built, everything dynamic.
  if (!stopped && !blown_up && !(p.stop_at_first_move && report.first_moved_index >= 0)) {
    for (int i = 0; i < n; ++i) sim.SetFrozen(i, false);
    const SettleOutcome o =
        sim.Settle(std::min(StepsFor(p.final_settle_min_s, dt), StepsFor(p.final_settle_s, dt)),
                   StepsFor(p.final_settle_s, dt), /*end_on_move=*/p.stop_at_first_move,
                   p.final_rest_steps, p.jitter_is_rest);
    note_mover(o, "in the final settle");
  }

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
        const int first_step = sim.steps();
        const DirectionEnd end = TransportDirection(sim, in, p, dt, settled, d.dx, d.dy, &t);
        report.transport_simulated_s += (sim.steps() - first_step) * dt;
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
