#include "fracture/bullet/bullet_world.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btAabbUtil2.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fracture/world/adapter_kit/check_body_desc.hpp>
#include <fracture/world/adapter_kit/slot_table.hpp>

static_assert(sizeof(btScalar) == FRACTURE_BULLET_SCALAR_BYTES,
              "Bullet's btScalar does not match the Bullet build this adapter links (BT_USE_DOUBLE_PRECISION)");

namespace fracture::bullet {
namespace {

constexpr std::uint32_t kNone = ~std::uint32_t(0);

btVector3 to_bt(const Eigen::Vector3d& v) { return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())}; }
Eigen::Vector3d to_eigen(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// The furthest point of a hull's collision surface from the origin (m).
double outer_radius(const std::vector<Eigen::Vector3d>& vertices, double margin) {
  double r = 0;
  for (const Eigen::Vector3d& v : vertices) r = std::max(r, v.norm());
  return r + margin;
}

// A body's angular sleeping threshold: the settings' one, or the one at which its rim (radius r)
// moves at the linear threshold when that is higher (see BodySettings).
double angular_sleeping_threshold(const BodySettings& s, double r) {
  return r > 0 ? std::max(s.angular_sleeping_threshold, s.linear_sleeping_threshold / r) : s.angular_sleeping_threshold;
}

// btDynamicsWorld keeps its post-tick callback protected and has no getter; a pointer to the
// member taken through a derived class reads it (the standard, well-defined idiom).
struct TickCallbackAccess : btDynamicsWorld {
  static btInternalTickCallback post_tick(const btDynamicsWorld& w) { return w.*(&TickCallbackAccess::m_internalTickCallback); }
};

// The worlds currently wrapped: the tick callback has only the world pointer to find its adapter
// (the world user info belongs to the user and is left alone). Looked up once per substep.
std::mutex registry_mutex;
std::vector<std::pair<const btDynamicsWorld*, BulletWorld::Impl*>> registry;

struct OwnedWorld {  // declaration order = construction order; destroyed in reverse (world first)
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
};

struct Slot {  // a tracked body (its id: adapter_kit::SlotTable)
  btRigidBody* body = nullptr;
  std::uint64_t group = 0;
  // Owned resources (empty for adopted bodies); the body is destroyed first.
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // the body's shape last (after its children)
  std::unique_ptr<btMotionState> motion;
  std::unique_ptr<btRigidBody> owned_body;
};

struct BlockedPair {
  BodyId older, newer;  // the newer body ignores the older (one side is enough for Bullet)
};

struct Group {
  std::uint32_t live = 0;        // bodies of the group alive
  std::uint64_t birth_tick = 0;  // substep count when its first live body was created
};

}  // namespace

struct BulletWorld::Impl {
  std::unique_ptr<OwnedWorld> owned;  // declared first: destroyed after everything else
  btDiscreteDynamicsWorld& world;
  btInternalTickCallback user_tick = nullptr;
  bool hooked = false;
  BodySettings settings;
  std::string error;

  adapter_kit::SlotTable<Slot> slots;
  std::unordered_map<const btCollisionObject*, std::uint32_t> slot_of;

  std::vector<ContactEvent> events;
  int substep = 0;          // substeps since the last clear
  std::uint64_t ticks = 0;  // substeps since construction
  double last_dt = 0;       // of the last substep (s), 0 before any
  double configured_dt = 1.0 / 60;

  std::unordered_map<std::uint64_t, Group> groups;
  std::vector<BlockedPair> blocked;

  Impl(btDiscreteDynamicsWorld& w, std::unique_ptr<OwnedWorld> o) : owned(std::move(o)), world(w) {
    std::lock_guard<std::mutex> lock(registry_mutex);
    for (const auto& entry : registry)
      if (entry.first == &world) {
        error = "another BulletWorld already wraps this btDiscreteDynamicsWorld";
        return;
      }
    registry.emplace_back(&world, this);
    user_tick = TickCallbackAccess::post_tick(world);
    world.setInternalTickCallback(&Impl::on_tick, world.getWorldUserInfo(), false);
    hooked = true;
    events.reserve(256);
  }

  ~Impl() {
    if (!hooked) return;
    for (std::uint32_t i = 0; i < slots.slot_count(); ++i)
      if (slots.live(i) && slots.at(i).owned_body) world.removeRigidBody(slots.at(i).body);
    slots = {};
    if (TickCallbackAccess::post_tick(world) == &Impl::on_tick) world.setInternalTickCallback(user_tick, world.getWorldUserInfo(), false);
    std::lock_guard<std::mutex> lock(registry_mutex);
    registry.erase(std::remove_if(registry.begin(), registry.end(), [&](const auto& e) { return e.second == this; }), registry.end());
  }

  static void on_tick(btDynamicsWorld* w, btScalar dt) {
    Impl* self = nullptr;
    {
      std::lock_guard<std::mutex> lock(registry_mutex);
      for (const auto& entry : registry)
        if (entry.first == w) self = entry.second;
    }
    if (!self) return;
    self->tick(double(dt));
    if (self->user_tick) self->user_tick(w, dt);
  }

  void tick(double dt) {
    last_dt = dt;
    try {  // nothing may unwind through Bullet's stepSimulation
      collect_contacts();
      release_separated_siblings();
    } catch (const std::exception& e) {
      error = std::string("step: the contacts of substep ") + std::to_string(substep) + " were lost: " + e.what();
    }
    ++substep;
    ++ticks;
  }

  BodyId fail(std::string message) {
    error = std::move(message);
    return {};
  }

  Slot* find(BodyId id) { return slots.find(id); }
  const Slot* find(BodyId id) const { return slots.find(id); }

  BodyId id_of(std::uint32_t index) const { return slots.id_of(index); }

  BodyId track(btRigidBody* body) {
    Slot slot;
    slot.body = body;
    const BodyId id = slots.insert(std::move(slot));
    slot_of.emplace(body, id.index);
    return id;
  }

  void untrack(BodyId id) {
    Slot& s = *slots.find(id);
    slot_of.erase(s.body);
    if (s.owned_body) world.removeRigidBody(s.body);
    s.owned_body.reset();  // body first, then what it referenced
    s.motion.reset();
    s.shapes.clear();
    slots.erase(id);  // the old id is stale from now on
  }

  BodyId add_owned(std::vector<std::unique_ptr<btCollisionShape>> shapes, const btTransform& pose, btScalar mass, const btVector3& inertia,
                   double friction, double restitution, bool small_debris = false) {
    auto motion = std::make_unique<btDefaultMotionState>(pose);
    btRigidBody::btRigidBodyConstructionInfo info(mass, motion.get(), shapes.back().get(), inertia);
    info.m_friction = btScalar(friction);
    info.m_restitution = btScalar(restitution);
    info.m_linearSleepingThreshold = btScalar(settings.linear_sleeping_threshold);
    info.m_angularSleepingThreshold = btScalar(settings.angular_sleeping_threshold);
    auto body = std::make_unique<btRigidBody>(info);  // sets the mass properties via setMassProps
    if (small_debris)                                 // never paired with other small debris (see the header comment)
      world.addRigidBody(body.get(), btBroadphaseProxy::DebrisFilter, btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::DebrisFilter);
    else
      world.addRigidBody(body.get());
    const BodyId id = track(body.get());
    Slot& s = *slots.find(id);
    s.shapes = std::move(shapes);
    s.motion = std::move(motion);
    s.owned_body = std::move(body);
    return id;
  }

  // A dynamic body of a checked description: its shapes, mass properties, pose, velocities, CCD
  // and sibling group (see the header comment).
  BodyId create(const RigidBodyDesc& desc) {
    std::vector<std::unique_ptr<btCollisionShape>> shapes;
    shapes.reserve(desc.parts.size() + desc.hulls.size() + 1);
    double inner_radius = 0;  // of a single hull about the centre of mass (m), for CCD
    double radius = 0;        // of the collision surface about the centre of mass (m), for sleeping
    for (const auto& part : desc.parts) {
      const ShrunkHull hull = shrink_hull(part, settings.hull);
      inner_radius = hull.origin_inner_radius;
      radius = std::max(radius, outer_radius(hull.vertices, hull.margin));
      shapes.push_back(make_hull_shape(hull));
    }
    for (const ConvexHull& hull : desc.hulls) {
      inner_radius = hull.inner_radius;
      radius = std::max(radius, outer_radius(hull.vertices, hull.margin));
      shapes.push_back(make_hull_shape(hull));
    }
    const bool single = shapes.size() == 1;
    if (!single) {
      auto compound = std::make_unique<btCompoundShape>(true, int(shapes.size()));
      for (const auto& child : shapes) compound->addChildShape(btTransform::getIdentity(), child.get());
      shapes.push_back(std::move(compound));
    }
    const Eigen::Quaterniond q = desc.orientation.normalized();
    const btTransform pose(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())), to_bt(desc.position));
    const BodyId id =
        add_owned(std::move(shapes), pose, btScalar(desc.mass), to_bt(desc.principal_inertia), desc.friction, desc.restitution, desc.small_debris);
    btRigidBody* body = slots.find(id)->body;
    body->setLinearVelocity(to_bt(desc.linear_velocity));
    body->setAngularVelocity(to_bt(desc.angular_velocity));
    body->setSleepingThresholds(btScalar(settings.linear_sleeping_threshold), btScalar(angular_sleeping_threshold(settings, radius)));
    if (settings.ccd && single && inner_radius > 0) {
      body->setCcdMotionThreshold(btScalar(inner_radius));
      body->setCcdSweptSphereRadius(btScalar(0.9 * inner_radius));
    }
    if (desc.sibling_group != 0) add_to_group(id, desc.sibling_group);
    return id;
  }

  // Checks a description (adapter_kit::check_body_desc, the message naming `call` and the body)
  // and makes its body.
  BodyId create_checked(const RigidBodyDesc& desc, const std::string& call) {
    if (!hooked) return fail(error);
    if (std::string why = adapter_kit::check_body_desc(desc, call); !why.empty()) return fail(std::move(why));
    return create(desc);
  }

  // Room for `count` more bodies in the adapter's and the world's arrays, so that a batch
  // regrows none of them (each grows geometrically: repeated small batches do not reallocate).
  void reserve(std::size_t count) {
    slots.reserve(count);
    if (double(slot_of.size() + count) > slot_of.max_load_factor() * double(slot_of.bucket_count())) slot_of.reserve(2 * (slot_of.size() + count));
    grow(world.getCollisionObjectArray(), std::size_t(world.getNumCollisionObjects()) + count);
    grow(world.getNonStaticRigidBodies(), std::size_t(world.getNonStaticRigidBodies().size()) + count);
  }
  template <class Array>
  static void grow(Array& a, std::size_t size) {
    const std::size_t capacity = std::size_t(a.capacity());
    if (capacity < size) a.reserve(decltype(a.capacity())(std::max(size, 2 * capacity)));
  }

  // Blocks the new body from the overlapping bodies of its group created in the same
  // inter-substep window (see the header comment). While the group has not been stepped all its
  // live bodies are of that window, and their broadphase AABBs are still their shapes' own (the
  // substep enlarges them by the contact threshold t): one broadphase query of the new body's
  // AABB grown by 2t finds those whose AABBs, grown by t, overlap its own grown by t.
  void add_to_group(BodyId id, std::uint64_t g) {
    Slot& s = *slots.find(id);
    s.group = g;
    Group& group = groups[g];
    if (group.live++ == 0) group.birth_tick = ticks;
    if (group.birth_tick != ticks) return;  // the group has been stepped: no blocking
    struct Siblings : btBroadphaseAabbCallback {
      Impl& impl;
      BodyId id;
      std::uint64_t g;
      btVector3 lo, hi;
      Siblings(Impl& i, BodyId b, std::uint64_t group) : impl(i), id(b), g(group) {}
      bool process(const btBroadphaseProxy* q) override {
        const std::uint32_t index = impl.slot_index(static_cast<const btCollisionObject*>(q->m_clientObject));
        if (index == kNone || index == id.index || impl.slots.at(index).group != g) return true;
        if (!TestAabbAgainstAabb2(lo, hi, q->m_aabbMin, q->m_aabbMax)) return true;  // the tree's boxes are fatter
        impl.slots.at(id.index).body->setIgnoreCollisionCheck(impl.slots.at(index).body, true);
        impl.blocked.push_back({impl.id_of(index), id});
        return true;
      }
    } siblings(*this, id, g);
    s.body->getCollisionShape()->getAabb(s.body->getWorldTransform(), siblings.lo, siblings.hi);
    const btScalar t2 = 2 * gContactBreakingThreshold;
    siblings.lo -= btVector3(t2, t2, t2);
    siblings.hi += btVector3(t2, t2, t2);
    world.getBroadphase()->aabbTest(siblings.lo, siblings.hi, siblings);
  }

  void unblock(const BlockedPair& pair) {
    Slot* older = find(pair.older);
    Slot* newer = find(pair.newer);
    if (older && newer) newer->body->setIgnoreCollisionCheck(older->body, false);
  }

  void release_separated_siblings() {
    for (std::size_t i = 0; i < blocked.size();) {
      const Slot* a = find(blocked[i].older);
      const Slot* b = find(blocked[i].newer);
      const btBroadphaseProxy* p = a ? a->body->getBroadphaseHandle() : nullptr;
      const btBroadphaseProxy* q = b ? b->body->getBroadphaseHandle() : nullptr;
      if (p && q && TestAabbAgainstAabb2(p->m_aabbMin, p->m_aabbMax, q->m_aabbMin, q->m_aabbMax)) {
        ++i;
        continue;
      }
      unblock(blocked[i]);
      blocked[i] = blocked.back();
      blocked.pop_back();
    }
  }

  std::uint32_t slot_index(const btCollisionObject* o) const {
    auto it = slot_of.find(o);
    return it == slot_of.end() ? kNone : it->second;
  }

  static double inverse_mass(const btCollisionObject* o) {
    const btRigidBody* rb = btRigidBody::upcast(o);
    return rb && !rb->isStaticOrKinematicObject() ? double(rb->getInvMass()) : 0.0;
  }

  void collect_contacts() {
    btDispatcher* dispatcher = world.getDispatcher();
    const bool two_directions = (world.getSolverInfo().m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;
    const int manifolds = dispatcher->getNumManifolds();
    for (int i = 0; i < manifolds; ++i) {
      const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
      const int points = m->getNumContacts();
      if (points == 0) continue;
      const btCollisionObject* o0 = m->getBody0();
      const btCollisionObject* o1 = m->getBody1();
      if (!o0->isActive() && !o1->isActive()) continue;  // a sleeping island: not solved, stale impulses
      const std::uint32_t s0 = slot_index(o0), s1 = slot_index(o1);
      if (s0 == kNone && s1 == kNone) continue;
      const double w0 = inverse_mass(o0), w1 = inverse_mass(o1);
      // a = the tracked body, then the dynamic one, then Bullet's body A.
      const int rank0 = (s0 != kNone ? 2 : 0) + (w0 > 0 ? 1 : 0);
      const int rank1 = (s1 != kNone ? 2 : 0) + (w1 > 0 ? 1 : 0);
      const bool swap = rank1 > rank0;
      const double sign = swap ? -1.0 : 1.0;
      for (int j = 0; j < points; ++j) {
        const btManifoldPoint& pt = m->getContactPoint(j);
        if (!(pt.getAppliedImpulse() > 0)) continue;
        // Body A (o0) receives +n λ + friction; n = m_normalWorldOnB points from B to A.
        btVector3 impulse = pt.m_normalWorldOnB * pt.getAppliedImpulse() + pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1;
        if (two_directions) impulse += pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
        ContactEvent e;
        e.a = s0 == kNone ? BodyId{} : id_of(s0);
        e.b = s1 == kNone ? BodyId{} : id_of(s1);
        e.inverse_mass_a = w0;
        e.inverse_mass_b = w1;
        e.point = to_eigen(pt.getPositionWorldOnA());
        if (swap) {
          std::swap(e.a, e.b);
          std::swap(e.inverse_mass_a, e.inverse_mass_b);
          e.point = to_eigen(pt.getPositionWorldOnB());
        }
        e.normal = sign * to_eigen(pt.m_normalWorldOnB);
        e.impulse = sign * to_eigen(impulse);
        e.step = substep;
        events.push_back(e);
      }
    }
  }
};

BulletWorld::BulletWorld(btDiscreteDynamicsWorld& world) : impl_(std::make_unique<Impl>(world, nullptr)) {}

std::unique_ptr<BulletWorld> BulletWorld::make_default(const Eigen::Vector3d& gravity) {
  auto owned = std::make_unique<OwnedWorld>();
  // Bullet's convex-plane and convex-convex algorithms find one point per step; a box sliding at
  // 2 m/s at 60 Hz outruns its manifold (points break after 2 cm of drift) and rocks on one
  // corner, 3 cm deep. Perturbed extra points (when a manifold has fewer than 3) keep it flat:
  // 0.7 mm deep on a plane, 1 mm on a box (tests/bullet, "sliding").
  owned->configuration.setPlaneConvexMultipointIterations(3, 3);
  owned->configuration.setConvexConvexMultipointIterations(3, 3);
  // With one friction direction (along the slip) nothing resists slipping across it: 30 isolated
  // 1 cm debris hulls on the ground at 60 Hz tumbled in place (rim speed > 5 cm/s) in 43 % of
  // their steps and 8 were asleep after 5 s; with two, 0 % and all 30 (2 cm ones on a box: 35 %
  // and 14, against 20 % and 22). A settled pile of 200 pieces steps as fast (15.3 ms against
  // 15.6-16.6 ms). The cost: stacks of three 20 cm hull boxes on a static box rock a little more
  // and sleep later (median 5.9 s against 2.6 s; 3 of 10 not within 15 s).
  owned->world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  owned->world.setGravity(to_bt(gravity));
  btDiscreteDynamicsWorld& world = owned->world;
  std::unique_ptr<BulletWorld> out(new BulletWorld(world));
  out->impl_->owned = std::move(owned);
  return out;
}

BulletWorld::~BulletWorld() = default;

int BulletWorld::step(double dt, int max_substeps, double fixed_dt) {
  if (!(dt > 0) || !std::isfinite(dt) || !(fixed_dt >= 0) || !std::isfinite(fixed_dt)) {
    impl_->error = "step: dt must be positive and finite, fixed_dt >= 0";
    return 0;
  }
  if (fixed_dt == 0) {          // exactly one substep of dt, without Bullet's time accumulator (whose
    impl_->configured_dt = dt;  // float remainder can swallow a step when dt changes)
    return impl_->world.stepSimulation(btScalar(dt), 0);
  }
  impl_->configured_dt = fixed_dt;
  return impl_->world.stepSimulation(btScalar(dt), max_substeps, btScalar(fixed_dt));
}

BodyId BulletWorld::adopt(btRigidBody* body) {
  Impl& s = *impl_;
  if (!s.hooked) return s.fail(s.error);
  if (!body || !body->isInWorld()) return s.fail("adopt: the body is null or not in the world");
  const std::uint32_t index = s.slot_index(body);
  if (index != kNone) return s.id_of(index);
  return s.track(body);
}

BodyId BulletWorld::add_static_box(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& position, double friction, double restitution) {
  Impl& s = *impl_;
  if (!s.hooked) return s.fail(s.error);
  if (!finite(half_extents) || !(half_extents.minCoeff() > 0) || !finite(position))
    return s.fail("add_static_box: half extents must be positive and finite, the position finite");
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  shapes.push_back(std::make_unique<btBoxShape>(to_bt(half_extents)));  // its margin is inside the extents
  btTransform pose(btQuaternion::getIdentity(), to_bt(position));
  return s.add_owned(std::move(shapes), pose, 0, btVector3(0, 0, 0), friction, restitution);
}

BodyId BulletWorld::add_ground_plane(const Eigen::Vector3d& normal, double offset, double friction, double restitution) {
  Impl& s = *impl_;
  if (!s.hooked) return s.fail(s.error);
  if (!finite(normal) || !(normal.norm() > 0) || !std::isfinite(offset))
    return s.fail("add_ground_plane: the normal must be non-zero and finite, the offset finite");
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  shapes.push_back(std::make_unique<btStaticPlaneShape>(to_bt(normal.normalized()), btScalar(offset)));
  return s.add_owned(std::move(shapes), btTransform::getIdentity(), 0, btVector3(0, 0, 0), friction, restitution);
}

btRigidBody* BulletWorld::rigid_body(BodyId id) const {
  const Slot* s = impl_->find(id);
  return s ? s->body : nullptr;
}

std::size_t BulletWorld::body_count() const { return impl_->slot_of.size(); }
btDiscreteDynamicsWorld& BulletWorld::dynamics_world() const { return impl_->world; }
const BodySettings& BulletWorld::body_settings() const { return impl_->settings; }
void BulletWorld::set_body_settings(const BodySettings& settings) { impl_->settings = settings; }
const std::string& BulletWorld::last_error() const { return impl_->error; }

BodyId BulletWorld::create_body(const RigidBodyDesc& desc) { return impl_->create_checked(desc, "create_body"); }

void BulletWorld::create_bodies(const RigidBodyDesc* descs, std::size_t count, BodyId remove, BodyId* out) {
  destroy_body(remove);
  impl_->reserve(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = impl_->create_checked(descs[i], "create_bodies[" + std::to_string(i) + "]");
}

double BulletWorld::collision_margin() const { return impl_->settings.hull.margin; }

void BulletWorld::destroy_body(BodyId id) {
  Impl& s = *impl_;
  Slot* slot = s.find(id);
  if (!slot) return;
  for (std::size_t i = 0; i < s.blocked.size();) {
    if (s.blocked[i].older == id || s.blocked[i].newer == id) {
      s.unblock(s.blocked[i]);  // no dangling pointer left in a sibling's ignore list
      s.blocked[i] = s.blocked.back();
      s.blocked.pop_back();
    } else {
      ++i;
    }
  }
  if (slot->group != 0) {
    auto it = s.groups.find(slot->group);
    if (it != s.groups.end() && --it->second.live == 0) s.groups.erase(it);
  }
  s.untrack(id);
}

std::optional<BodyState> BulletWorld::body_state(BodyId id) const {
  const Slot* slot = impl_->find(id);
  if (!slot) return std::nullopt;
  const btRigidBody& b = *slot->body;
  BodyState out;
  const btTransform& t = b.getCenterOfMassTransform();
  out.position = to_eigen(t.getOrigin());
  const btQuaternion r = t.getRotation();
  out.orientation = Eigen::Quaterniond(double(r.w()), double(r.x()), double(r.y()), double(r.z()));
  out.linear_velocity = to_eigen(b.getLinearVelocity());
  out.angular_velocity = to_eigen(b.getAngularVelocity());
  if (!b.isStaticOrKinematicObject() && b.getInvMass() > 0) out.mass = 1.0 / double(b.getInvMass());
  out.principal_inertia = to_eigen(b.getLocalInertia());
  out.asleep = !b.isActive();
  return out;
}

ContactEvents BulletWorld::contact_events() const { return {impl_->events.data(), impl_->events.size()}; }

void BulletWorld::clear_contact_events() {
  impl_->events.clear();  // keeps the capacity: no allocation in steady state
  impl_->substep = 0;
}

Eigen::Vector3d BulletWorld::gravity() const { return to_eigen(impl_->world.getGravity()); }

double BulletWorld::step_size() const { return impl_->last_dt > 0 ? impl_->last_dt : impl_->configured_dt; }

}  // namespace fracture::bullet
