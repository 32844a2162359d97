#pragma once
// Geometry of single tets and whole tet meshes: signed volume, dihedral angles, quality.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "fracture/mesh/tet_mesh.hpp"

namespace fracture {

/// Signed volume (m^3) of the tet (a,b,c,d): det[b-a, c-a, d-a] / 6, positive when oriented.
template <class Scalar>
Scalar tet_signed_volume(const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b, const Eigen::Matrix<Scalar, 3, 1>& c,
                         const Eigen::Matrix<Scalar, 3, 1>& d) {
  return (b - a).dot((c - a).cross(d - a)) / Scalar(6);
}

/// The six interior dihedral angles (radians) of a tet, one per edge. A degenerate tet
/// (a zero-area face) gives NaN for the angles at that face.
template <class Scalar>
Eigen::Matrix<Scalar, 6, 1> tet_dihedral_angles(const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b,
                                                const Eigen::Matrix<Scalar, 3, 1>& c, const Eigen::Matrix<Scalar, 3, 1>& d) {
  using V = Eigen::Matrix<Scalar, 3, 1>;
  const V p[4] = {a, b, c, d};
  // Outward face normals, face i opposite node i.
  V n[4];
  for (int f = 0; f < 4; ++f) {
    const V& p0 = p[kTetFaces[f][0]];
    n[f] = (p[kTetFaces[f][1]] - p0).cross(p[kTetFaces[f][2]] - p0);
    const Scalar len = n[f].norm();
    n[f] = len > Scalar(0) ? V(n[f] / len) : V::Constant(std::numeric_limits<Scalar>::quiet_NaN());
  }
  // The edge (i,j) lies on the two faces opposite the other two nodes k,l; the interior
  // dihedral angle there is pi minus the angle between those outward normals.
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  Eigen::Matrix<Scalar, 6, 1> angles;
  for (int e = 0; e < 6; ++e) {
    int other[2], m = 0;
    for (int k = 0; k < 4; ++k)
      if (k != kEdges[e][0] && k != kEdges[e][1]) other[m++] = k;
    const Scalar cosine = std::clamp(-n[other[0]].dot(n[other[1]]), Scalar(-1), Scalar(1));
    angles(e) = std::acos(cosine);
  }
  return angles;
}

/// Summary of the element quality of a tet mesh.
template <class Scalar>
struct TetQuality {
  Scalar volume = 0;            ///< total signed volume (m^3)
  Scalar min_volume = 0;        ///< smallest signed tet volume (m^3)
  Scalar min_dihedral_deg = 0;  ///< smallest dihedral angle over all tets (degrees)
  Scalar max_dihedral_deg = 0;  ///< largest dihedral angle over all tets (degrees)
  int inverted = 0;             ///< tets with signed volume <= 0
};

/// Volume and dihedral-angle statistics of a mesh.
template <class Scalar>
TetQuality<Scalar> tet_quality(const TetMesh<Scalar>& mesh) {
  using V = Eigen::Matrix<Scalar, 3, 1>;
  TetQuality<Scalar> q;
  q.min_volume = std::numeric_limits<Scalar>::infinity();
  q.min_dihedral_deg = std::numeric_limits<Scalar>::infinity();
  q.max_dihedral_deg = -std::numeric_limits<Scalar>::infinity();
  const Scalar to_deg = Scalar(180) / Scalar(EIGEN_PI);
  for (int t = 0; t < mesh.num_tets(); ++t) {
    const V a = mesh.nodes.row(mesh.tets(t, 0)).transpose(), b = mesh.nodes.row(mesh.tets(t, 1)).transpose();
    const V c = mesh.nodes.row(mesh.tets(t, 2)).transpose(), d = mesh.nodes.row(mesh.tets(t, 3)).transpose();
    const Scalar v = tet_signed_volume(a, b, c, d);
    q.volume += v;
    q.min_volume = std::min(q.min_volume, v);
    if (!(v > Scalar(0))) ++q.inverted;
    const auto angles = tet_dihedral_angles(a, b, c, d);
    for (int e = 0; e < 6; ++e) {
      const Scalar deg = angles(e) * to_deg;
      if (!std::isfinite(deg)) {
        q.min_dihedral_deg = 0;
        q.max_dihedral_deg = 180;
        continue;
      }
      q.min_dihedral_deg = std::min(q.min_dihedral_deg, deg);
      q.max_dihedral_deg = std::max(q.max_dihedral_deg, deg);
    }
  }
  if (mesh.num_tets() == 0) q.min_volume = q.min_dihedral_deg = q.max_dihedral_deg = 0;
  return q;
}

}  // namespace fracture
