#pragma once
// BoundarySurface: what the contact load needs of a body's surface: boundary nodes with their
// areas and normals, face normals and areas, and a closest-point tree for projecting contacts.

#include <Eigen/Dense>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/elastic_forces.hpp"
#include "fracture/mesh/closest_point.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/mesh/tri_mesh.hpp"

namespace fracture {

/// The boundary of a tet mesh, prepared for contact loads.
template <class Scalar = double>
struct BoundarySurface {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  std::vector<int> nodes;           ///< boundary nodes (indices into the mesh), ascending
  Eigen::VectorXi node_slot;        ///< #N: position in `nodes`, or -1 for interior nodes
  Vector node_area;                 ///< per boundary node: a third of the adjacent boundary faces' area (m^2)
  NodalMatrix<Scalar> node_normal;  ///< per boundary node: area-weighted unit outward normal
  NodalMatrix<Scalar> face_normal;  ///< #B faces: unit outward normals
  Vector face_area;                 ///< #B faces (m^2)
  Scalar mean_edge = 0;             ///< mean boundary edge length (m)
  ClosestPointTree<Scalar> tree;    ///< over the boundary faces (face ids = rows of boundary_faces)
};

/// Builds the BoundarySurface of `mesh` (boundary_faces must be up to date).
template <class Scalar>
BoundarySurface<Scalar> make_boundary_surface(const TetMesh<Scalar>& mesh) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  BoundarySurface<Scalar> s;
  const int F = static_cast<int>(mesh.boundary_faces.rows());
  s.node_slot.setConstant(mesh.num_nodes(), -1);
  for (int f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) s.node_slot(mesh.boundary_faces(f, k)) = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (s.node_slot(i) == 0) {
      s.node_slot(i) = static_cast<int>(s.nodes.size());
      s.nodes.push_back(i);
    }
  const int B = static_cast<int>(s.nodes.size());
  s.node_area.setZero(B);
  s.node_normal.setZero(B, 3);
  s.face_normal.resize(F, 3);
  s.face_area.resize(F);
  Scalar edges = 0;
  for (int f = 0; f < F; ++f) {
    const Vector3 a = mesh.nodes.row(mesh.boundary_faces(f, 0)).transpose();
    const Vector3 b = mesh.nodes.row(mesh.boundary_faces(f, 1)).transpose();
    const Vector3 c = mesh.nodes.row(mesh.boundary_faces(f, 2)).transpose();
    const Vector3 n = (b - a).cross(c - a);
    const Scalar twice_area = n.norm();
    s.face_area(f) = twice_area / 2;
    s.face_normal.row(f) = (twice_area > 0 ? Vector3(n / twice_area) : Vector3(Vector3::Zero())).transpose();
    edges += (b - a).norm() + (c - b).norm() + (a - c).norm();
    for (int k = 0; k < 3; ++k) {
      const int slot = s.node_slot(mesh.boundary_faces(f, k));
      s.node_area(slot) += s.face_area(f) / 3;
      s.node_normal.row(slot) += n.transpose() / 2;  // area-weighted
    }
  }
  for (int i = 0; i < B; ++i) {
    const Scalar len = s.node_normal.row(i).norm();
    if (len > 0) s.node_normal.row(i) /= len;
  }
  s.mean_edge = F > 0 ? edges / (3 * F) : Scalar(0);
  TriMesh<Scalar> surface;
  surface.vertices = mesh.nodes;
  surface.faces = mesh.boundary_faces;
  s.tree = ClosestPointTree<Scalar>(surface);
  return s;
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM BoundarySurface<double> make_boundary_surface<double>(const TetMesh<double>&);
}  // namespace fracture
#endif
