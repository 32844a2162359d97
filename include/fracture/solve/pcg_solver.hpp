#pragma once
// PcgSolver: preconditioned conjugate gradients for a symmetric positive definite matrix
// stored as its lower triangle. Preconditioner: the diagonal (Jacobi), or another solver's
// factorization (for the corotational iterations: the pre-factored linear stiffness).

#include <cmath>
#include <string>

#include "fracture/solve/linear_solver.hpp"

namespace fracture {

/// Settings of the conjugate-gradient iterations.
struct PcgSettings {
  double tolerance = 1e-10;    ///< stop when ||b - A x|| <= tolerance ||b|| (dimensionless)
  int max_iterations = 20000;  ///< give up (NotConverged) after this many iterations
};

namespace detail {

/// Preconditioned conjugate gradients (Saad, "Iterative Methods for Sparse Linear Systems",
/// 2003, Alg. 9.1) continuing from x with residual r = b - A x, until ||r|| <= tolerance * bnorm or
/// max_iterations. `apply(p, q)` sets q = A p; `precondition(r, z)` sets z = M^-1 r and returns a
/// Status. Not converging is reported in `report`, not as an error; a non-positive curvature
/// p^T A p stops with `breakdown`.
template <class Scalar, class Apply, class Precondition>
Status conjugate_gradient(Apply&& apply, Precondition&& precondition, Eigen::Matrix<Scalar, Eigen::Dynamic, 1> r, Scalar bnorm,
                          Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& x, double tolerance, int max_iterations, LinearSolveReport& report,
                          const char* breakdown) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  Vector z, p, q;
  if (Status s = precondition(r, z); !s) return s;
  p = z;
  Scalar rz = r.dot(z), rnorm = r.norm();
  const Scalar threshold = static_cast<Scalar>(tolerance) * bnorm;
  int k = 0;
  while (rnorm > threshold && k < max_iterations) {
    apply(p, q);
    const Scalar pq = p.dot(q);
    if (!(pq > Scalar(0))) return Status(ErrorCode::InvalidArgument, breakdown);
    const Scalar alpha = rz / pq;
    x.noalias() += alpha * p;
    r.noalias() -= alpha * q;
    ++k;
    rnorm = r.norm();
    if (rnorm <= threshold) break;
    if (Status s = precondition(r, z); !s) return s;
    const Scalar rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  report.iterations = k;
  report.relative_residual = static_cast<double>(rnorm / bnorm);
  report.converged = rnorm <= threshold;
  return {};
}

}  // namespace detail

/// Conjugate gradients (Hestenes & Stiefel 1952; Saad, "Iterative Methods for Sparse Linear
/// Systems", 2003, Alg. 9.1) on the matrix given to factorize(), which must stay alive.
template <class Scalar = double>
class PcgSolver final : public LinearSolver<Scalar> {
 public:
  using typename LinearSolver<Scalar>::SparseMatrix;
  using typename LinearSolver<Scalar>::Vector;

  /// Jacobi preconditioner.
  explicit PcgSolver(PcgSettings settings = {}) : settings_(settings) {}
  /// `preconditioner` (not owned; must outlive this object, already factored) applies M^-1.
  PcgSolver(const LinearSolver<Scalar>* preconditioner, PcgSettings settings) : settings_(settings), preconditioner_(preconditioner) {}

  Status analyze(const SparseMatrix& lower) override {
    if (lower.rows() != lower.cols()) return Status(ErrorCode::InvalidArgument, "PCG: matrix is not square");
    return {};
  }

  /// Keeps a pointer to `lower` and, for the Jacobi preconditioner, its inverse diagonal.
  Status factorize(const SparseMatrix& lower) override {
    matrix_ = nullptr;
    if (!preconditioner_) {
      inverse_diagonal_ = lower.diagonal();
      if (!(inverse_diagonal_.minCoeff() > Scalar(0)) || !inverse_diagonal_.allFinite())
        return Status(ErrorCode::InvalidArgument, "PCG: the matrix has a non-positive diagonal entry: not positive definite");
      inverse_diagonal_ = inverse_diagonal_.cwiseInverse();
    }
    matrix_ = &lower;
    return {};
  }

  /// Solves to settings().tolerance; NotConverged when max_iterations is reached first.
  Status solve(const Vector& b, Vector& x, LinearSolveReport* report = nullptr) const override {
    LinearSolveReport local;
    LinearSolveReport& r = report ? *report : local;
    x.setZero(b.size());
    if (Status s = iterate(b, x, settings_.tolerance, settings_.max_iterations, r); !s) return s;
    if (!r.converged)
      return Status(ErrorCode::NotConverged, "PCG: relative residual " + std::to_string(r.relative_residual) + " after " +
                                                 std::to_string(r.iterations) + " iterations (tolerance " + std::to_string(settings_.tolerance) +
                                                 ")");
    return {};
  }

  /// CG from the initial guess in `x` until ||b - A x|| <= tolerance ||b|| or max_iterations.
  /// Not meeting the tolerance is reported in `report.converged`, not as an error (the
  /// corotational iterations use a few inexact inner solves on purpose).
  Status iterate(const Vector& b, Vector& x, double tolerance, int max_iterations, LinearSolveReport& report) const {
    report = LinearSolveReport{};
    if (!matrix_) return Status(ErrorCode::InternalError, "PCG: solve() before factorize()");
    const SparseMatrix& A = *matrix_;
    if (b.size() != A.rows() || x.size() != A.rows()) return Status(ErrorCode::InvalidArgument, "PCG: vector of the wrong size");
    const Scalar bnorm = b.norm();
    if (!std::isfinite(static_cast<double>(bnorm))) return Status(ErrorCode::NonFiniteValue, "PCG: right-hand side is not finite");
    if (bnorm == Scalar(0)) {
      x.setZero();
      return {};
    }
    auto apply = [&A](const Vector& p, Vector& q) { q.noalias() = A.template selfadjointView<Eigen::Lower>() * p; };
    auto precondition_r = [this](const Vector& r, Vector& z) { return precondition(r, z); };
    return detail::conjugate_gradient<Scalar>(apply, precondition_r, b - A.template selfadjointView<Eigen::Lower>() * x, bnorm, x, tolerance,
                                              max_iterations, report, "PCG: breakdown (p^T A p <= 0): matrix not positive definite");
  }

  SolverBackend backend() const override { return SolverBackend::Pcg; }
  std::size_t memory_bytes() const override { return static_cast<std::size_t>(inverse_diagonal_.size()) * sizeof(Scalar); }
  const PcgSettings& settings() const { return settings_; }

 private:
  Status precondition(const Vector& r, Vector& z) const {
    if (preconditioner_) return preconditioner_->solve(r, z);
    z = inverse_diagonal_.cwiseProduct(r);
    return {};
  }

  PcgSettings settings_;
  const LinearSolver<Scalar>* preconditioner_ = nullptr;
  const SparseMatrix* matrix_ = nullptr;
  Vector inverse_diagonal_;
};

}  // namespace fracture
