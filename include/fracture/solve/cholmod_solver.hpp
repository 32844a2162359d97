#pragma once
// CholmodSolver: SuiteSparse CHOLMOD supernodal Cholesky through Eigen's CholmodSupport.
// Optional backend: needs the fracture::cholmod CMake component (which links CHOLMOD and
// defines FRACTURE_HAS_CHOLMOD=1). CHOLMOD's Supernodal module is GPL-licensed. Double only:
// make_linear_solver() gives float bodies the Eigen solver instead.

#include <Eigen/CholmodSupport>
#include <memory>

#include "fracture/solve/blas_threads.hpp"
#include "fracture/solve/linear_solver.hpp"

namespace fracture {

/// Supernodal LL^T (CHOLMOD; BLAS-3 kernels: link OpenBLAS for its speed, see DEPENDENCIES.md).
class CholmodSolver final : public LinearSolver<double> {
 public:
  CholmodSolver() : llt_(std::make_unique<Llt>()) { detail::use_one_blas_thread(); }

  Status analyze(const SparseMatrix& lower) override {
    matrix_ = nullptr;
    llt_->analyzePattern(lower);
    if (llt_->info() != Eigen::Success) return Status(ErrorCode::InternalError, "CHOLMOD: symbolic analysis failed");
    analyzed_ = true;
    return {};
  }

  Status factorize(const SparseMatrix& lower) override {
    matrix_ = nullptr;
    if (!analyzed_) return Status(ErrorCode::InternalError, "CHOLMOD: factorize() before analyze()");
    llt_->factorize(lower);
    if (llt_->info() != Eigen::Success)
      return Status(ErrorCode::InvalidArgument, "CHOLMOD: the stiffness matrix is not positive definite (are all rigid modes constrained?)");
    matrix_ = &lower;
    return {};
  }

  Status solve(const Vector& b, Vector& x, LinearSolveReport* report = nullptr) const override {
    if (!matrix_) return Status(ErrorCode::InternalError, "CHOLMOD: solve() before a successful factorize()");
    if (b.size() != matrix_->rows()) return Status(ErrorCode::InvalidArgument, "CHOLMOD: right-hand side has the wrong size");
    x = llt_->solve(b);
    if (llt_->info() != Eigen::Success) return Status(ErrorCode::InternalError, "CHOLMOD: solve failed");
    if (report) *report = LinearSolveReport{1, 0.0, true};
    return {};
  }

  Status solve_block(const Matrix& B, Matrix& X) const override {
    if (!matrix_) return Status(ErrorCode::InternalError, "CHOLMOD: solve_block() before a successful factorize()");
    if (B.rows() != matrix_->rows()) return Status(ErrorCode::InvalidArgument, "CHOLMOD: right-hand sides have the wrong size");
    X = llt_->solve(B);
    if (llt_->info() != Eigen::Success) return Status(ErrorCode::InternalError, "CHOLMOD: solve failed");
    return {};
  }

  SolverBackend backend() const override { return SolverBackend::Cholmod; }

  /// CHOLMOD's own count of the memory it holds (factor and workspace).
  std::size_t memory_bytes() const override { return static_cast<std::size_t>(llt_->cholmod().memory_inuse); }

 private:
  using Llt = Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>;
  std::unique_ptr<Llt> llt_;  // Eigen's CHOLMOD wrappers cannot be moved
  const SparseMatrix* matrix_ = nullptr;
  bool analyzed_ = false;
};

}  // namespace fracture
