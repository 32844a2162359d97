#pragma once
// EigenLdltSolver: Eigen's SimplicialLDLT (AMD ordering). Always available, MPL-2.0.

#include <Eigen/SparseCholesky>
#include <string>

#include "fracture/solve/linear_solver.hpp"

namespace fracture {

/// Sparse LDL^T of a symmetric positive definite matrix (lower triangle stored). Practical up to
/// a few 10^4 unknowns (simplicial: no dense kernels); see DEPENDENCIES.md for measured costs.
template <class Scalar = double>
class EigenLdltSolver final : public LinearSolver<Scalar> {
 public:
  using typename LinearSolver<Scalar>::SparseMatrix;
  using typename LinearSolver<Scalar>::Vector;

  Status analyze(const SparseMatrix& lower) override {
    matrix_ = nullptr;
    ldlt_.analyzePattern(lower);
    if (ldlt_.info() != Eigen::Success) return Status(ErrorCode::InternalError, "SimplicialLDLT: symbolic analysis failed");
    analyzed_ = true;
    return {};
  }

  Status factorize(const SparseMatrix& lower) override {
    matrix_ = nullptr;
    if (!analyzed_) return Status(ErrorCode::InternalError, "SimplicialLDLT: factorize() before analyze()");
    ldlt_.factorize(lower);
    if (ldlt_.info() != Eigen::Success)
      return Status(ErrorCode::InvalidArgument, "SimplicialLDLT: the stiffness matrix is singular (are all rigid modes constrained?)");
    const auto d = ldlt_.vectorD();
    if (!(d.minCoeff() > Scalar(0)) || !d.allFinite())
      return Status(ErrorCode::InvalidArgument, "SimplicialLDLT: the stiffness matrix is not positive definite (min pivot " +
                                                    std::to_string(double(d.minCoeff())) + "); are all rigid modes constrained?");
    matrix_ = &lower;
    return {};
  }

  Status solve(const Vector& b, Vector& x, LinearSolveReport* report = nullptr) const override {
    if (!matrix_) return Status(ErrorCode::InternalError, "SimplicialLDLT: solve() before a successful factorize()");
    if (b.size() != matrix_->rows()) return Status(ErrorCode::InvalidArgument, "SimplicialLDLT: right-hand side has the wrong size");
    x = ldlt_.solve(b);
    if (report) {
      report->iterations = 1;
      report->converged = true;
      report->relative_residual = 0;
    }
    return {};
  }

  SolverBackend backend() const override { return SolverBackend::EigenLdlt; }

  std::size_t memory_bytes() const override {
    if (!matrix_) return 0;
    // The factor L (values + row indices) and D, the permutation and its inverse.
    const std::size_t n = static_cast<std::size_t>(matrix_->rows());
    return static_cast<std::size_t>(factor_nonzeros()) * (sizeof(Scalar) + sizeof(int)) + n * (sizeof(Scalar) + 3 * sizeof(int));
  }

  /// Nonzeros of the factor L (strictly lower part).
  Eigen::Index factor_nonzeros() const { return matrix_ ? ldlt_.matrixL().nestedExpression().nonZeros() : 0; }

 private:
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  const SparseMatrix* matrix_ = nullptr;
  bool analyzed_ = false;
};

}  // namespace fracture
