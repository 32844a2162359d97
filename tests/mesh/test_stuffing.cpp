// Isosurface stuffing on analytic signed distances: exactness where the surface lies on
// lattice planes, the dihedral-angle guarantee, closed manifold boundaries, convergence.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

#include "fracture/mesh/isosurface_stuffing.hpp"

using fracture::BccLattice;
using Vec3 = Eigen::Vector3d;

namespace {

double box_distance(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  const Vec3 centre = (lo + hi) / 2, half = (hi - lo) / 2;
  const Vec3 q = (x - centre).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Every edge of the boundary surface is shared by exactly two boundary faces, traversed in
// opposite directions: the boundary is closed, manifold and consistently oriented.
bool boundary_is_closed_and_oriented(const fracture::TetMesh<double>& m) {
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < m.boundary_faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{m.boundary_faces(f, k), m.boundary_faces(f, (k + 1) % 3)}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    auto twin = directed.find({edge.second, edge.first});
    if (twin == directed.end() || twin->second != 1) return false;
  }
  return true;
}

BccLattice<double> lattice_around(const Vec3& lo, const Vec3& hi, double h, const Vec3& shift) {
  BccLattice<double> lattice;
  lattice.cell = h;
  lattice.origin = lo - Vec3::Constant(2 * h) + shift * h;
  lattice.cells = (((hi - lo) / h).array() + 4).ceil().cast<int>();
  return lattice;
}

}  // namespace

TEST_CASE("A box whose faces lie on lattice planes is meshed exactly", "[mesh][stuffing]") {
  const Vec3 lo(0, 0, 0), hi(1, 0.75, 0.5);
  BccLattice<double> lattice;
  lattice.cell = 0.125;  // exact in binary: nodes land exactly on the faces
  lattice.origin = Vec3::Constant(-0.25);
  lattice.cells = Eigen::Vector3i(12, 10, 8);
  const auto mesh = fracture::isosurface_stuffing(lattice, [&](const Vec3& x) { return box_distance(x, lo, hi); });
  const auto q = fracture::tet_quality(mesh);
  CHECK(q.volume == Approx(0.375).epsilon(1e-13));
  CHECK(q.inverted == 0);
  CHECK(boundary_is_closed_and_oriented(mesh));
  const Vec3 mesh_lo = mesh.nodes.colwise().minCoeff(), mesh_hi = mesh.nodes.colwise().maxCoeff();
  CHECK((mesh_lo - lo).norm() < 1e-15);
  CHECK((mesh_hi - hi).norm() < 1e-15);
}

TEST_CASE("Dihedral angles stay inside the isosurface-stuffing bounds on random shapes", "[mesh][stuffing]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  double min_deg = 180, max_deg = 0;
  int inverted = 0, open = 0, steiner = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Vec3 c(U(rng), U(rng), U(rng));
    const double r = 0.4 + 0.6 * U(rng);
    const Vec3 half(r, r * (0.4 + 0.6 * U(rng)), r * (0.3 + 0.7 * U(rng)));
    const int shape = trial % 3;
    auto phi = [&](const Vec3& x) {
      const Vec3 d = x - c;
      if (shape == 0) return d.norm() - r;                                                // sphere
      if (shape == 1) return std::hypot(std::hypot(d.x(), d.y()) - r, d.z()) - 0.35 * r;  // torus
      return box_distance(x, c - half, c + half);                                         // box, sharp
    };
    const double h = r * (0.1 + 0.25 * U(rng));
    const auto lattice = lattice_around(c - Vec3::Constant(1.4 * r), c + Vec3::Constant(1.4 * r), h, Vec3(U(rng), U(rng), U(rng)));
    fracture::StuffingStats stats;
    const auto mesh = fracture::isosurface_stuffing(lattice, phi, {}, &stats);
    REQUIRE(mesh.num_tets() > 0);
    const auto q = fracture::tet_quality(mesh);
    min_deg = std::min(min_deg, q.min_dihedral_deg);
    max_deg = std::max(max_deg, q.max_dihedral_deg);
    inverted += q.inverted;
    open += !boundary_is_closed_and_oriented(mesh);
    steiner += stats.steiner_points;
  }
  // Labelle & Shewchuk (2007) prove [10.7829, 164.8009] degrees for these warp thresholds.
  CHECK(min_deg >= 10.78);
  CHECK(max_deg <= 164.81);
  CHECK(inverted == 0);
  CHECK(open == 0);
  CHECK(steiner == 0);
}

TEST_CASE("Boundary nodes lie on the surface and the volume converges on a sphere", "[mesh][stuffing]") {
  const double r = 1.0;
  auto phi = [&](const Vec3& x) { return x.norm() - r; };
  const double exact = 4.0 / 3.0 * EIGEN_PI;
  double previous_error = 1;
  for (double h : {0.4, 0.2, 0.1}) {
    const auto mesh = fracture::isosurface_stuffing(lattice_around(Vec3::Constant(-r), Vec3::Constant(r), h, Vec3(0.3, 0.1, 0.7)), phi);
    double worst = 0;
    for (int f = 0; f < mesh.boundary_faces.rows(); ++f)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(phi(mesh.nodes.row(mesh.boundary_faces(f, k)).transpose())));
    // Linear interpolation of the distance along an edge of length h misses by O(h^2 / r).
    CHECK(worst <= h * h / r);
    const double error = std::abs(fracture::tet_quality(mesh).volume / exact - 1);
    CHECK(error < previous_error);  // second order: the error shrinks with every refinement
    previous_error = error;
  }
  CHECK(previous_error < 0.01);
}

TEST_CASE("Stuffing is deterministic", "[mesh][stuffing]") {
  auto phi = [](const Vec3& x) { return std::hypot(std::hypot(x.x(), x.y()) - 1.0, x.z()) - 0.4; };
  const auto lattice = lattice_around(Vec3(-1.5, -1.5, -0.5), Vec3(1.5, 1.5, 0.5), 0.11, Vec3(0.2, 0.4, 0.6));
  const auto a = fracture::isosurface_stuffing(lattice, phi), b = fracture::isosurface_stuffing(lattice, phi);
  REQUIRE(a.num_tets() == b.num_tets());
  CHECK(a.tets == b.tets);
  CHECK(a.nodes == b.nodes);
}
