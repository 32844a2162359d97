#pragma once
// Exact mass, centre of mass and inertia tensor of a uniform-density tet mesh.

#include <Eigen/Dense>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/mesh/tri_mesh.hpp"

namespace fracture {

/// Rigid-body mass properties.
template <class Scalar = double>
struct MassProperties {
  Scalar mass = 0;                                                            ///< (kg)
  Scalar volume = 0;                                                          ///< (m^3)
  Eigen::Matrix<Scalar, 3, 1> center = Eigen::Matrix<Scalar, 3, 1>::Zero();   ///< centre of mass (m)
  Eigen::Matrix<Scalar, 3, 3> inertia = Eigen::Matrix<Scalar, 3, 3>::Zero();  ///< inertia tensor about the centre of mass (kg m^2)
};

/// Volume moments of a set of tets, accumulated tet by tet (pieces gather theirs while they are
/// assembled): with vertices p_i relative to a reference point, ∫ p p^T dV = V/20 (sum_i p_i p_i^T
/// + s s^T), s = sum_i p_i; only the six distinct entries of the symmetric second moment are kept.
template <class Scalar>
struct MassMoments {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  Vector3 ref = Vector3::Zero();  // the first tet's first node, for accuracy far from the origin
  bool empty = true;
  Scalar volume = 0;
  Vector3 first = Vector3::Zero();
  Scalar xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;

  void add(const Vector3& x0, const Vector3& x1, const Vector3& x2, const Vector3& x3) {
    if (empty) {
      ref = x0;
      empty = false;
    }
    const Vector3 p0 = x0 - ref, p1 = x1 - ref, p2 = x2 - ref, p3 = x3 - ref;
    const Scalar V = (p1 - p0).dot((p2 - p0).cross(p3 - p0)) / Scalar(6);
    const Vector3 s = p0 + p1 + p2 + p3;
    volume += V;
    first += V * s / Scalar(4);
    const Scalar w = V / Scalar(20);
    auto entry = [&](int i, int j) { return s(i) * s(j) + p0(i) * p0(j) + p1(i) * p1(j) + p2(i) * p2(j) + p3(i) * p3(j); };
    xx += w * entry(0, 0);
    yy += w * entry(1, 1);
    zz += w * entry(2, 2);
    xy += w * entry(0, 1);
    xz += w * entry(0, 2);
    yz += w * entry(1, 2);
  }

  /// The mass properties of these tets at density rho (kg/m^3).
  MassProperties<Scalar> finish(double density) const {
    MassProperties<Scalar> mp;
    if (empty) return mp;
    Matrix3 second;
    second << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    const Scalar rho = static_cast<Scalar>(density);
    const Vector3 c = first / volume;
    const Matrix3 Jc = second - volume * c * c.transpose();
    mp.volume = volume;
    mp.mass = rho * volume;
    mp.center = c + ref;
    mp.inertia = rho * (Jc.trace() * Matrix3::Identity() - Jc);
    return mp;
  }
};

/// Mass properties of `mesh` filled with density rho (kg/m^3), integrated exactly over the tets
/// (not from a bounding box); the inertia is rho (tr(J) I - J), J the second moment about the
/// centre of mass.
template <class Scalar>
MassProperties<Scalar> mass_properties(const TetMesh<Scalar>& mesh, double density) {
  MassMoments<Scalar> moments;
  for (int t = 0; t < mesh.num_tets(); ++t)
    moments.add(mesh.nodes.row(mesh.tets(t, 0)).transpose(), mesh.nodes.row(mesh.tets(t, 1)).transpose(), mesh.nodes.row(mesh.tets(t, 2)).transpose(),
                mesh.nodes.row(mesh.tets(t, 3)).transpose());
  return moments.finish(density);
}

/// Mass properties of the solid bounded by the closed, outward-oriented surface `surface`
/// (divergence theorem: the signed tets joining one vertex to every face; Mirtich 1996), filled
/// with density rho (kg/m^3). The same accumulator as mass_properties, so both agree exactly on
/// a tet mesh and its boundary.
template <class Scalar>
MassProperties<Scalar> surface_mass_properties(const TriMesh<Scalar>& surface, double density) {
  MassMoments<Scalar> moments;
  if (surface.num_faces() == 0) return moments.finish(density);
  const Eigen::Matrix<Scalar, 3, 1> apex = surface.vertices.row(0).transpose();
  for (int f = 0; f < surface.num_faces(); ++f)
    moments.add(apex, surface.vertices.row(surface.faces(f, 0)).transpose(), surface.vertices.row(surface.faces(f, 1)).transpose(),
                surface.vertices.row(surface.faces(f, 2)).transpose());
  return moments.finish(density);
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM MassProperties<double> mass_properties<double>(const TetMesh<double>&, double);
FRACTURE_EXTERN_TEMPLATE_FEM MassProperties<double> surface_mass_properties<double>(const TriMesh<double>&, double);
}  // namespace fracture
#endif
