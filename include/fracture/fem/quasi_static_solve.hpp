#pragma once
// solve_impact: the quasi-static displacement of a body under a nodal load (SPEC §2), linear
// or warped-stiffness (corotational) by fixed-point re-linearization.

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/constrained_system.hpp"
#include "fracture/fem/elastic_forces.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/solve/pcg_solver.hpp"

namespace fracture {

/// Element model of the solve.
enum class SolveMode {
  Linear,        ///< small-strain linear elasticity, R_e = I: one solve with the pre-factored matrix
  Corotational,  ///< warped stiffness f_e = R_e K_e (R_e^T x_e - X_e) (Müller & Gross 2004), fixed-point iterations
};

/// "linear" or "corotational".
inline const char* to_string(SolveMode mode) { return mode == SolveMode::Linear ? "linear" : "corotational"; }

/// Parses "linear" or "corotational" (also "corot").
inline Result<SolveMode> solve_mode_by_name(const std::string& name) {
  if (name == "linear") return SolveMode::Linear;
  if (name == "corotational" || name == "corot") return SolveMode::Corotational;
  return Error{ErrorCode::InvalidArgument, "unknown solve mode '" + name + "' (known: linear, corotational)"};
}

/// How each corotational iteration solves K'(x_k) x_{k+1} = f_ext - f0'(x_k).
enum class CorotationalInnerSolve {
  PcgPrefactored,  ///< conjugate gradients on K', preconditioned by the pre-factored linear K0 (default; Jacobi on the assembled K' for the Pcg
                   ///< backend)
  Refactorize,     ///< factor K' anew each iteration with the body's backend (exact inner solves; costs a factorization each)
};

/// Settings of solve_impact.
struct SolveSettings {
  SolveMode mode = SolveMode::Linear;
  /// Corotational stop: max_i |x_{k+1,i} - x_{k,i}| <= tolerance · body size (dimensionless; body
  /// size = bounding-box diagonal). On bench_fem's impact (a 1 m fall of spot on its side, max |u|
  /// ~ 5e-4 size) the defaults stop after 3 iterations with the strain energy within 1e-7 of the
  /// converged value.
  double tolerance = 1e-8;
  int max_iterations = 30;  ///< corotational fixed-point iterations before giving up (reported as not converged)
  CorotationalInnerSolve inner = CorotationalInnerSolve::PcgPrefactored;
  double inner_tolerance = 3e-3;  ///< PcgPrefactored: relative residual reduction of each inner solve (the outer rate is at least this)
  int max_inner_iterations = 50;  ///< PcgPrefactored: CG iterations per inner solve
  /// Orientation of the body in the frame of the forces (rotation about its centre of mass): the
  /// solution is then the deformation of the body so oriented. Identity (the default, and what an
  /// engine adapter should use after transforming contacts into body coordinates) means the forces
  /// are in the rest frame. Only the corotational model is invariant under this rotation.
  Eigen::Matrix3d body_rotation = Eigen::Matrix3d::Identity();
  bool compute_residual = true;  ///< Linear: measure the final equilibrium residual (one more force pass; Corotational always has it)
};

/// The displacement of a body and how it was obtained.
template <class Scalar = double>
struct ImpactSolution {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  NodalMatrix<Scalar> displacements;  ///< #N by 3: u = x - X (m), in the frame of the forces
  std::vector<Matrix3> rotations;     ///< #T element rotations R_e (identity in Linear mode)
  std::vector<char> inverted;         ///< #T: 1 where det F_e <= 0 at the solution
  int inverted_count = 0;             ///< number of inverted tets
  SolveMode mode = SolveMode::Linear;
  int iterations = 0;        ///< fixed-point iterations (1 in Linear mode): a fixed-point scheme, not Newton (K' is not the tangent)
  int inner_iterations = 0;  ///< CG iterations summed over the corotational iterations (0 when none ran)
  double residual = 0;       ///< ||f_ext - f_int(x)|| / ||f_ext|| over the unknowns (2-norms), if computed
  double last_step = 0;      ///< max nodal |x_k - x_{k-1}| of the last iteration (m)
  bool converged = false;    ///< Linear: the solve succeeded; Corotational: the step tolerance was met
  double ms_system = 0;      ///< assembling and factoring an impact-specific system (fixed nodes), else 0
  double ms_total = 0;       ///< all of solve_impact (ms)
};

namespace detail {

template <class Scalar>
struct Frame {
  const DofMap<Scalar>* dofs;
  Eigen::Matrix<Scalar, 3, 3> Q;  // global rotation of the unknowns' frame

  // (Q B_i)^T r_i for the free components of every node.
  void gather(const NodalMatrix<Scalar>& r, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& out) const {
    out.setZero(dofs->num_free);
    for (int i = 0; i < r.rows(); ++i) {
      Eigen::Matrix<Scalar, 3, 1> v = Q.transpose() * r.row(i).transpose();
      if (const auto* B = dofs->basis(i)) v = B->transpose() * v;
      for (int k = 0; k < 3; ++k)
        if (const int d = dofs->index(3 * i + k); d >= 0) out(d) = v(k);
    }
  }
  // u_i += Q B_i δ_i; returns max_i |Q B_i δ_i|.
  Scalar scatter_add(const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& delta, NodalMatrix<Scalar>& u) const {
    Scalar step = 0;
    for (int i = 0; i < u.rows(); ++i) {
      Eigen::Matrix<Scalar, 3, 1> v = Eigen::Matrix<Scalar, 3, 1>::Zero();
      bool any = false;
      for (int k = 0; k < 3; ++k)
        if (const int d = dofs->index(3 * i + k); d >= 0) v(k) = delta(d), any = true;
      if (!any) continue;
      if (const auto* B = dofs->basis(i)) v = *B * v;
      v = Q * v;
      u.row(i) += v.transpose();
      step = std::max(step, v.norm());
    }
    return step;
  }
};

// Preconditioned CG (detail::conjugate_gradient) from x = 0 with the operator `apply`
// (q = A p, here K' without assembling it) and the pre-factored solver `M` as preconditioner.
template <class Scalar, class Apply>
Status preconditioned_cg(Apply&& apply, const LinearSolver<Scalar>& M, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b,
                         Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& x, double tolerance, int max_iterations, LinearSolveReport& report) {
  report = LinearSolveReport{};
  x.setZero(b.size());
  const Scalar bnorm = b.norm();
  if (!(bnorm > Scalar(0))) return {};
  auto precondition = [&M](const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& r, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& z) { return M.solve(r, z); };
  return conjugate_gradient<Scalar>(apply, precondition, b, bnorm, x, tolerance, max_iterations, report,
                                    "corotational CG: breakdown (p^T K' p <= 0): K' not positive definite");
}

}  // namespace detail

namespace detail {

// The load and settings solve_impact is given, checked.
template <class Scalar>
Status check_solve_inputs(const PreparedBody<Scalar>& body, const NodalLoad<Scalar>& load, const SolveSettings& settings) {
  const int N = body.mesh.num_nodes();
  if (load.forces.rows() != N) return Error{ErrorCode::InvalidArgument, "solve_impact: forces must be #N by 3 (" + std::to_string(N) + " nodes)"};
  if (!load.forces.allFinite()) return Error{ErrorCode::NonFiniteValue, "solve_impact: forces contain NaN or Inf"};
  if (!(settings.tolerance > 0) || !(settings.max_iterations >= 1) || !(settings.inner_tolerance > 0) || !(settings.max_inner_iterations >= 1))
    return Error{ErrorCode::InvalidArgument, "solve_impact: tolerances must be > 0 and iteration caps >= 1"};
  const Eigen::Matrix3d Q = settings.body_rotation;
  if (!Q.allFinite() || (Q.transpose() * Q - Eigen::Matrix3d::Identity()).norm() > 1e-9 || Q.determinant() < 0)
    return Error{ErrorCode::InvalidArgument, "solve_impact: body_rotation is not a rotation matrix"};
  if (load.fixed_displacements.size() != 0 &&
      (load.fixed_displacements.rows() != static_cast<Eigen::Index>(load.fixed_nodes.size()) || load.fixed_nodes.empty()))
    return Error{ErrorCode::InvalidArgument, "solve_impact: fixed_displacements must be #fixed by 3"};
  if (load.fixed_displacements.size() != 0 && !load.fixed_displacements.allFinite())
    return Error{ErrorCode::NonFiniteValue, "solve_impact: fixed_displacements contain NaN or Inf"};
  return {};
}

// The system of the solve: the body's support, or one assembled and factored for the load's
// fixed nodes (into `local`; its time in sol.ms_system).
template <class Scalar>
Result<const ConstrainedSystem<Scalar>*> system_for(const PreparedBody<Scalar>& body, const NodalLoad<Scalar>& load, ConstrainedSystem<Scalar>& local,
                                                    ImpactSolution<Scalar>& sol) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const auto& mesh = body.mesh;
  const int N = mesh.num_nodes();
  if (load.fixed_nodes.empty()) {
    if (!body.system.factored())
      return Error{ErrorCode::InvalidArgument, "solve_impact: the body was prepared without factorization; give fixed nodes"};
    return &body.system;
  }
  for (const int i : load.fixed_nodes)
    if (i < 0 || i >= N)
      return Error{ErrorCode::IndexOutOfRange, "solve_impact: fixed node " + std::to_string(i) + " outside [0, " + std::to_string(N) + ")"};
  // At least three non-collinear fixed nodes, or rigid modes remain.
  bool spread = false;
  const Vector3 x0 = mesh.nodes.row(load.fixed_nodes[0]).transpose();
  int far = load.fixed_nodes[0];
  for (const int i : load.fixed_nodes)
    if ((mesh.nodes.row(i).transpose() - x0).squaredNorm() > (mesh.nodes.row(far).transpose() - x0).squaredNorm()) far = i;
  const Vector3 e = mesh.nodes.row(far).transpose() - x0;
  for (const int i : load.fixed_nodes)
    if (e.cross(Vector3(mesh.nodes.row(i).transpose() - x0)).norm() > Scalar(1e-9) * e.squaredNorm()) {
      spread = true;
      break;
    }
  if (!spread)
    return Error{ErrorCode::InvalidArgument, "solve_impact: the fixed nodes must include at least three non-collinear nodes (" +
                                                 std::to_string(load.fixed_nodes.size()) + " given)"};
  const auto t0 = std::chrono::steady_clock::now();
  Result<ConstrainedSystem<Scalar>> built =
      make_constrained_system(mesh, body.elements, make_fixed_dof_map<Scalar>(N, load.fixed_nodes), body.solver_settings, true);
  if (!built) return built.error();
  local = std::move(built.value());
  sol.ms_system = elapsed_ms(t0);
  return &local;
}

// The start: the rest shape rigidly rotated by Q about the centre of mass (prescribed nodes
// displaced first). The state is the displacement u = x - X, which keeps small strains precise.
template <class Scalar>
NodalMatrix<Scalar> starting_displacements(const PreparedBody<Scalar>& body, const NodalLoad<Scalar>& load, const Eigen::Matrix<Scalar, 3, 3>& Q) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const int N = body.mesh.num_nodes();
  const Vector3 c = body.mass.center;
  NodalMatrix<Scalar> u = NodalMatrix<Scalar>::Zero(N, 3);
  for (std::size_t k = 0; k < load.fixed_nodes.size() && load.fixed_displacements.size() != 0; ++k)
    u.row(load.fixed_nodes[k]) = load.fixed_displacements.row(static_cast<Eigen::Index>(k));
  if (!Q.isIdentity(Scalar(0)))
    for (int i = 0; i < N; ++i) {
      const Vector3 X = body.mesh.nodes.row(i).transpose();
      u.row(i) = (c + Q * (X + Vector3(u.row(i).transpose()) - c) - X).transpose();
    }
  return u;
}

// One solve's state, from the start to the converged displacements, and its two methods.
template <class Scalar>
struct ImpactSolve {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const PreparedBody<Scalar>& body;
  const NodalLoad<Scalar>& load;
  const SolveSettings& settings;
  const ConstrainedSystem<Scalar>& system;
  const Matrix3 Q;
  const bool rigid_start;  // nothing prescribed: f_int = 0 and R_e = Q exactly at the start
  Frame<Scalar> frame;
  NodalMatrix<Scalar> u, fint;
  Vector b, delta, bf;
  ImpactSolution<Scalar>& sol;

  ImpactSolve(const PreparedBody<Scalar>& body_, const NodalLoad<Scalar>& load_, const SolveSettings& settings_,
              const ConstrainedSystem<Scalar>& system_, ImpactSolution<Scalar>& sol_)
      : body(body_),
        load(load_),
        settings(settings_),
        system(system_),
        Q(settings_.body_rotation.template cast<Scalar>()),
        rigid_start(load_.fixed_displacements.size() == 0),
        frame{&system_.dofs, settings_.mode == SolveMode::Corotational ? Q : Matrix3::Identity()},
        u(starting_displacements(body_, load_, Q)),
        sol(sol_) {
    frame.gather(load.forces, bf);
  }

  double relative_residual() {
    frame.gather(load.forces - fint, b);
    const Scalar fnorm = bf.norm();
    return fnorm > 0 ? static_cast<double>(b.norm() / fnorm) : static_cast<double>(b.norm());
  }

  // Linear: one solve K0 u = f.
  Status linear() {
    const auto& mesh = body.mesh;
    const int T = mesh.num_tets();
    if (rigid_start && Q.isIdentity(Scalar(0))) {
      b = bf;  // u = 0 (no pose, nothing prescribed): f_int = 0 exactly, the right-hand side is the load
    } else {
      elastic_forces(mesh, body.elements, u, nullptr, fint);
      frame.gather(load.forces - fint, b);
    }
    if (Status s = system.solver->solve(b, delta); !s) return s;
    sol.last_step = static_cast<double>(frame.scatter_add(delta, u));
    sol.iterations = 1;
    sol.converged = true;
    sol.rotations.assign(static_cast<std::size_t>(T), Matrix3::Identity());
    if (settings.compute_residual) {
      sol.inverted_count = elastic_forces(mesh, body.elements, u, nullptr, fint, &sol.inverted);
      sol.residual = relative_residual();
    } else {
      sol.inverted.assign(static_cast<std::size_t>(T), 0);
      for (int t = 0; t < T; ++t)
        if (!((body.elements.displacement_gradient(mesh, t, u) + Matrix3::Identity()).determinant() > 0))
          sol.inverted[static_cast<std::size_t>(t)] = 1, ++sol.inverted_count;
    }
    return {};
  }

  // Corotational: the fixed-point iterations x_{k+1} = x_k + K'_k^-1 (f_ext - f_int(x_k)).
  Status corotational() {
    const auto& mesh = body.mesh;
    const int T = mesh.num_tets(), N = mesh.num_nodes();
    // State after each iteration: u_k, its rotations R_k and f_int(u_k), from one fused pass.
    if (rigid_start) {
      sol.rotations.assign(static_cast<std::size_t>(T), Q);
      sol.inverted.assign(static_cast<std::size_t>(T), 0);
      fint.setZero(N, 3);
    } else {
      sol.inverted_count = rotations_and_elastic_forces(mesh, body.elements, u, sol.rotations, sol.inverted, fint);
    }
    const Scalar step_tol = static_cast<Scalar>(settings.tolerance) * body.size;
    for (int k = 1; k <= settings.max_iterations; ++k) {
      frame.gather(load.forces - fint, b);
      if (k == 1 && rigid_start) {
        if (Status s = system.solver->solve(b, delta); !s) return s;  // K'_0 = K0 exactly
      } else if (Status s = inner_solve(); !s) {
        return s;
      }
      sol.last_step = static_cast<double>(frame.scatter_add(delta, u));
      sol.iterations = k;
      if (!u.allFinite()) return Error{ErrorCode::NonFiniteValue, "solve_impact: corotational iterations diverged (non-finite positions)"};
      sol.inverted_count = rotations_and_elastic_forces(mesh, body.elements, u, sol.rotations, sol.inverted, fint);
      if (static_cast<Scalar>(sol.last_step) <= step_tol) {
        sol.converged = true;
        break;
      }
    }
    sol.residual = relative_residual();  // f_int(u) of the last pass: no extra cost
    return {};
  }

 private:
  std::vector<Matrix3> relative_;                       // Q^T R_e: the rotations in the frame of the unknowns
  typename ConstrainedSystem<Scalar>::SparseMatrix K_;  // K' in the frame of the unknowns
  std::unique_ptr<LinearSolver<Scalar>> refactor_;
  NodalMatrix<Scalar> work_, work_out_;

  // K' of the current rotations, values only, into the fixed pattern.
  void assemble() {
    const int T = body.mesh.num_tets();
    const bool rest_frame = Q.isIdentity(Scalar(0));
    if (!rest_frame) {
      relative_.resize(static_cast<std::size_t>(T));
      for (int t = 0; t < T; ++t) relative_[static_cast<std::size_t>(t)] = Q.transpose() * sol.rotations[static_cast<std::size_t>(t)];
    }
    if (K_.nonZeros() == 0) K_ = system.assembler.pattern();
    system.assembler.assemble(body.mesh, body.elements, system.dofs, rest_frame ? &sol.rotations : &relative_, K_);
  }

  // delta = K'^-1 b by settings.inner.
  Status inner_solve() {
    const auto* iterative = dynamic_cast<const PcgSolver<Scalar>*>(system.solver.get());
    LinearSolveReport rep;
    if (settings.inner == CorotationalInnerSolve::PcgPrefactored && !iterative) {
      // CG on K' preconditioned by the factored K0. Most inner solves need one or two products
      // with K': those are applied matrix-free (stiffness_product, a third of the cost of
      // assembling); from the third product on K' is assembled (values only, into the fixed
      // pattern) and applied as a sparse matrix.
      int products = 0;
      bool assembled = false;
      auto apply = [&](const Vector& p, Vector& q) {
        if (++products > 2 && !assembled) {
          assemble();
          assembled = true;
        }
        if (assembled) {
          q.noalias() = K_.template selfadjointView<Eigen::Lower>() * p;
        } else {
          work_.setZero(body.mesh.num_nodes(), 3);
          frame.scatter_add(p, work_);
          stiffness_product(body.mesh, body.elements, work_, &sol.rotations, work_out_);
          frame.gather(work_out_, q);
        }
      };
      if (Status s = preconditioned_cg(apply, *system.solver, b, delta, settings.inner_tolerance, settings.max_inner_iterations, rep); !s) return s;
    } else if (settings.inner == CorotationalInnerSolve::PcgPrefactored) {
      // The Pcg backend factors nothing: Jacobi-preconditioned CG on the assembled K' (to
      // inner_tolerance, within the backend's iteration cap) rather than CG nested in CG.
      assemble();
      PcgSolver<Scalar> pcg(iterative->settings());
      if (Status s = pcg.factorize(K_); !s) return s;
      delta.setZero(b.size());
      if (Status s = pcg.iterate(b, delta, settings.inner_tolerance, iterative->settings().max_iterations, rep); !s) return s;
    } else {
      assemble();
      if (!refactor_) {
        Result<std::unique_ptr<LinearSolver<Scalar>>> made = make_linear_solver<Scalar>(body.solver_settings);
        if (!made) return made.error();
        refactor_ = std::move(made.value());
        if (Status s = refactor_->analyze(K_); !s) return s;
      }
      if (Status s = refactor_->factorize(K_); !s) return s;
      if (Status s = refactor_->solve(b, delta, &rep); !s) return s;
    }
    sol.inner_iterations += rep.iterations;
    return {};
  }
};

}  // namespace detail

/// Solves f_int(x) = f_ext for the body's displacement under `load` (SPEC §2).
///
/// Supports: load.fixed_nodes empty -> the body's 3-2-1 support and its pre-factored K0 (the load
/// should be self-equilibrated, as make_impact_load's InertiaRelief makes it; otherwise the
/// support carries the imbalance); otherwise those nodes are prescribed (at
/// load.fixed_displacements, default zero) and an impact-specific system is assembled and factored
/// with the body's backend (ms_system; LocalRadius needs this for every impact).
///
/// Linear: one solve K0 u = f. Corotational: from x_0 (the rest shape, rigidly rotated by
/// settings.body_rotation) iterate: R_e from x_k (polar_rotation), K'_k = sum R_e K_e R_e^T and
/// f0'_k = -sum R_e K_e X_e, x_{k+1} = K'_k^-1 (f_ext - f0'_k), written in residual form
/// x_{k+1} = x_k + K'_k^-1 (f_ext - f_int(x_k)), until the step is below tolerance · size or
/// max_iterations. The first iteration, where K'_0 = K0, uses the factorization directly; later
/// ones solve with CG preconditioned by K0 (inexact, inner_tolerance; K' applied matrix-free for
/// the first two products, then assembled into its fixed pattern) or refactor the assembled K'
/// (settings.inner). K' is not the tangent of f_int (the derivative of R_e is left out), so this
/// is a fixed-point scheme with linear convergence at a rate of the order of the strains and
/// element rotations (about 2e-3 per iteration on the benchmark drop); it is
/// reported as such (iterations, residual, converged), and non-convergence is returned, not hidden.
///
/// Errors: InvalidArgument for forces of the wrong shape, fixed-node indices out of range, a
/// body_rotation that is not a rotation, fewer than three non-collinear fixed nodes, a body
/// prepared without factorization used with its support; NonFiniteValue for NaN/Inf forces or
/// a diverged iteration; the solver's errors.
template <class Scalar>
Result<ImpactSolution<Scalar>> solve_impact(const PreparedBody<Scalar>& body, const NodalLoad<Scalar>& load, const SolveSettings& settings = {}) {
  try {
    const auto t_start = std::chrono::steady_clock::now();
    if (Status s = detail::check_solve_inputs(body, load, settings); !s) return s.error();
    ImpactSolution<Scalar> sol;
    sol.mode = settings.mode;
    ConstrainedSystem<Scalar> local;
    Result<const ConstrainedSystem<Scalar>*> system = detail::system_for(body, load, local, sol);
    if (!system) return system.error();
    detail::ImpactSolve<Scalar> solve(body, load, settings, *system.value(), sol);
    if (Status s = settings.mode == SolveMode::Corotational ? solve.corotational() : solve.linear(); !s) return s.error();
    sol.displacements = std::move(solve.u);
    sol.ms_total = detail::elapsed_ms(t_start);
    return sol;
  } catch (const std::bad_alloc&) {
    return Error{ErrorCode::InternalError, "solve_impact: out of memory"};
  } catch (const std::exception& e) {
    return Error{ErrorCode::InternalError, std::string("solve_impact: ") + e.what()};
  }
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<ImpactSolution<double>> solve_impact<double>(const PreparedBody<double>&, const NodalLoad<double>&,
                                                                                 const SolveSettings&);
}  // namespace fracture
#endif
