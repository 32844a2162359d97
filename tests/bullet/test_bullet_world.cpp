// fracture::bullet::BulletWorld against the real Bullet (no mocks).
#include <catch2/catch.hpp>

#include <btBulletDynamicsCommon.h>
#include <fracture/bullet/bullet_world.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>

using Eigen::Vector3d;
using fracture::BodyId;
using fracture::RigidBodyDesc;
using fracture::bullet::BulletWorld;

namespace {

constexpr double g = 9.81;

// A box body: 8 corner points, exact mass properties of a uniform box.
RigidBodyDesc box_desc(const Vector3d& half, double mass, const Vector3d& position) {
  RigidBodyDesc d;
  std::vector<Vector3d> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z());
  d.parts.push_back(corners);
  d.mass = mass;
  const Vector3d s = half.cwiseProduct(half);
  d.principal_inertia = mass / 3 * Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
  d.position = position;
  return d;
}

RigidBodyDesc cube_desc(double half, double mass, const Vector3d& position) { return box_desc(Vector3d::Constant(half), mass, position); }

// Sum of the impulses received by body `a` in the events (flipping those where it is `b`).
Vector3d impulse_on(const BulletWorld& w, BodyId body, int step = -1) {
  Vector3d sum = Vector3d::Zero();
  for (const fracture::ContactEvent& e : w.contact_events()) {
    if (step >= 0 && e.step != step) continue;
    if (e.a == body) sum += e.impulse;
    if (e.b == body) sum -= e.impulse;
  }
  return sum;
}

void run(BulletWorld& w, double seconds, double dt) {
  for (int i = 0, n = int(std::lround(seconds / dt)); i < n; ++i) {
    w.step(dt);
    w.clear_contact_events();
  }
}

}  // namespace

TEST_CASE("BulletWorld ids: create, destroy, stale ids, new generation on slot reuse", "[bullet]") {
  auto w = BulletWorld::make_default();
  const BodyId a = w->create_body(cube_desc(0.1, 1, {0, 0, 1}));
  const BodyId b = w->create_body(cube_desc(0.1, 1, {1, 0, 1}));
  REQUIRE(a.valid());
  REQUIRE(b.valid());
  CHECK(a != b);
  CHECK(w->body_count() == 2);
  CHECK(w->dynamics_world().getNumCollisionObjects() == 2);
  CHECK(w->rigid_body(a) != nullptr);
  CHECK(w->body_state(a).has_value());

  w->destroy_body(a);
  CHECK_FALSE(w->body_state(a).has_value());
  CHECK(w->rigid_body(a) == nullptr);
  CHECK(w->body_count() == 1);
  CHECK(w->dynamics_world().getNumCollisionObjects() == 1);
  w->destroy_body(a);  // stale: ignored
  w->destroy_body(BodyId{});
  CHECK(w->body_count() == 1);

  const BodyId c = w->create_body(cube_desc(0.1, 1, {2, 0, 1}));
  REQUIRE(c.valid());
  CHECK(c.index == a.index);            // the slot is reused...
  CHECK(c.generation != a.generation);  // ...under a new generation
  CHECK_FALSE(w->body_state(a).has_value());
  CHECK(w->body_state(c).has_value());
  CHECK(w->body_state(b).has_value());
}

TEST_CASE("BulletWorld rejects unusable descriptions with an invalid id", "[bullet]") {
  auto w = BulletWorld::make_default();
  const RigidBodyDesc good = cube_desc(0.1, 1, {0, 0, 0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<RigidBodyDesc> bad(9, good);
  bad[0].parts.clear();
  bad[1].parts.emplace_back();
  bad[2].parts[0][3].y() = nan;
  bad[3].mass = 0;
  bad[4].mass = -1;
  bad[5].mass = inf;
  bad[6].principal_inertia.z() = 0;
  bad[7].principal_inertia.x() = inf;
  bad[8].linear_velocity.x() = nan;
  for (const RigidBodyDesc& d : bad) {
    CHECK_FALSE(w->create_body(d).valid());
    CHECK_FALSE(w->last_error().empty());
  }
  CHECK(w->body_count() == 0);
  CHECK(w->dynamics_world().getNumCollisionObjects() == 0);
  CHECK(w->create_body(good).valid());
}

TEST_CASE("BulletWorld body_state reports the description's mass, inertia, pose and velocities", "[bullet]") {
  auto w = BulletWorld::make_default();
  RigidBodyDesc d = box_desc({0.3, 0.2, 0.1}, 2.5, {1, 2, 3});
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()));
  d.linear_velocity = {0.5, -1, 2};
  d.angular_velocity = {0.1, 0.2, -0.3};
  // A second part makes a compound: the mass properties must still come from the desc.
  RigidBodyDesc two = d;
  two.parts.push_back({{0.3, 0.2, 0.1}, {0.5, 0.2, 0.1}, {0.3, 0.4, 0.1}, {0.3, 0.2, 0.3}});
  for (const RigidBodyDesc& desc : {d, two}) {
    const BodyId id = w->create_body(desc);
    REQUIRE(id.valid());
    const auto s = w->body_state(id);
    REQUIRE(s);
    CHECK(s->mass == Approx(desc.mass).epsilon(1e-6));
    for (int k = 0; k < 3; ++k) {
      CHECK(s->principal_inertia[k] == Approx(desc.principal_inertia[k]).epsilon(1e-6));
      CHECK(s->position[k] == Approx(desc.position[k]).epsilon(1e-6));
      CHECK(s->linear_velocity[k] == Approx(desc.linear_velocity[k]).epsilon(1e-6));
      CHECK(s->angular_velocity[k] == Approx(desc.angular_velocity[k]).epsilon(1e-6));
    }
    CHECK(s->orientation.angularDistance(desc.orientation) < 1e-6);
  }
  const BodyId ground = w->add_ground_plane({0, 0, 1}, 0);
  const BodyId wall = w->add_static_box({1, 1, 1}, {5, 0, 0});
  for (BodyId id : {ground, wall}) {
    const auto s = w->body_state(id);
    REQUIRE(s);
    CHECK(std::isinf(s->mass));
    CHECK(fracture::kinetic_energy(*s) == 0);
  }
}

TEST_CASE("BulletWorld resting box: the normal impulses of one step sum to m g dt and point up", "[bullet]") {
  auto w = BulletWorld::make_default();
  const BodyId ground = w->add_ground_plane({0, 0, 1}, 0);
  const double m = 1, dt = 1.0 / 60;
  const BodyId box = w->create_body(cube_desc(0.1, m, {0, 0, 0.1}));
  run(*w, 1.0, dt);
  w->step(dt);
  const auto events = w->contact_events();
  REQUIRE(events.size >= 3);
  Vector3d normal_sum = Vector3d::Zero();
  for (const fracture::ContactEvent& e : events) {
    CHECK(e.a == box);  // the dynamic tracked body comes first
    CHECK(e.b == ground);
    CHECK(e.inverse_mass_a == Approx(1 / m));
    CHECK(e.inverse_mass_b == 0);
    CHECK(e.normal.z() == Approx(1).margin(1e-6));  // from the ground towards the box: up
    CHECK(e.point.z() == Approx(0).margin(2e-3));   // on the box's bottom face
    normal_sum += e.impulse.dot(e.normal) * e.normal;
  }
  CHECK(normal_sum.z() == Approx(m * g * dt).epsilon(1e-3));
  CHECK(impulse_on(*w, box).z() == Approx(m * g * dt).epsilon(1e-3));
  CHECK(impulse_on(*w, box).head<2>().norm() < 5e-3 * m * g * dt);  // friction at rest: Bullet's jitter only
}

TEST_CASE("BulletWorld resting contact works with any up axis", "[bullet]") {
  auto w = BulletWorld::make_default(Vector3d(0, -g, 0));
  CHECK(w->gravity().isApprox(Vector3d(0, -g, 0), 1e-6));
  w->add_ground_plane({0, 2, 0}, 0);  // the normal's length does not matter
  const BodyId box = w->create_body(cube_desc(0.1, 2, {0, 0.1, 0}));
  run(*w, 1.0, 1.0 / 60);
  w->step(1.0 / 60);
  const Vector3d j = impulse_on(*w, box);
  CHECK(j.y() == Approx(2 * g / 60).epsilon(1e-3));
  CHECK(std::abs(j.x()) + std::abs(j.z()) < 5e-3 * j.y());
  CHECK(w->body_state(box)->position.y() == Approx(0.1).margin(1e-3));
}

TEST_CASE("BulletWorld sleeping bodies report no (stale) contact events", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  const BodyId box = w->create_body(cube_desc(0.1, 1, {0, 0, 0.1}));
  run(*w, 4.0, 1.0 / 60);
  REQUIRE(w->rigid_body(box)->getActivationState() == ISLAND_SLEEPING);
  w->step(1.0 / 60);
  CHECK(w->contact_events().size == 0);
  w->clear_contact_events();
  w->rigid_body(box)->activate();
  w->step(1.0 / 60);
  CHECK(impulse_on(*w, box).z() == Approx(g / 60).epsilon(1e-2));
}

TEST_CASE("BulletWorld box dropped from 1 m without restitution: the impact impulse is m v", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  const double m = 2, h = 1, dt = 1.0 / 240;
  const BodyId box = w->create_body(cube_desc(0.1, m, {0, 0, 0.1 + h}));
  double impulse = 0;
  int impact_steps = 0;
  for (int i = 0; i < 2000; ++i) {
    w->clear_contact_events();
    w->step(dt);
    if (w->contact_events().size == 0 && impact_steps == 0) continue;
    impulse += impulse_on(*w, box).z();
    ++impact_steps;
    if (w->body_state(box)->linear_velocity.z() > -1e-3) break;
  }
  INFO("impact steps " << impact_steps);
  REQUIRE(impact_steps > 0);
  CHECK(impact_steps <= 4);
  CHECK(impulse == Approx(m * std::sqrt(2 * g * h)).epsilon(0.05));
}

TEST_CASE("BulletWorld sliding box: the friction impulse opposes the velocity", "[bullet]") {
  const bool two_directions = GENERATE(false, true);  // Bullet's default is one, make_default's two
  INFO("SOLVER_USE_2_FRICTION_DIRECTIONS " << two_directions);
  auto w = BulletWorld::make_default();
  int& mode = w->dynamics_world().getSolverInfo().m_solverMode;
  mode = two_directions ? mode | SOLVER_USE_2_FRICTION_DIRECTIONS : mode & ~SOLVER_USE_2_FRICTION_DIRECTIONS;
  w->add_ground_plane({0, 0, 1}, 0);  // friction 1: the box's 0.5 is the contact's (Bullet multiplies)
  const double m = 1.5, mu = 0.5, dt = 1.0 / 60;
  RigidBodyDesc d = cube_desc(0.1, m, {0, 0, 0.1});
  d.friction = mu;
  d.linear_velocity = {2, 1, 0};
  const BodyId box = w->create_body(d);
  w->step(dt);
  w->clear_contact_events();
  const Vector3d v0 = w->body_state(box)->linear_velocity;
  Vector3d total = Vector3d::Zero(), v = v0;
  int steps = 0;
  while (Vector3d(v.x(), v.y(), 0).norm() > 0.3 && steps < 600) {
    w->step(dt);
    const Vector3d j = impulse_on(*w, box);
    w->clear_contact_events();
    CHECK(j.x() * v.x() + j.y() * v.y() < 0);  // against the velocity the step started with
    total += j;
    v = w->body_state(box)->linear_velocity;
    ++steps;
  }
  REQUIRE(steps > 10);
  const Vector3d horizontal(total.x(), total.y(), 0), dv = v - v0;
  // Friction is the only horizontal force: the events carry the whole momentum change.
  CHECK((horizontal - m * Vector3d(dv.x(), dv.y(), 0)).norm() < 1e-3 * m * dv.norm());
  CHECK(horizontal.normalized().dot(Vector3d(v0.x(), v0.y(), 0).normalized()) < -0.999);
  CHECK(total.z() == Approx(m * g * dt * steps + m * dv.z()).epsilon(1e-3));
  CHECK(horizontal.norm() == Approx(mu * total.z()).epsilon(0.03));  // Coulomb while sliding
}

TEST_CASE("BulletWorld hulls are shrunk by the margin: a box rests at its half height", "[bullet]") {
  auto w = BulletWorld::make_default();
  for (double margin : {0.004, 0.02}) {
    fracture::bullet::BodySettings s;
    s.hull.margin = margin;
    w->set_body_settings(s);
    w->add_ground_plane({0, 0, 1}, 0);
    w->add_static_box({0.5, 0.5, 0.25}, {3, 0, 0.25});
    const BodyId on_plane = w->create_body(cube_desc(0.1, 1, {0, 0, 0.102}));
    const BodyId on_box = w->create_body(cube_desc(0.1, 1, {3, 0, 0.602}));
    auto* hull = static_cast<btConvexHullShape*>(w->rigid_body(on_plane)->getCollisionShape());
    CHECK(double(hull->getMargin()) == Approx(margin));
    run(*w, 2.0, 1.0 / 60);
    INFO("margin " << margin);
    CHECK(w->body_state(on_plane)->position.z() == Approx(0.1).margin(1e-3));
    CHECK(w->body_state(on_box)->position.z() == Approx(0.6).margin(1e-3));
    w->destroy_body(on_plane);
    w->destroy_body(on_box);
  }
}

TEST_CASE("BulletWorld a stack of hull boxes rests at its exact heights and falls asleep", "[bullet]") {
  // Without make_default's multipoint contacts this stack topples (measured).
  auto w = BulletWorld::make_default();
  w->add_static_box({5, 5, 0.5}, {0, 0, -0.5});
  std::vector<BodyId> ids;
  for (int k = 0; k < 3; ++k) ids.push_back(w->create_body(cube_desc(0.1, 1, {0, 0, 0.101 + 0.2 * k})));
  // Hull boxes on a box rock at up to 0.1 m/s (both friction modes); this stack sleeps after
  // 6.5 s with make_default's two friction directions, 5.5 s with one (measured).
  run(*w, 8.0, 1.0 / 60);
  for (int k = 0; k < 3; ++k) {
    CHECK(w->body_state(ids[k])->position.z() == Approx(0.1 + 0.2 * k).margin(1.5e-3));
    CHECK(w->rigid_body(ids[k])->getActivationState() == ISLAND_SLEEPING);
    CHECK(w->body_state(ids[k])->asleep);
  }
}

TEST_CASE("BulletWorld siblings created overlapping do not push each other apart", "[bullet]") {
  auto w = BulletWorld::make_default(Vector3d::Zero());
  for (std::uint64_t group_b : {7, 8, 0}) {
    RigidBodyDesc a = cube_desc(0.1, 1, {0, 0, 0}), b = cube_desc(0.1, 1, {0.15, 0, 0});  // 5 cm overlap
    a.sibling_group = 7;
    b.sibling_group = group_b;
    const BodyId ia = w->create_body(a), ib = w->create_body(b);
    run(*w, 0.5, 1.0 / 60);
    const double va = w->body_state(ia)->linear_velocity.x(), vb = w->body_state(ib)->linear_velocity.x();
    INFO("group of b " << group_b);
    if (group_b == 7) {
      CHECK(std::abs(va) < 1e-9);
      CHECK(std::abs(vb) < 1e-9);
    } else {
      CHECK(va < -0.01);  // penetration recovery pushes them apart
      CHECK(vb > 0.01);
    }
    w->destroy_body(ia);
    w->destroy_body(ib);
  }
}

TEST_CASE("BulletWorld siblings collide once they have come apart", "[bullet]") {
  auto w = BulletWorld::make_default(Vector3d::Zero());
  RigidBodyDesc a = cube_desc(0.1, 1, {0, 0, 0}), b = cube_desc(0.1, 1, {0.15, 0, 0});
  a.sibling_group = b.sibling_group = 3;
  a.linear_velocity = {-1, 0, 0};
  b.linear_velocity = {1, 0, 0};
  const BodyId ia = w->create_body(a), ib = w->create_body(b);
  run(*w, 0.5, 1.0 / 60);  // 1 m apart
  REQUIRE(w->body_state(ib)->position.x() - w->body_state(ia)->position.x() > 0.9);
  w->rigid_body(ia)->setLinearVelocity(btVector3(1, 0, 0));
  w->rigid_body(ib)->setLinearVelocity(btVector3(-1, 0, 0));
  bool touched = false;
  double min_gap = 1e9;
  for (int i = 0; i < 60; ++i) {
    w->step(1.0 / 60);
    for (const auto& e : w->contact_events()) touched |= (e.a == ia && e.b == ib) || (e.a == ib && e.b == ia);
    w->clear_contact_events();
    min_gap = std::min(min_gap, w->body_state(ib)->position.x() - w->body_state(ia)->position.x());
  }
  CHECK(touched);
  // Contact at 0.2 m between centres; Bullet finds it one step late (the 2 m/s closing speed covers
  // 3.3 cm per step, more than its 2 cm contact threshold), so allow that much penetration.
  CHECK(min_gap > 0.2 - 2.0 / 60);
  CHECK(w->body_state(ia)->linear_velocity.x() < 0.05);
}

TEST_CASE("BulletWorld a body joining its group after a step is not blocked", "[bullet]") {
  auto w = BulletWorld::make_default(Vector3d::Zero());
  RigidBodyDesc a = cube_desc(0.1, 1, {0, 0, 0}), b = cube_desc(0.1, 1, {0.15, 0, 0});
  a.sibling_group = b.sibling_group = 11;
  const BodyId ia = w->create_body(a);
  w->step(1.0 / 60);
  const BodyId ib = w->create_body(b);
  run(*w, 0.5, 1.0 / 60);
  CHECK(w->body_state(ia)->linear_velocity.x() < -0.01);
  CHECK(w->body_state(ib)->linear_velocity.x() > 0.01);
}

TEST_CASE("BulletWorld destroying a blocked sibling leaves the others consistent", "[bullet]") {
  auto w = BulletWorld::make_default(Vector3d::Zero());
  std::vector<BodyId> ids;
  for (int i = 0; i < 4; ++i) {
    RigidBodyDesc d = cube_desc(0.1, 1, {0.15 * i, 0, 0});
    d.sibling_group = 5;
    ids.push_back(w->create_body(d));
  }
  w->step(1.0 / 60);
  w->destroy_body(ids[1]);
  for (BodyId id : {ids[0], ids[2], ids[3]}) CHECK(w->rigid_body(id)->getNumObjectsWithoutCollision() <= 2);
  CHECK(w->rigid_body(ids[2])->getNumObjectsWithoutCollision() == 0);  // it ignored only ids[1]
  run(*w, 0.5, 1.0 / 60);
  for (BodyId id : {ids[0], ids[2], ids[3]}) CHECK(w->body_state(id)->linear_velocity.norm() < 1e-9);
}

namespace {
int user_ticks = 0;
void* user_info_seen = nullptr;
int user_near_calls = 0;
void user_tick(btDynamicsWorld* world, btScalar) {
  ++user_ticks;
  user_info_seen = world->getWorldUserInfo();
}
void user_near(btBroadphasePair& pair, btCollisionDispatcher& dispatcher, const btDispatcherInfo& info) {
  ++user_near_calls;
  btCollisionDispatcher::defaultNearCallback(pair, dispatcher, info);
}
}  // namespace

TEST_CASE("BulletWorld chains the user's callbacks and leaves the user's world as it found it", "[bullet]") {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  world.setGravity(btVector3(0, 0, -g));
  int marker = 0;
  world.setInternalTickCallback(&user_tick, &marker, false);
  dispatcher.setNearCallback(&user_near);
  btStaticPlaneShape ground_shape(btVector3(0, 0, 1), 0);
  btRigidBody ground(0, nullptr, &ground_shape);
  world.addRigidBody(&ground);
  btBoxShape prop_shape(btVector3(0.1, 0.1, 0.1));
  btVector3 prop_inertia;
  prop_shape.calculateLocalInertia(3, prop_inertia);
  btRigidBody prop(3, nullptr, &prop_shape, prop_inertia);
  prop.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(2, 0, 0.1)));
  world.addRigidBody(&prop);
  user_ticks = user_near_calls = 0;
  {
    BulletWorld w(world);
    const BodyId box = w.create_body(cube_desc(0.1, 1, {0, 0, 0.1}));
    const BodyId adopted = w.adopt(&prop);
    REQUIRE(adopted.valid());
    CHECK(w.adopt(&prop) == adopted);
    CHECK(w.body_state(adopted)->mass == Approx(3));
    w.add_static_box({0.1, 0.1, 0.1}, {5, 0, 0});
    CHECK(world.getNumCollisionObjects() == 4);
    for (int i = 0; i < 30; ++i) w.step(1.0 / 60);
    CHECK(user_ticks == 30);
    CHECK(user_info_seen == &marker);
    CHECK(world.getWorldUserInfo() == &marker);
    CHECK(user_near_calls > 0);
    // Contacts with the user's untracked ground: a is the tracked body, b invalid.
    bool box_on_ground = false, prop_on_ground = false;
    for (const auto& e : w.contact_events()) {
      CHECK(e.a.valid());
      CHECK_FALSE(e.b.valid());
      CHECK(e.normal.z() == Approx(1).margin(1e-6));
      box_on_ground |= e.a == box;
      prop_on_ground |= e.a == adopted;
    }
    CHECK(box_on_ground);
    CHECK(prop_on_ground);
    // Stepped by the user directly: the events are still collected.
    w.clear_contact_events();
    world.stepSimulation(btScalar(1.0 / 60), 1, btScalar(1.0 / 60));
    CHECK(w.contact_events().size > 0);
    CHECK(user_ticks == 31);
    // A second adapter on the same world is inert.
    BulletWorld second(world);
    CHECK_FALSE(second.create_body(cube_desc(0.1, 1, {0, 0, 3})).valid());
    CHECK_FALSE(second.last_error().empty());
    // destroy_body on an adopted body forgets it and leaves it in the world.
    w.destroy_body(adopted);
    CHECK(w.rigid_body(adopted) == nullptr);
    CHECK(prop.isInWorld());
  }
  CHECK(world.getNumCollisionObjects() == 2);
  CHECK(world.getCollisionObjectArray()[0] == &ground);
  CHECK(world.getCollisionObjectArray()[1] == &prop);
  CHECK(dispatcher.getNearCallback() == &user_near);
  CHECK(world.getWorldUserInfo() == &marker);
  const int ticks = user_ticks;
  world.stepSimulation(btScalar(1.0 / 60), 1, btScalar(1.0 / 60));
  CHECK(user_ticks == ticks + 1);  // the user's callback is installed directly again
  world.removeRigidBody(&prop);
  world.removeRigidBody(&ground);
}

TEST_CASE("BulletWorld events accumulate over substeps until cleared", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  const BodyId box = w->create_body(cube_desc(0.1, 1, {0, 0, 0.1}));
  run(*w, 0.5, 1.0 / 60);
  CHECK(w->step_size() == Approx(1.0 / 60));
  CHECK(w->step(3.0 / 120, 3, 1.0 / 120) == 3);
  CHECK(w->step_size() == Approx(1.0 / 120));
  std::set<int> steps;
  for (const auto& e : w->contact_events()) steps.insert(e.step);
  CHECK(steps == std::set<int>{0, 1, 2});
  for (int s = 0; s < 3; ++s) CHECK(impulse_on(*w, box, s).z() == Approx(g / 120).epsilon(1e-2));
  w->step(1.0 / 120);  // accumulates
  steps.clear();
  for (const auto& e : w->contact_events()) steps.insert(e.step);
  CHECK(steps == std::set<int>{0, 1, 2, 3});
  w->clear_contact_events();
  CHECK(w->contact_events().size == 0);
  w->step(1.0 / 120);
  REQUIRE(w->contact_events().size > 0);
  for (const auto& e : w->contact_events()) CHECK(e.step == 0);
}

TEST_CASE("BulletWorld CCD stops small fast debris at a thin wall", "[bullet]") {
  for (bool ccd : {true, false}) {
    auto w = BulletWorld::make_default();
    fracture::bullet::BodySettings s;
    s.ccd = ccd;
    w->set_body_settings(s);
    w->add_static_box({1, 1, 0.01}, {0, 0, 0});             // 2 cm thick
    RigidBodyDesc d = cube_desc(0.01, 0.01, {0, 0, 0.77});  // a 2 cm cube at 30 m/s: 0.5 m per step
    d.linear_velocity = {0, 0, -30};
    const BodyId id = w->create_body(d);
    run(*w, 0.5, 1.0 / 60);
    INFO("ccd " << ccd);
    if (ccd)
      CHECK(w->body_state(id)->position.z() > 0);
    else
      CHECK(w->body_state(id)->position.z() < -1);  // control: without CCD it tunnels
  }
}

TEST_CASE("BulletWorld validates helper and step arguments", "[bullet]") {
  auto w = BulletWorld::make_default();
  CHECK_FALSE(w->add_ground_plane({0, 0, 0}, 0).valid());
  CHECK_FALSE(w->add_static_box({1, -1, 1}, {0, 0, 0}).valid());
  CHECK_FALSE(w->adopt(nullptr).valid());
  CHECK(w->step(-1) == 0);
  CHECK(w->step(std::numeric_limits<double>::quiet_NaN()) == 0);
  btBoxShape shape(btVector3(1, 1, 1));
  btRigidBody outside(1, nullptr, &shape);
  CHECK_FALSE(w->adopt(&outside).valid());  // not in the world
}

// --- ready hulls, batched creation, sleeping, small debris -------------------------------------

namespace {

// A box hull ready for the world: its polytope is the box shrunk by `margin` (8 vertices, 6 quads
// counter-clockwise from outside), so that polytope + margin is the box of half extents `half`.
fracture::ConvexHull box_hull(const Vector3d& half, double margin) {
  fracture::ConvexHull h;
  const Vector3d inner = half - Vector3d::Constant(margin);
  for (int i = 0; i < 8; ++i) h.vertices.emplace_back((i & 1 ? 1 : -1) * inner.x(), (i & 2 ? 1 : -1) * inner.y(), (i & 4 ? 1 : -1) * inner.z());
  h.face_vertices = {1, 3, 7, 5, 0, 4, 6, 2, 2, 6, 7, 3, 0, 1, 5, 4, 4, 5, 7, 6, 0, 2, 3, 1};  // +x -x +y -y +z -z
  for (int f = 0; f < 6; ++f) {
    Vector3d n = Vector3d::Zero();
    n[f / 2] = f % 2 ? -1 : 1;
    h.planes.emplace_back(n.x(), n.y(), n.z(), inner[f / 2]);
    h.face_offsets.push_back(4 * f);
  }
  h.face_offsets.push_back(24);
  h.margin = margin;
  h.inner_radius = half.minCoeff();
  return h;
}

RigidBodyDesc ready_box_desc(const Vector3d& half, double mass, const Vector3d& position, double margin) {
  RigidBodyDesc d = box_desc(half, mass, position);
  d.parts.clear();
  d.hulls.push_back(box_hull(half, margin));
  return d;
}

// Kinetic energy of the bodies relative to their common centre of mass (J): what pushing each
// other apart gives them.
double internal_energy(const BulletWorld& w, const std::vector<BodyId>& ids) {
  double m = 0, ke = 0;
  Vector3d p = Vector3d::Zero();
  for (BodyId id : ids) {
    const fracture::BodyState s = *w.body_state(id);
    m += s.mass;
    p += s.mass * s.linear_velocity;
    ke += fracture::kinetic_energy(s);
  }
  return ke - 0.5 * p.squaredNorm() / m;
}

// A convex piece of debris: n points on an ellipsoid of semi-axes in [size/4, size/2] (all hull
// vertices), with the mass properties of that ellipsoid at 2500 kg/m^3.
RigidBodyDesc debris_desc(std::mt19937& rng, double size, const Vector3d& position) {
  std::uniform_real_distribution<double> u(0.5, 1);
  std::normal_distribution<double> n;
  const Vector3d a = 0.5 * size * Vector3d(u(rng), u(rng), u(rng));
  RigidBodyDesc d;
  d.parts.resize(1);
  for (int i = 0, count = 16 + int(rng() % 17); i < count; ++i) {
    const double x = n(rng), y = n(rng), z = n(rng);
    d.parts[0].push_back(Vector3d(x, y, z).normalized().cwiseProduct(a));
  }
  d.mass = 2500 * 4.0 / 3 * M_PI * a.prod();
  const Vector3d s = a.cwiseProduct(a);
  d.principal_inertia = d.mass / 5 * Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
  d.position = position;
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(u(rng) * 12, Vector3d(n(rng), n(rng), n(rng)).normalized()));
  return d;
}

}  // namespace

TEST_CASE("BulletWorld a body from a ready hull rests at its geometric height and carries its weight", "[bullet]") {
  auto w = BulletWorld::make_default();
  const BodyId ground = w->add_ground_plane({0, 0, 1}, 0);
  const double margin = w->collision_margin(), m = 0.8, dt = 1.0 / 60;
  CHECK(margin == Approx(fracture::bullet::BodySettings{}.hull.margin));
  const Vector3d half(0.1, 0.07, 0.05);
  const BodyId box = w->create_body(ready_box_desc(half, m, {0, 0, half.z() + 0.001}, margin));
  REQUIRE(box.valid());
  // The hull as given: no hull computation, no reduction, its margin.
  const auto* shape = dynamic_cast<const btConvexHullShape*>(w->rigid_body(box)->getCollisionShape());
  REQUIRE(shape != nullptr);
  CHECK(shape->getNumPoints() == 8);
  CHECK(double(shape->getMargin()) == Approx(margin));
  CHECK(double(shape->getUnscaledPoints()[7].x()) == Approx(half.x() - margin));
  CHECK(double(w->rigid_body(box)->getCcdMotionThreshold()) == Approx(half.z()));  // inner_radius
  run(*w, 1.0, dt);
  w->step(dt);
  CHECK(w->body_state(box)->position.z() == Approx(half.z()).margin(1e-3));  // stated tolerance: 1 mm
  CHECK(impulse_on(*w, box).z() == Approx(m * g * dt).epsilon(1e-3));
  for (const fracture::ContactEvent& e : w->contact_events()) CHECK(e.b == ground);
}

TEST_CASE("BulletWorld a ready hull and the point cloud of the same box rest at the same height", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  w->add_static_box({0.5, 0.5, 0.1}, {3, 0, 0.1});
  const Vector3d half(0.05, 0.03, 0.02);  // debris-sized: the margin (4 mm) is a fifth of its thickness
  const double margin = w->collision_margin();
  const BodyId ready = w->create_body(ready_box_desc(half, 0.2, {0, 0, 0.021}, margin));
  const BodyId cloud = w->create_body(box_desc(half, 0.2, {1, 0, 0.021}));
  const BodyId ready_on_box = w->create_body(ready_box_desc(half, 0.2, {3, 0, 0.221}, margin));
  const BodyId cloud_on_box = w->create_body(box_desc(half, 0.2, {3.3, 0, 0.221}));
  run(*w, 1.0, 1.0 / 60);
  const double z_ready = w->body_state(ready)->position.z(), z_cloud = w->body_state(cloud)->position.z();
  CHECK(z_ready == Approx(half.z()).margin(1e-3));
  CHECK(z_ready == Approx(z_cloud).margin(2e-4));
  CHECK(w->body_state(ready_on_box)->position.z() == Approx(0.2 + half.z()).margin(1e-3));
  CHECK(w->body_state(ready_on_box)->position.z() == Approx(w->body_state(cloud_on_box)->position.z()).margin(2e-4));
}

TEST_CASE("BulletWorld rejects unusable ready hulls with a clear last_error", "[bullet]") {
  auto w = BulletWorld::make_default();
  const RigidBodyDesc good = ready_box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 1}, w->collision_margin());
  REQUIRE(w->create_body(good).valid());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<std::function<void(fracture::ConvexHull&)>, std::string>> bad = {
      {[](fracture::ConvexHull& h) { h.vertices.resize(3); }, "fewer than 4 vertices"},
      {[&](fracture::ConvexHull& h) { h.vertices[2].y() = nan; }, "not finite"},
      {[](fracture::ConvexHull& h) { h.face_offsets.pop_back(); }, "face_offsets"},
      {[](fracture::ConvexHull& h) { h.face_vertices[5] = 8; }, "does not exist"},
      {[](fracture::ConvexHull& h) { h.planes[1].head<3>() *= 2; }, "unit"},
      {[](fracture::ConvexHull& h) { h.face_offsets[1] = 2; }, "fewer than 3 vertices"},
      {[](fracture::ConvexHull& h) { h.margin = -0.001; }, "margin"}};
  for (const auto& [edit, message] : bad) {
    RigidBodyDesc d = good;
    edit(d.hulls[0]);
    CHECK_FALSE(w->create_body(d).valid());
    CHECK_THAT(w->last_error(), Catch::Contains("create_body") && Catch::Contains(message));
  }
  RigidBodyDesc none = good;
  none.hulls.clear();
  CHECK_FALSE(w->create_body(none).valid());
  CHECK_THAT(w->last_error(), Catch::Contains("no parts and no hulls"));
  CHECK(w->body_count() == 1);
}

TEST_CASE("BulletWorld create_bodies removes the parent and creates the pieces in one call", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  const BodyId parent = w->create_body(cube_desc(0.2, 8, {0, 0, 0.2}));
  std::vector<RigidBodyDesc> descs;
  for (int i = 0; i < 5; ++i) descs.push_back(ready_box_desc(Vector3d::Constant(0.05), 0.5 + i, {0.3 * i, 0, 0.05}, w->collision_margin()));
  descs[2].mass = 0;  // refused: its id is invalid, the others are made
  std::vector<BodyId> out(descs.size());
  w->create_bodies(descs.data(), descs.size(), parent, out.data());
  CHECK_FALSE(w->body_state(parent).has_value());
  CHECK_FALSE(out[2].valid());
  CHECK_THAT(w->last_error(), Catch::Contains("mass"));
  std::set<BodyId> distinct;
  double mass = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i == 2) continue;
    REQUIRE(out[i].valid());
    distinct.insert(out[i]);
    mass += w->body_state(out[i])->mass;
  }
  CHECK(distinct.size() == 4);
  CHECK(mass == Approx(0.5 + 1.5 + 3.5 + 4.5).epsilon(1e-6));
  CHECK(w->body_count() == 5);  // the ground and four pieces
  run(*w, 0.5, 1.0 / 60);
  for (BodyId id : distinct) CHECK(w->body_state(id)->position.z() == Approx(0.05).margin(1e-3));
}

TEST_CASE("BulletWorld siblings created overlapping in one create_bodies call do not push apart", "[bullet]") {
  for (std::uint64_t group_b : {4, 5}) {
    auto w = BulletWorld::make_default();  // free fall: no ground
    const double margin = w->collision_margin();
    std::vector<RigidBodyDesc> descs = {ready_box_desc(Vector3d::Constant(0.1), 1, {0, 0, 0}, margin),
                                        ready_box_desc(Vector3d::Constant(0.1), 1, {0.15, 0, 0}, margin)};
    descs[0].sibling_group = 4;
    descs[1].sibling_group = group_b;
    std::vector<BodyId> ids(2);
    w->create_bodies(descs.data(), 2, BodyId{}, ids.data());
    run(*w, 0.5, 1.0 / 60);
    INFO("group of b " << group_b);
    if (group_b == 4) {
      CHECK(internal_energy(*w, ids) < 1e-9);
      CHECK(w->body_state(ids[0])->linear_velocity.z() == Approx(-g * 0.5).epsilon(1e-4));  // falling freely
    } else {
      CHECK(internal_energy(*w, ids) > 1e-3);  // control: penetration recovery pushes them apart
    }
  }
}

TEST_CASE("BulletWorld a box dropped on the ground falls asleep, a sliding one stays awake", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  const double h = 0.01;  // a 2 cm cube of debris
  const BodyId dropped = w->create_body(ready_box_desc(Vector3d::Constant(h), 0.02, {0, 0, h + 0.1}, 0.002));
  RigidBodyDesc slider = ready_box_desc(Vector3d::Constant(h), 0.02, {0, 1, h}, 0.002);
  slider.friction = 0;  // frictionless: it keeps sliding
  slider.linear_velocity = {0.5, 0, 0};
  const BodyId sliding = w->create_body(slider);
  run(*w, 1.0, 1.0 / 60);  // landed at 0.14 s
  CHECK_FALSE(w->body_state(dropped)->asleep);
  run(*w, 2.5, 1.0 / 60);  // T = 3.5 s: Bullet sleeps a body 2 s after it came to rest
  CHECK(w->body_state(dropped)->asleep);
  CHECK(w->body_state(dropped)->position.z() == Approx(h).margin(1e-3));
  CHECK(fracture::kinetic_energy(*w->body_state(dropped)) == 0);
  const fracture::BodyState s = *w->body_state(sliding);
  CHECK_FALSE(s.asleep);
  CHECK(s.linear_velocity.x() == Approx(0.5).epsilon(1e-3));
  CHECK(s.position.x() == Approx(0.5 * 3.5).epsilon(1e-2));
}

TEST_CASE("BulletWorld a heap of centimetre debris falls asleep within a couple of seconds", "[bullet]") {
  // At 240 Hz substeps: such heaps (12 seeds) slept 2.9-5.1 s after their drop. At 60 Hz a
  // piece of a heap twitches (> 5 cm/s at its rim) in about 1 % of its steps, and Bullet sleeps
  // an island only once all its bodies have been still for 2 s: they took 3.7-11.5 s (isolated
  // pieces sleep at 60 Hz within 5 s, see the next test).
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<BodyId> ids;
  for (int i = 0; i < 30; ++i) {  // 1-5 cm pieces dropped from up to 25 cm onto each other
    const double size = 0.01 * std::pow(5.0, u(rng));
    ids.push_back(w->create_body(debris_desc(rng, size, {0.15 * u(rng), 0.15 * u(rng), 0.05 + 0.2 * u(rng)})));
  }
  auto count_asleep = [&] {
    int n = 0;
    for (BodyId id : ids) n += w->body_state(id)->asleep;
    return n;
  };
  for (int frame = 0; frame < 60; ++frame) w->step(1.0 / 60, 4, 1.0 / 240);
  CHECK(count_asleep() == 0);  // still settling after 1 s
  for (int frame = 0; frame < 5 * 60; ++frame) w->step(1.0 / 60, 4, 1.0 / 240);
  CHECK(count_asleep() == int(ids.size()));  // T = 6 s
  for (BodyId id : ids) CHECK(w->body_state(id)->position.z() > 0);
}

TEST_CASE("BulletWorld isolated centimetre debris falls asleep at 60 Hz", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<BodyId> ids;
  for (int i = 0; i < 30; ++i) {  // 1-10 cm pieces, 0.5 m apart, dropped from 1 cm
    const double size = 0.01 * std::pow(10.0, u(rng));
    ids.push_back(w->create_body(debris_desc(rng, size, {0.5 * (i % 6), 0.5 * (i / 6), 0.06})));
  }
  run(*w, 5.0, 1.0 / 60);
  int asleep = 0;
  for (BodyId id : ids) asleep += w->body_state(id)->asleep;
  CHECK(asleep == int(ids.size()));  // with one friction direction, 1-2 cm pieces tumble in place instead
}

TEST_CASE("BulletWorld small debris passes through small debris and rests on everything else", "[bullet]") {
  auto w = BulletWorld::make_default();
  w->add_ground_plane({0, 0, 1}, 0);
  const double h = 0.02, margin = w->collision_margin();
  auto crumb = [&](const Vector3d& at, bool small) {
    RigidBodyDesc d = ready_box_desc(Vector3d::Constant(h), 0.05, at, margin);
    d.small_debris = small;
    return w->create_body(d);
  };
  const BodyId lower = crumb({0, 0, h}, true), upper = crumb({0.005, 0, 3 * h + 0.05}, true);
  // A normal box of 20 cm (Bullet lets a 4 cm hull box sink through a 4 cm hull box at 60 Hz,
  // small debris or not) and a static box.
  const BodyId base = w->create_body(ready_box_desc(Vector3d::Constant(0.1), 1, {1, 0, 0.1}, margin));
  const BodyId on_base = crumb({1.02, 0, 0.2 + h + 0.05}, true);
  w->add_static_box({0.1, 0.1, 0.1}, {2, 0, 0.1});
  const BodyId on_static = crumb({2, 0.03, 0.2 + h + 0.05}, true);
  run(*w, 2.0, 1.0 / 60);
  CHECK(w->body_state(upper)->position.z() == Approx(h).margin(1e-3));  // went through `lower` to the ground
  CHECK(w->body_state(lower)->position.z() == Approx(h).margin(1e-3));
  CHECK(w->body_state(on_base)->position.z() == Approx(0.2 + h).margin(1e-3));  // rests on the normal box
  CHECK(w->body_state(base)->position.z() == Approx(0.1).margin(1e-3));
  CHECK(w->body_state(on_static)->position.z() == Approx(0.2 + h).margin(1e-3));
  CHECK(w->rigid_body(upper)->getBroadphaseHandle()->m_collisionFilterGroup == btBroadphaseProxy::DebrisFilter);
  CHECK(w->rigid_body(base)->getBroadphaseHandle()->m_collisionFilterGroup == btBroadphaseProxy::DefaultFilter);
}

TEST_CASE("BulletWorld last_error names the call, the body and the problem", "[bullet]") {
  auto w = BulletWorld::make_default();
  fracture::World& world = *w;
  CHECK(world.last_error().empty());
  RigidBodyDesc bad = cube_desc(0.1, 1, {0, 0, 1});
  bad.name = "vase, piece 3";
  bad.mass = -1;
  CHECK_FALSE(world.create_body(bad).valid());
  CHECK(world.last_error() == "create_body('vase, piece 3'): mass -1 kg is not positive and finite");
  CHECK(&world.last_error() == &w->last_error());  // the same message through fracture::World
  // Unnamed, in a batch: the call names its index.
  std::vector<RigidBodyDesc> descs(2, cube_desc(0.1, 1, {0, 0, 1}));
  descs[1].principal_inertia.y() = 0;
  std::vector<BodyId> out(2);
  w->create_bodies(descs.data(), 2, BodyId{}, out.data());
  CHECK(out[0].valid());
  CHECK_FALSE(out[1].valid());
  CHECK_THAT(w->last_error(), Catch::StartsWith("create_bodies[1](unnamed body): principal inertia") && Catch::Contains("not positive and finite"));
  RigidBodyDesc slippery = cube_desc(0.1, 1, {0, 0, 1});
  slippery.friction = -0.5;
  CHECK_FALSE(w->create_body(slippery).valid());
  CHECK_THAT(w->last_error(), Catch::Contains("friction -0.5"));
  // A success leaves the last message; the static helpers report theirs the same way.
  REQUIRE(w->create_body(cube_desc(0.1, 1, {1, 0, 1})).valid());
  CHECK_THAT(w->last_error(), Catch::Contains("friction -0.5"));
  CHECK_FALSE(w->add_ground_plane({0, 0, 0}, 0).valid());
  CHECK_THAT(w->last_error(), Catch::StartsWith("add_ground_plane") && Catch::Contains("normal"));
}
