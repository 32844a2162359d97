// Strain energy: consistency with the work of the loads, principal stresses, frames.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem/box_mesh.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/quasi_static_solve.hpp"

using namespace fracture;

TEST_CASE("linear strain energy equals half the work of the loads (f.u/2)", "[energy]") {
  const TetMesh<double> mesh = test::box_mesh(5, 4, 3, 1.0, 0.6, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, materials::ice());
  REQUIRE(body.ok());
  ImpactInput in;
  Contact c;
  c.point = Eigen::Vector3d(0.2, 0.3, 0.5);
  c.impulse = Eigen::Vector3d(0.5, 0.1, -1.0);
  in.contacts = {c};
  in.flat_counterpart = false;  // a point impact
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), in);
  REQUIRE(load.ok());
  Result<ImpactSolution<double>> sol = solve_impact(body.value(), load->load);
  REQUIRE(sol.ok());
  Result<StrainEnergy<double>> e = strain_energy(body.value(), sol.value(), /*all_principal_stresses=*/true);
  REQUIRE(e.ok());
  const double work = 0.5 * (load->load.forces.array() * sol->displacements.array()).sum();
  CHECK(e->total == Approx(work).epsilon(1e-10));
  CHECK(e->energy.sum() == Approx(e->total).epsilon(1e-12));
  for (int t = 0; t < mesh.num_tets(); ++t) {
    CHECK(e->energy_density(t) >= 0);
    CHECK(e->principal_stresses(t, 0) >= e->principal_stresses(t, 1));
    CHECK(e->principal_stresses(t, 1) >= e->principal_stresses(t, 2));
  }
  // Without them, the largest is found from the tets whose Gershgorin bound reaches the largest
  // diagonal stress: the same number as a pass over all, and nothing else differs.
  Result<StrainEnergy<double>> pruned = strain_energy(body.value(), sol.value());
  REQUIRE(pruned.ok());
  CHECK(pruned->principal_stresses.rows() == 0);
  CHECK(e->max_principal_stress == e->principal_stresses.col(0).maxCoeff());
  CHECK(pruned->max_principal_stress == e->max_principal_stress);
  CHECK(pruned->total == e->total);
  CHECK(pruned->energy == e->energy);
  CHECK_FALSE(strain_energy(body->mesh, body->elements, NodalMatrix<double>(NodalMatrix<double>::Zero(3, 3))).ok());
}

TEST_CASE("uniaxial stress: principal stresses (sigma, 0, 0) and psi = sigma^2 / 2E, in any orientation", "[energy]") {
  const TetMesh<double> mesh = test::box_mesh(2, 2, 2, 1.0, 1.0, 1.0);
  const Material mat{10e9, 0.3, 1000, 1};
  Result<TetElements<double>> el = compute_tet_elements(mesh, mat);
  REQUIRE(el.ok());
  const double sigma = 2e6, eps = sigma / mat.youngs_modulus;
  const Eigen::Vector3d stretch(eps, -mat.poisson_ratio * eps, -mat.poisson_ratio * eps);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  NodalMatrix<double> u(mesh.num_nodes(), 3);
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Eigen::Vector3d X = mesh.nodes.row(i).transpose();
    u.row(i) = (Q * (X + stretch.cwiseProduct(X)) - X).transpose();  // stretched, then rotated rigidly
  }
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(mesh.num_tets()), Q);
  Result<StrainEnergy<double>> e = strain_energy(mesh, el.value(), u, &R, /*all_principal_stresses=*/true);
  REQUIRE(e.ok());
  Result<StrainEnergy<double>> pruned = strain_energy(mesh, el.value(), u, &R);
  REQUIRE(pruned.ok());
  CHECK(pruned->max_principal_stress == Approx(sigma).epsilon(1e-9));  // a double root of 0 below it
  CHECK(pruned->max_principal_stress == e->max_principal_stress);
  for (int t = 0; t < mesh.num_tets(); ++t) {
    CHECK(e->principal_stresses(t, 0) == Approx(sigma).epsilon(1e-9));
    CHECK(std::abs(e->principal_stresses(t, 1)) <= 1e-9 * sigma);
    CHECK(std::abs(e->principal_stresses(t, 2)) <= 1e-9 * sigma);
    CHECK(e->energy_density(t) == Approx(sigma * sigma / (2 * mat.youngs_modulus)).epsilon(1e-9));
    // World-frame stress: sigma along the rotated x axis.
    const Eigen::Vector3d ax = Q.col(0);
    CHECK(ax.dot(e->stress[static_cast<std::size_t>(t)] * ax) == Approx(sigma).epsilon(1e-9));
  }
  CHECK(e->total == Approx(sigma * sigma / (2 * mat.youngs_modulus)).epsilon(1e-9));  // unit volume
}

TEST_CASE("principal values: the closed form with its fallback is as accurate as long-double QR, clustered or not", "[energy]") {
  // Rotated diagonal matrices with known eigenvalues: distinct, a double root (biaxial), a
  // triple root (hydrostatic), two zeros (uniaxial), roots 1e-6 apart and all zero.
  const Eigen::Vector3d cases[] = {{-3, 1, 2}, {2, 2, -1}, {5, 5, 5}, {1, 0, 0}, {1, 1 + 1e-6, -0.5}, {0, 0, 0}, {1e-3, -2e-3, 7}};
  unsigned state = 12345;
  auto uniform = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / 16777216.0 - 0.5;
  };
  for (const Eigen::Vector3d& ev : cases)
    for (int r = 0; r < 50; ++r) {
      const Eigen::Matrix3d q = Eigen::Quaterniond(uniform(), uniform(), uniform(), uniform()).normalized().toRotationMatrix();
      const Eigen::Matrix3d a = 3e7 * q * ev.asDiagonal() * q.transpose();
      const Eigen::Matrix<long double, 3, 3> al = a.cast<long double>();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<long double, 3, 3>> reference(al, Eigen::EigenvaluesOnly);
      const Eigen::Vector3d got = detail::symmetric_eigenvalues<double>(a);
      const double scale = std::max(a.norm(), 1e-300);
      for (int k = 0; k < 3; ++k) CHECK(std::abs(got(k) - static_cast<double>(reference.eigenvalues()(k))) <= 1e-14 * scale);
      CHECK(got(0) <= got(1));
      CHECK(got(1) <= got(2));
    }
}
