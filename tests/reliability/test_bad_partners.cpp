// Zero-mass (static) and kinematic partners in the real engines: a glass block struck by a
// kinematic paddle at 20 m/s, and thrown at 20 m/s against a static (mass 0) box the adapter
// adopted. The engines report these partners with inverse mass 0; FractureSystem must treat them
// as infinitely heavy: no error, no NaN in any body or piece, the block pushed or broken.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "fem/box_mesh.hpp"
#include "fracture/world/fracture_system.hpp"
#if FRACTURE_TEST_BULLET
#include <btBulletDynamicsCommon.h>

#include "fracture/bullet/bullet_world.hpp"
#endif
#if FRACTURE_TEST_ODE
#include <ode/ode.h>

#include "fracture/ode/ode_world.hpp"
#endif

using Vec3 = Eigen::Vector3d;

namespace {

// One engine with the partner in it. `step` advances the engine by dt; `partner` is the
// adapter's id for the partner when it tracks it (adopted), else invalid.
struct Scene {
  std::string engine;
  fracture::World* world = nullptr;
  std::function<void(double)> step;
  fracture::BodyId partner;
  std::shared_ptr<void> keep;  // engine objects
};

fracture::BreakableDesc glass_block(const Vec3& velocity) {
  fracture::BreakableDesc d;
  d.mesh = fracture::test::box_mesh(4, 4, 4, 0.2, 0.2, 0.2);  // [0, 0.2]^3, 20 kg
  d.material = fracture::materials::glass();
  d.linear_velocity = velocity;
  d.fracture.tensile_strength = 0;  // the energy alone decides: these hits break it
  d.name = "block";
  return d;
}

struct Outcome {
  std::vector<std::string> errors;
  int events = 0;
  bool finite = true;
  double block_vx = 0;  // the block's (or its pieces' mass-weighted) x velocity at the end (m/s)
};

Outcome run(Scene& scene, fracture::BodyId block, fracture::FractureSystem& system) {
  Outcome o;
  std::set<fracture::BodyId> bodies = {block};
  const double dt = 1.0 / 240;
  for (int i = 0; i < 120; ++i) {
    scene.step(dt);
    const fracture::StepReport& r = system.update();
    for (const auto& e : r.errors) o.errors.push_back(e.message);
    for (const auto& e : r.events) {
      ++o.events;
      bodies.erase(e.parent);
      for (const auto& p : e.pieces) bodies.insert(p.id);
      o.finite = o.finite && std::isfinite(e.strain_energy);
    }
  }
  double m = 0, px = 0;
  for (fracture::BodyId id : bodies) {
    auto s = scene.world->body_state(id);
    if (!s) continue;
    o.finite = o.finite && s->position.allFinite() && s->linear_velocity.allFinite() && s->angular_velocity.allFinite() &&
               s->orientation.coeffs().allFinite();
    m += s->mass;
    px += s->mass * s->linear_velocity.x();
  }
  o.block_vx = m > 0 ? px / m : 0;
  return o;
}

#if FRACTURE_TEST_BULLET
// A kinematic paddle (mass 0, CF_KINEMATIC_OBJECT) moved by its motion state at `speed` along +x.
Scene bullet_scene(bool kinematic) {
  struct Objects {
    std::unique_ptr<fracture::bullet::BulletWorld> world;
    btBoxShape shape{btVector3(0.1f, 0.3f, 0.3f)};
    btDefaultMotionState motion;
    std::unique_ptr<btRigidBody> body;
    fracture::BodyId adopted;
    ~Objects() {
      if (adopted.valid()) world->destroy_body(adopted);  // forgets it (not owned)
      if (body && world) world->dynamics_world().removeRigidBody(body.get());
    }
  };
  auto o = std::make_shared<Objects>();
  o->world = fracture::bullet::BulletWorld::make_default(Vec3::Zero());
  const double x0 = kinematic ? -0.3 : 0.6;
  o->motion.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(btScalar(x0), 0.1f, 0.1f)));
  o->body = std::make_unique<btRigidBody>(0, &o->motion, &o->shape);  // mass 0: static, or kinematic below
  if (kinematic) {
    o->body->setCollisionFlags(o->body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    o->body->setActivationState(DISABLE_DEACTIVATION);
  }
  o->world->dynamics_world().addRigidBody(o->body.get());
  Scene s;
  s.engine = kinematic ? "bullet, kinematic paddle" : "bullet, static box";
  s.world = o->world.get();
  if (!kinematic) s.partner = o->adopted = o->world->adopt(o->body.get());
  auto* objects = o.get();
  double x = x0;
  s.step = [objects, kinematic, x](double dt) mutable {
    if (kinematic) {
      x += 20 * dt;
      objects->motion.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(btScalar(x), 0.1f, 0.1f)));
    }
    objects->world->step(dt);
  };
  s.keep = o;
  return s;
}
#endif

#if FRACTURE_TEST_ODE
Scene ode_scene(bool kinematic) {
  struct Objects {
    std::unique_ptr<fracture::ode::OdeWorld> world;
    dBodyID body = nullptr;
    dGeomID geom = nullptr;
    fracture::BodyId adopted;
  };
  auto o = std::shared_ptr<Objects>(new Objects, [](Objects* p) {
    if (p->adopted.valid()) p->world->destroy_body(p->adopted);  // forgets it (not owned)
    if (p->geom) dGeomDestroy(p->geom);
    if (p->body) dBodyDestroy(p->body);
    delete p;
  });
  o->world = fracture::ode::OdeWorld::make_default(Vec3::Zero());
  o->geom = dCreateBox(o->world->space(), 0.2, 0.6, 0.6);
  Scene s;
  if (kinematic) {
    o->body = dBodyCreate(o->world->world());
    dBodySetKinematic(o->body);
    dGeomSetBody(o->geom, o->body);
    dBodySetPosition(o->body, -0.3, 0.1, 0.1);
    dBodySetLinearVel(o->body, 20, 0, 0);
    s.partner = o->adopted = o->world->adopt(o->body);  // tracked, and kinematic: inverse mass 0
  } else {
    dGeomSetPosition(o->geom, 0.6, 0.1, 0.1);  // no body: static
  }
  s.engine = kinematic ? "ode, kinematic paddle (adopted)" : "ode, static box";
  s.world = o->world.get();
  auto* objects = o.get();
  s.step = [objects](double dt) { objects->world->step(dt); };
  s.keep = o;
  return s;
}
#endif

std::vector<std::function<Scene(bool)>> engines() {
  std::vector<std::function<Scene(bool)>> e;
#if FRACTURE_TEST_BULLET
  e.push_back(bullet_scene);
#endif
#if FRACTURE_TEST_ODE
  e.push_back(ode_scene);
#endif
  return e;
}

}  // namespace

TEST_CASE("A kinematic paddle striking a glass block: no error, no NaN, the block pushed or broken", "[reliability][engines]") {
  for (const auto& make : engines()) {
    Scene scene = make(true);
    INFO(scene.engine);
    if (scene.partner.valid()) {
      auto p = scene.world->body_state(scene.partner);
      REQUIRE(p);
      CHECK(std::isinf(p->mass));  // kinematic: reported infinitely heavy
      CHECK(fracture::kinetic_energy(*p) == 0);
    }
    fracture::FractureSystem system(*scene.world);
    auto block = system.add_body(glass_block(Vec3::Zero()));
    REQUIRE(block.ok());
    const Outcome o = run(scene, block.value(), system);
    INFO(o.events << " fracture events");
    for (const auto& e : o.errors) FAIL_CHECK(e);
    CHECK(o.finite);
    CHECK(o.block_vx > 5);  // pushed along by the paddle (20 m/s) as a whole or in pieces
  }
}

TEST_CASE("A glass block thrown at a static (mass 0) box: no error, no NaN, it breaks or bounces", "[reliability][engines]") {
  for (const auto& make : engines()) {
    Scene scene = make(false);
    INFO(scene.engine);
    if (scene.partner.valid()) {
      auto p = scene.world->body_state(scene.partner);
      REQUIRE(p);
      CHECK(std::isinf(p->mass));
    }
    fracture::FractureSystem system(*scene.world);
    auto block = system.add_body(glass_block(Vec3(20, 0, 0)));
    REQUIRE(block.ok());
    const Outcome o = run(scene, block.value(), system);
    INFO(o.events << " fracture events");
    for (const auto& e : o.errors) FAIL_CHECK(e);
    CHECK(o.finite);
    CHECK(o.events >= 1);    // 20 m/s into a wall breaks 20 kg of glass (energy criterion)
    CHECK(o.block_vx < 20);  // and the wall stopped it: nothing went through
  }
}
