// The fracture core on a stuffed sphere with a synthetic impact field: conservation laws,
// closed pieces, determinism, budgets and the trends with energy and toughness.
#include <catch2/catch.hpp>

#include "fracture/fracture_body.hpp"
#include "fracture_checks.hpp"
#include "fracture/mesh/isosurface_stuffing.hpp"

using Vec3 = Eigen::Vector3d;

namespace {

const fracture::TetMesh<double>& sphere_mesh() {
  static const fracture::TetMesh<double> mesh = [] {
    fracture::BccLattice<double> lattice;
    lattice.cell = 0.025;
    lattice.origin = Vec3::Constant(-0.15);
    lattice.cells = Eigen::Vector3i::Constant(12);
    return fracture::isosurface_stuffing(lattice, [](const Vec3& x) { return x.norm() - 0.1; });
  }();
  return mesh;
}

// Energy concentrated around an impact on the sphere's surface; stress compressive along the
// impact direction with some shear, scaled like the energy.
fracture::StrainEnergy<double> impact_field(const fracture::TetMesh<double>& mesh, double total) {
  const Vec3 impact(0, 0, -0.1);
  const int T = mesh.num_tets();
  fracture::StrainEnergy<double> e;
  e.energy.resize(T);
  e.energy_density.resize(T);
  e.stress.resize(T);
  double sum = 0;
  for (int t = 0; t < T; ++t) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 4; ++k) c += mesh.nodes.row(mesh.tets(t, k)).transpose() / 4;
    const double v = fracture::tet_signed_volume<double>(mesh.nodes.row(mesh.tets(t, 0)).transpose(), mesh.nodes.row(mesh.tets(t, 1)).transpose(),
                                                         mesh.nodes.row(mesh.tets(t, 2)).transpose(), mesh.nodes.row(mesh.tets(t, 3)).transpose());
    const double psi = std::exp(-(c - impact).squaredNorm() / (0.06 * 0.06));
    e.energy_density(t) = psi;
    e.energy(t) = psi * v;
    Eigen::Matrix3d s;
    s << 0.3, 0.1, 0.0, 0.1, 0.2, 0.05, 0.0, 0.05, -1.0;
    e.stress[t] = psi * s;
    sum += psi * v;
  }
  const double scale = total / sum;
  e.energy *= scale;
  e.energy_density *= scale;
  for (auto& s : e.stress) s *= 1e7 * scale;
  e.total = total;
  return e;
}

fracture::Material glass() {
  fracture::Material m;
  m.youngs_modulus = 70e9;
  m.poisson_ratio = 0.22;
  m.density = 2500;
  m.toughness = 8.0;
  return m;
}

}  // namespace

TEST_CASE("Fracture conserves volume, momentum and the energy balance - pieces are closed", "[fracture]") {
  const auto& mesh = sphere_mesh();
  const double body_volume = fracture::tet_quality(mesh).volume;
  const auto placement = GENERATE(fracture::CutPlacement::Midpoint, fracture::CutPlacement::Bisector);
  const auto seed = GENERATE(1u, 2u, 3u);
  const auto speeds = GENERATE(fracture::PieceSpeeds::GlobalShare, fracture::PieceSpeeds::LocalEnergy);
  fracture::FractureSettings settings;
  settings.seed = seed;
  settings.cut = placement;
  settings.speeds = speeds;
  fracture::RigidMotion<double> motion;
  const auto parent_mass = fracture::mass_properties(mesh, glass().density);
  motion.center = parent_mass.center;
  motion.linear_velocity = Vec3(0.5, -0.2, -6.0);
  motion.angular_velocity = Vec3(1.0, 2.0, -0.5);
  const auto field = impact_field(mesh, 3.0);
  auto result = fracture::fracture_body(mesh, field, glass(), motion, settings);
  REQUIRE(result.ok());
  const auto& r = result.value();
  REQUIRE(r.fractured);
  INFO("pieces " << r.pieces.size() << ", points " << r.points << ", E_F " << r.fracture_energy << " of E_S " << r.strain_energy);
  CHECK(r.pieces.size() >= 2);
  CHECK(r.fracture_energy <= r.available_energy * (1 + 1e-12));

  double volume = 0;
  Vec3 momentum = Vec3::Zero(), angular = Vec3::Zero();
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    volume += r.pieces[i].volume;
    CHECK(r.pieces[i].volume >= settings.min_piece_volume_fraction * body_volume * (1 - 1e-12));
    CHECK(fracture_test::surface_ok(r.pieces[i].surface));
    auto mesh_copy = r.pieces[i].mesh;  // its own topology agrees with the surface built for it
    CHECK(mesh_copy.update_topology() == 0);
    CHECK(mesh_copy.boundary_faces.rows() == r.pieces[i].surface.num_faces());
    CHECK(fracture::tet_quality(r.pieces[i].mesh).inverted == 0);
    const auto& m = r.mass[i];
    momentum += m.mass * r.linear_velocity[i];
    angular += m.center.cross(m.mass * r.linear_velocity[i]) + m.inertia * r.angular_velocity[i];
  }
  CHECK(std::abs(volume / body_volume - 1) < 1e-12);
  const Vec3 p0 = parent_mass.mass * motion.linear_velocity;
  const Vec3 l0 = parent_mass.center.cross(p0) + parent_mass.inertia * motion.angular_velocity;
  CHECK((momentum - p0).norm() <= 1e-9 * p0.norm());
  CHECK((angular - l0).norm() <= 1e-9 * l0.norm());
  const double ke0 = 0.5 * parent_mass.mass * motion.linear_velocity.squaredNorm() +
                     0.5 * motion.angular_velocity.dot(parent_mass.inertia * motion.angular_velocity);
  const double released = r.strain_energy - r.fracture_energy;
  // The ledger: the pieces gain Delta KE, the rest is dissipated; one tau gives them all of it.
  const double gain = fracture_test::kinetic_energy(r) - ke0;
  CHECK(std::abs(gain - r.kinetic_energy_gain) <= 1e-9 * released);
  CHECK(std::abs(r.kinetic_energy_gain + r.dissipated_energy - released) <= 1e-9 * released);
  CHECK(r.kinetic_energy_gain <= released * (1 + 1e-9));
  if (speeds == fracture::PieceSpeeds::GlobalShare) CHECK(std::abs(gain - released) <= 1e-9 * released);
  if (speeds == fracture::PieceSpeeds::LocalEnergy) CHECK(r.max_relative_speed <= r.elastic_speed_bound + r.correction_speed + 1e-9);
  // Pieces that start from one rigid motion: the linear term of Delta E_K(tau) vanishes.
  CHECK(std::abs(r.tau_b) <= 1e-9 * std::sqrt(r.tau_a * released));
}

TEST_CASE("Same seed, same pieces - another seed, other pieces", "[fracture]") {
  const auto& mesh = sphere_mesh();
  const auto field = impact_field(mesh, 40.0);
  fracture::FractureSettings settings;
  auto a = fracture::fracture_body(mesh, field, glass(), {}, settings);
  auto b = fracture::fracture_body(mesh, field, glass(), {}, settings);
  settings.seed = 99;
  auto c = fracture::fracture_body(mesh, field, glass(), {}, settings);
  REQUIRE((a.ok() && b.ok() && c.ok()));
  CHECK(fracture::hash_pieces(a.value()) == fracture::hash_pieces(b.value()));
  CHECK(fracture::hash_pieces(a.value()) != fracture::hash_pieces(c.value()));
}

TEST_CASE("A scratch reused across bodies, sizes and settings gives the pieces a fresh one gives", "[fracture]") {
  const auto& large = sphere_mesh();
  const fracture::TetMesh<double> small = [] {
    fracture::BccLattice<double> lattice;
    lattice.cell = 0.04;
    lattice.origin = Vec3::Constant(-0.15);
    lattice.cells = Eigen::Vector3i::Constant(8);
    return fracture::isosurface_stuffing(lattice, [](const Vec3& x) { return x.norm() - 0.1; });
  }();
  REQUIRE(small.num_tets() < large.num_tets() / 2);
  struct Event {
    const fracture::TetMesh<double>* mesh;
    double energy;
    fracture::CutPlacement cut;
    double min_fraction;  // large enough in some events to merge pieces
  };
  const Event events[] = {{&large, 400.0, fracture::CutPlacement::Midpoint, 1e-4},
                          {&small, 40.0, fracture::CutPlacement::Bisector, 0.02},
                          {&large, 40.0, fracture::CutPlacement::Bisector, 0.05},
                          {&small, 400.0, fracture::CutPlacement::Midpoint, 1e-4},
                          {&large, 400.0, fracture::CutPlacement::Midpoint, 0.05}};
  fracture::FractureScratch<double> scratch;
  int merged = 0;
  for (const Event& e : events) {
    fracture::FractureSettings settings;
    settings.cut = e.cut;
    settings.min_piece_volume_fraction = e.min_fraction;
    const auto field = impact_field(*e.mesh, e.energy);
    auto fresh = fracture::fracture_body(*e.mesh, field, glass(), {}, settings);
    auto reused = fracture::fracture_body(*e.mesh, field, glass(), {}, settings, scratch);
    REQUIRE((fresh.ok() && reused.ok()));
    REQUIRE(fresh->fractured);
    CHECK(reused->pieces.size() == fresh->pieces.size());
    CHECK(reused->merged_pieces == fresh->merged_pieces);
    CHECK(reused->points == fresh->points);
    CHECK(reused->incremental_crack_area == fresh->incremental_crack_area);
    CHECK(reused->crack_area == fresh->crack_area);
    CHECK(fracture::hash_pieces(reused.value()) == fracture::hash_pieces(fresh.value()));
    merged += fresh->merged_pieces;
  }
  CHECK(merged > 0);  // the merge's buffers were exercised too
}

TEST_CASE("Weak impacts do not break - more energy gives more pieces, more toughness fewer", "[fracture]") {
  const auto& mesh = sphere_mesh();
  fracture::FractureSettings settings;
  auto weak = fracture::fracture_body(mesh, impact_field(mesh, 0.01), glass(), {}, settings);
  REQUIRE(weak.ok());
  CHECK_FALSE(weak->fractured);
  CHECK_THAT(weak->reason, Catch::Contains("eta"));
  settings.always_break = true;  // the thesis' behaviour
  auto forced = fracture::fracture_body(mesh, impact_field(mesh, 0.01), glass(), {}, settings);
  REQUIRE(forced.ok());
  CHECK(forced->fractured);
  settings.always_break = false;

  auto mean_pieces = [&](double energy, double toughness) {
    double sum = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      settings.seed = seed;
      settings.toughness = toughness;
      auto r = fracture::fracture_body(mesh, impact_field(mesh, energy), glass(), {}, settings);
      REQUIRE(r.ok());
      sum += static_cast<double>(r->pieces.size());
    }
    return sum / 6;
  };
  // A crack through the middle of this 0.1 m sphere costs about Gc * 0.03 m^2 = 0.25 J.
  const double low = mean_pieces(0.8, 8.0), high = mean_pieces(4.0, 8.0), tough = mean_pieces(4.0, 24.0);
  INFO("mean pieces: " << low << " at 0.8 J, " << high << " at 4 J, " << tough << " at 4 J with 3x the toughness");
  CHECK(high > low);
  CHECK(tough < high);
}

TEST_CASE("The points budget is honoured and reported", "[fracture]") {
  const auto& mesh = sphere_mesh();
  fracture::FractureSettings settings;
  settings.max_points = 5;
  auto r = fracture::fracture_body(mesh, impact_field(mesh, 1000.0), glass(), {}, settings);
  REQUIRE(r.ok());
  CHECK(r->points == 5);
  CHECK(r->points_budget_reached);
  CHECK(r->pieces.size() <= 5 * 2);  // a region can fall apart, but not without limit here
}

TEST_CASE("The energy-weighted distance and the density weighting are selectable", "[fracture]") {
  const auto& mesh = sphere_mesh();
  const auto field = impact_field(mesh, 40.0);
  fracture::FractureSettings plain, weighted, density;
  weighted.distance = fracture::PartitionDistance::EnergyWeighted;
  density.sampling = fracture::SamplingWeight::EnergyDensity;
  auto a = fracture::fracture_body(mesh, field, glass(), {}, plain);
  auto b = fracture::fracture_body(mesh, field, glass(), {}, weighted);
  auto c = fracture::fracture_body(mesh, field, glass(), {}, density);
  REQUIRE((a.ok() && b.ok() && c.ok()));
  CHECK((b->fractured && c->fractured));
  CHECK(fracture::hash_pieces(a.value()) != fracture::hash_pieces(b.value()));
  CHECK(fracture::hash_pieces(a.value()) != fracture::hash_pieces(c.value()));
}

TEST_CASE("The crack area tracked point by point equals the pieces' crack area", "[fracture]") {
  // The point loop re-splits only the tets whose owners changed (with Midpoint cuts, only those
  // whose owner pattern changed); the pieces split every tet from scratch.
  const auto& mesh = sphere_mesh();
  const auto field = impact_field(mesh, 40.0);
  const fracture::CutPlacement cut = GENERATE(fracture::CutPlacement::Midpoint, fracture::CutPlacement::Bisector);
  fracture::FractureSettings settings;
  settings.cut = cut;
  settings.min_piece_volume_fraction = 1e-12;  // no merging: every crack separates two pieces
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    settings.seed = seed;
    auto r = fracture::fracture_body(mesh, field, glass(), {}, settings);
    REQUIRE(r.ok());
    REQUIRE(r.value().fractured);
    REQUIRE(r.value().merged_pieces == 0);
    CHECK(r.value().crack_area > 0);
    CHECK(std::abs(r.value().incremental_crack_area - r.value().crack_area) <= 1e-12 * r.value().crack_area);
  }
}
