#pragma once
// Post-fracture velocities from the released energy (Zheng & James, "Rigid-body fracture sound
// with precomputed soundbanks", SIGGRAPH 2010; SPEC §7). Each crack triangle i of piece d
// pushes it with s_i = a_i P_i n_i (P_i the Cauchy stress of the parent tet holding the
// triangle, n_i outward from d); one scale tau makes the kinetic energy rise by E_S - E_F.

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/mesh/tri_mesh.hpp"

namespace fracture {

/// A rigid body's motion: velocity of the point `center` and angular velocity.
template <class Scalar = double>
struct RigidMotion {
  Eigen::Matrix<Scalar, 3, 1> linear_velocity = Eigen::Matrix<Scalar, 3, 1>::Zero();   ///< (m/s) at `center`
  Eigen::Matrix<Scalar, 3, 1> angular_velocity = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< (rad/s)
  Eigen::Matrix<Scalar, 3, 1> center = Eigen::Matrix<Scalar, 3, 1>::Zero();            ///< (m)
};

/// The tau solve and the resulting piece velocities.
template <class Scalar = double>
struct TauVelocities {
  double tau = 0;                                             ///< (s): impulse per unit crack force
  double a = 0;                                               ///< quadratic coefficient of Delta E_K(tau) (J/s^2)
  double b = 0;                                               ///< linear coefficient (J/s): zero to rounding when pieces start from one rigid motion
  double released = 0;                                        ///< E_S - E_F that the pieces receive (J), 0 when negative
  std::vector<Eigen::Matrix<Scalar, 3, 1>> linear_velocity;   ///< per piece, of its centre of mass (m/s)
  std::vector<Eigen::Matrix<Scalar, 3, 1>> angular_velocity;  ///< per piece (rad/s)
};

/// @param surfaces     each piece's outward surface, crack faces tagged TriMesh::kCrackTag
/// @param parent_tet   per piece, per surface face: the parent tet holding it
/// @param stress       per parent tet, Cauchy stress (Pa, tension positive)
/// @param mass         per piece, exact mass properties
/// @param parent       the parent's rigid motion at the moment of fracture
/// @param released     E_S - E_F (J)
template <class Scalar>
TauVelocities<Scalar> tau_velocities(const std::vector<const TriMesh<Scalar>*>& surfaces, const std::vector<const std::vector<int>*>& parent_tet,
                                     const std::vector<Eigen::Matrix<Scalar, 3, 3>>& stress, const std::vector<MassProperties<Scalar>>& mass,
                                     const RigidMotion<Scalar>& parent, double released) {
  using Vec3d = Eigen::Vector3d;
  const size_t P = surfaces.size();
  TauVelocities<Scalar> out;
  out.released = released > 0 && std::isfinite(released) ? released : 0.0;
  std::vector<Vec3d> S(P, Vec3d::Zero()), J(P, Vec3d::Zero()), IinvJ(P, Vec3d::Zero());
  std::vector<Vec3d> v0(P), w0(P);
  double a = 0, b = 0;
  for (size_t d = 0; d < P; ++d) {
    const TriMesh<Scalar>& s = *surfaces[d];
    const Vec3d c = mass[d].center.template cast<double>();
    for (int f = 0; f < s.num_faces(); ++f) {
      if (s.tags.size() == 0 || s.tags(f) != TriMesh<Scalar>::kCrackTag) continue;
      const Vec3d p0 = s.vertices.row(s.faces(f, 0)).transpose().template cast<double>();
      const Vec3d p1 = s.vertices.row(s.faces(f, 1)).transpose().template cast<double>();
      const Vec3d p2 = s.vertices.row(s.faces(f, 2)).transpose().template cast<double>();
      const Vec3d area_normal = (p1 - p0).cross(p2 - p0) / 2;  // a_i n_i
      const Eigen::Matrix3d P_i = stress[static_cast<size_t>((*parent_tet[d])[static_cast<size_t>(f)])].template cast<double>();
      const Vec3d s_i = P_i * area_normal;
      S[d] += s_i;
      J[d] += ((p0 + p1 + p2) / 3 - c).cross(s_i);
    }
    const Eigen::Matrix3d I = mass[d].inertia.template cast<double>();
    IinvJ[d] = I.ldlt().solve(J[d]);
    const double m = static_cast<double>(mass[d].mass);
    w0[d] = parent.angular_velocity.template cast<double>();
    v0[d] = parent.linear_velocity.template cast<double>() + w0[d].cross(c - parent.center.template cast<double>());
    if (m > 0) a += S[d].squaredNorm() / (2 * m);
    a += J[d].dot(IinvJ[d]) / 2;
    b += v0[d].dot(S[d]) + w0[d].dot(J[d]);
  }
  out.a = a;
  out.b = b;
  // a tau^2 + b tau = released, positive root (numerically stable form).
  if (a > 0 && out.released > 0) {
    const double disc = std::sqrt(b * b + 4 * a * out.released);
    out.tau = b >= 0 ? 2 * out.released / (b + disc) : (disc - b) / (2 * a);
  }
  out.linear_velocity.resize(P);
  out.angular_velocity.resize(P);
  for (size_t d = 0; d < P; ++d) {
    const double m = static_cast<double>(mass[d].mass);
    out.linear_velocity[d] = (v0[d] + (m > 0 ? out.tau / m : 0.0) * S[d]).template cast<Scalar>();
    out.angular_velocity[d] = (w0[d] + out.tau * IinvJ[d]).template cast<Scalar>();
  }
  return out;
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FRACTURE TauVelocities<double> tau_velocities<double>(const std::vector<const TriMesh<double>*>&,
                                                                               const std::vector<const std::vector<int>*>&,
                                                                               const std::vector<Eigen::Matrix3d>&,
                                                                               const std::vector<MassProperties<double>>&, const RigidMotion<double>&,
                                                                               double);
}  // namespace fracture
#endif
