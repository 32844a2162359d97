// The fracture core fed by the real FEM stage on the bundled bodies: mesh -> prepare -> impact
// load -> quasi-static solve -> strain energy -> fracture, at several impacts and seeds.
#include <catch2/catch.hpp>

#include "fracture/break_body.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture_checks.hpp"

using Vec3 = Eigen::Vector3d;

namespace {

struct Scenario {
  fracture::PreparedBody<double> body;
  fracture::Material material;
};

const fracture::PreparedBody<double>& prepared(const std::string& name) {
  static std::map<std::string, fracture::PreparedBody<double>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  auto surface = fracture::read_obj(std::string(FRACTURE_ASSETS_DIR) + "/" + name);
  REQUIRE(surface.ok());
  fracture::TetrahedralizeSettings settings;
  settings.target_tets = 4000;
  settings.measure = false;
  auto mesh = fracture::tetrahedralize(surface.value(), settings);
  REQUIRE(mesh.ok());
  auto body = fracture::prepare_body(mesh.value(), fracture::materials::glass());
  REQUIRE(body.ok());
  return cache.emplace(name, std::move(body.value())).first->second;
}

// An impact at the extreme node of the body along -direction, the body moving along
// `direction` at `speed` (m/s) onto a static ground: impulse m v against the motion, broken with
// `settings` (the solve's energy, uncapped), the pieces starting from `motion`.
fracture::FractureResult<double> impact(const fracture::PreparedBody<double>& body, const Vec3& direction, double speed,
                                        const fracture::FractureSettings& settings, fracture::RigidMotion<double> motion = {}) {
  int extreme = 0;
  (body.mesh.nodes * direction).maxCoeff(&extreme);
  fracture::BreakInput input;
  fracture::Contact contact;
  contact.point = body.mesh.nodes.row(extreme).transpose();
  contact.impulse = -direction.normalized() * body.mass.mass * speed;
  input.impact.contacts.push_back(contact);
  input.impact.body_velocity = direction.normalized() * speed;
  input.motion = motion;
  fracture::BreakSettings bs;
  bs.load.share = fracture::ContactShare::Engine;  // the impulse m v at the one point, as given
  bs.cap_energy = false;
  bs.fracture = settings;
  bs.collision_shapes = false;
  fracture::BreakScratch scratch;
  auto broken = fracture::break_body(body, input, bs, scratch);
  REQUIRE(broken.ok());
  return std::move(broken->result);
}

}  // namespace

TEST_CASE("Fractures of spot and fandisk conserve volume, momentum and energy, with closed pieces", "[fracture][pipeline]") {
  const std::string name = GENERATE(as<std::string>{}, "spot.obj", "fandisk.obj");
  const auto& body = prepared(name);
  const fracture::Material glass = fracture::materials::glass();
  const Vec3 direction = GENERATE(Vec3(0, 0, -1), Vec3(0.6, -0.3, -0.74));
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    fracture::FractureSettings settings;
    settings.seed = seed;
    settings.toughness = 1.0;       // weak enough that these impacts give tens of pieces
    settings.tensile_strength = 0;  // the energy alone decides
    fracture::RigidMotion<double> motion;
    motion.center = body.mass.center;
    motion.linear_velocity = -direction.normalized() * 2.0;  // rebounding
    motion.angular_velocity = Vec3(0.3, -0.1, 0.2);
    const fracture::FractureResult<double> result = impact(body, direction, 8.0, settings, motion);
    INFO(name << " seed " << seed << ": " << result.pieces.size() << " pieces, E_S " << result.strain_energy << " J, E_F " << result.fracture_energy
              << " J");
    const double min_volume = settings.min_piece_volume_fraction * body.mass.volume;
    fracture_test::check_fracture_invariants(body.mesh, glass.density, motion, result, min_volume);
  }
}

TEST_CASE("A gentle touch does not break spot - a harder one gives more pieces", "[fracture][pipeline]") {
  const auto& body = prepared("spot.obj");
  auto count = [&](double speed) {
    double sum = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      fracture::FractureSettings settings;
      settings.seed = seed;
      settings.tensile_strength = 0;  // the energy criterion alone
      const fracture::FractureResult<double> r = impact(body, Vec3(0, 0, -1), speed, settings);
      UNSCOPED_INFO(speed << " m/s seed " << seed << ": E_S " << r.strain_energy << " J, " << r.points << " points, " << r.pieces.size()
                          << " pieces");
      sum += r.fractured ? static_cast<double>(r.pieces.size()) : 1.0;
    }
    return sum / 4;
  };
  CHECK(count(0.01) == 1.0);
  const double slow = count(0.3), fast = count(1.0);
  INFO("mean pieces at 0.3 m/s: " << slow << ", at 1 m/s: " << fast);
  CHECK(fast > slow);
}

TEST_CASE("The stress criterion: no crack while the largest principal stress is below the strength", "[fracture][pipeline]") {
  const auto& body = prepared("spot.obj");
  const fracture::Material glass = fracture::materials::glass();
  fracture::FractureSettings settings;  // the material's strength: 45 MPa
  const fracture::FractureResult<double> held = impact(body, Vec3(0, 0, -1), 1.0, settings);
  INFO("max principal stress " << held.max_principal_stress << " Pa, E_S " << held.strain_energy << " J");
  CHECK_FALSE(held.fractured);
  CHECK(held.max_principal_stress > 0);
  CHECK(held.max_principal_stress < glass.tensile_strength);
  CHECK(held.hold == fracture::HoldReason::BelowStrength);
  CHECK_THAT(held.reason, Catch::Contains("principal stress"));
  // The same impact (the same field) breaks a material that holds less than that stress.
  settings.tensile_strength = 0.5 * held.max_principal_stress;
  CHECK(impact(body, Vec3(0, 0, -1), 1.0, settings).fractured);
}
