// Rotation extraction: proper rotations for every F, agreement of the fast path with the SVD,
// and the failure of the Newton polar decomposition that motivates the SVD.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <random>

#include "fracture/fem/rotation.hpp"

using namespace fracture;
using Eigen::Matrix3d;

namespace {
Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}
bool is_rotation(const Matrix3d& R, double tol = 1e-12) {
  return (R.transpose() * R - Matrix3d::Identity()).norm() < tol && std::abs(R.determinant() - 1) < tol;
}
}  // namespace

TEST_CASE("polar_rotation recovers R of F = R S, fast path equals SVD", "[fem][rotation]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Matrix3d R = random_rotation(rng);
    Matrix3d A;
    for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = u(rng);
    const double strain = trial < 100 ? 1e-3 : 0.15;  // impact-sized and large stretches
    const Matrix3d S = Matrix3d::Identity() + strain * 0.5 * (A + A.transpose());
    const Matrix3d F = R * S;
    const PolarRotation<double> fast = polar_rotation(F), svd = polar_rotation_svd(F);
    CHECK_FALSE(fast.inverted);
    CHECK(is_rotation(fast.rotation));
    CHECK((fast.rotation - R).norm() < 1e-12);
    CHECK((fast.rotation - svd.rotation).norm() < 1e-12);
  }
}

TEST_CASE("polar_rotation is a proper rotation for inverted, flat and singular F", "[fem][rotation]") {
  std::mt19937 rng(11);
  const Matrix3d R = random_rotation(rng);
  // Inverted: one axis reflected (det F < 0).
  const Matrix3d F_inv = R * Eigen::Vector3d(1.0, 0.9, -0.3).asDiagonal();
  PolarRotation<double> p = polar_rotation(F_inv);
  CHECK(p.inverted);
  CHECK(is_rotation(p.rotation));
  // The sign fix flips the smallest singular direction: R^T F is symmetric with one negative eigenvalue.
  const Matrix3d S = p.rotation.transpose() * F_inv;
  CHECK((S - S.transpose()).norm() < 1e-12);
  CHECK(S.determinant() < 0);
  // Flat (det F = 0), rank one, zero.
  for (const Matrix3d& F :
       {Matrix3d(R * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal()), Matrix3d(Eigen::Vector3d(1, 2, 3) * Eigen::RowVector3d(0.5, -1, 2)),
        Matrix3d(Matrix3d::Zero()), Matrix3d(R * Eigen::Vector3d(1.0, 1e-9, 1e-12).asDiagonal())}) {
    const PolarRotation<double> q = polar_rotation(F);
    CHECK(is_rotation(q.rotation));
    CHECK(q.rotation.allFinite());
  }
  CHECK(polar_rotation(R * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal()).inverted);  // flat counts as inverted
  // Non-finite input: identity, flagged.
  Matrix3d nan = Matrix3d::Identity();
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const PolarRotation<double> q = polar_rotation(nan);
  CHECK(q.inverted);
  CHECK(q.rotation == Matrix3d::Identity());
}

TEST_CASE("Newton polar decomposition returns a reflection for an inverted tet", "[fem][rotation]") {
  // This is why the SVD with sign fix is the method (SPEC §2): the Newton iteration converges
  // to the orthogonal polar factor, which for det F < 0 is a reflection, not a rotation.
  std::mt19937 rng(3);
  const Matrix3d R = random_rotation(rng);
  const Matrix3d F_inv = R * Eigen::Vector3d(1.0, 0.95, -0.2).asDiagonal();
  bool converged = false;
  const Matrix3d N = detail::newton_polar(F_inv, 50, &converged);
  CHECK(converged);
  CHECK((N.transpose() * N - Matrix3d::Identity()).norm() < 1e-12);  // orthogonal...
  CHECK(N.determinant() == Approx(-1.0).margin(1e-12));              // ...but a reflection
  CHECK(polar_rotation_svd(F_inv).rotation.determinant() == Approx(1.0).margin(1e-12));
  // Near singular: the iteration does not reach a rotation (or fails outright).
  const Matrix3d F_flat = R * Eigen::Vector3d(1.0, 1.0, 1e-300).asDiagonal();
  bool flat_converged = true;
  const Matrix3d M = detail::newton_polar(F_flat, 50, &flat_converged);
  const bool good = flat_converged && M.allFinite() && (M.transpose() * M - Matrix3d::Identity()).norm() < 1e-9;
  CHECK_FALSE(good);
  CHECK(is_rotation(polar_rotation(F_flat).rotation));
}
