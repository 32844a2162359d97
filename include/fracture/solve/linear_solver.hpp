#pragma once
// LinearSolver: the one small interface behind which the sparse backends sit (Eigen
// SimplicialLDLT, CHOLMOD supernodal, preconditioned conjugate gradients).

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cstddef>

#include "fracture/result.hpp"

namespace fracture {

/// Which sparse solver a body's stiffness is factored (or iterated) with.
enum class SolverBackend {
  Auto,       ///< CHOLMOD when the fracture::cholmod component is compiled in (and Scalar is double), else EigenLdlt
  EigenLdlt,  ///< Eigen SimplicialLDLT with AMD ordering: always available, permissive licence (MPL-2.0)
  Cholmod,    ///< SuiteSparse CHOLMOD supernodal Cholesky (optional component, GPL; double only)
  Pcg,        ///< conjugate gradients with a diagonal (Jacobi) preconditioner: nothing is factored
};

/// Short stable name: "auto", "eigen-ldlt", "cholmod", "pcg".
inline const char* to_string(SolverBackend b) {
  switch (b) {
    case SolverBackend::Auto: return "auto";
    case SolverBackend::EigenLdlt: return "eigen-ldlt";
    case SolverBackend::Cholmod: return "cholmod";
    case SolverBackend::Pcg: return "pcg";
  }
  return "unknown";
}

/// What one solve did. Direct solvers report one iteration and the residual they reached
/// only when asked to measure it (iterative ones always).
struct LinearSolveReport {
  int iterations = 0;            ///< CG iterations (1 for a direct solve)
  double relative_residual = 0;  ///< ||b - A x|| / ||b|| (2-norms), when measured
  bool converged = true;         ///< an iterative solve met its tolerance
};

/// A solver for a symmetric positive definite sparse matrix of which only the lower triangle
/// is stored (column-major, as the assembly produces it). The matrix passed to analyze()/
/// factorize() must stay alive and unchanged while solve() is used (an iterative solver keeps a
/// pointer to it). Not safe to use one object from several threads at once (CHOLMOD solves
/// through a shared workspace); different objects are independent.
template <class Scalar = double>
class LinearSolver {
 public:
  using SparseMatrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  virtual ~LinearSolver() = default;

  /// Symbolic analysis (ordering, elimination tree) of `lower`'s pattern.
  virtual Status analyze(const SparseMatrix& lower) = 0;
  /// Numeric factorization of `lower`, which has the pattern given to analyze().
  virtual Status factorize(const SparseMatrix& lower) = 0;
  /// x = A^-1 b. `report` is optional.
  virtual Status solve(const Vector& b, Vector& x, LinearSolveReport* report = nullptr) const = 0;
  /// X = A^-1 B for several right-hand sides: column by column, unless the backend solves a
  /// block at once (CHOLMOD: one pass over the factor, BLAS-3).
  virtual Status solve_block(const Matrix& B, Matrix& X) const {
    X.resize(B.rows(), B.cols());
    Vector x;
    for (Eigen::Index j = 0; j < B.cols(); ++j) {
      if (Status s = solve(B.col(j), x); !s) return s;
      X.col(j) = x;
    }
    return {};
  }
  /// The backend actually used (never Auto).
  virtual SolverBackend backend() const = 0;
  /// Bytes held by the factorization (0 for an iterative solver), for memory reports.
  virtual std::size_t memory_bytes() const = 0;

  /// analyze() then factorize().
  Status compute(const SparseMatrix& lower) {
    if (Status s = analyze(lower); !s) return s;
    return factorize(lower);
  }
};

namespace detail {
template <class Scalar>
double relative_residual(const typename LinearSolver<Scalar>::SparseMatrix& lower, const typename LinearSolver<Scalar>::Vector& b,
                         const typename LinearSolver<Scalar>::Vector& x) {
  const double nb = static_cast<double>(b.norm());
  const typename LinearSolver<Scalar>::Vector r = b - lower.template selfadjointView<Eigen::Lower>() * x;
  return nb > 0 ? static_cast<double>(r.norm()) / nb : static_cast<double>(r.norm());
}
}  // namespace detail

}  // namespace fracture
