// fracture::bullet::BulletWorld against the real Bullet (no mocks).
#include <catch2/catch.hpp>

#include <btBulletDynamicsCommon.h>
#include <fracture/bullet/bullet_world.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <set>

using fracture::BodyId;
using fracture::RigidBodyDesc;
using fracture::bullet::BulletWorld;
using Eigen::Vector3d;

namespace {

constexpr double g = 9.81;

// A box body: 8 corner points, exact mass properties of a uniform box.
RigidBodyDesc box_desc(const Vector3d& half, double mass, const Vector3d& position) {
  RigidBodyDesc d;
  std::vector<Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z());
  d.parts.push_back(corners);
  d.mass = mass;
  const Vector3d s = half.cwiseProduct(half);
  d.principal_inertia = mass / 3 * Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
  d.position = position;
  return d;
}

RigidBodyDesc cube_desc(double half, double mass, const Vector3d& position) {
  return box_desc(Vector3d::Constant(half), mass, position);
}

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
  CHECK(c.index == a.index);  // the slot is reused...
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
  const bool two_directions = GENERATE(false, true);  // Bullet's default is one friction direction
  INFO("SOLVER_USE_2_FRICTION_DIRECTIONS " << two_directions);
  auto w = BulletWorld::make_default();
  if (two_directions) w->dynamics_world().getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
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
  run(*w, 6.0, 1.0 / 60);
  for (int k = 0; k < 3; ++k) {
    CHECK(w->body_state(ids[k])->position.z() == Approx(0.1 + 0.2 * k).margin(1.5e-3));
    CHECK(w->rigid_body(ids[k])->getActivationState() == ISLAND_SLEEPING);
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
    w->add_static_box({1, 1, 0.01}, {0, 0, 0});  // 2 cm thick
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
