// break_body: the one pipeline function. It must give exactly what the stages give when chained
// by hand, its collision shapes must hold each piece, and its result must not depend on the
// executor that computed the shapes.
#include <catch2/catch.hpp>

#include "fracture/break_body.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "../fem/box_mesh.hpp"

using Vec3 = Eigen::Vector3d;

namespace {

const fracture::PreparedBody<double>& spot_body() {
  static const fracture::PreparedBody<double> body = [] {
    auto surface = fracture::read_obj(std::string(FRACTURE_ASSETS_DIR) + "/spot.obj");
    REQUIRE(surface.ok());
    fracture::TetrahedralizeSettings t;
    t.target_tets = 4000;
    t.measure = false;
    auto mesh = fracture::tetrahedralize(surface.value(), t);
    REQUIRE(mesh.ok());
    return fracture::prepare_body(mesh.value(), fracture::materials::glass()).value();
  }();
  return body;
}

// A fall at `speed` (m/s) onto a static ground, on the body's lowest node.
fracture::BreakInput fall(const fracture::PreparedBody<double>& body, double speed) {
  int lowest = 0;
  body.mesh.nodes.col(2).minCoeff(&lowest);
  fracture::BreakInput in;
  fracture::Contact c;
  c.point = body.mesh.nodes.row(lowest).transpose();
  c.impulse = Vec3(0, 0, body.mass.mass * speed);
  in.impact.contacts.push_back(c);
  in.impact.flat_counterpart = false;  // a small counterpart: the point as given
  in.impact.body_velocity = Vec3(0, 0, -speed);
  in.motion.center = body.mass.center;
  in.motion.linear_velocity = Vec3(0.5, 0, 0);  // after the impact: sliding on
  return in;
}

fracture::BreakSettings settings_for(std::uint64_t seed) {
  fracture::BreakSettings s;
  s.fracture.seed = seed;
  s.fracture.toughness = 1.0;
  s.fracture.tensile_strength = 0;  // the energy alone decides
  s.fracture.max_points = 40;
  s.shapes.hull.margin = 0.002;
  return s;
}

}  // namespace

TEST_CASE("break_body gives what the stages give when chained by hand", "[fracture][break_body]") {
  const auto& body = spot_body();
  const fracture::BreakInput in = fall(body, 6.0);
  const fracture::BreakSettings s = settings_for(3);
  fracture::BreakScratch scratch;
  auto broken = fracture::break_body(body, in, s, scratch);
  REQUIRE(broken.ok());
  REQUIRE(broken->broken);

  fracture::ImpactLoadSettings load_settings = s.load;
  load_settings.min_patch_radius = body.material.length;
  auto load = fracture::make_impact_load(body, in.impact, load_settings);
  REQUIRE(load.ok());
  auto solution = fracture::solve_impact(body, load->load, s.solve);
  REQUIRE(solution.ok());
  auto energy = fracture::strain_energy(body, solution.value());
  REQUIRE(energy.ok());
  const double removed = fracture::body_kinetic_energy_loss(body, in.impact);
  CHECK(broken->kinetic_energy_removed == removed);
  CHECK(broken->strain_energy_uncapped == energy->total);
  fracture::apply_energy_cap(fracture::cap_strain_energy(energy->total, removed), energy.value());
  CHECK(broken->strain_energy == energy->total);
  CHECK(broken->strain_energy <= removed);
  auto averaged = fracture::nonlocal_average(body.mesh, body.elements, body.material.length, energy.value());
  REQUIRE(averaged.ok());
  CHECK_FALSE(averaged->applied);  // glass's 0.09 mm is far under these tets
  auto by_hand = fracture::fracture_body(body.mesh, energy.value(), body.material, in.motion, s.fracture);
  REQUIRE(by_hand.ok());
  CHECK(broken->hash == fracture::hash_pieces(by_hand.value()));
  CHECK(broken->result.pieces.size() == by_hand->pieces.size());
}

TEST_CASE("break_body's collision hulls hold each piece and sit in its principal frame", "[fracture][break_body]") {
  const auto& body = spot_body();
  fracture::BreakScratch scratch;
  const fracture::BreakSettings s = settings_for(5);
  auto broken = fracture::break_body(body, fall(body, 6.0), s, scratch);
  REQUIRE(broken.ok());
  REQUIRE(broken->broken);
  const auto& r = broken->result;
  REQUIRE(broken->shapes.size() == r.pieces.size());
  double worst_excess = 0;
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    const fracture::PieceShape& shape = broken->shapes[i];
    INFO("piece " << i << " of " << r.pieces.size() << ", " << r.pieces[i].mesh.num_tets() << " tets");
    CHECK((shape.center - r.mass[i].center).norm() < 1e-12);
    CHECK(std::abs(shape.axes.determinant() - 1) < 1e-9);
    CHECK(shape.moments.minCoeff() > 0);
    CHECK(shape.parts == static_cast<int>(shape.hulls.size() + shape.clouds.size()));
    REQUIRE(shape.parts >= 1);
    // Every node of the piece lies within the collision surface of some hull (hull + margin),
    // but for the corners the reduction to support vertices cuts.
    const double size = (r.pieces[i].mesh.nodes.colwise().maxCoeff() - r.pieces[i].mesh.nodes.colwise().minCoeff()).norm();
    for (int n = 0; n < r.pieces[i].mesh.num_nodes(); ++n) {
      const Vec3 p = shape.to_body(r.pieces[i].mesh.nodes.row(n).transpose());
      double nearest = 1e300;  // how far outside the closest hull it lies (<= 0: inside)
      for (const fracture::ConvexHull& h : shape.hulls) {
        double worst = -1e300;
        for (const Eigen::Vector4d& plane : h.planes) worst = std::max(worst, plane.head<3>().dot(p) - plane(3) - h.margin);
        nearest = std::min(nearest, worst);
      }
      if (!shape.clouds.empty()) nearest = std::min(nearest, 0.0);
      worst_excess = std::max(worst_excess, nearest / size);
    }
    // The centre of mass is inside a single-hull piece (engines' CCD and contact need it).
    if (shape.hulls.size() == 1) CHECK(shape.hulls[0].inner_radius > 0);
  }
  // The reduction to support vertices cuts corners (measured 0.068 of a piece's size at 32).
  CHECK(worst_excess < 0.1);
}

TEST_CASE("break_body gives the same result whatever executor computes the shapes", "[fracture][break_body]") {
  const auto& body = spot_body();
  const fracture::BreakInput in = fall(body, 6.0);
  const fracture::BreakSettings s = settings_for(7);
  fracture::BreakScratch scratch;
  auto alone = fracture::break_body(body, in, s, scratch);
  REQUIRE(alone.ok());
  REQUIRE(alone->broken);
  for (int threads : {1, 2, 4}) {
    fracture::ThreadPool pool(threads);
    auto pooled = fracture::break_body(body, in, s, scratch, &pool);
    REQUIRE(pooled.ok());
    CHECK(pooled->hash == alone->hash);
    REQUIRE(pooled->shapes.size() == alone->shapes.size());
    for (size_t i = 0; i < pooled->shapes.size(); ++i) {
      REQUIRE(pooled->shapes[i].hulls.size() == alone->shapes[i].hulls.size());
      for (size_t k = 0; k < pooled->shapes[i].hulls.size(); ++k) CHECK(pooled->shapes[i].hulls[k].vertices == alone->shapes[i].hulls[k].vertices);
    }
  }
}

TEST_CASE("break_body keeps a body whole under its piece budget, and says why", "[fracture][break_body]") {
  const auto& body = spot_body();
  fracture::BreakSettings s = settings_for(9);
  s.max_pieces = 3;
  s.fracture.max_points = 200;
  fracture::BreakScratch scratch;
  auto r = fracture::break_body(body, fall(body, 8.0), s, scratch);
  REQUIRE(r.ok());
  if (r->broken) {
    CHECK(r->result.pieces.size() <= 3);
  } else {
    CHECK(r->reason == "piece budget");
    CHECK_FALSE(r->budget.empty());
  }
  CHECK(r->fracture_attempts >= 1);
  // A bad fracture setting is an error naming it, not a crash.
  s.fracture.eta = 2;
  auto bad = fracture::break_body(body, fall(body, 8.0), s, scratch);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("eta") != std::string::npos);
}

// The material length (issue 19): the hit of a 5 m drop on the hoof of a 0.5 m glass spot, at
// 5k, 10k and 20k tets (bench/bench_length measures it to 40k). The per-tet tension of the
// strength check sharpens with the mesh near the contact; averaged over a length the meshes
// resolve (0.06 m: twice the coarsest tets), it settles, and so does E_S.
TEST_CASE("a material length the mesh resolves makes the strength's stress converge under refinement", "[fracture][break_body][length]") {
  auto surface = fracture::read_obj(std::string(FRACTURE_ASSETS_DIR) + "/spot.obj");
  REQUIRE(surface.ok());
  fracture::TriMesh<double> spot = surface.value();
  const Eigen::RowVector3d lo = spot.vertices.colwise().minCoeff(), hi = spot.vertices.colwise().maxCoeff();
  spot.vertices = (spot.vertices.rowwise() - 0.5 * (lo + hi)) * (0.5 / (hi - lo).maxCoeff());
  Eigen::Index lowest = 0;
  spot.vertices.col(1).minCoeff(&lowest);
  fracture::Material glass = fracture::materials::glass();
  glass.length = 0.06;
  const double speed = std::sqrt(2 * 9.81 * 5.0);
  std::vector<double> averaged, per_tet, energy;
  for (const int target : {5000, 10000, 20000}) {
    auto mesh = fracture::tetrahedralize_to(spot, target);
    REQUIRE(mesh.ok());
    const auto body = fracture::prepare_body(mesh.value(), glass);
    REQUIRE(body.ok());
    fracture::BreakInput in;
    fracture::Contact c;
    c.point = spot.vertices.row(lowest).transpose();
    c.normal = Vec3::UnitY();  // the ground's
    c.impulse = Vec3(0, body->mass.mass * speed, 0);
    in.impact.contacts.push_back(c);
    in.impact.body_velocity = Vec3(0, -speed, 0);
    in.motion.center = body->mass.center;
    in.kinetic_energy_removed = 0.5 * body->mass.mass * speed * speed;
    fracture::BreakSettings s;
    s.collision_shapes = false;
    fracture::BreakScratch scratch;
    auto broken = fracture::break_body(body.value(), in, s, scratch);
    REQUIRE(broken.ok());
    REQUIRE(broken->averaged.applied);
    CHECK(broken->averaged.mesh_length < 0.5 * glass.length);
    for (const auto& patch : broken->patches) CHECK(patch.patch_radius >= glass.length);  // the smallest patch
    averaged.push_back(broken->result.max_principal_stress);
    per_tet.push_back(broken->averaged.local_max_principal_stress);
    energy.push_back(broken->strain_energy);
  }
  INFO("averaged " << averaged[0] << " " << averaged[1] << " " << averaged[2] << "; per tet " << per_tet[0] << " " << per_tet[1] << " " << per_tet[2]
                   << "; E_S " << energy[0] << " " << energy[1] << " " << energy[2]);
  CHECK(per_tet[2] > 1.4 * per_tet[0]);  // measured: 49.7, 53.9, 80.9 MPa
  for (int k = 1; k < 3; ++k) {
    CHECK(averaged[k] == Approx(averaged[0]).epsilon(0.10));  // measured: 17.4, 17.4, 18.3 MPa
    CHECK(energy[k] == Approx(energy[0]).epsilon(0.06));      // measured: 27.3, 26.6, 27.9 J
  }
}
