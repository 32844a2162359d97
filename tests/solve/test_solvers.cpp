// Sparse solver backends agree with each other; the factory resolves Auto and float.
#include <catch2/catch.hpp>
#include <cstdio>
#include <random>

#include "fem/box_mesh.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/solve/make_linear_solver.hpp"
#include "fracture/solve/pcg_solver.hpp"

using namespace fracture;

namespace {
ImpactInput corner_impact() {
  ImpactInput in;
  Contact c;
  c.point = Eigen::Vector3d(0.9, 0.1, 0.5);
  c.impulse = Eigen::Vector3d(-0.2, 0.1, -1.5);
  in.contacts = {c};
  in.body_velocity = Eigen::Vector3d(0, 0, 2);
  return in;
}
}  // namespace

TEST_CASE("solver backends agree on the support system", "[solve]") {
  const TetMesh<double> mesh = test::box_mesh(6, 4, 3, 1.0, 0.6, 0.5);
  Result<PreparedBody<double>> body = prepare_body(mesh, materials::concrete(), PrepareSettings{{SolverBackend::EigenLdlt, {}}, {-1, -1, -1}, true});
  REQUIRE(body.ok());
  const auto& K = *body->system.stiffness;
  std::mt19937 rng(1);
  std::normal_distribution<double> n;
  Eigen::VectorXd rhs(K.rows());
  for (int i = 0; i < rhs.size(); ++i) rhs(i) = n(rng);
  Eigen::VectorXd reference;
  REQUIRE(body->system.solver->solve(rhs, reference).ok());
  CHECK(detail::relative_residual<double>(K, rhs, reference) < 1e-12);

  std::vector<SolverBackend> backends = {SolverBackend::Pcg};
  if (cholmod_available()) backends.push_back(SolverBackend::Cholmod);
  for (const SolverBackend b : backends) {
    SolverSettings s;
    s.backend = b;
    s.pcg.tolerance = 1e-13;
    Result<std::unique_ptr<LinearSolver<double>>> solver = make_linear_solver<double>(s);
    REQUIRE(solver.ok());
    CHECK(solver.value()->backend() == b);
    REQUIRE(solver.value()->compute(K).ok());
    Eigen::VectorXd x;
    LinearSolveReport rep;
    REQUIRE(solver.value()->solve(rhs, x, &rep).ok());
    std::printf("%s: %d iteration(s), difference to LDLT %.2e\n", to_string(b), rep.iterations, (x - reference).norm() / reference.norm());
    CHECK((x - reference).norm() <= 1e-9 * reference.norm());
  }
  // PCG preconditioned by the factorization of the same matrix: one iteration.
  PcgSolver<double> pre(body->system.solver.get(), PcgSettings{1e-12, 10});
  REQUIRE(pre.compute(K).ok());
  Eigen::VectorXd x;
  LinearSolveReport rep;
  REQUIRE(pre.solve(rhs, x, &rep).ok());
  CHECK(rep.iterations <= 2);
  CHECK((x - reference).norm() <= 1e-10 * reference.norm());
  // A PCG that cannot converge in its budget says so.
  PcgSolver<double> starved(PcgSettings{1e-14, 3});
  REQUIRE(starved.compute(K).ok());
  Status st = starved.solve(rhs, x, &rep);
  CHECK(st.error().code == ErrorCode::NotConverged);
}

TEST_CASE("every backend gives the same impact energy, linear and corotational", "[solve]") {
  const TetMesh<double> mesh = test::box_mesh(6, 4, 3, 1.0, 0.6, 0.5);
  std::vector<SolverBackend> backends = {SolverBackend::EigenLdlt, SolverBackend::Pcg};
  if (cholmod_available()) backends.push_back(SolverBackend::Cholmod);
  for (const SolveMode mode : {SolveMode::Linear, SolveMode::Corotational}) {
    double reference = 0;
    for (const SolverBackend b : backends) {
      PrepareSettings ps;
      ps.solver.backend = b;
      ps.solver.pcg.tolerance = 1e-13;
      Result<PreparedBody<double>> body = prepare_body(mesh, materials::glass(), ps);
      REQUIRE(body.ok());
      CHECK(body->system.solver->backend() == b);
      Result<ImpactLoad<double>> load = make_impact_load(body.value(), corner_impact());
      REQUIRE(load.ok());
      SolveSettings s;
      s.mode = mode;
      s.tolerance = 1e-14;
      Result<ImpactSolution<double>> sol = solve_impact(body.value(), load->load, s);
      REQUIRE(sol.ok());
      CHECK(sol->converged);
      const double E = strain_energy(body.value(), sol.value())->total;
      std::printf("%s / %s: E = %.12e J, %d iteration(s)\n", to_string(b), mode == SolveMode::Linear ? "linear" : "corotational", E, sol->iterations);
      if (reference == 0) reference = E;
      CHECK(std::abs(E - reference) <= 1e-9 * reference);
    }
  }
}

TEST_CASE("the factory: Auto picks CHOLMOD when compiled in, float falls back to Eigen", "[solve]") {
  CHECK(resolve_backend<double>(SolverBackend::Auto) == (cholmod_available() ? SolverBackend::Cholmod : SolverBackend::EigenLdlt));
  CHECK(resolve_backend<float>(SolverBackend::Auto) == SolverBackend::EigenLdlt);
  CHECK(resolve_backend<float>(SolverBackend::Cholmod) == SolverBackend::EigenLdlt);
  if (!cholmod_available()) {
    SolverSettings s;
    s.backend = SolverBackend::Cholmod;
    CHECK(make_linear_solver<double>(s).error().code == ErrorCode::InvalidArgument);
  }
  CHECK(solver_backend_by_name("eigen-ldlt").value() == SolverBackend::EigenLdlt);
  CHECK_FALSE(solver_backend_by_name("mumps").ok());

  // A float body (CHOLMOD requested: Eigen used) agrees with double to float precision.
  const TetMesh<double> mesh = test::box_mesh(4, 3, 3, 1.0, 0.6, 0.5);
  TetMesh<float> fmesh;
  fmesh.nodes = mesh.nodes.cast<float>();
  fmesh.tets = mesh.tets;
  fmesh.update_topology();
  PrepareSettings ps;
  ps.solver.backend = SolverBackend::Cholmod;
  Result<PreparedBody<float>> fbody = prepare_body(fmesh, materials::glass(), ps);
  REQUIRE(fbody.ok());
  CHECK(fbody->system.solver->backend() == SolverBackend::EigenLdlt);
  Result<PreparedBody<double>> dbody = prepare_body(mesh, materials::glass());
  REQUIRE(dbody.ok());
  Result<ImpactLoad<float>> fl = make_impact_load(fbody.value(), corner_impact());
  Result<ImpactLoad<double>> dl = make_impact_load(dbody.value(), corner_impact());
  REQUIRE(fl.ok());
  REQUIRE(dl.ok());
  for (const SolveMode mode : {SolveMode::Linear, SolveMode::Corotational}) {
    SolveSettings s;
    s.mode = mode;
    s.tolerance = 1e-6;  // float cannot resolve 1e-10 of the body size
    Result<ImpactSolution<float>> fs = solve_impact(fbody.value(), fl->load, s);
    Result<ImpactSolution<double>> ds = solve_impact(dbody.value(), dl->load, s);
    REQUIRE(fs.ok());
    REQUIRE(ds.ok());
    const double Ef = strain_energy(fbody.value(), fs.value())->total, Ed = strain_energy(dbody.value(), ds.value())->total;
    // Float factorizations of a stiffness with condition number ~1e6 lose most of float's
    // precision: about 1 % here. FEM in float is possible, double is the default for this reason.
    std::printf("float body: E = %.6e J, double %.6e J (%s)\n", Ef, Ed, mode == SolveMode::Linear ? "linear" : "corotational");
    CHECK(Ef == Approx(Ed).epsilon(3e-2));
  }
}
