#pragma once
// TriMesh: a triangle surface (the input of the mesher, the output surface of a piece).

#include <Eigen/Core>

namespace fracture {

/// A triangle surface. Closed surfaces are oriented counter-clockwise seen from outside
/// (normals point out of the body).
template <class Scalar = double>
struct TriMesh {
  using Vertices = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

  Vertices vertices;     ///< #V by 3 positions (m)
  Faces faces;           ///< #F by 3 vertex indices
  Eigen::VectorXi tags;  ///< #F face tags (kSurfaceTag, kCrackTag), or empty when untagged

  static constexpr int kSurfaceTag = 0;  ///< a face of the original body surface
  static constexpr int kCrackTag = 1;    ///< a face created by fracture (interior material)

  int num_vertices() const { return static_cast<int>(vertices.rows()); }
  int num_faces() const { return static_cast<int>(faces.rows()); }
};

}  // namespace fracture
