// nonlocal_average: the material length's average of the stress and the energy density. It must
// keep a uniform field, never exceed the field it averages, leave a field alone when the length
// is under the tets, and turn a point source (whose per-tet density grows as h^-3 under
// refinement) into a density that converges.
#include <catch2/catch.hpp>

#include "../fem/box_mesh.hpp"
#include "fracture/energy/nonlocal_average.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/tet_elements.hpp"

using namespace fracture;

namespace {

struct Field {
  TetMesh<double> mesh;
  TetElements<double> elements;
  StrainEnergy<double> energy;
};

// A 1 m x 0.5 m x 0.5 m block of n x n/2 x n/2 cubes, every tet with stress `stress` and density `psi`.
Field uniform_block(int n, const Eigen::Matrix3d& stress, double psi) {
  Field f;
  f.mesh = test::box_mesh(n, n / 2, n / 2, 1.0, 0.5, 0.5);
  f.elements = compute_tet_elements(f.mesh, materials::glass()).value();
  const int T = f.mesh.num_tets();
  f.energy.stress.assign(static_cast<std::size_t>(T), stress);
  f.energy.strain.assign(static_cast<std::size_t>(T), Eigen::Matrix3d::Zero());
  f.energy.energy_density = Eigen::VectorXd::Constant(T, psi);
  f.energy.energy = f.energy.energy_density.cwiseProduct(f.elements.volume);
  f.energy.total = f.energy.energy.sum();
  f.energy.max_principal_stress = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(stress).eigenvalues().maxCoeff();
  return f;
}

Eigen::Vector3d centroid(const TetMesh<double>& mesh, int t) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) c += mesh.nodes.row(mesh.tets(t, k)).transpose();
  return c / 4;
}

// The tet whose centroid is nearest to p.
int tet_at(const TetMesh<double>& mesh, const Eigen::Vector3d& p) {
  int best = 0;
  for (int t = 1; t < mesh.num_tets(); ++t)
    if ((centroid(mesh, t) - p).squaredNorm() < (centroid(mesh, best) - p).squaredNorm()) best = t;
  return best;
}

}  // namespace

TEST_CASE("nonlocal_average keeps a uniform field", "[energy][nonlocal]") {
  Eigen::Matrix3d stress;
  stress << 3e6, 1e6, 0, 1e6, -2e6, 5e5, 0, 5e5, 1e6;
  Field f = uniform_block(12, stress, 250.0);
  Result<NonlocalAverage> a = nonlocal_average(f.mesh, f.elements, 0.2, f.energy);
  REQUIRE(a.ok());
  CHECK(a->applied);
  CHECK(a->grid_spacing == Approx(0.2 / std::sqrt(5.0) / 1.5));
  const double sigma1 = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(stress).eigenvalues().maxCoeff();
  CHECK(f.energy.max_principal_stress == Approx(sigma1).epsilon(1e-12));
  CHECK((f.energy.energy_density.array() - 250.0).abs().maxCoeff() < 1e-10);
  CHECK(f.energy.total == Approx(250.0 * 0.25).epsilon(1e-12));  // integrals stay the solve's
}

TEST_CASE("nonlocal_average leaves the field alone while the length is under the tets", "[energy][nonlocal]") {
  Field f = uniform_block(8, Eigen::Matrix3d::Identity() * 1e6, 1.0);
  f.energy.energy_density(7) = 50.0;
  f.energy.max_principal_stress = 7e6;
  const Eigen::VectorXd before = f.energy.energy_density;
  Result<NonlocalAverage> a = nonlocal_average(f.mesh, f.elements, materials::glass().length, f.energy);
  REQUIRE(a.ok());
  CHECK_FALSE(a->applied);
  CHECK(a->mesh_length > 100 * materials::glass().length);
  CHECK(f.energy.energy_density == before);  // bit for bit
  CHECK(f.energy.max_principal_stress == 7e6);
  Result<NonlocalAverage> none = nonlocal_average(f.mesh, f.elements, 0.0, f.energy);
  REQUIRE(none.ok());
  CHECK_FALSE(none->applied);
}

TEST_CASE("nonlocal_average of a point source converges where the per-tet density grows as h^-3", "[energy][nonlocal]") {
  // A source of Q = 1 J in the tet at p: per tet Q / V_t, which grows 27x from n = 8 to n = 24.
  const Eigen::Vector3d p(0.47, 0.24, 0.26);
  const double radius = 0.15;
  std::vector<double> peak, per_tet, integral;
  for (const int n : {8, 16, 24}) {
    Field f = uniform_block(n, Eigen::Matrix3d::Zero(), 0.0);
    const int hot = tet_at(f.mesh, p);
    f.energy.energy_density(hot) = 1.0 / f.elements.volume(hot);
    f.energy.stress[static_cast<std::size_t>(hot)] = Eigen::Matrix3d::Zero();
    f.energy.stress[static_cast<std::size_t>(hot)](0, 0) = 1.0 / f.elements.volume(hot);
    per_tet.push_back(f.energy.energy_density(hot));
    Result<NonlocalAverage> a = nonlocal_average(f.mesh, f.elements, radius, f.energy);
    REQUIRE(a.ok());
    REQUIRE(a->applied);
    peak.push_back(f.energy.energy_density.maxCoeff());
    integral.push_back(f.energy.energy_density.dot(f.elements.volume));
    // Never above what it averages, never negative; the stress's peak is the density's (same source).
    CHECK(peak.back() <= per_tet.back());
    CHECK(f.energy.energy_density.minCoeff() >= 0);
    CHECK(f.energy.max_principal_stress == Approx(peak.back()).epsilon(1e-9));
  }
  CHECK(per_tet[2] / per_tet[0] > 20);

  CHECK(peak[1] == Approx(peak[0]).epsilon(0.02));  // measured: 172.7, 171.9, 171.1
  CHECK(peak[2] == Approx(peak[1]).epsilon(0.02));
  for (const double q : integral) CHECK(q == Approx(1.0).epsilon(0.05));  // the source's integral, nearly: normalized per point

  // The kernel's reach: along each axis, the taps' 3 sigma (to a cell) and a cell at each
  // interpolation; something within R/2 in every direction.
  Field f = uniform_block(16, Eigen::Matrix3d::Zero(), 0.0);
  const int hot = tet_at(f.mesh, p);
  f.energy.energy_density(hot) = 1.0 / f.elements.volume(hot);
  Result<NonlocalAverage> a = nonlocal_average(f.mesh, f.elements, radius, f.energy);
  REQUIRE(a.ok());
  const double reach = 3 * radius / std::sqrt(5.0) + 3 * a->grid_spacing;
  int beyond = 0, within = 0;
  for (int t = 0; t < f.mesh.num_tets(); ++t) {
    const Eigen::Vector3d d = centroid(f.mesh, t) - centroid(f.mesh, hot);
    if (d.cwiseAbs().maxCoeff() > reach + 1e-9) beyond += f.energy.energy_density(t) != 0;
    if (d.norm() < 0.5 * radius) within += !(f.energy.energy_density(t) > 0);
  }
  CHECK(beyond == 0);
  CHECK(within == 0);
}

TEST_CASE("nonlocal_average refuses a bad radius or a field of the wrong size", "[energy][nonlocal]") {
  Field f = uniform_block(4, Eigen::Matrix3d::Zero(), 0.0);
  CHECK(nonlocal_average(f.mesh, f.elements, -1.0, f.energy).error().code == ErrorCode::InvalidArgument);
  CHECK(nonlocal_average(f.mesh, f.elements, std::numeric_limits<double>::quiet_NaN(), f.energy).error().code == ErrorCode::InvalidArgument);
  f.energy.stress.pop_back();
  Result<NonlocalAverage> bad = nonlocal_average(f.mesh, f.elements, 0.3, f.energy);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("does not match") != std::string::npos);
}
