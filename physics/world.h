// Internal to physics/: the Bullet world of one replay and the conversions
// between the planner's millimetres and Bullet's metres. Only physics/*.cc
// include this (Bullet stays behind physics/replay.h).
//
// Physics replay on Bullet 3.24 (single precision). The settings are those of
// docs/DEPENDENCIES.md ("Bullet") that gave right verdicts: friction sqrt(mu) per body,
// friction anchors, fixed step 1/240 s (1/480 s above 2 m), 20 solver
// iterations, two friction directions, no sleeping, restitution 0, rolling
// and spinning friction 0, a static box as the deck, one fresh world per
// run. Bullet objects are owned by World (RAII) and nothing else.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "btBulletDynamicsCommon.h"
#include "physics/replay.h"
#include "planner/geometry.h"

namespace palletplan::physics::internal {

inline constexpr double kGravity = 9.81;          // m/s²
inline constexpr double kMmToM = 1e-3;
// Collision margin: at most this, and at most a fifth of the smallest
// half-extent (Bullet's default 4 cm would round off a 38 mm board).
inline constexpr double kMaxMarginM = 0.004;

inline btVector3 CentreM(const Box& b) {
  return btVector3(static_cast<btScalar>((b.x + b.size_x / 2.0) * kMmToM),
                   static_cast<btScalar>((b.y + b.size_y / 2.0) * kMmToM),
                   static_cast<btScalar>((b.z + b.size_z / 2.0) * kMmToM));
}

inline btVector3 HalfExtentsM(const Box& b) {
  return btVector3(static_cast<btScalar>(b.size_x * 0.5 * kMmToM),
                   static_cast<btScalar>(b.size_y * 0.5 * kMmToM),
                   static_cast<btScalar>(b.size_z * 0.5 * kMmToM));
}

inline bool Finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Angle (radians) of a rotation given as a unit quaternion.
inline double RotationAngle(const btQuaternion& q) {
  const double xyz = std::sqrt(double(q.x()) * q.x() + double(q.y()) * q.y() +
                               double(q.z()) * q.z());
  return 2.0 * std::atan2(xyz, std::fabs(double(q.w())));
}

inline constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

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

}  // namespace palletplan::physics::internal
