#pragma once
// DofMap: which nodal displacement components are unknowns of a constrained system, in which
// local basis, and their numbering. Supports fixed nodes (all three components) and the
// statically determinate 3-2-1 support whose directions follow the body.

#include <Eigen/Dense>
#include <array>
#include <vector>

namespace fracture {

/// Maps the 3N nodal components to unknowns. Node i's displacement is u_i = B_i ũ_i with B_i
/// its local basis (identity for most nodes; see `basis`) and ũ_i its local components; a local
/// component is either an unknown (index >= 0) or constrained (-1). Unknowns are numbered node
/// by node, then component, so the numbering is monotone in (node, component).
template <class Scalar = double>
struct DofMap {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Eigen::VectorXi index;               ///< 3N: unknown of (node i, local component k) at 3 i + k, or -1
  int num_free = 0;                    ///< number of unknowns
  Eigen::VectorXi basis_slot;          ///< #N: index into `bases`, or -1 for the identity basis
  std::vector<Matrix3> bases;          ///< local bases (columns: local axes, orthonormal, rest frame)
  std::vector<int> constrained_nodes;  ///< nodes with at least one constrained component, ascending

  int num_nodes() const { return static_cast<int>(basis_slot.size()); }
  /// Local basis of `node`, or nullptr for the identity.
  const Matrix3* basis(int node) const {
    const int s = basis_slot(node);
    return s < 0 ? nullptr : &bases[static_cast<std::size_t>(s)];
  }
};

namespace detail {
template <class Scalar>
void number_dofs(DofMap<Scalar>& d) {
  int next = 0;
  d.constrained_nodes.clear();
  for (int i = 0; i < d.num_nodes(); ++i) {
    bool constrained = false;
    for (int k = 0; k < 3; ++k) {
      if (d.index(3 * i + k) >= 0)
        d.index(3 * i + k) = next++;
      else
        constrained = true;
    }
    if (constrained) d.constrained_nodes.push_back(i);
  }
  d.num_free = next;
}
}  // namespace detail

/// Every component of the nodes in `fixed` constrained (identity bases). Indices must be in
/// [0, num_nodes) (duplicates are harmless).
template <class Scalar = double>
DofMap<Scalar> make_fixed_dof_map(int num_nodes, const std::vector<int>& fixed) {
  DofMap<Scalar> d;
  d.index.setZero(3 * num_nodes);
  d.basis_slot.setConstant(num_nodes, -1);
  for (const int i : fixed) d.index.template segment<3>(3 * i).setConstant(-1);
  detail::number_dofs(d);
  return d;
}

/// A statically determinate 3-2-1 support: node a held in all three directions, node b in the
/// two directions perpendicular to (X_b - X_a), node c along the normal of the plane (a, b, c).
/// The directions are attached to the body (not to the coordinate axes), so the same support
/// rotates with a rotated body.
template <class Scalar = double>
struct Support321 {
  std::array<int, 3> nodes = {-1, -1, -1};  ///< a, b, c
  /// Local basis at b: columns (e1 = (X_b-X_a)/|X_b-X_a|, e2, e3); e2 and e3 are held.
  Eigen::Matrix<Scalar, 3, 3> basis_b = Eigen::Matrix<Scalar, 3, 3>::Identity();
  /// Local basis at c: columns (t1, t2, n), n the unit normal of plane (a, b, c); n is held.
  Eigen::Matrix<Scalar, 3, 3> basis_c = Eigen::Matrix<Scalar, 3, 3>::Identity();
};

/// The DofMap of a 3-2-1 support.
template <class Scalar = double>
DofMap<Scalar> make_support_dof_map(int num_nodes, const Support321<Scalar>& s) {
  DofMap<Scalar> d;
  d.index.setZero(3 * num_nodes);
  d.basis_slot.setConstant(num_nodes, -1);
  const int a = s.nodes[0], b = s.nodes[1], c = s.nodes[2];
  d.index.template segment<3>(3 * a).setConstant(-1);
  d.index(3 * b + 1) = d.index(3 * b + 2) = -1;
  d.index(3 * c + 2) = -1;
  d.bases = {s.basis_b, s.basis_c};
  d.basis_slot(b) = 0;
  d.basis_slot(c) = 1;
  detail::number_dofs(d);
  return d;
}

}  // namespace fracture
