// Quasi-static solve: finite-difference checks, corotational invariance (and the linear
// artifact), inertia relief, support independence, fixed-node boundary conditions.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "fem/box_mesh.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/elastic_forces.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"

using namespace fracture;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

Matrix3d rotation(double angle, const Vector3d& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

double energy_at(const PreparedBody<double>& body, const NodalMatrix<double>& x, bool corot) {
  std::vector<Matrix3d> R;
  std::vector<char> inv;
  const NodalMatrix<double> u = x - body.mesh.nodes;
  if (corot) tet_rotations(body.mesh, body.elements, u, R, inv);
  Result<StrainEnergy<double>> e = strain_energy(body.mesh, body.elements, NodalMatrix<double>(x - body.mesh.nodes), corot ? &R : nullptr);
  REQUIRE(e.ok());
  return e->total;
}

NodalMatrix<double> forces_at(const PreparedBody<double>& body, const NodalMatrix<double>& x, bool corot) {
  std::vector<Matrix3d> R;
  std::vector<char> inv;
  const NodalMatrix<double> u = x - body.mesh.nodes;
  if (corot) tet_rotations(body.mesh, body.elements, u, R, inv);
  NodalMatrix<double> f;
  elastic_forces(body.mesh, body.elements, u, corot ? &R : nullptr, f);
  return f;
}

// An oblique, off-centre impact on the top face of a box body, with two contacts.
ImpactInput box_impact(double scale = 1.0) {
  ImpactInput in;
  Contact a;
  a.point = Vector3d(0.31, 0.22, 0.5);
  a.impulse = scale * Vector3d(0.3, -0.1, -2.0);
  Contact b;
  b.point = Vector3d(0.62, 0.35, 0.5);
  b.impulse = scale * Vector3d(-0.1, 0.2, -1.0);
  in.contacts = {a, b};
  in.body_velocity = Vector3d(0, 0, 3.0);
  in.flat_counterpart = false;  // a small counterpart: the two points as given
  return in;
}

}  // namespace

TEST_CASE("finite differences: elastic forces are the gradient of the strain energy", "[fem][fd]") {
  const TetMesh<double> mesh = test::box_mesh(3, 2, 2, 1.0, 0.7, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, Material{1e6, 0.3, 1000, 1});
  REQUIRE(body.ok());
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  // A deformed state: rotated by 40 degrees, stretched a few per cent, nodes jittered.
  const Matrix3d Q = rotation(0.7, Vector3d(1, 2, -1));
  Matrix3d S = Matrix3d::Identity();
  S(0, 0) = 1.03, S(1, 2) = S(2, 1) = 0.02;
  NodalMatrix<double> x(mesh.num_nodes(), 3);
  for (int i = 0; i < mesh.num_nodes(); ++i)
    x.row(i) = (Q * S * mesh.nodes.row(i).transpose() + 0.005 * Vector3d(u(rng), u(rng), u(rng))).transpose();
  NodalMatrix<double> d(mesh.num_nodes(), 3);
  for (int i = 0; i < d.size(); ++i) d.data()[i] = u(rng);
  const double h = 1e-6;
  for (const bool corot : {false, true}) {
    const NodalMatrix<double> f = forces_at(body.value(), x, corot);
    const double directional = (f.array() * d.array()).sum();
    const double fd = (energy_at(body.value(), x + h * d, corot) - energy_at(body.value(), x - h * d, corot)) / (2 * h);
    INFO((corot ? "corotational" : "linear") << ": f.d = " << directional << ", FD = " << fd);
    CHECK(std::abs(fd - directional) <= 1e-6 * std::abs(directional));
  }
}

TEST_CASE("finite differences: the stiffness is the derivative of the forces (and K' is not, off rest)", "[fem][fd]") {
  const TetMesh<double> mesh = test::box_mesh(3, 2, 2, 1.0, 0.7, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, Material{1e6, 0.3, 1000, 1});
  REQUIRE(body.ok());
  const int N = mesh.num_nodes();
  const DofMap<double> all = make_fixed_dof_map<double>(N, {});
  const StiffnessAssembler<double> assembler(mesh, all);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  NodalMatrix<double> d(N, 3);
  for (int i = 0; i < d.size(); ++i) d.data()[i] = u(rng);
  const Eigen::Map<const Eigen::VectorXd> dv(d.data(), 3 * N);  // node-major = unknown order for `all`
  const double h = 1e-6;

  auto fd_jacobian = [&](const NodalMatrix<double>& x, bool corot) {
    const NodalMatrix<double> df = (forces_at(body.value(), x + h * d, corot) - forces_at(body.value(), x - h * d, corot)) / (2 * h);
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(df.data(), 3 * N));
  };
  auto stiffness_times_d = [&](const std::vector<Matrix3d>* R) {
    Eigen::SparseMatrix<double> K = assembler.pattern();
    assembler.assemble(mesh, body->elements, all, R, K);
    return Eigen::VectorXd(K.selfadjointView<Eigen::Lower>() * dv);
  };

  // Linear: K is the exact Jacobian everywhere.
  NodalMatrix<double> x = mesh.nodes;
  for (int i = 0; i < N; ++i) x.row(i) += 0.01 * Vector3d(u(rng), u(rng), u(rng)).transpose();
  const Eigen::VectorXd Kd = stiffness_times_d(nullptr);
  CHECK((fd_jacobian(x, false) - Kd).norm() <= 1e-7 * Kd.norm());

  // Corotational at a rigidly rotated rest shape: K' = R K R^T is the exact tangent.
  const Matrix3d Q = rotation(1.1, Vector3d(0.2, 1, 0.4));
  NodalMatrix<double> xr(N, 3);
  for (int i = 0; i < N; ++i) xr.row(i) = (Q * mesh.nodes.row(i).transpose()).transpose();
  std::vector<Matrix3d> R(static_cast<std::size_t>(mesh.num_tets()), Q);
  const Eigen::VectorXd KRd = stiffness_times_d(&R);
  CHECK((fd_jacobian(xr, true) - KRd).norm() <= 1e-6 * KRd.norm());

  // Strained and rotated: K' = sum R K_e R^T leaves out dR/dx, so it is not the tangent. The
  // mismatch is of the order of the strain: the reason the corotational solve is a fixed-point
  // scheme, not Newton.
  Matrix3d S = Matrix3d::Identity();
  S(0, 0) = 1.05;
  S(0, 1) = S(1, 0) = 0.03;
  NodalMatrix<double> xs(N, 3);
  for (int i = 0; i < N; ++i) xs.row(i) = (Q * S * mesh.nodes.row(i).transpose()).transpose();
  std::vector<char> inv;
  tet_rotations(mesh, body->elements, NodalMatrix<double>(xs - mesh.nodes), R, inv);
  const Eigen::VectorXd KSd = stiffness_times_d(&R);
  const double mismatch = (fd_jacobian(xs, true) - KSd).norm() / KSd.norm();
  std::printf("corotational K' vs tangent at 5%% strain: relative mismatch %.3e\n", mismatch);
  CHECK(mismatch > 1e-3);
  CHECK(mismatch < 0.5);
}

TEST_CASE("corotational: a rigidly rotated body has zero force and energy - linear does not", "[fem][corotational]") {
  const TetMesh<double> mesh = test::box_mesh(3, 3, 2, 1.0, 0.8, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, Material{1e9, 0.25, 1000, 1});
  REQUIRE(body.ok());
  const Matrix3d Q = rotation(0.6, Vector3d(1, -1, 2));
  NodalMatrix<double> x(mesh.num_nodes(), 3);
  for (int i = 0; i < mesh.num_nodes(); ++i) x.row(i) = (Q * mesh.nodes.row(i).transpose() + Vector3d(3, -2, 1)).transpose();
  const NodalMatrix<double> f_lin = forces_at(body.value(), x, false), f_cor = forces_at(body.value(), x, true);
  const double E_lin = energy_at(body.value(), x, false), E_cor = energy_at(body.value(), x, true);
  std::printf("rigid rotation of 34 deg: linear energy %.6e J, max force %.6e N; corotational %.3e J, %.3e N\n", E_lin, f_lin.cwiseAbs().maxCoeff(),
              E_cor, f_cor.cwiseAbs().maxCoeff());
  CHECK(f_cor.cwiseAbs().maxCoeff() <= 1e-12 * f_lin.cwiseAbs().maxCoeff());
  CHECK(std::abs(E_cor) <= 1e-20 * E_lin);
  // The linear artifact: a rigid motion costs energy of the order E (1 - cos θ)^2 V.
  const double theta = 0.6, scale = 1e9 * std::pow(1 - std::cos(theta), 2) * 0.4;
  CHECK(E_lin > 0.01 * scale);
}

TEST_CASE("corotational: the same impact on a rotated body gives the same energy - linear fails visibly", "[fem][corotational]") {
  const TetMesh<double> mesh = test::box_mesh(4, 4, 3, 1.0, 0.6, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, Material{2e6, 0.3, 800, 1});
  REQUIRE(body.ok());
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), box_impact(0.5));
  REQUIRE(load.ok());
  const Matrix3d Q = rotation(1.9, Vector3d(0.3, 1.0, -0.6));
  NodalLoad<double> rotated = load->load;
  for (int i = 0; i < mesh.num_nodes(); ++i) rotated.forces.row(i) = (Q * load->load.forces.row(i).transpose()).transpose();

  SolveSettings s;
  s.mode = SolveMode::Corotational;
  s.tolerance = 1e-14;
  s.max_iterations = 60;
  Result<ImpactSolution<double>> a = solve_impact(body.value(), load->load, s);
  s.body_rotation = Q;
  Result<ImpactSolution<double>> b = solve_impact(body.value(), rotated, s);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->converged);
  CHECK(b->converged);
  const double Ea = strain_energy(body.value(), a.value())->total, Eb = strain_energy(body.value(), b.value())->total;
  const double umax = a->displacements.cwiseAbs().maxCoeff();
  std::printf("corotational: E = %.12e J (rest frame, %d it), %.12e J (rotated 109 deg, %d it), rel diff %.2e; max |u| %.3e m\n", Ea, a->iterations,
              Eb, b->iterations, std::abs(Ea - Eb) / Ea, umax);
  CHECK(std::abs(Ea - Eb) <= 1e-9 * Ea);
  // The deformed shape is the rotated one.
  const Vector3d c = body->mass.center;
  double shape_err = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Vector3d xa = mesh.nodes.row(i).transpose() + a->displacements.row(i).transpose();
    const Vector3d xb = mesh.nodes.row(i).transpose() + b->displacements.row(i).transpose();
    shape_err = std::max(shape_err, (xb - c - Q * (xa - c)).norm());
  }
  CHECK(shape_err <= 1e-9 * umax);

  // Linear mode: the rotation becomes a displacement with spurious strain (and the rest-frame
  // stiffness sees the loads in the wrong frame): the energy is wrong by orders of magnitude.
  SolveSettings lin;
  Result<ImpactSolution<double>> la = solve_impact(body.value(), load->load, lin);
  lin.body_rotation = Q;
  Result<ImpactSolution<double>> lb = solve_impact(body.value(), rotated, lin);
  REQUIRE(la.ok());
  REQUIRE(lb.ok());
  const double La = strain_energy(body.value(), la.value())->total, Lb = strain_energy(body.value(), lb.value())->total;
  double linear_shape_err = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Vector3d xa = mesh.nodes.row(i).transpose() + la->displacements.row(i).transpose();
    const Vector3d xb = mesh.nodes.row(i).transpose() + lb->displacements.row(i).transpose();
    linear_shape_err = std::max(linear_shape_err, (xb - c - Q * (xa - c)).norm());
  }
  std::printf("linear: E = %.6e J (rest frame), %.6e J (rotated): ratio %.3e; deformed shape off by %.3e m (body size %.2f m)\n", La, Lb, Lb / La,
              linear_shape_err, body->size);
  CHECK(std::abs(La - Ea) <= 0.05 * Ea);  // in the rest frame, at these strains, linear is close
  // The artifact: the statically determinate support lets the linear model absorb the rotation
  // as an infinitesimal rigid motion (no linear strain), so the body is grossly distorted and it
  // meets the loads in the wrong frame: the energy is off by a large factor.
  CHECK(std::abs(Lb - La) > 1.0 * La);
  CHECK(linear_shape_err > 0.1 * body->size);
}

TEST_CASE("inertia relief: the load is self-equilibrated and the support carries nothing", "[fem][inertia_relief]") {
  const TetMesh<double> mesh = test::box_mesh(5, 4, 3, 1.0, 0.6, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, materials::marble());
  REQUIRE(body.ok());
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), box_impact());
  REQUIRE(load.ok());
  std::printf("inertia relief: net force %.2e, net moment %.2e (relative)\n", load->net_force_rel, load->net_moment_rel);
  CHECK(load->net_force_rel <= 1e-12);
  CHECK(load->net_moment_rel <= 1e-12);
  CHECK(load->applied_force.norm() > 0);
  CHECK(load->rigid_acceleration.isApprox(load->applied_force / body->mass.mass));
  for (const SolveMode mode : {SolveMode::Linear, SolveMode::Corotational}) {
    SolveSettings s;
    s.mode = mode;
    Result<ImpactSolution<double>> sol = solve_impact(body.value(), load->load, s);
    REQUIRE(sol.ok());
    CHECK(sol->converged);
    CHECK(sol->residual <= 1e-8);  // includes the support nodes' components that are unknowns
    // Reactions at the support: f_int - f_ext at the support nodes, relative to the load.
    NodalMatrix<double> f;
    elastic_forces(body->mesh, body->elements, sol->displacements, mode == SolveMode::Corotational ? &sol->rotations : nullptr, f);
    double reaction = 0;
    for (const int n : body->support.nodes) reaction = std::max(reaction, (f.row(n) - load->load.forces.row(n)).norm());
    const double fmax = load->load.forces.rowwise().norm().maxCoeff();
    INFO("reaction " << reaction << " N, largest nodal load " << fmax << " N");
    CHECK(reaction <= (mode == SolveMode::Linear ? 1e-12 : 1e-5) * fmax);
  }
}

TEST_CASE("inertia relief: the stress does not depend on the 3-2-1 support chosen", "[fem][inertia_relief]") {
  const TetMesh<double> mesh = test::box_mesh(5, 4, 3, 1.0, 0.6, 0.5);
  PrepareSettings s1, s2;
  s2.support_nodes = {7, 100, 55};
  Result<PreparedBody<double>> b1 = prepare_body(mesh, materials::glass(), s1);
  Result<PreparedBody<double>> b2 = prepare_body(mesh, materials::glass(), s2);
  REQUIRE(b1.ok());
  REQUIRE(b2.ok());
  REQUIRE(b1->support.nodes != b2->support.nodes);
  Result<ImpactLoad<double>> load = make_impact_load(b1.value(), box_impact());
  REQUIRE(load.ok());
  for (const SolveMode mode : {SolveMode::Linear, SolveMode::Corotational}) {
    SolveSettings s;
    s.mode = mode;
    s.tolerance = 1e-14;
    Result<ImpactSolution<double>> u1 = solve_impact(b1.value(), load->load, s);
    Result<ImpactSolution<double>> u2 = solve_impact(b2.value(), load->load, s);
    REQUIRE(u1.ok());
    REQUIRE(u2.ok());
    const auto e1 = strain_energy(b1.value(), u1.value()), e2 = strain_energy(b2.value(), u2.value());
    double diff = 0, top = 0;
    for (int t = 0; t < mesh.num_tets(); ++t) {
      diff = std::max(diff, (e1->stress[static_cast<std::size_t>(t)] - e2->stress[static_cast<std::size_t>(t)]).norm());
      top = std::max(top, e1->stress[static_cast<std::size_t>(t)].norm());
    }
    std::printf("%s: stress difference between supports %.3e (relative), energies %.12e / %.12e J\n",
                mode == SolveMode::Linear ? "linear" : "corotational", diff / top, e1->total, e2->total);
    // Linear: exact (self-equilibrated load). Corotational: the load is equilibrated in the rest
    // shape, not in the deformed one, so the support carries a reaction of the order of strain x
    // load; the difference is of that order.
    CHECK(diff <= (mode == SolveMode::Linear ? 1e-9 : 1e-4) * top);
  }
}

TEST_CASE("LocalRadius: nodes beyond r_coll fixed - too few fixed nodes is an error", "[fem][local_radius]") {
  const TetMesh<double> mesh = test::box_mesh(5, 4, 3, 1.0, 0.6, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, materials::glass());
  REQUIRE(body.ok());
  ImpactLoadSettings ls;
  ls.boundary = BoundaryCondition::LocalRadius;
  ls.local_radius = 10.0;
  Result<ImpactLoad<double>> none = make_impact_load(body.value(), box_impact(), ls);
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().code == ErrorCode::InvalidArgument);
  CHECK(none.error().message.find("non-collinear") != std::string::npos);
  ls.local_radius = 0;
  CHECK_FALSE(make_impact_load(body.value(), box_impact(), ls).ok());

  double previous = 0;
  for (const double r : {0.4, 0.55}) {
    ls.local_radius = r;
    Result<ImpactLoad<double>> load = make_impact_load(body.value(), box_impact(), ls);
    REQUIRE(load.ok());
    CHECK(load->load.fixed_nodes.size() >= 3);
    Result<ImpactSolution<double>> sol = solve_impact(body.value(), load->load);
    REQUIRE(sol.ok());
    CHECK(sol->ms_system > 0);  // its own factorization
    for (const int n : load->load.fixed_nodes) CHECK(sol->displacements.row(n).norm() == 0);
    const double E = strain_energy(body.value(), sol.value())->total;
    std::printf("LocalRadius r_coll = %.2f m: %zu fixed nodes, E = %.6e J\n", r, load->load.fixed_nodes.size(), E);
    CHECK(E > 0);
    if (previous > 0) CHECK(std::abs(E - previous) > 1e-3 * previous);  // the energy depends on r_coll
    previous = E;
  }
}

TEST_CASE("solve_impact and prepare_body reject bad input with clear errors", "[fem][errors]") {
  const TetMesh<double> mesh = test::box_mesh(2, 2, 2, 1.0, 1.0, 1.0);
  Result<PreparedBody<double>> body = prepare_body(mesh, materials::glass());
  REQUIRE(body.ok());
  NodalLoad<double> load;
  load.forces.setZero(3, 3);
  CHECK(solve_impact(body.value(), load).error().code == ErrorCode::InvalidArgument);
  load.forces.setZero(mesh.num_nodes(), 3);
  load.forces(0, 0) = std::nan("");
  CHECK(solve_impact(body.value(), load).error().code == ErrorCode::NonFiniteValue);
  load.forces.setZero(mesh.num_nodes(), 3);
  load.fixed_nodes = {0, 1, 2};  // collinear: the x axis
  Result<ImpactSolution<double>> collinear = solve_impact(body.value(), load);
  REQUIRE_FALSE(collinear.ok());
  CHECK(collinear.error().message.find("non-collinear") != std::string::npos);
  load.fixed_nodes = {0, 1, 9999};
  CHECK(solve_impact(body.value(), load).error().code == ErrorCode::IndexOutOfRange);
  load.fixed_nodes.clear();
  SolveSettings s;
  s.body_rotation = 2 * Matrix3d::Identity();
  CHECK(solve_impact(body.value(), load, s).error().code == ErrorCode::InvalidArgument);

  // Two face-disconnected boxes in one mesh.
  TetMesh<double> two = mesh;
  const int N = mesh.num_nodes();
  two.nodes.conservativeResize(2 * N, 3);
  two.nodes.bottomRows(N) = mesh.nodes.rowwise() + Eigen::RowVector3d(5, 0, 0);
  two.tets.conservativeResize(2 * mesh.num_tets(), 4);
  two.tets.bottomRows(mesh.num_tets()) = mesh.tets.array() + N;
  two.update_topology();
  Result<PreparedBody<double>> split = prepare_body(two, materials::glass());
  REQUIRE_FALSE(split.ok());
  CHECK(split.error().message.find("2 face-connected components") != std::string::npos);
  // A zero-volume (flat) tet.
  TetMesh<double> flat = mesh;
  flat.nodes.row(flat.tets(0, 3)) = flat.nodes.row(flat.tets(0, 0));
  CHECK(prepare_body(flat, materials::glass()).error().code == ErrorCode::DegenerateElement);
  Material bad = materials::glass();
  bad.density = 0;
  CHECK(prepare_body(mesh, bad).error().message.find("density") != std::string::npos);
}

TEST_CASE("corotational non-convergence is reported, not hidden", "[fem][corotational]") {
  // A soft cantilever under a large tip load: large rotations need many fixed-point iterations.
  const TetMesh<double> mesh = test::box_mesh(10, 2, 2, 1.0, 0.1, 0.1);
  Result<PreparedBody<double>> body = prepare_body(mesh, Material{1e6, 0.3, 1000, 1});
  REQUIRE(body.ok());
  NodalLoad<double> load;
  load.forces.setZero(mesh.num_nodes(), 3);
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    if (mesh.nodes(i, 0) == 0) load.fixed_nodes.push_back(i);
    if (mesh.nodes(i, 0) == 1.0) load.forces(i, 2) = -2.0;
  }
  SolveSettings s;
  s.mode = SolveMode::Corotational;
  s.max_iterations = 2;
  Result<ImpactSolution<double>> sol = solve_impact(body.value(), load, s);
  REQUIRE(sol.ok());
  CHECK_FALSE(sol->converged);
  CHECK(sol->iterations == 2);
  CHECK(sol->residual > 1e-3);
  s.max_iterations = 200;
  s.inner = CorotationalInnerSolve::Refactorize;
  Result<ImpactSolution<double>> more = solve_impact(body.value(), load, s);
  REQUIRE(more.ok());
  std::printf("large-rotation cantilever: %d fixed-point iterations (refactorized), residual %.2e, tip deflection %.3f m\n", more->iterations,
              more->residual, -more->displacements.col(2).minCoeff());
  CHECK(more->converged);
  CHECK(more->residual < 1e-6);
}
