// Linear tets: element stiffness, assembly, patch test, uniaxial bar, masses.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "fem/box_mesh.hpp"
#include "fracture/fem/elastic_forces.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/fem/stiffness_assembly.hpp"
#include "fracture/fem/tet_elements.hpp"
#include "fracture/mesh/tet_geometry.hpp"

using namespace fracture;

namespace {
TetMesh<double> single_tet(const Eigen::Matrix<double, 4, 3>& p) {
  TetMesh<double> m;
  m.nodes = p;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  m.update_topology();
  return m;
}
}  // namespace

TEST_CASE("K_e is symmetric positive semi-definite with exactly six zero eigenvalues", "[fem][elements]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Material mat{70e9, 0.3, 2500, 10};
  int tested = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix<double, 4, 3> p;
    for (int i = 0; i < 12; ++i) p(i / 3, i % 3) = u(rng);
    const double V = tet_signed_volume<double>(p.row(0).transpose(), p.row(1).transpose(), p.row(2).transpose(), p.row(3).transpose());
    if (std::abs(V) < 0.02) continue;  // keep reasonably shaped tets
    if (V < 0) p.row(1).swap(p.row(2));
    const TetMesh<double> mesh = single_tet(p);
    Result<TetElements<double>> e = compute_tet_elements(mesh, mat);
    REQUIRE(e.ok());
    const Eigen::Matrix<double, 12, 12> K = e->stiffness(0);
    CHECK((K - K.transpose()).norm() <= 1e-12 * K.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(K);
    const auto ev = eig.eigenvalues();  // ascending
    const double top = ev(11);
    int zeros = 0, positive = 0;
    for (int i = 0; i < 12; ++i) {
      if (std::abs(ev(i)) <= 1e-10 * top)
        ++zeros;
      else if (ev(i) > 1e-6 * top)
        ++positive;
    }
    CHECK(zeros == 6);
    CHECK(positive == 6);
    CHECK(ev(0) >= -1e-10 * top);
    // The assembly's closed-form blocks equal V B^T C B.
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const auto g = e->gradients(0);
        const Eigen::Vector3d ga = g.row(a).transpose(), gb = g.row(b).transpose();
        const Eigen::Matrix3d blk = TetElements<double>::rotated_block(e->volume(0), e->lambda, e->mu, ga, gb, ga.dot(gb));
        CHECK((blk - K.block<3, 3>(3 * a, 3 * b)).norm() <= 1e-12 * K.norm());
      }
    // Rigid modes are in the null space.
    Eigen::Matrix<double, 12, 1> translation, rotation;
    for (int a = 0; a < 4; ++a) {
      translation.segment<3>(3 * a) = Eigen::Vector3d(1, -2, 0.5);
      rotation.segment<3>(3 * a) = Eigen::Vector3d(0.3, -0.2, 0.7).cross(Eigen::Vector3d(p.row(a).transpose()));
    }
    CHECK((K * translation).norm() <= 1e-12 * K.norm() * translation.norm());
    CHECK((K * rotation).norm() <= 1e-12 * K.norm() * rotation.norm());
    ++tested;
  }
  CHECK(tested > 20);
}

TEST_CASE("compute_tet_elements rejects degenerate and inverted tets", "[fem][elements]") {
  const Material mat = materials::glass();
  Eigen::Matrix<double, 4, 3> p;
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  TetMesh<double> mesh = single_tet(p);
  REQUIRE(compute_tet_elements(mesh, mat).ok());
  std::swap(mesh.tets(0, 1), mesh.tets(0, 2));
  Result<TetElements<double>> inv = compute_tet_elements(mesh, mat);
  REQUIRE_FALSE(inv.ok());
  CHECK(inv.error().code == ErrorCode::InvertedElement);
  p.row(3) << 0.3, 0.3, 0;  // flat
  Result<TetElements<double>> flat = compute_tet_elements(single_tet(p), mat);
  REQUIRE_FALSE(flat.ok());
  CHECK(flat.error().code == ErrorCode::DegenerateElement);
  Material bad = mat;
  bad.poisson_ratio = 0.6;
  CHECK(compute_tet_elements(mesh, bad).error().code == ErrorCode::InvalidArgument);
}

TEST_CASE("assembled stiffness equals the sum of element matrices, including local support bases", "[fem][assembly]") {
  const TetMesh<double> mesh = test::box_mesh(3, 2, 2, 1.5, 1.0, 0.8);
  const Material mat{10e9, 0.3, 1000, 1};
  Result<TetElements<double>> e = compute_tet_elements(mesh, mat);
  REQUIRE(e.ok());
  Result<Support321<double>> support = choose_support(mesh, Eigen::Vector3d(0.75, 0.5, 0.4));
  REQUIRE(support.ok());
  const DofMap<double> dofs = make_support_dof_map<double>(mesh.num_nodes(), support.value());
  CHECK(dofs.num_free == 3 * mesh.num_nodes() - 6);
  const StiffnessAssembler<double> assembler(mesh, dofs);
  Eigen::SparseMatrix<double> K = assembler.pattern();
  // Random element rotations exercise the corotational path too.
  std::mt19937 rng(2);
  std::normal_distribution<double> n;
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(mesh.num_tets()));
  for (auto& r : R) r = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  assembler.assemble(mesh, e.value(), dofs, &R, K);
  // Dense reference: T^T (sum_e R K_e R^T) T restricted to the unknowns.
  const int N3 = 3 * mesh.num_nodes();
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(N3, N3);
  for (int t = 0; t < mesh.num_tets(); ++t) {
    Eigen::Matrix<double, 12, 12> Rb = Eigen::Matrix<double, 12, 12>::Zero();
    for (int a = 0; a < 4; ++a) Rb.block<3, 3>(3 * a, 3 * a) = R[static_cast<std::size_t>(t)];
    const Eigen::Matrix<double, 12, 12> Ke = Rb * e->stiffness(t) * Rb.transpose();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) full.block<3, 3>(3 * mesh.tets(t, a), 3 * mesh.tets(t, b)) += Ke.block<3, 3>(3 * a, 3 * b);
  }
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(N3, dofs.num_free);
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Eigen::Matrix3d B = dofs.basis(i) ? *dofs.basis(i) : Eigen::Matrix3d::Identity();
    for (int k = 0; k < 3; ++k)
      if (dofs.index(3 * i + k) >= 0) T.block<3, 1>(3 * i, dofs.index(3 * i + k)) = B.col(k);
  }
  const Eigen::MatrixXd reference = T.transpose() * full * T;
  auto dense = [](const Eigen::SparseMatrix<double>& lower) {
    const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
    return Eigen::MatrixXd(full);
  };
  const Eigen::MatrixXd assembled = dense(K);
  REQUIRE(assembled.rows() == reference.rows());
  CHECK((assembled - reference).norm() <= 1e-12 * reference.norm());
  // The matrix-free product equals the assembled matrix: T^T K'(R) (T p) = K p.
  Eigen::VectorXd pv = Eigen::VectorXd::Random(dofs.num_free);
  const Eigen::VectorXd Tp = T * pv;
  NodalMatrix<double> v(mesh.num_nodes(), 3), y;
  for (int i = 0; i < mesh.num_nodes(); ++i) v.row(i) = Tp.segment<3>(3 * i).transpose();
  stiffness_product(mesh, e.value(), v, &R, y);
  const Eigen::VectorXd yv = T.transpose() * Eigen::Map<const Eigen::VectorXd>(y.data(), N3);
  const Eigen::VectorXd Kp = K.selfadjointView<Eigen::Lower>() * pv;
  CHECK((yv - Kp).norm() <= 1e-12 * Kp.norm());
  // Re-assembly writes values only: same pattern, same result.
  const Eigen::Index nnz = K.nonZeros();
  const int* inner = K.innerIndexPtr();
  assembler.assemble(mesh, e.value(), dofs, &R, K);
  CHECK(K.nonZeros() == nnz);
  CHECK(K.innerIndexPtr() == inner);
  CHECK((dense(K) - reference).norm() <= 1e-12 * reference.norm());
}

TEST_CASE("patch test: a linear displacement field is reproduced exactly", "[fem][patch]") {
  TetMesh<double> mesh = test::box_mesh(4, 3, 3, 1.0, 0.8, 0.6);
  // Perturb interior nodes so the patch is irregular.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  std::vector<char> boundary(static_cast<std::size_t>(mesh.num_nodes()), 0);
  for (int f = 0; f < mesh.boundary_faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) boundary[static_cast<std::size_t>(mesh.boundary_faces(f, k))] = 1;
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (!boundary[static_cast<std::size_t>(i)])
      for (int k = 0; k < 3; ++k) mesh.nodes(i, k) += u(rng);
  const Material mat{50e9, 0.27, 2000, 5};
  Result<PreparedBody<double>> body = prepare_body(mesh, mat);
  REQUIRE(body.ok());
  Eigen::Matrix3d A;
  A << 1e-3, 2e-4, -3e-4, 5e-4, -7e-4, 1e-4, -2e-4, 3e-4, 4e-4;
  const Eigen::Vector3d b(1e-4, -2e-4, 3e-4);
  NodalMatrix<double> exact(mesh.num_nodes(), 3);
  for (int i = 0; i < mesh.num_nodes(); ++i) exact.row(i) = (A * mesh.nodes.row(i).transpose() + b).transpose();

  // Zero interior residual forces of the linear field.
  NodalMatrix<double> f;
  elastic_forces(body->mesh, body->elements, exact, nullptr, f);
  double fmax = 0, interior_max = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    fmax = std::max(fmax, f.row(i).norm());
    if (!boundary[static_cast<std::size_t>(i)]) interior_max = std::max(interior_max, f.row(i).norm());
  }
  CHECK(fmax > 0);
  CHECK(interior_max <= 1e-12 * fmax);

  // Boundary prescribed to the field, no loads: the interior reproduces it exactly.
  for (const SolveMode mode : {SolveMode::Linear, SolveMode::Corotational}) {
    NodalLoad<double> load;
    load.forces.setZero(mesh.num_nodes(), 3);
    for (int i = 0; i < mesh.num_nodes(); ++i)
      if (boundary[static_cast<std::size_t>(i)]) load.fixed_nodes.push_back(i);
    load.fixed_displacements.resize(static_cast<Eigen::Index>(load.fixed_nodes.size()), 3);
    for (std::size_t k = 0; k < load.fixed_nodes.size(); ++k)
      load.fixed_displacements.row(static_cast<Eigen::Index>(k)) = exact.row(load.fixed_nodes[k]);
    SolveSettings settings;
    settings.mode = mode;
    settings.tolerance = 1e-14;
    Result<ImpactSolution<double>> sol = solve_impact(body.value(), load, settings);
    REQUIRE(sol.ok());
    const double err = (sol->displacements - exact).cwiseAbs().maxCoeff();
    // A homogeneous deformation is an exact solution of both models (constant stress is
    // divergence-free); corotational reaches it to its fixed-point tolerance.
    INFO("mode " << (mode == SolveMode::Linear ? "linear" : "corotational") << ", iterations " << sol->iterations);
    CHECK(err <= 1e-10 * exact.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("uniaxial bar: elongation and Poisson contraction equal the analytic values", "[fem][bar]") {
  const double L = 2.0, w = 0.3, h = 0.2, P = 1e5;  // m, m, m, N
  const Material mat{30e9, 0.2, 2400, 100};
  const TetMesh<double> mesh = test::box_mesh(10, 3, 2, L, w, h);
  Result<PreparedBody<double>> body = prepare_body(mesh, mat);
  REQUIRE(body.ok());
  // Self-equilibrated end tractions +-P/A, integrated exactly (a third of each face to its nodes).
  NodalLoad<double> load;
  load.forces.setZero(mesh.num_nodes(), 3);
  const auto& bf = body->mesh.boundary_faces;
  for (int f = 0; f < bf.rows(); ++f) {
    const Eigen::Vector3d a = mesh.nodes.row(bf(f, 0)).transpose(), b = mesh.nodes.row(bf(f, 1)).transpose(),
                          c = mesh.nodes.row(bf(f, 2)).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a) / 2;  // outward, |n| = area
    if (std::abs(n.normalized().x()) < 0.5) continue;
    const Eigen::Vector3d t = P / (w * h) * Eigen::Vector3d(n.x() > 0 ? 1 : -1, 0, 0);
    for (int k = 0; k < 3; ++k) load.forces.row(bf(f, k)) += (t * n.norm() / 3).transpose();
  }
  Result<ImpactSolution<double>> sol = solve_impact(body.value(), load);
  REQUIRE(sol.ok());
  const auto& u = sol->displacements;
  // The exact solution is affine, u = G X + t, with sym(G) = diag(eps_x, eps_t, eps_t); the 3-2-1
  // support adds an infinitesimal rigid rotation (the skew part of G), which carries no strain.
  const double eps_x = P / (w * h) / mat.youngs_modulus, eps_t = -mat.poisson_ratio * eps_x;
  const Eigen::Matrix3d G = body->elements.displacement_gradient(body->mesh, 0, u);
  double affine_err = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Eigen::Vector3d dX = (mesh.nodes.row(i) - mesh.nodes.row(0)).transpose();
    affine_err = std::max(affine_err, (Eigen::Vector3d((u.row(i) - u.row(0)).transpose()) - G * dX).norm());
  }
  CHECK(affine_err <= 1e-9 * eps_x * L);
  const Eigen::Matrix3d strain = 0.5 * (G + G.transpose());
  INFO("strain " << strain);
  CHECK(strain(0, 0) == Approx(eps_x).epsilon(1e-9));  // elongation P L / (E A) over the length L
  CHECK(strain(1, 1) == Approx(eps_t).epsilon(1e-9));  // Poisson contraction
  CHECK(strain(2, 2) == Approx(eps_t).epsilon(1e-9));
  CHECK(std::abs(strain(0, 1)) + std::abs(strain(0, 2)) + std::abs(strain(1, 2)) <= 1e-9 * eps_x);
  std::printf("uniaxial bar: eps_x %.12e (exact %.12e), eps_y %.12e (exact %.12e)\n", strain(0, 0), eps_x, strain(1, 1), eps_t);
  CHECK(sol->residual <= 1e-10);
}

TEST_CASE("lumped masses and exact mass properties of a box", "[fem][mass]") {
  const double a = 2.0, b = 1.0, c = 0.5, rho = 1500;
  TetMesh<double> mesh = test::box_mesh(4, 3, 2, a, b, c);
  mesh.nodes.rowwise() += Eigen::RowVector3d(10, -5, 3);  // away from the origin
  const Material mat{1e9, 0.3, rho, 1};
  Result<TetElements<double>> e = compute_tet_elements(mesh, mat);
  REQUIRE(e.ok());
  const double m = rho * a * b * c;
  CHECK(lumped_masses(mesh, e.value(), rho).sum() == Approx(m).epsilon(1e-12));
  const MassProperties<double> mp = mass_properties(mesh, rho);
  CHECK(mp.mass == Approx(m).epsilon(1e-12));
  CHECK((mp.center - Eigen::Vector3d(10 + a / 2, -5 + b / 2, 3 + c / 2)).norm() < 1e-12);
  const Eigen::Vector3d I_exact(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12);
  CHECK((mp.inertia.diagonal() - I_exact).norm() <= 1e-10 * I_exact.norm());
  CHECK((mp.inertia - Eigen::Matrix3d(mp.inertia.diagonal().asDiagonal())).norm() <= 1e-10 * I_exact.norm());
}
