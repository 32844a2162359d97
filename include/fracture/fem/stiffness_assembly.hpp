#pragma once
// StiffnessAssembler: the global sparsity pattern of a constrained stiffness matrix, built once,
// with an index map from every element entry to its value slot, so that re-assembly (linear or
// corotational, K' = sum R_e K_e R_e^T) writes values only.

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "fracture/fem/dof_map.hpp"
#include "fracture/fem/tet_elements.hpp"
#include "fracture/mesh/tet_mesh.hpp"

namespace fracture {

/// Pattern and slot map of the lower triangle (column-major) of the stiffness restricted to the
/// unknowns of a DofMap. Each tet contributes 78 entries of its symmetric 12×12 matrix to the lower
/// triangle (6 off-diagonal 3×3 blocks and the lower halves of 4 diagonal blocks).
template <class Scalar = double>
class StiffnessAssembler {
 public:
  using SparseMatrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  static constexpr int kEntries = 78;

  StiffnessAssembler() = default;

  /// Builds the pattern of `mesh`'s stiffness over the unknowns of `dofs` (values zero).
  StiffnessAssembler(const TetMesh<Scalar>& mesh, const DofMap<Scalar>& dofs) {
    const int N = mesh.num_nodes(), T = mesh.num_tets();
    const int n = dofs.num_free;
    // Node graph, lower part: for each column node j, the row nodes i >= j sharing a tet.
    std::vector<std::pair<int, int>> pairs;  // (j, i)
    pairs.reserve(static_cast<std::size_t>(T) * 10);
    for (int t = 0; t < T; ++t)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const int i = mesh.tets(t, a), j = mesh.tets(t, b);
          if (i >= j) pairs.emplace_back(j, i);
        }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    std::vector<int> node_start(static_cast<std::size_t>(N) + 1, 0);
    for (const auto& p : pairs) ++node_start[static_cast<std::size_t>(p.first) + 1];
    for (int j = 0; j < N; ++j) node_start[static_cast<std::size_t>(j) + 1] += node_start[static_cast<std::size_t>(j)];

    // Columns of unknowns, in order (the numbering is monotone in node, then component).
    std::vector<int> outer(static_cast<std::size_t>(n) + 1, 0);
    std::vector<int> inner;
    inner.reserve(pairs.size() * 9);
    int column = 0;
    for (int j = 0; j < N; ++j)
      for (int cj = 0; cj < 3; ++cj) {
        const int c = dofs.index(3 * j + cj);
        if (c < 0) continue;
        for (int k = node_start[static_cast<std::size_t>(j)]; k < node_start[static_cast<std::size_t>(j) + 1]; ++k) {
          const int i = pairs[static_cast<std::size_t>(k)].second;
          for (int ci = (i == j ? cj : 0); ci < 3; ++ci) {
            const int r = dofs.index(3 * i + ci);
            if (r >= 0) inner.push_back(r);
          }
        }
        outer[static_cast<std::size_t>(++column)] = static_cast<int>(inner.size());
      }
    pattern_.resize(n, n);
    pattern_.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), pattern_.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), pattern_.innerIndexPtr());
    std::fill(pattern_.valuePtr(), pattern_.valuePtr() + inner.size(), Scalar(0));

    // Slot of every lower-triangle element entry, in the order assemble() visits them.
    slots_.resize(static_cast<std::size_t>(T) * kEntries);
    for (int t = 0; t < T; ++t) {
      int e = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const int i = mesh.tets(t, a), j = mesh.tets(t, b);
          if (i < j) continue;
          for (int ci = 0; ci < 3; ++ci)
            for (int cj = 0, cj_end = a == b ? ci + 1 : 3; cj < cj_end; ++cj) {
              const int r = dofs.index(3 * i + ci), c = dofs.index(3 * j + cj);
              int slot = -1;
              if (r >= 0 && c >= 0) {
                const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[c];
                const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[c + 1];
                slot = static_cast<int>(std::lower_bound(begin, end, r) - pattern_.innerIndexPtr());
              }
              slots_[static_cast<std::size_t>(t) * kEntries + static_cast<std::size_t>(e++)] = slot;
            }
        }
    }
  }

  /// The pattern (values zero): copy it once, then assemble() into the copy.
  const SparseMatrix& pattern() const { return pattern_; }

  /// K = sum_e B^T (R_e K_e R_e^T) B over the unknowns, written into `K` (which must have this
  /// pattern, e.g. a copy of pattern()): values are overwritten, the structure is untouched.
  /// @param rotations  #T element rotations (in the frame of the unknowns), or nullptr for R = I (linear)
  void assemble(const TetMesh<Scalar>& mesh, const TetElements<Scalar>& elements, const DofMap<Scalar>& dofs, const std::vector<Matrix3>* rotations,
                SparseMatrix& K) const {
    Scalar* values = K.valuePtr();
    std::fill(values, values + K.nonZeros(), Scalar(0));
    const Scalar lambda = elements.lambda, mu = elements.mu;
    for (int t = 0; t < elements.num_tets(); ++t) {
      const int* slot = &slots_[static_cast<std::size_t>(t) * kEntries];
      const Eigen::Matrix<Scalar, 4, 3> g = elements.gradients(t);
      Vector3 gr[4];
      const Vector3 g0[4] = {g.row(0).transpose(), g.row(1).transpose(), g.row(2).transpose(), g.row(3).transpose()};
      for (int a = 0; a < 4; ++a) gr[a] = rotations ? Vector3((*rotations)[static_cast<std::size_t>(t)] * g0[a]) : g0[a];
      const Scalar V = elements.volume(t);
      const Matrix3* basis[4];
      for (int a = 0; a < 4; ++a) basis[a] = dofs.basis(mesh.tets(t, a));
      int e = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          if (mesh.tets(t, a) < mesh.tets(t, b)) continue;
          Matrix3 Kab = TetElements<Scalar>::rotated_block(V, lambda, mu, gr[a], gr[b], g0[a].dot(g0[b]));
          if (basis[a]) Kab = basis[a]->transpose() * Kab;
          if (basis[b]) Kab = Kab * *basis[b];
          if (a == b) {
            for (int ci = 0; ci < 3; ++ci)
              for (int cj = 0; cj <= ci; ++cj, ++e)
                if (slot[e] >= 0) values[slot[e]] += Kab(ci, cj);
          } else {
            for (int ci = 0; ci < 3; ++ci)
              for (int cj = 0; cj < 3; ++cj, ++e)
                if (slot[e] >= 0) values[slot[e]] += Kab(ci, cj);
          }
        }
    }
  }

  /// Bytes of the pattern and the slot map.
  std::size_t memory_bytes() const {
    return slots_.size() * sizeof(int) + static_cast<std::size_t>(pattern_.nonZeros()) * (sizeof(Scalar) + sizeof(int)) +
           static_cast<std::size_t>(pattern_.cols() + 1) * sizeof(int);
  }

 private:
  SparseMatrix pattern_;
  std::vector<int> slots_;  // #T × kEntries
};

}  // namespace fracture
