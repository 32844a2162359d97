#pragma once
// Rotation of a deformation gradient: the proper rotation R of the polar decomposition F = R S
// (warped stiffness, Müller & Gross 2004), robust for inverted and near-singular F.

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace fracture {

/// The rotation extracted from a deformation gradient.
template <class Scalar>
struct PolarRotation {
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< proper: R^T R = I, det R = +1
  bool inverted = false;                                                           ///< det F <= 0 (or F not finite): the element is inverted or flat
};

/// Polar rotation by a 3×3 SVD with sign fix: F = U S V^T, then the sign of the last column of U
/// (and of the smallest singular value) is flipped when det U < 0, likewise for V, so that U and
/// V are proper rotations and R = U V^T has det R = +1 for every F, including inverted (det F < 0),
/// flat (det F = 0) and rank-deficient F. R is the rotation closest to F (it maximises tr(R^T F)
/// over SO(3)). A non-finite F gives R = I and inverted = true.
template <class Derived>
PolarRotation<typename Derived::Scalar> polar_rotation_svd(const Eigen::MatrixBase<Derived>& F) {
  using Scalar = typename Derived::Scalar;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  PolarRotation<Scalar> out;
  const Matrix3 f = F;
  if (!f.allFinite()) {
    out.inverted = true;
    return out;
  }
  out.inverted = !(f.determinant() > Scalar(0));
  Eigen::JacobiSVD<Matrix3> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < Scalar(0)) U.col(2) = -U.col(2);
  if (V.determinant() < Scalar(0)) V.col(2) = -V.col(2);
  out.rotation = U * V.transpose();
  return out;
}

namespace detail {

/// Plain Newton iteration for the orthogonal polar factor: R <- (R + R^-T) / 2 from R = F.
/// It converges (quadratically) to the orthogonal factor of any nonsingular F, which is a
/// reflection (det = -1) when det F < 0, and it breaks down (division by det ~ 0) near singular F.
/// Kept only to show in the tests why it cannot be the method; see polar_rotation_svd.
/// @param converged  optional; set when ||R_{k+1} - R_k||_F <= 8 eps within max_iterations
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> newton_polar(const Eigen::Matrix<Scalar, 3, 3>& F, int max_iterations = 30, bool* converged = nullptr) {
  Eigen::Matrix<Scalar, 3, 3> R = F;
  bool done = false;
  for (int k = 0; k < max_iterations && !done; ++k) {
    const Eigen::Matrix<Scalar, 3, 3> next = Scalar(0.5) * (R + R.inverse().transpose());
    done = (next - R).norm() <= Scalar(8) * std::numeric_limits<Scalar>::epsilon();
    R = next;
    if (!R.allFinite()) break;
  }
  if (converged) *converged = done && R.allFinite();
  return R;
}

}  // namespace detail

/// Polar rotation of F, the same R as polar_rotation_svd (to rounding), faster for the common
/// case. For det F > 0 the polar factor is unique and proper, and the Newton iteration
/// R <- (R + R^-T)/2 from R = F converges to it quadratically: with R_k = U S_k,
/// S_{k+1} - I ~ (S_k - I)^2 / 2, so once a step changes R by less than sqrt(32 eps) the new
/// iterate is exact to about 16 eps and is accepted (1–2 steps at impact strains, 3–5 at
/// strains of 10 %). F that is inverted, flat, non-finite, or so stretched or near-singular that
/// the iteration has not converged within 8 steps, goes through the SVD with sign fix. About 10x
/// faster than the SVD, which is what makes the corotational iterations affordable.
template <class Derived>
PolarRotation<typename Derived::Scalar> polar_rotation(const Eigen::MatrixBase<Derived>& F) {
  using Scalar = typename Derived::Scalar;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const Matrix3 f = F;
  const Scalar accept = Scalar(32) * std::numeric_limits<Scalar>::epsilon();  // bound on the squared step
  Matrix3 R = f, C;
  for (int k = 0; k < 8; ++k) {
    // R^-T = cofactor(R) / det R, the cofactor columns being cross products of R's columns.
    C.col(0) = R.col(1).cross(R.col(2));
    C.col(1) = R.col(2).cross(R.col(0));
    C.col(2) = R.col(0).cross(R.col(1));
    const Scalar det = R.col(0).dot(C.col(0));
    if (!(det > Scalar(0))) break;  // inverted or flat F (the sign of det is kept by the iteration); NaN
    const Matrix3 next = Scalar(0.5) * (R + C * (Scalar(1) / det));
    const Scalar change = (next - R).squaredNorm();
    R = next;
    if (change <= accept) {
      PolarRotation<Scalar> out;
      out.rotation = R;
      out.inverted = false;
      return out;
    }
  }
  return polar_rotation_svd(f);
}

}  // namespace fracture
