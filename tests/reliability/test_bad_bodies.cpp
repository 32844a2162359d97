// Bodies at absurd scales (a 0.1 mm and a 10 km cube), bodies thinner than the mesher can
// resolve, and the whole pipeline on them (mesh -> prepare -> impact -> solve -> fracture):
// either handled, with finite results and closed pieces, or refused with a reason.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "fracture/break_body.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/fracture_checks.hpp"

using fracture::ErrorCode;
using Vec3 = Eigen::Vector3d;

namespace {

fracture::TriMesh<double> box_surface(const Vec3& lo, const Vec3& hi) {
  fracture::TriMesh<double> box;
  box.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) box.vertices.row(i) << ((i & 1) ? hi.x() : lo.x()), ((i & 2) ? hi.y() : lo.y()), ((i & 4) ? hi.z() : lo.z());
  box.faces.resize(12, 3);
  box.faces << 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5;
  return box;
}

}  // namespace

TEST_CASE("A 0.1 mm and a 10 km glass cube are meshed, solved and broken exactly like their metre-sized twins", "[reliability][scale]") {
  // The mesher works scale-free: a body far from metre size is meshed scaled by a power of two
  // (exact in floating point). So the cube of side L gives exactly the mesh of its twin of side
  // L2 = 2^k L (k chosen to bring it near 1 m, where nothing is rescaled), scaled back. The same
  // drop (4 m/s onto a corner, energy criterion, Gc scaled with L so that crack energy and strain
  // energy scale alike, and the material length with L, as the tets) then gives the same energy
  // density and the same pieces at both sizes,
  // and the pieces are closed and conserve volume and momentum.
  struct Outcome {
    fracture::TetMesh<double> mesh;
    double energy_per_volume = 0;
    size_t pieces = 0;
  };
  auto drop = [](double L) {
    INFO("cube of side " << L << " m");
    Outcome o;
    fracture::TetrahedralizeSettings settings;
    settings.target_tets = 1500;
    settings.measure = false;
    fracture::TetrahedralizeReport report;
    auto mesh = fracture::tetrahedralize(box_surface(Vec3::Zero(), Vec3::Constant(L)), settings, &report, "cube");
    REQUIRE(mesh.ok());
    CHECK(report.cell_size > 0.05 * L);
    CHECK(report.cell_size < 0.5 * L);
    REQUIRE(mesh->nodes.allFinite());
    o.mesh = mesh.value();
    fracture::Material glass = fracture::materials::glass();
    glass.length *= L;  // a physical length would not scale: the 0.1 mm cube is glass's own 0.09 mm
    auto body = fracture::prepare_body(mesh.value(), glass);
    REQUIRE(body.ok());
    const double speed = 4;
    fracture::BreakInput input;
    fracture::Contact contact;
    int corner = 0;
    mesh->nodes.rowwise().sum().minCoeff(&corner);
    contact.point = mesh->nodes.row(corner).transpose();
    contact.impulse = Vec3(0, 0, 1) * body->mass.mass * speed;
    input.impact.contacts.push_back(contact);
    input.impact.body_velocity = Vec3(0, 0, -speed);
    input.motion.center = body->mass.center;
    input.motion.linear_velocity = Vec3(0.3, -0.2, 1.0);       // rebounding (m/s)
    input.motion.angular_velocity = Vec3(0.3, 0.1, -0.2) / L;  // the same rim speeds at every size
    fracture::BreakSettings bs;
    bs.load.share = fracture::ContactShare::Engine;  // the corner contact as given (a flat ground would hold the bottom face)
    bs.cap_energy = false;                           // the solve's energy as it is
    bs.fracture.tensile_strength = 0;
    bs.fracture.toughness = 8.2 * L;
    bs.collision_shapes = false;
    fracture::BreakScratch scratch;
    auto broken = fracture::break_body(body.value(), input, bs, scratch);
    REQUIRE(broken.ok());
    REQUIRE(std::isfinite(broken->strain_energy));
    REQUIRE(broken->strain_energy > 0);
    o.energy_per_volume = broken->strain_energy / body->mass.volume;
    o.pieces = broken->result.pieces.size();
    REQUIRE(broken->result.fractured);
    fracture_test::check_fracture_invariants(body->mesh, body->material.density, input.motion, broken->result,
                                             bs.fracture.min_piece_volume_fraction * body->mass.volume);
    return o;
  };
  for (double L : {1e-4, 1e4}) {
    const int k = -std::ilogb(L * std::sqrt(3.0));  // the twin's diagonal lies in [1, 2) m
    const double L2 = std::ldexp(L, k);
    INFO("cube of side " << L << " m, twin of side " << L2 << " m");
    const Outcome small_or_large = drop(L), twin = drop(L2);
    REQUIRE(small_or_large.mesh.num_tets() == twin.mesh.num_tets());
    CHECK(small_or_large.mesh.tets == twin.mesh.tets);
    CHECK((small_or_large.mesh.nodes * std::ldexp(1.0, k) - twin.mesh.nodes).cwiseAbs().maxCoeff() == 0);
    CHECK(small_or_large.energy_per_volume == Approx(twin.energy_per_volume).epsilon(1e-6));
    CHECK(small_or_large.pieces == twin.pieces);
  }
}

TEST_CASE("A body thinner than the mesher's cell, at any scale, is refused naming its thickness", "[reliability][scale]") {
  for (double L : {1e-4, 1.0, 1e4}) {
    INFO("plate of side " << L << " m, 1e-4 as thick");
    fracture::TetrahedralizeSettings settings;
    settings.target_tets = 200;  // cells of about 0.3 L: the plate is a thousand times thinner
    auto plate = fracture::tetrahedralize(box_surface(Vec3::Zero(), Vec3(L, L, 1e-4 * L)), settings, nullptr, "plate");
    REQUIRE_FALSE(plate.ok());
    CHECK(plate.error().code == ErrorCode::TooSmall);
    CHECK_THAT(plate.error().message, Catch::Contains("plate") && Catch::Contains("smallest extent"));
  }
}
