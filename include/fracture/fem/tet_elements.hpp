#pragma once
// Per-tet precompute of linear tetrahedral elements: rest-shape inverse Dm^-1, volume, shape
// gradients and the 12×12 element stiffness K_e = V_e B_e^T C B_e; lumped nodal masses.

#include <Eigen/Dense>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// Precomputed linear tets of one mesh and material. Shape gradients are the rows of Dm^-1
/// (node 1..3) and minus their sum (node 0), so they are not stored twice; K_e is not stored
/// either (1.15 kB a tet): stiffness() forms it as V B^T C B, and the assembly uses the
/// equivalent closed form K_ab = V (mu (g_a·g_b) I + mu g_b g_a^T + lambda g_a g_b^T), which the
/// tests check against it.
template <class Scalar = double>
struct TetElements {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix12 = Eigen::Matrix<Scalar, 12, 12>;
  using Gradients = Eigen::Matrix<Scalar, 4, 3>;

  /// #T by 9: row t is Dm^-1 of tet t, row-major (1/m); Dm = [X1-X0, X2-X0, X3-X0].
  Eigen::Matrix<Scalar, Eigen::Dynamic, 9, Eigen::RowMajor> rest_inverse;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> volume;  ///< #T rest volumes V_e (m^3), > 0
  Scalar lambda = 0;                                ///< first Lamé parameter (Pa)
  Scalar mu = 0;                                    ///< shear modulus (Pa)

  int num_tets() const { return static_cast<int>(volume.size()); }

  /// Dm^-1 of tet t (1/m).
  Matrix3 rest_inverse_matrix(int t) const { return Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(rest_inverse.row(t).data()); }

  /// Shape-function gradients of tet t: row a is grad N_a (1/m), a = 0..3.
  Gradients gradients(int t) const {
    Gradients g;
    g.template bottomRows<3>() = rest_inverse_matrix(t);
    g.row(0) = -g.template bottomRows<3>().colwise().sum();
    return g;
  }

  /// Deformation gradient F = Ds Dm^-1 of tet t from node positions x (#N by 3, m).
  template <class Positions>
  Matrix3 deformation_gradient(const TetMesh<Scalar>& mesh, int t, const Positions& x) const {
    const Vector3 x0 = x.row(mesh.tets(t, 0)).transpose();
    Matrix3 Ds;
    for (int k = 0; k < 3; ++k) Ds.col(k) = x.row(mesh.tets(t, k + 1)).transpose() - x0;
    return Ds * rest_inverse_matrix(t);
  }

  /// Displacement gradient grad u = Du Dm^-1 of tet t from nodal displacements u (#N by 3, m),
  /// Du = [u1-u0, u2-u0, u3-u0]. F = I + grad u, computed this way without the cancellation of
  /// forming positions X + u first (strains of 1e-6 keep their full precision).
  template <class Displacements>
  Matrix3 displacement_gradient(const TetMesh<Scalar>& mesh, int t, const Displacements& u) const {
    const Vector3 u0 = u.row(mesh.tets(t, 0)).transpose();
    Matrix3 Du;
    for (int k = 0; k < 3; ++k) Du.col(k) = u.row(mesh.tets(t, k + 1)).transpose() - u0;
    return Du * rest_inverse_matrix(t);
  }

  /// The isotropic Hooke matrix C (6×6, Voigt order xx, yy, zz, yz, xz, xy with engineering shear strains).
  Eigen::Matrix<Scalar, 6, 6> hooke() const {
    Eigen::Matrix<Scalar, 6, 6> C = Eigen::Matrix<Scalar, 6, 6>::Zero();
    C.template topLeftCorner<3, 3>().setConstant(lambda);
    C.template topLeftCorner<3, 3>().diagonal().array() += 2 * mu;
    C.template bottomRightCorner<3, 3>().diagonal().setConstant(mu);
    return C;
  }

  /// Strain-displacement matrix B (6×12) of tet t: Voigt strain = B u_e, u_e = (u_0, u_1, u_2, u_3).
  Eigen::Matrix<Scalar, 6, 12> strain_displacement(int t) const {
    const Gradients g = gradients(t);
    Eigen::Matrix<Scalar, 6, 12> B = Eigen::Matrix<Scalar, 6, 12>::Zero();
    for (int a = 0; a < 4; ++a) {
      const Scalar gx = g(a, 0), gy = g(a, 1), gz = g(a, 2);
      B(0, 3 * a + 0) = gx;
      B(1, 3 * a + 1) = gy;
      B(2, 3 * a + 2) = gz;
      B(3, 3 * a + 1) = gz, B(3, 3 * a + 2) = gy;  // gamma_yz
      B(4, 3 * a + 0) = gz, B(4, 3 * a + 2) = gx;  // gamma_xz
      B(5, 3 * a + 0) = gy, B(5, 3 * a + 1) = gx;  // gamma_xy
    }
    return B;
  }

  /// The element stiffness K_e = V_e B^T C B (12×12, N/m), DOF order (node, component).
  Matrix12 stiffness(int t) const {
    const Eigen::Matrix<Scalar, 6, 12> B = strain_displacement(t);
    return volume(t) * (B.transpose() * hooke() * B);
  }

  /// The 3×3 block K_ab of tet t seen through the rotation R (that is, R K_ab R^T), from the
  /// rotated gradients ĝ = R g: V (mu (g_a·g_b) I + mu ĝ_b ĝ_a^T + lambda ĝ_a ĝ_b^T).
  static Matrix3 rotated_block(Scalar V, Scalar lambda, Scalar mu, const Vector3& ga, const Vector3& gb, Scalar ga_dot_gb) {
    Matrix3 K = (V * lambda) * ga * gb.transpose() + (V * mu) * gb * ga.transpose();
    K.diagonal().array() += V * mu * ga_dot_gb;
    return K;
  }
};

/// Precomputes the elements of `mesh` for `material`.
/// Errors: InvalidArgument for an invalid material (see validate_material) or an empty mesh;
/// IndexOutOfRange for a node index outside [0, #N); NonFiniteValue for NaN/Inf coordinates;
/// DegenerateElement for a tet with |V| <= 1e-12 L^3 (L its longest edge); InvertedElement for a
/// tet with negative volume (TetMesh tets are positively oriented: see make_tet_mesh).
template <class Scalar>
Result<TetElements<Scalar>> compute_tet_elements(const TetMesh<Scalar>& mesh, const Material& material) try {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  if (Status s = validate_material(material); !s) return s.error();
  const int T = mesh.num_tets(), N = mesh.num_nodes();
  if (T == 0) return Error{ErrorCode::InvalidArgument, "tet mesh has no tets"};
  if (!mesh.nodes.allFinite()) return Error{ErrorCode::NonFiniteValue, "tet mesh has NaN or Inf node coordinates"};
  const LameParameters lame = lame_parameters(material);
  TetElements<Scalar> e;
  e.lambda = static_cast<Scalar>(lame.lambda);
  e.mu = static_cast<Scalar>(lame.mu);
  e.rest_inverse.resize(T, 9);
  e.volume.resize(T);
  for (int t = 0; t < T; ++t) {
    for (int k = 0; k < 4; ++k)
      if (mesh.tets(t, k) < 0 || mesh.tets(t, k) >= N)
        return Error{ErrorCode::IndexOutOfRange,
                     "tet " + std::to_string(t) + " references node " + std::to_string(mesh.tets(t, k)) + " outside [0, " + std::to_string(N) + ")"};
    const Vector3 X0 = mesh.nodes.row(mesh.tets(t, 0)).transpose();
    Matrix3 Dm;
    Scalar longest = 0;
    for (int k = 0; k < 3; ++k) {
      Dm.col(k) = mesh.nodes.row(mesh.tets(t, k + 1)).transpose() - X0;
      longest = std::max(longest, Dm.col(k).norm());
    }
    for (int i = 1; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) longest = std::max(longest, (Dm.col(i - 1) - Dm.col(j - 1)).norm());
    const Scalar V = Dm.determinant() / Scalar(6);
    if (!(std::abs(V) > Scalar(1e-12) * longest * longest * longest))
      return Error{ErrorCode::DegenerateElement, "tet " + std::to_string(t) + " has zero volume (" + std::to_string(double(V)) + " m^3)"};
    if (V < 0)
      return Error{ErrorCode::InvertedElement,
                   "tet " + std::to_string(t) + " is inverted (volume " + std::to_string(double(V)) + " m^3); tets must be positively oriented"};
    e.volume(t) = V;
    const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor> inv = Dm.inverse();
    e.rest_inverse.row(t) = Eigen::Map<const Eigen::Matrix<Scalar, 1, 9>>(inv.data());
  }
  return e;
} catch (const std::exception& ex) {
  return Error{ErrorCode::InternalError, std::string("compute_tet_elements: ") + ex.what()};
}

/// Lumped nodal masses (kg): each tet gives a quarter of rho V_e to each of its nodes.
/// @return #N masses; they sum to the body's mass
template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> lumped_masses(const TetMesh<Scalar>& mesh, const TetElements<Scalar>& elements, double density) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> m = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(mesh.num_nodes());
  for (int t = 0; t < elements.num_tets(); ++t) {
    const Scalar quarter = static_cast<Scalar>(density) * elements.volume(t) / Scalar(4);
    for (int k = 0; k < 4; ++k) m(mesh.tets(t, k)) += quarter;
  }
  return m;
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<TetElements<double>> compute_tet_elements<double>(const TetMesh<double>&, const Material&);
FRACTURE_EXTERN_TEMPLATE_FEM Eigen::VectorXd lumped_masses<double>(const TetMesh<double>&, const TetElements<double>&, double);
}  // namespace fracture
#endif
