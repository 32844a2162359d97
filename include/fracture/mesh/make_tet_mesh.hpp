#pragma once
// make_tet_mesh: the one place where a tet mesh supplied from outside (a file, the user) is
// validated and repaired where the repair is unambiguous. Every reader calls it.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/mesh/detail/disjoint_sets.hpp"
#include "fracture/mesh/detail/text_io.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// What make_tet_mesh found and repaired in a supplied tet mesh.
struct TetMeshReport {
  static constexpr int kMaxExamples = 8;  ///< size cap of reoriented_examples

  int reoriented_tets = 0;               ///< inverted tets (negative volume) whose nodes 1 and 2 were swapped
  std::vector<int> reoriented_examples;  ///< the first (at most kMaxExamples) reoriented tets, input indices
  int removed_unreferenced_nodes = 0;    ///< nodes used by no tet, removed
  int components = 0;                    ///< face-connected components of tets
  int boundary_faces = 0;                ///< faces owned by a single tet (#B of the result)
};

namespace detail {

/// Smallest rotation of a triangle: two faces with the same node set have the same orientation
/// exactly when their smallest rotations are equal.
inline std::array<int, 3> smallest_rotation(int a, int b, int c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

inline std::string tet_string(const int* t) {
  return "(" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) + ", " + std::to_string(t[3]) + ")";
}

template <class Scalar>
Result<TetMesh<Scalar>> make_tet_mesh_impl(typename TetMesh<Scalar>::Nodes nodes, typename TetMesh<Scalar>::Tets tets, TetMeshReport* report,
                                           const std::string& source) {
  using V = Eigen::Vector3d;  // checks in double: exact for float input and far below the tolerances
  const std::string name = source_name(source, "tet mesh");
  const int N = static_cast<int>(nodes.rows());
  const int T = static_cast<int>(tets.rows());
  TetMeshReport rep;

  if (T == 0)
    return Error{source.empty() ? ErrorCode::InvalidArgument : ErrorCode::EmptyFile,
                 name + " contains no tetrahedra (" + std::to_string(N) + " nodes)"};

  {  // NaN / Inf coordinates
    int count = 0, first = -1;
    for (int i = 0; i < N; ++i)
      if (!nodes.row(i).allFinite()) {
        if (count++ == 0) first = i;
      }
    if (count > 0)
      return Error{ErrorCode::NonFiniteValue,
                   name + ": " + std::to_string(count) + " node(s) with NaN or Inf coordinates; first: node " + std::to_string(first)};
  }
  {  // indices out of range
    int count = 0, first = -1, first_node = 0;
    for (int t = 0; t < T; ++t)
      for (int k = 0; k < 4; ++k)
        if (tets(t, k) < 0 || tets(t, k) >= N) {
          if (count == 0) first = t, first_node = tets(t, k);
          ++count;
          break;
        }
    if (count > 0)
      return Error{ErrorCode::IndexOutOfRange, name + ": " + std::to_string(count) + " tet(s) reference nodes outside [0, " + std::to_string(N) +
                                                   "); first: tet " + std::to_string(first) + " references node " + std::to_string(first_node)};
  }
  {  // repeated nodes
    int count = 0, first = -1;
    for (int t = 0; t < T; ++t) {
      const int* n = &tets(t, 0);
      if (n[0] == n[1] || n[0] == n[2] || n[0] == n[3] || n[1] == n[2] || n[1] == n[3] || n[2] == n[3]) {
        if (count++ == 0) first = t;
      }
    }
    if (count > 0)
      return Error{ErrorCode::DegenerateElement, name + ": " + std::to_string(count) + " tet(s) repeat a node; first: tet " + std::to_string(first) +
                                                     " " + tet_string(&tets(first, 0))};
  }

  // Zero volume, then re-orientation of inverted tets.
  std::vector<char> flipped(static_cast<size_t>(T), 0);
  {
    int count = 0, first = -1;
    for (int t = 0; t < T; ++t) {
      V p[4];
      for (int k = 0; k < 4; ++k) p[k] = nodes.row(tets(t, k)).transpose().template cast<double>();
      const double volume = (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])) / 6.0;
      double longest = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) longest = std::max(longest, (p[i] - p[j]).squaredNorm());
      longest = std::sqrt(longest);
      if (!(std::abs(volume) > 1e-12 * longest * longest * longest)) {
        if (count++ == 0) first = t;
      } else if (volume < 0) {
        flipped[static_cast<size_t>(t)] = 1;
      }
    }
    if (count > 0)
      return Error{ErrorCode::DegenerateElement, name + ": " + std::to_string(count) +
                                                     " tet(s) with zero volume (|V| <= 1e-12 L^3, L the longest "
                                                     "edge); first: tet " +
                                                     std::to_string(first) + " " + tet_string(&tets(first, 0))};
  }
  for (int t = 0; t < T; ++t)
    if (flipped[static_cast<size_t>(t)]) {
      std::swap(tets(t, 1), tets(t, 2));
      if (static_cast<int>(rep.reoriented_examples.size()) < TetMeshReport::kMaxExamples) rep.reoriented_examples.push_back(t);
      ++rep.reoriented_tets;
    }

  // Faces: none shared by more than two tets, and every shared face seen with opposite
  // orientations (its two tets on opposite sides). Otherwise the elements overlap.
  {
    struct FaceRef {
      std::array<int, 3> key;       // sorted nodes
      std::array<int, 3> oriented;  // smallest rotation of the outward face
      int tet;
    };
    std::vector<FaceRef> faces;
    faces.reserve(static_cast<size_t>(T) * 4);
    for (int t = 0; t < T; ++t)
      for (const auto& lf : kTetFaces) {
        const int a = tets(t, lf[0]), b = tets(t, lf[1]), c = tets(t, lf[2]);
        std::array<int, 3> key = {a, b, c};
        std::sort(key.begin(), key.end());
        faces.push_back({key, smallest_rotation(a, b, c), t});
      }
    std::sort(faces.begin(), faces.end(), [](const FaceRef& x, const FaceRef& y) { return x.key != y.key ? x.key < y.key : x.tet < y.tet; });
    int over_shared = 0, overlaps = 0;
    size_t first_over = 0, first_overlap = 0;
    for (size_t i = 0; i < faces.size();) {
      size_t j = i + 1;
      while (j < faces.size() && faces[j].key == faces[i].key) ++j;
      if (j - i > 2) {
        if (over_shared++ == 0) first_over = i;
      } else if (j - i == 2 && faces[i].oriented == faces[i + 1].oriented) {
        if (overlaps++ == 0) first_overlap = i;
      }
      i = j;
    }
    auto face_string = [](const std::array<int, 3>& k) {
      return "(" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " + std::to_string(k[2]) + ")";
    };
    if (over_shared > 0) {
      const FaceRef& f = faces[first_over];
      std::string owners;
      for (size_t k = first_over; k < faces.size() && faces[k].key == f.key; ++k)
        owners += (owners.empty() ? "" : ", ") + std::to_string(faces[k].tet);
      return Error{ErrorCode::NonManifold, name + ": " + std::to_string(over_shared) + " face(s) shared by more than two tets; first: face " +
                                               face_string(f.key) + " shared by tets " + owners};
    }
    if (overlaps > 0) {
      const int a = faces[first_overlap].tet, b = faces[first_overlap + 1].tet;
      const bool fa = flipped[static_cast<size_t>(a)] != 0, fb = flipped[static_cast<size_t>(b)] != 0;
      const int culprit = fb || !fa ? b : a;
      const int other = culprit == a ? b : a;
      const std::string where = " across face " + face_string(faces[first_overlap].key) + " (" + std::to_string(overlaps) + " such face(s))";
      if (fa || fb)
        return Error{ErrorCode::InvertedElement, name + ": tet " + std::to_string(culprit) +
                                                     " is inverted and cannot be re-oriented unambiguously: re-oriented, it overlaps tet " +
                                                     std::to_string(other) + where};
      return Error{ErrorCode::InvertedElement,
                   name + ": tet " + std::to_string(culprit) + " overlaps tet " + std::to_string(other) + ": both lie on the same side" + where};
    }
  }

  // Remove unreferenced nodes, keeping the relative order of the others.
  std::vector<int> new_index(static_cast<size_t>(N), -1);
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < 4; ++k) new_index[static_cast<size_t>(tets(t, k))] = 0;
  int kept = 0;
  for (int i = 0; i < N; ++i)
    if (new_index[static_cast<size_t>(i)] == 0) new_index[static_cast<size_t>(i)] = kept++;
  TetMesh<Scalar> mesh;
  if (kept == N) {
    mesh.nodes = std::move(nodes);
  } else {
    mesh.nodes.resize(kept, 3);
    for (int i = 0; i < N; ++i)
      if (new_index[static_cast<size_t>(i)] >= 0) mesh.nodes.row(new_index[static_cast<size_t>(i)]) = nodes.row(i);
    for (int t = 0; t < T; ++t)
      for (int k = 0; k < 4; ++k) tets(t, k) = new_index[static_cast<size_t>(tets(t, k))];
  }
  rep.removed_unreferenced_nodes = N - kept;
  mesh.tets = std::move(tets);

  if (mesh.update_topology() != 0) return Error{ErrorCode::InternalError, name + ": faces shared by more than two tets after validation"};
  DisjointSets sets(T);
  for (int t = 0; t < T; ++t)
    for (int f = 0; f < 4; ++f)
      if (mesh.neighbors(t, f) >= 0) sets.unite(t, mesh.neighbors(t, f));
  for (int t = 0; t < T; ++t) rep.components += sets.find(t) == t;
  rep.boundary_faces = static_cast<int>(mesh.boundary_faces.rows());
  if (report) *report = std::move(rep);
  return mesh;
}

}  // namespace detail

/// Validates a supplied tet mesh and returns it ready for use, or the first problem found.
///
/// Checks, in this order, each failing with its own code and a message naming `source` (a file
/// name; may be empty), the first offending element and the count:
///   - no tets: EmptyFile (when `source` is set) or InvalidArgument;
///   - NaN or Inf coordinates (any node): NonFiniteValue;
///   - a node index outside [0, #N): IndexOutOfRange;
///   - a node repeated in a tet, or zero volume (|signed volume| <= 1e-12 L^3, L the tet's longest
///     edge): DegenerateElement;
///   - a face shared by more than two tets: NonManifold;
///   - inverted tets (negative signed volume) are re-oriented by swapping nodes 1 and 2. That is
///     unambiguous only if afterwards every face shared by two tets has them on opposite sides
///     (the face appears with opposite orientations); two tets on the same side of their shared
///     face overlap, and give InvertedElement naming the tet (the re-oriented one, if any).
/// Nodes used by no tet are removed, keeping the relative order of the others (tets are
/// renumbered accordingly; tets keep their order). The result has update_topology() applied.
///
/// @param nodes   #N by 3 node positions (m)
/// @param tets    #T by 4 node indices, any orientation
/// @param report  optional; filled on success with the repairs and the topology summary
/// @param source  name of the data source (file) for messages
template <class Scalar = double>
Result<TetMesh<Scalar>> make_tet_mesh(typename TetMesh<Scalar>::Nodes nodes, typename TetMesh<Scalar>::Tets tets, TetMeshReport* report = nullptr,
                                      const std::string& source = "") {
  try {
    return detail::make_tet_mesh_impl<Scalar>(std::move(nodes), std::move(tets), report, source);
  } catch (...) {
    return detail::error_from_exception(detail::source_name(source, "tet mesh"));
  }
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_MESH Result<TetMesh<double>> detail::make_tet_mesh_impl<double>(TetMesh<double>::Nodes, TetMesh<double>::Tets,
                                                                                         TetMeshReport*, const std::string&);
}  // namespace fracture
#endif
