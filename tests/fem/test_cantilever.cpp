// Cantilever: tip deflection converges to Timoshenko beam theory under refinement.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "fem/box_mesh.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"

using namespace fracture;

TEST_CASE("cantilever tip deflection converges to Euler-Bernoulli/Timoshenko", "[fem][cantilever]") {
  const double L = 1.0, b = 0.1, P = 100.0;  // m, m, N
  const Material mat{70e9, 0.25, 2700, 10};
  const double I = b * b * b * b / 12, A = b * b, G = mat.youngs_modulus / (2 * (1 + mat.poisson_ratio));
  const double kappa = 10 * (1 + mat.poisson_ratio) / (12 + 11 * mat.poisson_ratio);  // rectangular section (Cowper 1966)
  const double euler = P * L * L * L / (3 * mat.youngs_modulus * I);
  const double timoshenko = euler + P * L / (kappa * G * A);
  double error[3];
  const int nb[3] = {2, 4, 8};
  for (int k = 0; k < 3; ++k) {
    const TetMesh<double> mesh = test::box_mesh(10 * nb[k], nb[k], nb[k], L, b, b);
    Result<PreparedBody<double>> body = prepare_body(mesh, mat, PrepareSettings{{}, {-1, -1, -1}, false});
    REQUIRE(body.ok());
    NodalLoad<double> load;
    load.forces.setZero(mesh.num_nodes(), 3);
    std::vector<int> tip;
    for (int i = 0; i < mesh.num_nodes(); ++i) {
      if (mesh.nodes(i, 0) == 0) load.fixed_nodes.push_back(i);
      if (mesh.nodes(i, 0) == L) tip.push_back(i);
    }
    // Uniform shear traction -P/A on the tip face, integrated exactly (a third of each triangle per node).
    const auto& bf = body->mesh.boundary_faces;
    for (int f = 0; f < bf.rows(); ++f) {
      if (mesh.nodes(bf(f, 0), 0) != L || mesh.nodes(bf(f, 1), 0) != L || mesh.nodes(bf(f, 2), 0) != L) continue;
      const Eigen::Vector3d a = mesh.nodes.row(bf(f, 0)).transpose(), c = mesh.nodes.row(bf(f, 1)).transpose(),
                            d = mesh.nodes.row(bf(f, 2)).transpose();
      const double area = (c - a).cross(d - a).norm() / 2;
      for (int j = 0; j < 3; ++j) load.forces(bf(f, j), 2) -= P / A * area / 3;
    }
    REQUIRE(load.forces.col(2).sum() == Approx(-P));
    Result<ImpactSolution<double>> sol = solve_impact(body.value(), load);
    REQUIRE(sol.ok());
    double tip_deflection = 0;
    for (const int i : tip) tip_deflection -= sol->displacements(i, 2) / static_cast<double>(tip.size());
    error[k] = std::abs(tip_deflection - timoshenko) / timoshenko;
    std::printf(
        "cantilever %3d x %d x %d cubes (%6d tets): tip deflection %.6e m, Timoshenko %.6e m (Euler-Bernoulli %.6e): "
        "error %.2f%%\n",
        10 * nb[k], nb[k], nb[k], mesh.num_tets(), tip_deflection, timoshenko, euler, 100 * error[k]);
  }
  // Linear tets are too stiff in bending (shear locking): the error falls with refinement.
  CHECK(error[1] < 0.6 * error[0]);
  CHECK(error[2] < 0.6 * error[1]);
  CHECK(error[2] < 0.1);
}
