#pragma once
// TetMesh: linear tetrahedra with their face adjacency and boundary surface.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace fracture {

/// Local faces of a positively oriented tet (a,b,c,d) (det[b-a, c-a, d-a] > 0): face i is
/// opposite node i and its nodes are ordered so that its normal points out of the tet.
inline constexpr std::array<std::array<int, 3>, 4> kTetFaces = {{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

/// A tetrahedral mesh. `nodes` and `tets` are the data; `neighbors`, `boundary_faces` and
/// `boundary_face_tet` are derived by update_topology() and kept consistent by the functions
/// that build meshes (readers, the mesher, make_tet_mesh).
template <class Scalar = double>
struct TetMesh {
  using Nodes = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using Tets = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;
  using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

  Nodes nodes;                        ///< #N by 3 rest positions (m)
  Tets tets;                          ///< #T by 4 node indices, positively oriented
  Tets neighbors;                     ///< #T by 4: tet across local face i (kTetFaces[i]), -1 on the boundary
  Faces boundary_faces;               ///< #B by 3 boundary triangles, outward (counter-clockwise from outside)
  Eigen::VectorXi boundary_face_tet;  ///< #B: the tet owning each boundary face

  int num_nodes() const { return static_cast<int>(nodes.rows()); }
  int num_tets() const { return static_cast<int>(tets.rows()); }

  /// Rebuilds neighbors and the boundary surface from `tets`. Returns the number of faces
  /// shared by more than two tets (0 for a valid mesh; such faces are left unmatched).
  int update_topology() {
    // Each face is a key (its sorted node ids) with its tet and local index; sorting the keys
    // pairs the two sides of every interior face. 21 bits per id fit one 64-bit key.
    if (num_nodes() < (1 << 21))
      return match_faces(sorted_faces<std::uint64_t>([](const std::array<int, 3>& k) {
        return (static_cast<std::uint64_t>(k[0]) << 42) | (static_cast<std::uint64_t>(k[1]) << 21) | static_cast<std::uint64_t>(k[2]);
      }));
    return match_faces(sorted_faces<std::array<int, 3>>([](const std::array<int, 3>& k) { return k; }));
  }

 private:
  template <class Key>
  struct FaceRef {
    Key key;
    int tet, local;
    bool operator<(const FaceRef& o) const { return key != o.key ? key < o.key : tet < o.tet; }
  };

  template <class Key, class MakeKey>
  std::vector<FaceRef<Key>> sorted_faces(MakeKey&& make_key) const {
    const int T = num_tets();
    std::vector<FaceRef<Key>> faces;
    faces.reserve(static_cast<size_t>(T) * 4);
    for (int t = 0; t < T; ++t)
      for (int f = 0; f < 4; ++f) {
        std::array<int, 3> k = {tets(t, kTetFaces[f][0]), tets(t, kTetFaces[f][1]), tets(t, kTetFaces[f][2])};
        std::sort(k.begin(), k.end());
        faces.push_back({make_key(k), t, f});
      }
    std::sort(faces.begin(), faces.end());
    return faces;
  }

  // Pairs sorted faces with equal keys into neighbours; single ones are the boundary.
  template <class Face>
  int match_faces(const std::vector<Face>& faces) {
    const int T = num_tets();
    neighbors.setConstant(T, 4, -1);
    std::vector<int> boundary;
    int over_shared = 0;
    for (size_t i = 0; i < faces.size();) {
      size_t j = i + 1;
      while (j < faces.size() && faces[j].key == faces[i].key) ++j;
      if (j - i == 1) {
        boundary.push_back(static_cast<int>(i));
      } else if (j - i == 2) {
        neighbors(faces[i].tet, faces[i].local) = faces[i + 1].tet;
        neighbors(faces[i + 1].tet, faces[i + 1].local) = faces[i].tet;
      } else {
        ++over_shared;
      }
      i = j;
    }
    boundary_faces.resize(static_cast<Eigen::Index>(boundary.size()), 3);
    boundary_face_tet.resize(static_cast<Eigen::Index>(boundary.size()));
    for (size_t b = 0; b < boundary.size(); ++b) {
      const Face& f = faces[static_cast<size_t>(boundary[b])];
      for (int k = 0; k < 3; ++k) boundary_faces(static_cast<Eigen::Index>(b), k) = tets(f.tet, kTetFaces[f.local][k]);
      boundary_face_tet(static_cast<Eigen::Index>(b)) = f.tet;
    }
    return over_shared;
  }
};

}  // namespace fracture
