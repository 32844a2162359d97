// Bad physical input at every entry point that takes it: absurd materials (prepare_body,
// fracture_body, FractureSystem::add_body), NaN/Inf impacts (make_impact_load and the contact
// events FractureSystem reads from an engine), zero-mass partners. Each is refused with a message
// naming the problem, nothing throws and no NaN comes out.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "fem/box_mesh.hpp"
#include "fracture/fracture.hpp"
#include "fracture/world/fracture_system.hpp"

using fracture::ErrorCode;
using fracture::Material;
using Vec3 = Eigen::Vector3d;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct BadMaterial {
  const char* what;
  void (*apply)(Material&);
  const char* says;
};
const std::vector<BadMaterial> kBadMaterials = {
    {"E = 0", [](Material& m) { m.youngs_modulus = 0; }, "Young's modulus"},
    {"E < 0", [](Material& m) { m.youngs_modulus = -70e9; }, "Young's modulus"},
    {"nu = 0.5", [](Material& m) { m.poisson_ratio = 0.5; }, "Poisson"},
    {"nu > 0.5", [](Material& m) { m.poisson_ratio = 0.7; }, "Poisson"},
    {"Gc = 0", [](Material& m) { m.toughness = 0; }, "toughness"},
    {"Gc < 0", [](Material& m) { m.toughness = -8; }, "toughness"},
    {"rho = 0", [](Material& m) { m.density = 0; }, "density"},
    {"rho < 0", [](Material& m) { m.density = -2500; }, "density"},
    {"E NaN", [](Material& m) { m.youngs_modulus = kNaN; }, "Young's modulus"},
};

// A World that only holds bodies and hands out the contact events a test gives it: the events
// an engine would report, including the broken ones (NaN, Inf, a zero-mass partner).
class ScriptedWorld final : public fracture::World {
 public:
  std::vector<fracture::ContactEvent> events;
  std::map<std::uint32_t, fracture::BodyState> bodies;

  fracture::BodyId create_body(const fracture::RigidBodyDesc& d) override {
    if ((d.parts.empty() && d.hulls.empty()) || !(d.mass > 0)) return {};
    fracture::BodyState s;
    s.position = d.position;
    s.orientation = d.orientation;
    s.linear_velocity = d.linear_velocity;
    s.angular_velocity = d.angular_velocity;
    s.mass = d.mass;
    s.principal_inertia = d.principal_inertia;
    bodies[next_] = s;
    return {next_++, 1};
  }
  void destroy_body(fracture::BodyId id) override { bodies.erase(id.index); }
  std::optional<fracture::BodyState> body_state(fracture::BodyId id) const override {
    auto it = bodies.find(id.index);
    if (!id.valid() || it == bodies.end()) return std::nullopt;
    return it->second;
  }
  fracture::ContactEvents contact_events() const override { return {events.data(), events.size()}; }
  void clear_contact_events() override { events.clear(); }
  Vec3 gravity() const override { return {0, 0, -9.81}; }
  double step_size() const override { return 1.0 / 60; }

 private:
  std::uint32_t next_ = 1;
};

fracture::BreakableDesc glass_block() {
  fracture::BreakableDesc d;
  d.mesh = fracture::test::box_mesh(4, 4, 4, 0.2, 0.2, 0.2);
  d.material = fracture::materials::glass();
  d.name = "block";
  return d;
}

// A hard hit on the block's bottom face, from the ground (invalid id, static).
fracture::ContactEvent hit(fracture::BodyId body, const Vec3& centre) {
  fracture::ContactEvent e;
  e.a = body;
  e.point = centre + Vec3(0.01, 0.02, -0.1);
  e.normal = Vec3::UnitZ();
  e.impulse = Vec3(0, 0, 40);  // N s on a 20 kg block: 2 m/s
  return e;
}

bool all_finite(const fracture::StepReport& r) {
  for (const auto& e : r.events) {
    if (!std::isfinite(e.strain_energy)) return false;
    if (!e.result) continue;
    for (size_t i = 0; i < e.result->pieces.size(); ++i)
      if (!e.result->linear_velocity[i].allFinite() || !e.result->angular_velocity[i].allFinite()) return false;
  }
  return true;
}

// Results in the update() that ends the impact (these cases read that step's report).
fracture::FractureSystemSettings immediate() {
  fracture::FractureSystemSettings s;
  s.insert_delay_steps = 0;
  return s;
}

}  // namespace

TEST_CASE("An absurd material is refused by prepare_body, fracture_body and FractureSystem::add_body, naming the field", "[reliability][material]") {
  const fracture::TetMesh<double> mesh = fracture::test::box_mesh(2, 2, 2, 0.1, 0.1, 0.1);
  for (const BadMaterial& b : kBadMaterials) {
    INFO(b.what);
    Material m = fracture::materials::glass();
    b.apply(m);
    auto body = fracture::prepare_body(mesh, m);
    REQUIRE_FALSE(body.ok());
    CHECK(contains(body.error().message, b.says));

    ScriptedWorld world;
    fracture::FractureSystem system(world);
    fracture::BreakableDesc desc = glass_block();
    desc.material = m;
    desc.name = "vase_03.obj";
    auto added = system.add_body(desc);
    REQUIRE_FALSE(added.ok());
    CHECK(contains(added.error().message, b.says));
    CHECK(added.error().message.rfind("add_body('vase_03.obj'): ", 0) == 0);  // which body, first
    CHECK(world.bodies.empty());                                              // nothing half-made left in the World
  }
  // fracture_body reads Gc and rho (E and nu only reach it through the solved energy).
  auto body = fracture::prepare_body(mesh, fracture::materials::glass());
  REQUIRE(body.ok());
  fracture::StrainEnergy<double> energy;
  energy.energy = Eigen::VectorXd::Constant(mesh.num_tets(), 1.0);
  energy.energy_density = energy.energy / (0.001 / mesh.num_tets());
  energy.total = energy.energy.sum();
  for (const BadMaterial& b : kBadMaterials) {
    const std::string says = b.says;
    if (says != "toughness" && says != "density") continue;
    INFO(b.what);
    Material m = fracture::materials::glass();
    b.apply(m);
    auto r = fracture::fracture_body(mesh, energy, m, fracture::RigidMotion<double>{});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::InvalidArgument);
    CHECK(contains(r.error().message, says == "toughness" ? "Gc" : "density"));
  }
  // A toughness override that is absurd too.
  fracture::FractureSettings s;
  s.toughness = -1;
  auto r = fracture::fracture_body(mesh, energy, fracture::materials::glass(), fracture::RigidMotion<double>{}, s);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.error().message, "settings.toughness Gc = -1"));
  ScriptedWorld world;
  fracture::FractureSystem system(world);
  fracture::BreakableDesc desc = glass_block();
  desc.fracture.toughness = -1;
  auto added = system.add_body(desc);
  REQUIRE_FALSE(added.ok());
  CHECK(contains(added.error().message, "fracture.toughness Gc = -1"));
  desc.fracture.toughness = kNaN;
  CHECK_FALSE(system.add_body(desc).ok());
  CHECK(world.bodies.empty());
}

TEST_CASE("A body at risk of volumetric locking (nu close to 0.5) is registered and the next step warns once", "[reliability][material]") {
  ScriptedWorld world;
  fracture::FractureSystem system(world);
  fracture::BreakableDesc rubbery = glass_block();
  rubbery.material.poisson_ratio = 0.49;
  REQUIRE(system.add_body(glass_block()).ok());
  REQUIRE(system.add_body(rubbery).ok());  // accepted: it breaks, less accurately
  const fracture::StepReport& first = system.update();
  REQUIRE(first.warnings.size() == 1);  // the glass block has none
  CHECK(first.warnings[0].code == fracture::WarningCode::VolumetricLocking);
  CHECK(first.warnings[0].body.valid());
  CHECK(contains(first.warnings[0].message, "volumetric locking"));
  CHECK(first.errors.empty());
  CHECK(system.update().warnings.empty());  // once, not every step
}

TEST_CASE("An impact with a NaN or Inf impulse, point, normal or velocity is refused naming the field", "[reliability][impact]") {
  const fracture::TetMesh<double> mesh = fracture::test::box_mesh(3, 3, 3, 0.3, 0.3, 0.3);
  auto body = fracture::prepare_body(mesh, fracture::materials::glass());
  REQUIRE(body.ok());
  auto good = [] {
    fracture::ImpactInput in;
    in.contacts.push_back({Vec3(0.15, 0.15, 0.3), Vec3::Zero(), Vec3(0, 0, -5)});
    in.body_velocity = Vec3(0, 0, 3);
    return in;
  };
  REQUIRE(fracture::make_impact_load(body.value(), good()).ok());
  struct Case {
    const char* what;
    void (*apply)(fracture::ImpactInput&);
    ErrorCode code;
    const char* says;
  };
  const std::vector<Case> cases = {
      {"NaN impulse", [](fracture::ImpactInput& in) { in.contacts[0].impulse.x() = kNaN; }, ErrorCode::NonFiniteValue, "impulse of contact 0"},
      {"Inf impulse", [](fracture::ImpactInput& in) { in.contacts[0].impulse.z() = -kInf; }, ErrorCode::NonFiniteValue, "impulse of contact 0"},
      {"NaN impulse on a second contact",
       [](fracture::ImpactInput& in) {
         in.contacts.push_back({Vec3(0.1, 0.1, 0.3), Vec3::Zero(), Vec3(kNaN, kNaN, kNaN)});
       },
       ErrorCode::NonFiniteValue, "impulse of contact 1"},
      {"NaN point", [](fracture::ImpactInput& in) { in.contacts[0].point.y() = kNaN; }, ErrorCode::NonFiniteValue, "point of contact 0"},
      {"Inf normal", [](fracture::ImpactInput& in) { in.contacts[0].normal.y() = kInf; }, ErrorCode::NonFiniteValue, "normal of contact 0"},
      {"NaN velocity", [](fracture::ImpactInput& in) { in.body_velocity.z() = kNaN; }, ErrorCode::NonFiniteValue, "velocity"},
      {"NaN angular velocity", [](fracture::ImpactInput& in) { in.body_angular_velocity.x() = kNaN; }, ErrorCode::NonFiniteValue, "velocity"},
      {"zero-mass partner", [](fracture::ImpactInput& in) { in.other_mass = 0; }, ErrorCode::InvalidArgument, "other_mass"},
      {"NaN-mass partner", [](fracture::ImpactInput& in) { in.other_mass = kNaN; }, ErrorCode::InvalidArgument, "other_mass"},
      {"zero impulse", [](fracture::ImpactInput& in) { in.contacts[0].impulse.setZero(); }, ErrorCode::InvalidArgument, "impulse"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    fracture::ImpactInput in = good();
    c.apply(in);
    auto load = fracture::make_impact_load(body.value(), in);
    REQUIRE_FALSE(load.ok());
    CHECK(load.error().code == c.code);
    CHECK(contains(load.error().message, c.says));
  }
}

TEST_CASE("FractureSystem reports NaN/Inf contact events and zero-mass partners from the engine and stays usable", "[reliability][world]") {
  ScriptedWorld world;
  fracture::FractureSystem system(world, immediate());
  auto id = system.add_body(glass_block());
  REQUIRE(id.ok());
  const Vec3 centre = world.body_state(id.value())->position;

  struct Case {
    const char* what;
    void (*apply)(fracture::ContactEvent&);
    const char* says;
  };
  const std::vector<Case> cases = {
      {"NaN impulse", [](fracture::ContactEvent& e) { e.impulse.z() = kNaN; }, "impulse"},
      {"Inf impulse", [](fracture::ContactEvent& e) { e.impulse.x() = kInf; }, "impulse"},
      {"NaN point", [](fracture::ContactEvent& e) { e.point.x() = kNaN; }, "point"},
      {"NaN normal", [](fracture::ContactEvent& e) { e.normal.setConstant(kNaN); }, "normal"},
      {"zero-mass partner (infinite inverse mass)", [](fracture::ContactEvent& e) { e.inverse_mass_b = kInf; }, "inverse mass"},
      {"NaN inverse mass", [](fracture::ContactEvent& e) { e.inverse_mass_b = kNaN; }, "inverse mass"},
      {"negative inverse mass", [](fracture::ContactEvent& e) { e.inverse_mass_b = -1; }, "inverse mass"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    fracture::ContactEvent e = hit(id.value(), centre);
    c.apply(e);
    world.events = {e, e};
    const fracture::StepReport& r = system.update();
    REQUIRE(r.errors.size() == 1);
    CHECK(r.errors[0].code == fracture::ErrorCode::NonFiniteValue);
    CHECK(contains(r.errors[0].message, "2 with a NaN/Inf value"));  // how many, and which value
    CHECK(contains(r.errors[0].message, std::string("the ") + c.says));
    CHECK(r.impacts == 0);
    CHECK(r.events.empty());
    // The next (empty) step ends nothing: the broken events never started an impact.
    const fracture::StepReport& next = system.update();
    CHECK(next.errors.empty());
    CHECK(next.impacts == 0);
    CHECK(system.is_breakable(id.value()));
  }
  // A bad event mixed with a good one: the good one still makes the impact, and nothing is NaN.
  fracture::ContactEvent bad = hit(id.value(), centre);
  bad.impulse.setConstant(kNaN);
  world.events = {hit(id.value(), centre), bad};
  CHECK(system.update().errors.size() == 1);
  const fracture::StepReport& r = system.update();  // the impact ends with this step without a hit
  CHECK(r.errors.empty());
  CHECK(r.impacts == 1);
  CHECK(r.events.size() + r.unbroken.size() == 1);
  CHECK(all_finite(r));
}

TEST_CASE("An impact against a kinematic (infinitely heavy, moving) partner is evaluated without NaN", "[reliability][world]") {
  ScriptedWorld world;
  fracture::FractureSystem system(world, immediate());
  auto id = system.add_body(glass_block());
  REQUIRE(id.ok());
  // The partner: tracked by the World, infinite mass (kinematic), moving at 5 m/s.
  fracture::BodyState paddle;
  paddle.mass = kInf;
  paddle.linear_velocity = Vec3(0, 0, 5);
  world.bodies[100] = paddle;
  const Vec3 centre = world.body_state(id.value())->position;
  fracture::ContactEvent e = hit(id.value(), centre);
  e.b = {100, 1};
  e.inverse_mass_b = 0;
  world.events = {e};
  CHECK(system.update().errors.empty());
  const fracture::StepReport& r = system.update();
  CHECK(r.errors.empty());
  REQUIRE(r.impacts == 1);
  CHECK(r.events.size() + r.unbroken.size() == 1);
  CHECK(all_finite(r));
  for (const auto& u : r.unbroken) CHECK(std::isfinite(u.strain_energy));
}
