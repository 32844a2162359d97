#pragma once
// choose_support: the nodes and directions of a body's 3-2-1 support.

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/dof_map.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// The 3-2-1 support (see Support321) through `nodes` = {a, b, c}, or, where an entry is -1,
/// chosen far apart for a well-conditioned support: a the node farthest from `center`, b the
/// node farthest from a, c the node farthest from the line ab. Near-ties (within a relative
/// 1e-9) go to the lowest node index, so the choice does not change when the body is rotated.
/// Errors: InvalidArgument for out-of-range or repeated nodes, or a, b, c (nearly) collinear
/// (distance of c from line ab <= 1e-9 of |ab|).
template <class Scalar>
Result<Support321<Scalar>> choose_support(const TetMesh<Scalar>& mesh, const Eigen::Matrix<Scalar, 3, 1>& center,
                                          std::array<int, 3> nodes = {-1, -1, -1}) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const int N = mesh.num_nodes();
  if (N < 3) return Error{ErrorCode::InvalidArgument, "a 3-2-1 support needs at least three nodes"};
  for (int k = 0; k < 3; ++k)
    if (nodes[static_cast<std::size_t>(k)] < -1 || nodes[static_cast<std::size_t>(k)] >= N)
      return Error{ErrorCode::IndexOutOfRange,
                   "support node " + std::to_string(nodes[static_cast<std::size_t>(k)]) + " outside [0, " + std::to_string(N) + ")"};
  auto X = [&](int i) -> Vector3 { return mesh.nodes.row(i).transpose(); };
  auto argmax = [&](auto&& score) {
    int best = 0;
    Scalar best_score = score(0);
    for (int i = 1; i < N; ++i) {
      const Scalar s = score(i);
      if (s > best_score * (1 + Scalar(1e-9)) + Scalar(1e-300)) best = i, best_score = s;
    }
    return best;
  };
  if (nodes[0] < 0) nodes[0] = argmax([&](int i) { return (X(i) - center).squaredNorm(); });
  const Vector3 Xa = X(nodes[0]);
  if (nodes[1] < 0) nodes[1] = argmax([&](int i) { return (X(i) - Xa).squaredNorm(); });
  const Vector3 ab = X(nodes[1]) - Xa;
  if (nodes[2] < 0) nodes[2] = argmax([&](int i) { return ab.cross(X(i) - Xa).squaredNorm(); });
  if (nodes[0] == nodes[1] || nodes[0] == nodes[2] || nodes[1] == nodes[2])
    return Error{ErrorCode::InvalidArgument, "3-2-1 support nodes must be three different nodes"};
  const Scalar len = ab.norm();
  const Vector3 n = ab.cross(X(nodes[2]) - Xa);
  if (!(len > 0) || !(n.norm() > Scalar(1e-9) * len * len))
    return Error{ErrorCode::InvalidArgument, "3-2-1 support nodes " + std::to_string(nodes[0]) + ", " + std::to_string(nodes[1]) + ", " +
                                                 std::to_string(nodes[2]) + " are collinear"};
  Support321<Scalar> s;
  s.nodes = nodes;
  const Vector3 e1 = ab / len, normal = n.normalized();
  const Vector3 e2 = normal.cross(e1);  // in plane (a, b, c), perpendicular to ab
  s.basis_b.col(0) = e1;
  s.basis_b.col(1) = e2;
  s.basis_b.col(2) = normal;
  s.basis_c = s.basis_b;  // (t1, t2, n): the in-plane directions are free at c, n is held
  return s;
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<Support321<double>> choose_support<double>(const TetMesh<double>&, const Eigen::Vector3d&, std::array<int, 3>);
}  // namespace fracture
#endif
