#pragma once
// strain_energy: per-tet small strain in the corotated frame, Cauchy stress, principal
// stresses and strain-energy density, and the total strain energy E_S (SPEC §3).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/elastic_forces.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/fem/tet_elements.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

namespace detail {

// Eigenvalues (ascending) of a symmetric 3x3 matrix. The closed form (Eigen's computeDirect, the
// roots of the characteristic cubic) is 4-5x faster than the iterative QR solver and as accurate
// (1e-15 of |A|) while the eigenvalues are apart, but a double root of a cubic is only good to
// sqrt(machine epsilon) (1e-8 of |A|, e.g. the two zero stresses of a uniaxial state): when two
// of them are within 1% of the largest magnitude the iterative solver decides.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> symmetric_eigenvalues(const Eigen::Matrix<Scalar, 3, 3>& a) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 3, 3>> eig;
  eig.computeDirect(a, Eigen::EigenvaluesOnly);
  Eigen::Matrix<Scalar, 3, 1> v = eig.eigenvalues();
  const Scalar tolerance = Scalar(1e-2) * std::max(std::abs(v(0)), std::abs(v(2)));
  if (!(v(1) - v(0) >= tolerance && v(2) - v(1) >= tolerance)) {
    eig.compute(a, Eigen::EigenvaluesOnly);
    v = eig.eigenvalues();
  }
  return v;
}

}  // namespace detail

/// Strain, stress and energy of every tet of a deformed body.
template <class Scalar = double>
struct StrainEnergy {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  std::vector<Matrix3> strain;  ///< #T: R eps R^T, eps = sym(R^T F) - I (dimensionless), in the frame of the displacements
  std::vector<Matrix3> stress;  ///< #T: Cauchy stress R sigma R^T, sigma = lambda tr(eps) I + 2 mu eps (Pa, tension positive)
  /// #T by 3, descending (Pa); empty unless strain_energy was asked for them (all_principal_stresses)
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor> principal_stresses;
  double max_principal_stress = 0;  ///< the largest principal stress of any tet (Pa, tension positive; 0 for no tets)
  Vector energy_density;            ///< #T: psi = sigma : eps / 2 (J/m^3)
  Vector energy;                    ///< #T: psi V_e (J)
  double total = 0;                 ///< E_S = sum psi V_e (J), accumulated in double
};

/// Strain energy of the displacement field `u` (#N by 3, m) with element rotations `rotations`
/// (#T, from the solve; nullptr: R = I, the linear model's small strain sym(grad u)).
/// For a linear solution E_S = u^T K u / 2 = f^T u / 2.
///
/// The stress criterion needs only the largest principal stress: the eigenvalues are computed
/// for the tets whose Gershgorin bound (max_i sigma_ii + sum_j!=i |sigma_ij| >= lambda_max) reaches
/// the largest diagonal stress (<= the maximum), usually a small fraction of them, unless
/// `all_principal_stresses` asks for every tet's three.
/// Errors: InvalidArgument for arrays of the wrong size; NonFiniteValue for NaN/Inf displacements.
template <class Scalar>
Result<StrainEnergy<Scalar>> strain_energy(const TetMesh<Scalar>& mesh, const TetElements<Scalar>& elements, const NodalMatrix<Scalar>& u,
                                           const std::vector<typename TetElements<Scalar>::Matrix3>* rotations = nullptr,
                                           bool all_principal_stresses = false) try {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const int T = elements.num_tets();
  if (u.rows() != mesh.num_nodes()) return Error{ErrorCode::InvalidArgument, "strain_energy: displacements must be #N by 3"};
  if (rotations && static_cast<int>(rotations->size()) != T) return Error{ErrorCode::InvalidArgument, "strain_energy: rotations must be #T"};
  if (!u.allFinite()) return Error{ErrorCode::NonFiniteValue, "strain_energy: displacements contain NaN or Inf"};
  StrainEnergy<Scalar> out;
  out.strain.resize(static_cast<std::size_t>(T));
  out.stress.resize(static_cast<std::size_t>(T));
  if (all_principal_stresses) out.principal_stresses.resize(T, 3);
  out.energy_density.resize(T);
  out.energy.resize(T);
  // Stress in the element's own frame (the principal stresses are computed from it).
  auto strain_and_stress = [&](int t, const Matrix3& R, Matrix3& eps, Matrix3& sigma) {
    eps = detail::corotated_strain(elements.displacement_gradient(mesh, t, u), rotations ? &R : nullptr);
    sigma = (2 * elements.mu) * eps;
    sigma.diagonal().array() += elements.lambda * eps.trace();
  };
  std::vector<Scalar> bound(all_principal_stresses ? 0 : static_cast<std::size_t>(T));  // Gershgorin's, per tet
  Scalar largest_diagonal = -std::numeric_limits<Scalar>::infinity(), largest_row_sum = 0;
  double total = 0;
  for (int t = 0; t < T; ++t) {
    const Matrix3 R = rotations ? (*rotations)[static_cast<std::size_t>(t)] : Matrix3::Identity();
    Matrix3 eps, sigma;
    strain_and_stress(t, R, eps, sigma);
    const Scalar psi = Scalar(0.5) * (sigma.array() * eps.array()).sum();
    // The linear solve's rotations are all the identity: skip the products (the same values, up to the sign of a zero).
    const bool rotated = rotations && !R.isIdentity(Scalar(0));
    out.strain[static_cast<std::size_t>(t)] = rotated ? Matrix3(R * eps * R.transpose()) : eps;
    out.stress[static_cast<std::size_t>(t)] = rotated ? Matrix3(R * sigma * R.transpose()) : sigma;
    if (all_principal_stresses) {
      const Eigen::Matrix<Scalar, 3, 1> ev = detail::symmetric_eigenvalues(sigma);  // ascending
      out.principal_stresses.row(t) << ev(2), ev(1), ev(0);
    } else {
      const Eigen::Matrix<Scalar, 3, 1> row_sum = sigma.cwiseAbs().rowwise().sum();
      bound[static_cast<std::size_t>(t)] = (sigma.diagonal() + (row_sum - sigma.diagonal().cwiseAbs())).maxCoeff();
      largest_diagonal = std::max(largest_diagonal, sigma.diagonal().maxCoeff());
      largest_row_sum = std::max(largest_row_sum, row_sum.maxCoeff());
    }
    out.energy_density(t) = psi;
    out.energy(t) = psi * elements.volume(t);
    total += static_cast<double>(out.energy(t));
  }
  out.total = total;
  if (T > 0 && all_principal_stresses) out.max_principal_stress = static_cast<double>(out.principal_stresses.col(0).maxCoeff());
  if (T > 0 && !all_principal_stresses) {
    // A tet whose bound is under the largest diagonal stress cannot hold the maximum. The slack
    // covers the rounding of the bounds and of the eigenvalue solver (<= 1e-8 |sigma|), so the
    // maximum is the one a pass over every tet finds, bit for bit.
    const Scalar slack = Scalar(2e-6) * largest_row_sum;
    Scalar best = -std::numeric_limits<Scalar>::infinity();
    for (int t = 0; t < T; ++t) {
      if (bound[static_cast<std::size_t>(t)] + slack < largest_diagonal) continue;
      const Matrix3 R = rotations ? (*rotations)[static_cast<std::size_t>(t)] : Matrix3::Identity();
      Matrix3 eps, sigma;
      strain_and_stress(t, R, eps, sigma);
      best = std::max(best, detail::symmetric_eigenvalues(sigma)(2));
    }
    out.max_principal_stress = static_cast<double>(best);
  }
  return out;
} catch (const std::exception& e) {
  return Error{ErrorCode::InternalError, std::string("strain_energy: ") + e.what()};
}

/// Strain energy of a solution of solve_impact on `body`.
template <class Scalar>
Result<StrainEnergy<Scalar>> strain_energy(const PreparedBody<Scalar>& body, const ImpactSolution<Scalar>& solution,
                                           bool all_principal_stresses = false) {
  return strain_energy(body.mesh, body.elements, solution.displacements, &solution.rotations, all_principal_stresses);
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<StrainEnergy<double>> strain_energy<double>(const TetMesh<double>&, const TetElements<double>&,
                                                                                const NodalMatrix<double>&,
                                                                                const std::vector<TetElements<double>::Matrix3>*, bool);
FRACTURE_EXTERN_TEMPLATE_FEM Result<StrainEnergy<double>> strain_energy<double>(const PreparedBody<double>&, const ImpactSolution<double>&, bool);
}  // namespace fracture
#endif
