// fracture::ode::OdeWorld against the real ODE: ids, mass properties, contact impulses and their
// conventions, resting and stacking with the adapter's convex contacts, friction, sibling groups,
// a user-driven stepping loop, ready hulls, batched creation, sleeping and small debris.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fracture/ode/ode_world.hpp>
#include <ode/ode.h>  // the tests drive ODE directly too (the adapter header does not include it)
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

using Eigen::Vector3d;
using fracture::BodyId;
using fracture::BodyState;
using fracture::ContactEvent;
using fracture::RigidBodyDesc;
using fracture::ode::OdeWorld;

namespace {

constexpr double kDt = 1.0 / 240;  // s
constexpr double kG = 9.81;        // m/s^2

std::vector<Vector3d> box_points(const Vector3d& half, const Vector3d& centre = Vector3d::Zero()) {
  std::vector<Vector3d> p;
  for (int i = 0; i < 8; ++i)
    p.push_back(centre + Vector3d(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(), i & 4 ? half.z() : -half.z()));
  return p;
}

// A uniform box of the given half extents (m) and mass (kg) at position (m).
RigidBodyDesc box_desc(const Vector3d& half, double mass, const Vector3d& position) {
  RigidBodyDesc d;
  d.parts = {box_points(half)};
  d.mass = mass;
  const Vector3d s = half.cwiseProduct(half);
  d.principal_inertia = mass / 3 * Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
  d.position = position;
  return d;
}

// The impulse a body received from all events (N·s).
Vector3d impulse_on(const fracture::World& w, BodyId id) {
  Vector3d sum = Vector3d::Zero();
  for (const ContactEvent& e : w.contact_events()) {
    if (e.a == id) sum += e.impulse;
    if (e.b == id) sum -= e.impulse;
  }
  return sum;
}

BodyState state(const OdeWorld& w, BodyId id) {
  auto s = w.body_state(id);
  REQUIRE(s);
  return *s;
}

double angle_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b) * 180 / M_PI; }

// A box as a ready hull with the vertex and face order btConvexHullComputer gave its 8 corners
// (the adapter's hull computer until the adapter kit's Qhull replaced it): the stack of six of
// them in the Dantzig fallback test makes ODE's LCP fail, which Qhull's order does not.
RigidBodyDesc legacy_box_desc(const Vector3d& half, double mass, const Vector3d& position) {
  RigidBodyDesc d = box_desc(half, mass, position);
  const std::vector<Vector3d> corners = box_points(half);
  fracture::ConvexHull h;
  for (int i : {7, 3, 6, 5, 1, 2, 4, 0}) h.vertices.push_back(corners[std::size_t(i)]);
  h.face_vertices = {1, 5, 2, 0, 2, 6, 3, 0, 3, 4, 1, 0, 4, 7, 5, 1, 5, 7, 6, 2, 6, 7, 4, 3};
  for (int f = 0; f < 6; ++f) {
    const Vector3d a = h.vertices[std::size_t(h.face_vertices[std::size_t(4 * f)])];
    const Vector3d b = h.vertices[std::size_t(h.face_vertices[std::size_t(4 * f + 1)])];
    const Vector3d c = h.vertices[std::size_t(h.face_vertices[std::size_t(4 * f + 2)])];
    const Vector3d n = (b - a).cross(c - b).normalized();
    h.planes.emplace_back(n.x(), n.y(), n.z(), n.dot(a));
    h.face_offsets.push_back(4 * f);
  }
  h.face_offsets.push_back(24);
  h.inner_radius = half.minCoeff();
  d.parts.clear();
  d.hulls = {h};
  return d;
}

// make_default's world with auto-disable off, for tests that read the contacts of bodies resting
// longer than BodySettings::sleeping_time (a disabled body's contacts are not solved: no events).
std::unique_ptr<OdeWorld> never_sleeping_world() {
  auto w = OdeWorld::make_default();
  OdeWorld::BodySettings s;
  s.sleeping_time = INFINITY;
  w->set_body_settings(s);
  return w;
}

}  // namespace

TEST_CASE("ode ids: create, destroy, stale ids and generations", "[ode]") {
  auto w = OdeWorld::make_default();
  const BodyId a = w->create_body(box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 1}));
  REQUIRE(a.valid());
  REQUIRE(w->body(a) != nullptr);
  REQUIRE(w->body_state(a));
  w->destroy_body(a);
  CHECK_FALSE(w->body_state(a));
  CHECK(w->body(a) == nullptr);
  const BodyId b = w->create_body(box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 2}));
  REQUIRE(b.valid());
  CHECK(b.index == a.index);            // the slot is reused
  CHECK(b.generation != a.generation);  // with a new generation
  CHECK_FALSE(w->body_state(a));
  w->destroy_body(a);  // stale: must not touch b
  REQUIRE(w->body_state(b));
  CHECK(w->body_state(b)->position.z() == 2);
  w->destroy_body(BodyId{});
  CHECK_FALSE(w->body_state(BodyId{}));
  CHECK_FALSE(w->body_state(BodyId{12345, 1}));
}

TEST_CASE("ode create_body rejects unusable descriptions", "[ode]") {
  auto w = OdeWorld::make_default();
  const RigidBodyDesc good = box_desc({0.1, 0.2, 0.3}, 2, {0, 0, 1});
  REQUIRE(w->create_body(good).valid());
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto rejected = [&](auto edit) {
    RigidBodyDesc d = good;
    edit(d);
    return !w->create_body(d).valid();
  };
  CHECK(rejected([](RigidBodyDesc& d) { d.parts.clear(); }));
  CHECK(rejected([](RigidBodyDesc& d) { d.parts[0].resize(3); }));
  CHECK(rejected([](RigidBodyDesc& d) { d.parts.push_back({}); }));
  CHECK(rejected([](RigidBodyDesc& d) {  // flat: four coplanar points
    d.parts[0] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  }));
  CHECK(rejected([&](RigidBodyDesc& d) { d.parts[0][2].x() = nan; }));
  CHECK(rejected([](RigidBodyDesc& d) { d.mass = 0; }));
  CHECK(rejected([](RigidBodyDesc& d) { d.mass = -1; }));
  CHECK(rejected([&](RigidBodyDesc& d) { d.mass = inf; }));
  CHECK(rejected([](RigidBodyDesc& d) { d.principal_inertia.y() = 0; }));
  CHECK(rejected([&](RigidBodyDesc& d) { d.principal_inertia.z() = nan; }));
  CHECK(rejected([&](RigidBodyDesc& d) { d.position.x() = inf; }));
  CHECK(rejected([&](RigidBodyDesc& d) { d.linear_velocity.y() = nan; }));
  CHECK(rejected([](RigidBodyDesc& d) { d.orientation.coeffs().setZero(); }));
  CHECK(rejected([](RigidBodyDesc& d) { d.friction = -0.1; }));
  CHECK(rejected([](RigidBodyDesc& d) { d.restitution = 1.5; }));
}

TEST_CASE("ode body_state reports the mass, inertia, pose and velocities given", "[ode]") {
  auto w = OdeWorld::make_default();
  RigidBodyDesc d = box_desc({0.1, 0.2, 0.3}, 2.5, {1, 2, 3});
  d.principal_inertia = {0.011, 0.023, 0.037};  // any positive values, not the box's own
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()));
  d.linear_velocity = {0.5, -1, 2};
  d.angular_velocity = {3, 0.25, -1};
  const BodyId id = w->create_body(d);
  const BodyState s = state(*w, id);
  CHECK(s.mass == 2.5);
  CHECK(s.principal_inertia == d.principal_inertia);
  CHECK(s.position == d.position);
  CHECK(angle_deg(s.orientation, d.orientation) < 1e-9);
  CHECK(s.linear_velocity == d.linear_velocity);
  CHECK(s.angular_velocity == d.angular_velocity);
  CHECK(w->gravity() == Vector3d(0, 0, -9.81));
}

TEST_CASE("ode a box at rest on the ground receives m g dt upwards", "[ode]") {
  auto w = never_sleeping_world();
  const BodyId ground = w->add_ground_plane();
  REQUIRE(ground.valid());
  const double m = 1;
  const BodyId id = w->create_body(box_desc({0.1, 0.1, 0.1}, m, {0, 0, 0.1}));
  for (int i = 0; i < 480; ++i) w->step(kDt);
  w->clear_contact_events();
  w->step(kDt);
  const Vector3d J = impulse_on(*w, id);
  CHECK(J.z() == Approx(m * kG * kDt).epsilon(1e-3));
  CHECK(std::abs(J.x()) < 1e-6 * m * kG * kDt);
  CHECK(std::abs(J.y()) < 1e-6 * m * kG * kDt);
  CHECK(w->contact_events().size == OdeWorld::kMaxContactsPerPair);
  for (const ContactEvent& e : w->contact_events()) {
    CHECK(e.a == id);  // the tracked body is a, the ground b (a static helper: tracked too)
    CHECK(e.b == ground);
    CHECK(e.inverse_mass_a == Approx(1 / m));
    CHECK(e.inverse_mass_b == 0);
    CHECK(e.normal.z() == Approx(1));  // from the ground (b) towards the box (a)
    CHECK(e.impulse.z() > 0);
    CHECK(e.point.z() == Approx(0).margin(1e-3));
    CHECK(e.step == 0);
  }
  // It rests at its half height.
  CHECK(state(*w, id).position.z() == Approx(0.1).margin(1e-3));
  CHECK(w->step_size() == kDt);
}

TEST_CASE("ode a falling box reports the impulse of its impact", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane(Vector3d::UnitZ(), 0, 0.5, 0.0);
  const double m = 2;
  const BodyId id = w->create_body(box_desc({0.1, 0.1, 0.1}, m, {0, 0, 1.1}));  // bottom 1 m up
  double v_before = 0;
  int steps = 0;
  while (w->contact_events().size == 0 && steps < 2000) {
    v_before = state(*w, id).linear_velocity.z();
    w->step(kDt);
    ++steps;
  }
  REQUIRE(w->contact_events().size > 0);
  // The impact: until the box has stopped (its downward velocity is gone).
  int impact_steps = 1;
  while (state(*w, id).linear_velocity.z() < -1e-3 && impact_steps < 100) {
    w->step(kDt);
    ++impact_steps;
  }
  const Vector3d J = impulse_on(*w, id);
  INFO("v before " << v_before << " m/s, impact steps " << impact_steps << ", J " << J.transpose());
  CHECK(v_before == Approx(-std::sqrt(2 * kG * 1.0)).epsilon(0.02));
  // The contact stopped the fall and held the weight meanwhile.
  CHECK(J.z() == Approx(-m * v_before + m * kG * kDt * (impact_steps - 1)).epsilon(0.05));
  CHECK(J.z() == Approx(-m * v_before).epsilon(0.05));
  CHECK(J.head<2>().norm() < 1e-3 * J.z());
}

TEST_CASE("ode convex boxes rest and stack without drift", "[ode]") {
  auto w = never_sleeping_world();
  w->add_ground_plane();
  const Vector3d h(0.1, 0.1, 0.1);
  const BodyId lower = w->create_body(box_desc(h, 1, {0, 0, 0.1}));
  const BodyId upper = w->create_body(box_desc(h, 1, {0.03, 0.02, 0.3}));  // off-centre on it
  // On a static ODE box too (the convex-box path).
  REQUIRE(w->add_static_box({0.2, 0.2, 0.05}, {1, 0, 0.05}).valid());
  const BodyId on_box = w->create_body(box_desc(h, 1, {1.05, 0, 0.2}));
  const BodyState l0 = state(*w, lower), u0 = state(*w, upper), b0 = state(*w, on_box);
  double worst_normal = 1;
  for (int i = 0; i < 5 * 240; ++i) {
    w->step(kDt);
    for (const ContactEvent& e : w->contact_events()) worst_normal = std::min(worst_normal, e.impulse.dot(e.normal) / e.impulse.norm());
    w->clear_contact_events();
  }
  for (auto [id, s0] : {std::pair{lower, l0}, std::pair{upper, u0}, std::pair{on_box, b0}}) {
    const BodyState s = state(*w, id);
    INFO("moved " << (s.position - s0.position).transpose() << " m, turned " << angle_deg(s.orientation, s0.orientation) << " deg");
    CHECK((s.position - s0.position).norm() < 2e-3);
    CHECK(angle_deg(s.orientation, s0.orientation) < 0.5);
    CHECK(s.linear_velocity.norm() < 1e-3);
  }
  CHECK(worst_normal > -1e-9);  // every contact pushes a away from b (up to rounding)
  // The stack's weight: the lower box carries both.
  w->clear_contact_events();
  w->step(kDt);
  Vector3d from_ground = Vector3d::Zero();
  for (const ContactEvent& e : w->contact_events())
    if (e.a == lower && e.inverse_mass_b == 0) from_ground += e.impulse;
  CHECK(from_ground.z() == Approx(2 * kG * kDt).epsilon(1e-3));
}

TEST_CASE("ode a compound body and a hull of a noisy cloud rest at their geometric height", "[ode]") {
  auto w = never_sleeping_world();
  w->add_ground_plane();
  // Two boxes side by side in one body: the centre of mass (the origin) is outside both parts.
  RigidBodyDesc d = box_desc({0.2, 0.1, 0.1}, 2, {0, 0, 0.1});
  d.parts = {box_points({0.05, 0.1, 0.1}, {-0.15, 0, 0}), box_points({0.05, 0.1, 0.1}, {0.15, 0, 0})};
  const BodyId compound = w->create_body(d);
  REQUIRE(compound.valid());
  // A cloud: corners plus points inside and on the faces (the hull must drop or merge them).
  RigidBodyDesc c = box_desc({0.1, 0.1, 0.1}, 1, {1, 0, 0.1});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = 0; i < 200; ++i) c.parts[0].push_back({u(rng), u(rng), i % 2 ? u(rng) : -0.1});
  const BodyId cloud = w->create_body(c);
  REQUIRE(cloud.valid());
  for (int i = 0; i < 480; ++i) w->step(kDt);
  w->clear_contact_events();
  w->step(kDt);
  CHECK(state(*w, compound).position.z() == Approx(0.1).margin(1e-3));
  CHECK(angle_deg(state(*w, compound).orientation, Eigen::Quaterniond::Identity()) < 0.1);
  CHECK(impulse_on(*w, compound).z() == Approx(2 * kG * kDt).epsilon(1e-3));
  CHECK(state(*w, cloud).position.z() == Approx(0.1).margin(1e-3));
  CHECK(angle_deg(state(*w, cloud).orientation, Eigen::Quaterniond::Identity()) < 0.1);
  CHECK(impulse_on(*w, cloud).z() == Approx(kG * kDt).epsilon(1e-3));
}

TEST_CASE("ode friction opposes the sliding velocity", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane(Vector3d::UnitZ(), 0, 0.5);
  RigidBodyDesc d = box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 0.1});
  d.friction = 0.5;  // mu = sqrt(0.5 * 0.5)
  const Vector3d dir = Vector3d(1, 2, 0).normalized();
  d.linear_velocity = 2 * dir;
  const BodyId id = w->create_body(d);
  const int steps = 24;  // 0.1 s
  for (int i = 0; i < steps; ++i) w->step(kDt);
  const Vector3d J = impulse_on(*w, id);
  const Vector3d tangential(J.x(), J.y(), 0);
  INFO("tangential impulse " << tangential.transpose());
  CHECK(tangential.normalized().dot(-dir) > 0.999);
  // Coulomb: mu N over the slide.
  CHECK(tangential.norm() == Approx(0.5 * kG * steps * kDt).epsilon(0.02));
  const Vector3d v = state(*w, id).linear_velocity;
  CHECK(v.dot(dir) == Approx(2 - 0.5 * kG * steps * kDt).epsilon(0.02));
}

TEST_CASE("ode siblings created overlapping ignore each other until they separate", "[ode]") {
  const Vector3d h(0.1, 0.1, 0.1);
  auto make_pair = [&](OdeWorld& w, std::uint64_t g1, std::uint64_t g2) {
    RigidBodyDesc d1 = box_desc(h, 1, {0, 0, 0}), d2 = box_desc(h, 1, {0.15, 0, 0});  // 5 cm overlap
    d1.sibling_group = g1;
    d2.sibling_group = g2;
    return std::pair{w.create_body(d1), w.create_body(d2)};
  };
  SECTION("same group: not pushed apart") {
    auto w = OdeWorld::make_default(Vector3d::Zero());
    auto [a, b] = make_pair(*w, 7, 7);
    for (int i = 0; i < 120; ++i) w->step(kDt);
    CHECK(w->contact_events().size == 0);
    CHECK(state(*w, a).linear_velocity.norm() == 0);
    CHECK(state(*w, b).position.x() == 0.15);
  }
  SECTION("different groups and no group: pushed apart") {
    for (auto [g1, g2] : {std::pair{7, 8}, std::pair{0, 0}}) {
      auto w = OdeWorld::make_default(Vector3d::Zero());
      auto [a, b] = make_pair(*w, std::uint64_t(g1), std::uint64_t(g2));
      w->step(kDt);
      CHECK(w->contact_events().size > 0);
      CHECK(state(*w, a).linear_velocity.x() < 0);
      CHECK(state(*w, b).linear_velocity.x() > 0);
    }
  }
  SECTION("same group: once apart they collide") {
    auto w = OdeWorld::make_default(Vector3d::Zero());
    auto [a, b] = make_pair(*w, 7, 7);
    dBodySetLinearVel(w->body(a), -1, 0, 0);
    dBodySetLinearVel(w->body(b), 1, 0, 0);
    for (int i = 0; i < 60; ++i) w->step(kDt);  // 0.5 m apart now
    CHECK(w->contact_events().size == 0);
    REQUIRE(state(*w, b).position.x() - state(*w, a).position.x() > 0.3);
    dBodySetLinearVel(w->body(a), 1, 0, 0);
    dBodySetLinearVel(w->body(b), -1, 0, 0);
    for (int i = 0; i < 60; ++i) w->step(kDt);
    REQUIRE(w->contact_events().size > 0);
    for (const ContactEvent& e : w->contact_events()) CHECK(((e.a == a && e.b == b) || (e.a == b && e.b == a)));
    CHECK(state(*w, b).position.x() - state(*w, a).position.x() > 0.19);  // they did not pass through
    CHECK(impulse_on(*w, a).x() < -1);                                    // a was stopped
  }
  SECTION("siblings that first meet later collide") {
    auto w = OdeWorld::make_default(Vector3d::Zero());
    RigidBodyDesc d1 = box_desc(h, 1, {0, 0, 0}), d2 = box_desc(h, 1, {0.5, 0, 0});
    d1.sibling_group = d2.sibling_group = 3;
    d1.linear_velocity = {1, 0, 0};
    d2.linear_velocity = {-1, 0, 0};
    const BodyId a = w->create_body(d1), b = w->create_body(d2);
    for (int i = 0; i < 60; ++i) w->step(kDt);
    CHECK(w->contact_events().size > 0);
    CHECK(state(*w, b).position.x() - state(*w, a).position.x() > 0.19);
  }
}

namespace {

// The user's own world, space, ground and loop; the adapter wraps them.
struct UserLoop {
  dWorldID world;
  dSpaceID space;
  dJointGroupID contacts;
  dGeomID ground;
  std::unique_ptr<OdeWorld> adapter;

  UserLoop() {
    dInitODE2(0);
    world = dWorldCreate();
    dWorldSetGravity(world, 0, 0, -kG);
    dWorldSetERP(world, OdeWorld::kDefaultErp);
    dWorldSetCFM(world, OdeWorld::kDefaultCfm);
    dWorldSetContactMaxCorrectingVel(world, OdeWorld::kDefaultMaxCorrectingVelocity);
    space = dHashSpaceCreate(nullptr);
    contacts = dJointGroupCreate(0);
    ground = dCreatePlane(space, 0, 0, 1, 0);
    adapter = std::make_unique<OdeWorld>(world, space, contacts);
  }
  ~UserLoop() {
    adapter.reset();
    dJointGroupDestroy(contacts);
    dSpaceDestroy(space);
    dWorldDestroy(world);
    dCloseODE();
  }
  static void near(void* self, dGeomID o1, dGeomID o2) { static_cast<UserLoop*>(self)->adapter->collide(o1, o2); }
  void step(double dt) {
    dSpaceCollide(space, this, &near);
    dWorldStep(world, dt);
    adapter->after_step(dt);
    dJointGroupEmpty(contacts);
  }
};

}  // namespace

TEST_CASE("ode a user-driven loop with collide and after_step gives the same events as step", "[ode]") {
  auto own = OdeWorld::make_default();
  own->add_ground_plane(Vector3d::UnitZ(), 0, OdeWorld::kDefaultFriction, 0);
  UserLoop user;
  RigidBodyDesc d = box_desc({0.1, 0.15, 0.2}, 3, {0, 0, 0.5});
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3d(1, 1, 0).normalized()));
  d.angular_velocity = {0, 0, 2};
  const BodyId a = own->create_body(d), b = user.adapter->create_body(d);  // (own's ground took an id first)
  REQUIRE(a.valid());
  REQUIRE(b.valid());
  for (int i = 0; i < 240; ++i) {
    own->step(kDt);
    user.step(kDt);
  }
  const auto e1 = own->contact_events(), e2 = user.adapter->contact_events();
  REQUIRE(e1.size > 10);
  REQUIRE(e1.size == e2.size);
  for (std::size_t i = 0; i < e1.size; ++i) {
    CHECK(e1.data[i].a == a);
    CHECK(e2.data[i].a == b);
    CHECK(e1.data[i].step == e2.data[i].step);
    CHECK((e1.data[i].impulse - e2.data[i].impulse).norm() < 1e-12);
    CHECK((e1.data[i].normal - e2.data[i].normal).norm() < 1e-12);
    CHECK((e1.data[i].point - e2.data[i].point).norm() < 1e-12);
  }
  CHECK((state(*own, a).position - state(*user.adapter, b).position).norm() < 1e-12);
}

TEST_CASE("ode events accumulate with their step index until cleared", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  const BodyId id = w->create_body(box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 0.1}));
  for (int i = 0; i < 3; ++i) w->step(kDt);
  REQUIRE(w->contact_events().size > 0);
  int last = -1;
  for (const ContactEvent& e : w->contact_events()) {
    CHECK(e.step >= last);
    last = e.step;
  }
  CHECK(last == 2);
  w->clear_contact_events();
  CHECK(w->contact_events().size == 0);
  w->step(kDt);
  REQUIRE(w->contact_events().size > 0);
  for (const ContactEvent& e : w->contact_events()) CHECK(e.step == 0);
  CHECK(impulse_on(*w, id).z() > 0);
}

TEST_CASE("ode adopt tracks a user's body without owning it", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  dBodyID body = dBodyCreate(w->world());
  dMass m;
  dMassSetBoxTotal(&m, 2, 0.2, 0.2, 0.2);
  dBodySetMass(body, &m);
  dBodySetPosition(body, 0, 0, 0.1);
  dGeomID geom = dCreateBox(w->space(), 0.2, 0.2, 0.2);
  dGeomSetBody(geom, body);
  const BodyId id = w->adopt(body);
  REQUIRE(id.valid());
  CHECK(w->adopt(body) == id);
  CHECK_FALSE(w->adopt(nullptr).valid());
  CHECK(state(*w, id).mass == 2);
  for (int i = 0; i < 240; ++i) w->step(kDt);
  w->clear_contact_events();
  w->step(kDt);
  CHECK(impulse_on(*w, id).z() == Approx(2 * kG * kDt).epsilon(1e-3));
  w->destroy_body(id);
  CHECK_FALSE(w->body_state(id));
  CHECK(dBodyGetPosition(body)[2] == Approx(0.1).margin(1e-3));  // still there
  dGeomDestroy(geom);
  dBodyDestroy(body);
}

TEST_CASE("ode a hull of many vertices is reduced and still rests at its size", "[ode]") {
  auto w = never_sleeping_world();
  w->add_ground_plane();
  RigidBodyDesc d;
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  d.parts.resize(1);
  for (int i = 0; i < 500; ++i) {
    const double x = n(rng), y = n(rng), z = n(rng);  // in this order on every compiler (unlike three arguments)
    d.parts[0].push_back(0.1 * Vector3d(x, y, z).normalized());
  }
  d.mass = 1;
  d.principal_inertia = Vector3d::Constant(0.4 * 0.01);
  d.position = {0, 0, 0.1};
  const BodyId id = w->create_body(d);
  REQUIRE(id.valid());
  for (int i = 0; i < 3 * 240; ++i) w->step(kDt);
  w->clear_contact_events();
  w->step(kDt);
  const double z = state(*w, id).position.z();
  CHECK(z < 0.1 + 1e-4);
  // The reduced hull (kMaxHullVertices extremes) lies inside the sphere: the facet it rests on is a
  // few per cent closer to the centre (0.0941 m for this cloud, built with Clang; the cloud GCC drew
  // when the draws were three arguments, evaluated right to left, rested above 0.095 m).
  CHECK(z > 0.09);
  CHECK(impulse_on(*w, id).z() == Approx(kG * kDt).epsilon(1e-3));
}

TEST_CASE("ode a pile of random hulls settles on the ground and a wall", "[ode]") {
  auto w = never_sleeping_world();
  w->add_ground_plane();
  w->add_static_box({0.5, 0.05, 0.3}, {0, 0.4, 0.3});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<BodyId> ids;
  for (int i = 0; i < 25; ++i) {
    const Vector3d size(0.05 + 0.05 * std::abs(u(rng)), 0.05 + 0.05 * std::abs(u(rng)), 0.05 + 0.05 * std::abs(u(rng)));
    std::vector<Vector3d> p(6 + rng() % 30);
    for (auto& x : p) x = Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(size);
    Vector3d mean = Vector3d::Zero();
    for (const auto& x : p) mean += x / double(p.size());
    for (auto& x : p) x -= mean;  // the centre of mass at the origin, roughly
    RigidBodyDesc d;
    d.parts = {p};
    d.mass = 1;
    d.principal_inertia = Vector3d::Constant(size.squaredNorm() / 9);
    d.position = {0.2 * u(rng), 0.2 * u(rng), 0.2 + 0.25 * i};
    d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(3 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized()));
    ids.push_back(w->create_body(d));
    REQUIRE(ids.back().valid());
  }
  double worst_push = 0;
  for (int i = 0; i < 6 * 240; ++i) {
    w->step(kDt);
    for (const ContactEvent& e : w->contact_events()) worst_push = std::min(worst_push, e.impulse.dot(e.normal) / e.impulse.norm());
    w->clear_contact_events();
  }
  CHECK(worst_push > -1e-9);  // contacts only push (up to rounding)
  w->step(kDt);
  double ke = 0, lowest = INFINITY;
  for (BodyId id : ids) {
    ke += fracture::kinetic_energy(state(*w, id));
    lowest = std::min(lowest, state(*w, id).position.z());
  }
  CHECK(ke < 1e-8);
  CHECK(lowest > 0);
  Vector3d from_static = Vector3d::Zero();
  for (const ContactEvent& e : w->contact_events())
    if (e.inverse_mass_b == 0) from_static += e.impulse;
  CHECK(from_static.z() == Approx(25 * kG * kDt).epsilon(1e-3));
}

TEST_CASE("ode a rotated box cloud with points along its edges makes a valid hull", "[ode]") {
  // Points on the hull's edges are collinear in double precision; the hull computer's rounded grid
  // turns them into sliver faces, which the adapter removes (a tet mesh's straight crack edges do this).
  auto w = never_sleeping_world();
  w->add_ground_plane();
  const Vector3d h(0.1, 0.07, 0.05);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const std::vector<Vector3d> corners = box_points(h);
  std::vector<Vector3d> cloud = corners;
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b)
      if (__builtin_popcount(unsigned(a ^ b)) == 1)  // an edge of the box
        for (int k = 0; k < 5; ++k) cloud.push_back(corners[a] + u(rng) * (corners[b] - corners[a]));
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Vector3d(0.3, -0.5, 0.8).normalized()));
  for (auto& x : cloud) x = q * x;
  RigidBodyDesc d;
  d.parts = {cloud};
  d.mass = 1;
  d.principal_inertia = Vector3d::Constant(2.0 / 9 * h.squaredNorm());
  d.orientation = q.conjugate();  // the box is axis-aligned in the world
  d.position = {0, 0, h.z()};
  const BodyId id = w->create_body(d);
  REQUIRE(id.valid());
  for (int i = 0; i < 480; ++i) w->step(kDt);
  w->clear_contact_events();
  w->step(kDt);
  CHECK(state(*w, id).position.z() == Approx(h.z()).margin(1e-3));
  CHECK(angle_deg(state(*w, id).orientation, d.orientation) < 0.1);
  CHECK(impulse_on(*w, id).z() == Approx(kG * kDt).epsilon(1e-3));
}

TEST_CASE("ode pieces of a re-fracture in their parent's group ignore the siblings they overlap", "[ode]") {
  auto w = OdeWorld::make_default(Vector3d::Zero());
  const Vector3d h(0.1, 0.1, 0.1);
  RigidBodyDesc d = box_desc(h, 1, {0, 0, 0});
  d.sibling_group = 9;
  const BodyId first = w->create_body(d);
  d.position = {0.15, 0, 0};
  const BodyId parent = w->create_body(d);
  for (int i = 0; i < 10; ++i) w->step(kDt);
  w->destroy_body(parent);  // it breaks again: its pieces overlap `first` as it did
  const Vector3d q(0.05, 0.1, 0.1);
  RigidBodyDesc p1 = box_desc(q, 0.5, {0.1, 0, 0}), p2 = box_desc(q, 0.5, {0.2, 0, 0});
  p1.sibling_group = p2.sibling_group = 9;
  const BodyId a = w->create_body(p1), b = w->create_body(p2);
  for (int i = 0; i < 60; ++i) w->step(kDt);
  CHECK(w->contact_events().size == 0);
  for (BodyId id : {first, a, b}) CHECK(state(*w, id).linear_velocity.norm() == 0);
}

TEST_CASE("ode a failed Dantzig step is redone from the saved states with consistent impulses", "[ode]") {
  // A stack of six boxes (legacy_box_desc): ODE's LCP reports "s <= 0" at its second step (measured,
  // deterministic).
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  std::vector<BodyId> ids;
  for (int i = 0; i < 6; ++i) ids.push_back(w->create_body(legacy_box_desc({0.1, 0.1, 0.1}, 1, {0.01 * i, 0.005 * i, 0.1 + 0.2 * i})));
  int checked = 0;
  for (int k = 0; k < 240; ++k) {
    std::vector<BodyState> before;
    for (BodyId id : ids) before.push_back(state(*w, id));
    const int fallbacks = w->lcp_fallbacks();
    w->clear_contact_events();
    w->step(kDt);
    if (w->lcp_fallbacks() == fallbacks) continue;
    // The redone step integrated each body once: its momentum change is gravity plus its contacts.
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const Vector3d dv = state(*w, ids[i]).linear_velocity - before[i].linear_velocity;
      const Vector3d expected = Vector3d(0, 0, -kG * kDt) + impulse_on(*w, ids[i]);
      CHECK((dv - expected).norm() < 1e-6);
    }
    ++checked;
  }
  CHECK(checked >= 1);
  w->clear_contact_events();
  w->step(kDt);
  Vector3d from_ground = Vector3d::Zero();
  for (const ContactEvent& e : w->contact_events())
    if (e.inverse_mass_b == 0) from_ground += e.impulse;
  CHECK(from_ground.z() == Approx(6 * kG * kDt).epsilon(1e-3));
  for (int i = 0; i < 6; ++i) CHECK(state(*w, ids[std::size_t(i)]).position.z() == Approx(0.1 + 0.2 * i).margin(1e-3));
}

TEST_CASE("ode a block of 48 boxes is stepped with QuickStep and carries its weight", "[ode]") {
  // About 280 contact joints: above max_dantzig_contacts (Dantzig would take about 0.2 s a step).
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  std::vector<std::pair<BodyId, Vector3d>> boxes;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) {
        const Vector3d at(0.2 * i, 0.2 * j, 0.1 + 0.2 * k);
        boxes.push_back({w->create_body(box_desc({0.1, 0.1, 0.1}, 1, at)), at});
      }
  double worst = 0;
  for (int s = 0; s < 360; ++s) {
    w->clear_contact_events();
    w->step(kDt);
    if (s < 120) continue;
    double from_ground = 0;
    for (const ContactEvent& e : w->contact_events())
      if (e.inverse_mass_b == 0) from_ground += e.impulse.z();
    worst = std::max(worst, std::abs(from_ground / (48 * kG * kDt) - 1));
  }
  CHECK(w->contact_events().size > std::size_t(w->step_solver().max_dantzig_contacts));
  CHECK(worst < 1e-3);
  for (const auto& [id, at] : boxes) CHECK((state(*w, id).position - at).norm() < 1e-3);
  CHECK(w->lcp_fallbacks() == 0);
}

TEST_CASE("ode two default worlds stepped at once in two threads each give the one-thread result", "[ode]") {
  // Without a threading implementation of its own, ODE steps every world with one process-wide
  // job list, one job per island: two threads stepping many islands at once corrupt it and ODE
  // aborts the process (ReleaseAJob's assertion; seen in drop_benchmark --jobs 2, and in one
  // run of three of 300 separate boxes in plain ODE).
  auto settle = [] {
    auto w = OdeWorld::make_default();
    w->add_ground_plane();
    std::vector<BodyId> ids;
    for (int k = 0; k < 300; ++k)  // 300 islands: boxes 0.5 m apart, dropped from up to 0.3 cm
      ids.push_back(w->create_body(box_desc({0.1, 0.1, 0.1}, 1, {0.5 * (k % 20), 0.5 * (k / 20), 0.1 + 0.0005 * (k % 7)})));
    for (int i = 0; i < 240; ++i) w->step(kDt);
    std::vector<double> z;
    for (BodyId id : ids) z.push_back(state(*w, id).position.z());
    return z;
  };
  const std::vector<double> alone = settle();
  for (int round = 0; round < 3; ++round) {
    std::vector<double> first, second;
    std::thread a([&] { first = settle(); }), b([&] { second = settle(); });
    a.join();
    b.join();
    CHECK(first == alone);  // ODE is deterministic: bit-identical when nothing is shared
    CHECK(second == alone);
  }
  CHECK(alone.front() == Approx(0.1).margin(2e-3));  // resting on the ground
}

// --- ready hulls, batched creation, sleeping, small debris -------------------------------------

namespace {

// A box hull as FractureSystem would hand it to ODE: margin 0, 8 vertices, 6 quads
// counter-clockwise from outside, unit outward planes.
fracture::ConvexHull box_hull(const Vector3d& half, double margin = 0) {
  fracture::ConvexHull h;
  const Vector3d inner = half - Vector3d::Constant(margin);
  h.vertices = box_points(inner);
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

RigidBodyDesc ready_box_desc(const Vector3d& half, double mass, const Vector3d& position) {
  RigidBodyDesc d = box_desc(half, mass, position);
  d.parts.clear();
  d.hulls = {box_hull(half)};
  return d;
}

// Kinetic energy relative to the bodies' common centre of mass (J).
double internal_energy(const OdeWorld& w, const std::vector<BodyId>& ids) {
  double m = 0, ke = 0;
  Vector3d p = Vector3d::Zero();
  for (BodyId id : ids) {
    const BodyState s = state(w, id);
    m += s.mass;
    p += s.mass * s.linear_velocity;
    ke += fracture::kinetic_energy(s);
  }
  return ke - 0.5 * p.squaredNorm() / m;
}

// A convex piece of debris: 16-32 points on an ellipsoid of semi-axes in [size/4, size/2] (all
// hull vertices), with that ellipsoid's mass properties at 2500 kg/m^3.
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
  const double x = n(rng), y = n(rng), z = n(rng);
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(12 * u(rng), Vector3d(x, y, z).normalized()));
  return d;
}

void run(OdeWorld& w, double seconds) {
  for (int i = 0, n = int(std::lround(seconds / kDt)); i < n; ++i) {
    w.step(kDt);
    w.clear_contact_events();
  }
}

}  // namespace

TEST_CASE("ode a body from a ready hull rests at its geometric height and carries its weight", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  CHECK(w->collision_margin() == 0);
  const Vector3d half(0.1, 0.07, 0.05);
  const double m = 0.8;
  const BodyId lower = w->create_body(ready_box_desc(half, m, {0, 0, half.z()}));
  const BodyId upper = w->create_body(ready_box_desc(half, m, {0.02, 0.01, 3 * half.z()}));  // the SAT path
  REQUIRE(lower.valid());
  REQUIRE(upper.valid());
  run(*w, 1.0);
  w->step(kDt);
  CHECK(state(*w, lower).position.z() == Approx(half.z()).margin(1e-3));  // stated tolerance: 1 mm
  CHECK(state(*w, upper).position.z() == Approx(3 * half.z()).margin(1e-3));
  CHECK(angle_deg(state(*w, upper).orientation, Eigen::Quaterniond::Identity()) < 0.1);
  Vector3d from_ground = Vector3d::Zero();
  int points = 0;
  for (const ContactEvent& e : w->contact_events())
    if (e.a == lower && e.inverse_mass_b == 0) from_ground += e.impulse, ++points;
  CHECK(points == OdeWorld::kMaxContactsPerPair);
  CHECK(from_ground.z() == Approx(2 * m * kG * kDt).epsilon(1e-3));
  CHECK(impulse_on(*w, upper).z() == Approx(m * kG * kDt).epsilon(1e-3));
}

TEST_CASE("ode a ready hull and the point cloud of the same box rest at the same height", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  REQUIRE(w->add_static_box({0.5, 0.5, 0.1}, {3, 0, 0.1}).valid());
  const Vector3d half(0.05, 0.03, 0.02);
  const BodyId ready = w->create_body(ready_box_desc(half, 0.2, {0, 0, 0.021}));
  const BodyId cloud = w->create_body(box_desc(half, 0.2, {1, 0, 0.021}));
  const BodyId ready_on_box = w->create_body(ready_box_desc(half, 0.2, {3, 0, 0.221}));
  const BodyId cloud_on_box = w->create_body(box_desc(half, 0.2, {3.3, 0, 0.221}));
  run(*w, 1.0);
  CHECK(state(*w, ready).position.z() == Approx(half.z()).margin(1e-3));
  CHECK(state(*w, ready).position.z() == Approx(state(*w, cloud).position.z()).margin(1e-5));
  CHECK(state(*w, ready_on_box).position.z() == Approx(0.2 + half.z()).margin(1e-3));
  CHECK(state(*w, ready_on_box).position.z() == Approx(state(*w, cloud_on_box).position.z()).margin(1e-5));
}

TEST_CASE("ode a ready hull with a margin is used by its vertices (Bullet's shrunk hull)", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  RigidBodyDesc d = ready_box_desc(Vector3d::Constant(0.05), 0.5, {0, 0, 0.05});
  d.hulls = {box_hull(Vector3d::Constant(0.05), 0.004)};
  const BodyId id = w->create_body(d);
  REQUIRE(id.valid());
  run(*w, 1.0);
  CHECK(state(*w, id).position.z() == Approx(0.046).margin(1e-4));  // the polytope, without the margin
}

TEST_CASE("ode rejects unusable descriptions and ready hulls with a clear last_error", "[ode]") {
  auto w = OdeWorld::make_default();
  const RigidBodyDesc good = ready_box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 1});
  REQUIRE(w->create_body(good).valid());
  CHECK(w->last_error().empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::function<void(fracture::ConvexHull&)>, std::string>> bad = {
      {[](fracture::ConvexHull& h) { h.vertices.resize(3); }, "fewer than 4 vertices"},
      {[&](fracture::ConvexHull& h) { h.vertices[2].y() = nan; }, "not finite"},
      {[](fracture::ConvexHull& h) { h.face_offsets.pop_back(); }, "face_offsets"},
      {[](fracture::ConvexHull& h) { h.face_vertices[5] = 8; }, "does not exist"},
      {[](fracture::ConvexHull& h) { h.planes[1].head<3>() *= 2; }, "unit"},
      {[](fracture::ConvexHull& h) { std::reverse(h.face_vertices.begin(), h.face_vertices.begin() + 4); }, "clockwise"},
      {[](fracture::ConvexHull& h) {  // the -z face missing: an open surface
         h.planes.pop_back();
         h.face_offsets.pop_back();
         h.face_vertices.resize(20);
       },
       "shared by exactly two faces"},
      {[](fracture::ConvexHull& h) { h.planes[0].w() = -0.2; }, "strictly inside"}};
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
  RigidBodyDesc light = good;
  light.mass = 0;
  CHECK_FALSE(w->create_body(light).valid());
  CHECK_THAT(w->last_error(), Catch::Contains("mass"));
}

TEST_CASE("ode create_bodies removes the parent and creates the pieces in one call", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  const BodyId parent = w->create_body(box_desc({0.2, 0.2, 0.2}, 8, {0, 0, 0.2}));
  std::vector<RigidBodyDesc> descs;
  for (int i = 0; i < 5; ++i) descs.push_back(ready_box_desc(Vector3d::Constant(0.05), 0.5 + i, {0.3 * i, 0, 0.05}));
  descs[2].mass = 0;  // refused: its id is invalid, the others are made
  std::vector<BodyId> out(descs.size());
  w->create_bodies(descs.data(), descs.size(), parent, out.data());
  CHECK_FALSE(w->body_state(parent));
  CHECK(w->body(parent) == nullptr);
  CHECK_FALSE(out[2].valid());
  std::set<BodyId> distinct;
  double mass = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i == 2) continue;
    REQUIRE(out[i].valid());
    distinct.insert(out[i]);
    mass += state(*w, out[i]).mass;
  }
  CHECK(distinct.size() == 4);
  CHECK(mass == Approx(0.5 + 1.5 + 3.5 + 4.5).epsilon(1e-12));
  CHECK(dSpaceGetNumGeoms(w->space()) == 5);  // the ground and four pieces: the parent is gone
  run(*w, 0.5);
  for (BodyId id : distinct) CHECK(state(*w, id).position.z() == Approx(0.05).margin(1e-3));
}

TEST_CASE("ode siblings created overlapping in one create_bodies call do not push each other apart", "[ode]") {
  for (std::uint64_t group_b : {4, 5}) {
    auto w = OdeWorld::make_default();  // free fall: no ground
    std::vector<RigidBodyDesc> descs = {ready_box_desc(Vector3d::Constant(0.1), 1, {0, 0, 0}),
                                        ready_box_desc(Vector3d::Constant(0.1), 1, {0.15, 0, 0})};
    descs[0].sibling_group = 4;
    descs[1].sibling_group = group_b;
    std::vector<BodyId> ids(2);
    w->create_bodies(descs.data(), 2, BodyId{}, ids.data());
    run(*w, 0.5);
    INFO("group of b " << group_b);
    if (group_b == 4) {
      CHECK(internal_energy(*w, ids) < 1e-12);
      CHECK(state(*w, ids[0]).linear_velocity.z() == Approx(-kG * 0.5).epsilon(1e-9));  // falling freely
    } else {
      CHECK(internal_energy(*w, ids) > 1e-3);  // control: the contacts push them apart
    }
  }
}

TEST_CASE("ode a box dropped on the ground falls asleep and wakes when hit, a sliding one stays awake", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane(Vector3d::UnitZ(), 0, 0.5);
  const double h = 0.01;  // a 2 cm cube of debris
  const BodyId dropped = w->create_body(ready_box_desc(Vector3d::Constant(h), 0.02, {0, 0, h + 0.1}));
  RigidBodyDesc slider = ready_box_desc(Vector3d::Constant(h), 0.02, {0, 1, h});
  slider.friction = 0;  // frictionless: it keeps sliding
  slider.linear_velocity = {0.5, 0, 0};
  const BodyId sliding = w->create_body(slider);
  run(*w, 1.0);  // landed at 0.14 s
  CHECK_FALSE(state(*w, dropped).asleep);
  run(*w, 2.5);  // T = 3.5 s: ODE disables a body 2 s after it came to rest (sleeping_time)
  CHECK(state(*w, dropped).asleep);
  CHECK_FALSE(dBodyIsEnabled(w->body(dropped)));
  CHECK(state(*w, dropped).position.z() == Approx(h).margin(1e-3));
  w->clear_contact_events();
  w->step(kDt);
  for (const ContactEvent& e : w->contact_events()) CHECK(e.a != dropped);  // asleep on the ground: no contacts
  const BodyState s = state(*w, sliding);
  CHECK_FALSE(s.asleep);
  CHECK(s.linear_velocity.x() == Approx(0.5).epsilon(1e-6));
  // Another crumb falling on it wakes it (ODE's island walk), and both come to rest again.
  const BodyId hit = w->create_body(ready_box_desc(Vector3d::Constant(h), 0.02, {0.004, 0, 3 * h + 0.05}));
  bool woke = false;
  for (int i = 0; i < 240; ++i) {
    w->step(kDt);
    w->clear_contact_events();
    woke |= !state(*w, dropped).asleep;
  }
  CHECK(woke);
  CHECK(state(*w, hit).position.z() == Approx(3 * h).margin(1e-3));
}

TEST_CASE("ode a heap of centimetre debris falls asleep within a couple of seconds", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<BodyId> ids;
  for (int i = 0; i < 30; ++i) {  // 1-5 cm pieces dropped from up to 25 cm onto each other
    const double size = 0.01 * std::pow(5.0, u(rng));
    ids.push_back(w->create_body(debris_desc(rng, size, {0.15 * u(rng), 0.15 * u(rng), 0.05 + 0.2 * u(rng)})));
  }
  auto count_asleep = [&] {
    int n = 0;
    for (BodyId id : ids) n += state(*w, id).asleep;
    return n;
  };
  run(*w, 1.0);
  CHECK(count_asleep() == 0);  // still settling
  run(*w, 3.0);
  CHECK(count_asleep() == int(ids.size()));
  for (BodyId id : ids) CHECK(state(*w, id).position.z() > 0);
}

TEST_CASE("ode small debris passes through small debris and rests on everything else", "[ode]") {
  auto w = OdeWorld::make_default();
  w->add_ground_plane();
  const double h = 0.02;
  auto crumb = [&](const Vector3d& at, bool small) {
    RigidBodyDesc d = ready_box_desc(Vector3d::Constant(h), 0.05, at);
    d.small_debris = small;
    return w->create_body(d);
  };
  const BodyId lower = crumb({0, 0, h}, true), upper = crumb({0.005, 0, 3 * h + 0.05}, true);
  const BodyId base = crumb({1, 0, h}, false), on_base = crumb({1.005, 0, 3 * h + 0.05}, true);
  REQUIRE(w->add_static_box({0.1, 0.1, 0.1}, {2, 0, 0.1}).valid());
  const BodyId on_static = crumb({2, 0.03, 0.2 + h + 0.05}, true);
  run(*w, 2.0);
  CHECK(state(*w, upper).position.z() == Approx(h).margin(1e-3));  // went through `lower` to the ground
  CHECK(state(*w, lower).position.z() == Approx(h).margin(1e-3));
  CHECK(state(*w, on_base).position.z() == Approx(3 * h).margin(1e-3));  // rests on the normal box
  CHECK(state(*w, base).position.z() == Approx(h).margin(1e-3));
  CHECK(state(*w, on_static).position.z() == Approx(0.2 + h).margin(1e-3));
}

TEST_CASE("ode a sleeping box hit from above is supported by the ground as an awake one is", "[ode]") {
  // The same drop on a box resting on the ground, asleep or kept awake: the sleeping one's ground
  // contacts must be there in the step that wakes it, so both take the same impulses.
  auto drop_on = [](bool sleeping) {
    auto w = sleeping ? OdeWorld::make_default() : never_sleeping_world();
    w->add_ground_plane();
    const BodyId base = w->create_body(ready_box_desc(Vector3d::Constant(0.05), 0.2, {0, 0, 0.05}));
    run(*w, 3.0);
    REQUIRE(state(*w, base).asleep == sleeping);
    RigidBodyDesc d = ready_box_desc(Vector3d::Constant(0.05), 2, {0.01, 0, 0.16});
    d.linear_velocity = {0, 0, -3};
    const BodyId top = w->create_body(d);
    double from_ground = 0, lowest = INFINITY;
    bool hit = false;  // from the step the falling box first touches the base
    for (int i = 0; i < 24; ++i) {
      w->step(kDt);
      for (const ContactEvent& e : w->contact_events()) hit |= e.a == top || e.b == top;
      for (const ContactEvent& e : w->contact_events())
        if (hit && e.a == base && e.inverse_mass_b == 0) from_ground += e.impulse.z();
      w->clear_contact_events();
      lowest = std::min(lowest, state(*w, base).position.z());
    }
    return std::pair{from_ground, lowest};
  };
  const auto [awake_impulse, awake_lowest] = drop_on(false);
  const auto [asleep_impulse, asleep_lowest] = drop_on(true);
  CHECK(awake_impulse > 2 * 3);                                  // the ground stopped the falling box through the base
  CHECK(asleep_impulse == Approx(awake_impulse).epsilon(1e-4));  // (7.73 against 8.15 without the ground contacts)
  CHECK(asleep_lowest == Approx(awake_lowest).margin(1e-6));
  CHECK(asleep_lowest > 0.05 - 2e-3);  // (37.9 mm without them)
}

TEST_CASE("ode last_error names the call, the body and the problem", "[ode]") {
  auto w = OdeWorld::make_default();
  fracture::World& world = *w;
  CHECK(world.last_error().empty());
  RigidBodyDesc bad = box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 1});
  bad.name = "vase, piece 3";
  bad.mass = -1;
  CHECK_FALSE(world.create_body(bad).valid());
  CHECK(world.last_error() == "create_body('vase, piece 3'): mass -1 kg is not positive and finite");
  CHECK(&world.last_error() == &w->last_error());  // the same message through fracture::World
  // Unnamed, in a batch: the call names its index.
  std::vector<RigidBodyDesc> descs(2, box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 1}));
  descs[1].principal_inertia.y() = 0;
  std::vector<BodyId> out(2);
  w->create_bodies(descs.data(), 2, BodyId{}, out.data());
  CHECK(out[0].valid());
  CHECK_FALSE(out[1].valid());
  CHECK_THAT(w->last_error(), Catch::StartsWith("create_bodies[1](unnamed body): principal inertia") && Catch::Contains("not positive and finite"));
  // ODE's own limits on parts, in the same words.
  RigidBodyDesc few = box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 1});
  few.name = "shard";
  few.parts[0].resize(3);
  CHECK_FALSE(w->create_body(few).valid());
  CHECK(w->last_error() == "create_body('shard'): part 0: 3 points, a hull needs at least 4");
  RigidBodyDesc flat = box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 1});
  flat.parts[0] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  CHECK_FALSE(w->create_body(flat).valid());
  CHECK_THAT(w->last_error(), Catch::StartsWith("create_body(unnamed body): part 0:") && Catch::Contains("coplanar"));
  // A success leaves the last message; the helpers report theirs the same way.
  REQUIRE(w->create_body(box_desc({0.1, 0.1, 0.1}, 1, {1, 0, 1})).valid());
  CHECK_THAT(w->last_error(), Catch::Contains("coplanar"));
  CHECK_FALSE(w->add_ground_plane({0, 0, 0}, 0).valid());
  CHECK_THAT(w->last_error(), Catch::StartsWith("add_ground_plane") && Catch::Contains("normal"));
  CHECK_FALSE(w->adopt(nullptr).valid());
  CHECK(w->last_error() == "adopt: the body is null");
}

TEST_CASE("ode static helpers are tracked: ids, static state, events, removal", "[ode]") {
  auto w = never_sleeping_world();
  const BodyId ground = w->add_ground_plane();
  const BodyId wall = w->add_static_box({0.1, 0.2, 0.3}, {2, 0, 0.3});
  REQUIRE(ground.valid());
  REQUIRE(wall.valid());
  CHECK(w->body_count() == 2);
  CHECK(w->body(ground) == nullptr);  // a geom without a body
  CHECK(w->geom(ground) != nullptr);
  CHECK(dGeomGetClass(w->geom(wall)) == dBoxClass);
  for (BodyId id : {ground, wall}) {
    const BodyState s = state(*w, id);
    CHECK(std::isinf(s.mass));
    CHECK(s.asleep);
    CHECK(fracture::kinetic_energy(s) == 0);
  }
  CHECK(state(*w, wall).position == Vector3d(2, 0, 0.3));
  const BodyId box = w->create_body(box_desc({0.1, 0.1, 0.1}, 1, {0, 0, 0.1}));
  CHECK(w->geom(box) == nullptr);
  for (int i = 0; i < 10; ++i) w->step(kDt);
  REQUIRE(w->contact_events().size > 0);
  for (const ContactEvent& e : w->contact_events()) {
    CHECK(e.a == box);
    CHECK(e.b == ground);
  }
  w->destroy_body(ground);  // removes the plane: the box falls
  CHECK_FALSE(w->body_state(ground));
  CHECK(dSpaceGetNumGeoms(w->space()) == 2);  // the wall and the box
  w->clear_contact_events();
  for (int i = 0; i < 24; ++i) w->step(kDt);
  CHECK(w->contact_events().size == 0);
  CHECK(state(*w, box).position.z() < 0.05);
}
