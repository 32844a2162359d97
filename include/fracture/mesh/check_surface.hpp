#pragma once
// check_surface: what is wrong with a triangle surface, counted; prepare_closed_surface: the
// welded, outward surface the mesher can use, or the first fatal problem as an Error.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/mesh/detail/disjoint_sets.hpp"
#include "fracture/mesh/detail/text_io.hpp"
#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// The defects and the topology of a triangle surface, as counted by check_surface. Everything
/// from `degenerate_faces` on is computed on the connectivity after welding exactly coincident
/// vertices, so a seam of duplicated vertices does not look like a hole. Faces with an
/// out-of-range index are left out of those counts; so are collapsed faces (a repeated vertex
/// after welding), which have no edges of their own.
struct SurfaceReport {
  int vertices = 0;                                  ///< #V of the input
  int faces = 0;                                     ///< #F of the input
  int non_finite_vertices = 0;                       ///< vertices with a NaN or Inf coordinate
  int out_of_range_indices = 0;                      ///< face indices outside [0, #V)
  int degenerate_faces = 0;                          ///< collapsed faces plus faces of zero area (|cross| <= 1e-12 L^2)
  int collapsed_faces = 0;                           ///< of those, faces with a repeated vertex (after welding)
  int duplicate_vertices = 0;                        ///< vertices at exactly the position of a lower-numbered one
  int unreferenced_vertices = 0;                     ///< welded vertices used by no in-range face
  int boundary_edges = 0;                            ///< edges used by one face (holes)
  int unwelded_boundary_edges = 0;                   ///< the same count before welding (seams of duplicated vertices included)
  int non_manifold_edges = 0;                        ///< edges used by three or more faces
  int inconsistent_edges = 0;                        ///< edges that both their faces traverse in the same direction
  int components = 0;                                ///< edge-connected components of faces
  double volume = 0;                                 ///< enclosed signed volume (m^3), positive when outward; meaningful when closed
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< bounding-box size of the referenced vertices (m)

  // First offenders, for messages (input indices; edges as welded vertex pairs; -1 when none).
  int first_non_finite_vertex = -1;
  int first_out_of_range_face = -1;
  int first_degenerate_face = -1;
  std::array<int, 2> first_boundary_edge = {-1, -1};
  std::array<int, 2> first_non_manifold_edge = {-1, -1};
  std::array<int, 2> first_inconsistent_edge = {-1, -1};

  bool closed() const { return boundary_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0; }
  bool consistently_oriented() const { return inconsistent_edges == 0; }
};

namespace detail {

/// What check_surface computes on the way, reused by prepare_closed_surface.
struct SurfaceAnalysis {
  SurfaceReport report;
  std::vector<int> weld;        // #V: the lowest-numbered vertex at the same position
  std::vector<char> face_kept;  // #F: in range and not collapsed
};

template <class Scalar>
SurfaceAnalysis analyze_surface(const TriMesh<Scalar>& mesh) {
  using V = Eigen::Vector3d;  // in double: exact for float input
  SurfaceAnalysis out;
  SurfaceReport& r = out.report;
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  r.vertices = nv;
  r.faces = nf;
  auto vertex = [&](int i) -> V { return mesh.vertices.row(i).transpose().template cast<double>(); };

  std::vector<char> finite(static_cast<size_t>(nv), 1);
  for (int i = 0; i < nv; ++i)
    if (!mesh.vertices.row(i).allFinite()) {
      finite[static_cast<size_t>(i)] = 0;
      if (r.non_finite_vertices++ == 0) r.first_non_finite_vertex = i;
    }

  // Weld exactly equal positions onto the lowest index (non-finite vertices stay apart).
  out.weld.resize(static_cast<size_t>(nv));
  std::vector<int> order;
  order.reserve(static_cast<size_t>(nv));
  for (int i = 0; i < nv; ++i) {
    out.weld[static_cast<size_t>(i)] = i;
    if (finite[static_cast<size_t>(i)]) order.push_back(i);
  }
  auto less = [&](int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (mesh.vertices(a, k) != mesh.vertices(b, k)) return mesh.vertices(a, k) < mesh.vertices(b, k);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  for (size_t i = 1; i < order.size(); ++i) {
    const int a = order[i - 1], b = order[i];
    if (mesh.vertices.row(a) == mesh.vertices.row(b)) {
      out.weld[static_cast<size_t>(b)] = out.weld[static_cast<size_t>(a)];  // a sorts first: lowest index
      ++r.duplicate_vertices;
    }
  }

  // Faces: range, collapse, area; referenced vertices and their bounding box.
  out.face_kept.assign(static_cast<size_t>(nf), 0);
  std::vector<char> referenced(static_cast<size_t>(nv), 0);
  V lo = V::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int f = 0; f < nf; ++f) {
    bool in_range = true;
    for (int k = 0; k < 3; ++k)
      if (mesh.faces(f, k) < 0 || mesh.faces(f, k) >= nv) {
        in_range = false;
        ++r.out_of_range_indices;
      }
    if (!in_range) {
      if (r.first_out_of_range_face < 0) r.first_out_of_range_face = f;
      continue;
    }
    int w[3];
    for (int k = 0; k < 3; ++k) {
      w[k] = out.weld[static_cast<size_t>(mesh.faces(f, k))];
      referenced[static_cast<size_t>(w[k])] = 1;
      if (finite[static_cast<size_t>(w[k])]) {
        lo = lo.cwiseMin(vertex(w[k]));
        hi = hi.cwiseMax(vertex(w[k]));
      }
    }
    const bool collapsed = w[0] == w[1] || w[1] == w[2] || w[0] == w[2];
    bool degenerate = collapsed;
    if (!collapsed) {
      const V a = vertex(w[0]), b = vertex(w[1]), c = vertex(w[2]);
      const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
      degenerate = !((b - a).cross(c - a).norm() > 1e-12 * longest);
    }
    if (collapsed) ++r.collapsed_faces;
    if (degenerate && r.degenerate_faces++ == 0) r.first_degenerate_face = f;
    out.face_kept[static_cast<size_t>(f)] = !collapsed;
  }
  for (int i = 0; i < nv; ++i)
    if (out.weld[static_cast<size_t>(i)] == i && !referenced[static_cast<size_t>(i)]) ++r.unreferenced_vertices;
  if (lo.allFinite() && hi.allFinite()) r.extent = hi - lo;
  const V center = lo.allFinite() && hi.allFinite() ? V(0.5 * (lo + hi)) : V::Zero();

  // Edges of the kept faces, grouped by their (welded) end points.
  struct EdgeRef {
    std::array<int, 2> key;  // sorted end points
    bool forward;            // traversed from key[0] to key[1]
    int face;
  };
  std::vector<EdgeRef> edges;
  edges.reserve(static_cast<size_t>(nf) * 3);
  for (int f = 0; f < nf; ++f) {
    if (!out.face_kept[static_cast<size_t>(f)]) continue;
    int w[3];
    for (int k = 0; k < 3; ++k) w[k] = out.weld[static_cast<size_t>(mesh.faces(f, k))];
    for (int k = 0; k < 3; ++k) {
      const int a = w[k], b = w[(k + 1) % 3];
      edges.push_back({{std::min(a, b), std::max(a, b)}, a < b, f});
    }
    // Divergence theorem, about the box centre to keep the sum well conditioned.
    const V a = vertex(w[0]) - center, b = vertex(w[1]) - center, c = vertex(w[2]) - center;
    r.volume += a.dot(b.cross(c)) / 6.0;
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeRef& x, const EdgeRef& y) { return x.key != y.key ? x.key < y.key : x.face < y.face; });
  DisjointSets sets(nf);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const size_t uses = j - i;
    if (uses == 1) {
      if (r.boundary_edges++ == 0) r.first_boundary_edge = edges[i].key;
    } else if (uses >= 3) {
      if (r.non_manifold_edges++ == 0) r.first_non_manifold_edge = edges[i].key;
    } else if (edges[i].forward == edges[i + 1].forward) {
      if (r.inconsistent_edges++ == 0) r.first_inconsistent_edge = edges[i].key;
    }
    for (size_t k = i + 1; k < j; ++k) sets.unite(edges[i].face, edges[k].face);
    i = j;
  }
  for (int f = 0; f < nf; ++f)
    if (out.face_kept[static_cast<size_t>(f)] && sets.find(f) == f) ++r.components;

  // Boundary edges on the input indices, to tell seams from holes.
  std::vector<std::array<int, 2>> raw;
  raw.reserve(edges.size());
  for (int f = 0; f < nf; ++f) {
    if (!out.face_kept[static_cast<size_t>(f)]) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      if (a != b) raw.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(raw.begin(), raw.end());
  for (size_t i = 0; i < raw.size();) {
    size_t j = i + 1;
    while (j < raw.size() && raw[j] == raw[i]) ++j;
    r.unwelded_boundary_edges += j - i == 1;
    i = j;
  }
  return out;
}

inline std::string edge_string(const std::array<int, 2>& e) { return "(" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + ")"; }

}  // namespace detail

/// Counts the defects of a triangle surface (see SurfaceReport). Never fails.
///
/// @param mesh  #V by 3 vertices (m), #F by 3 faces
template <class Scalar>
SurfaceReport check_surface(const TriMesh<Scalar>& mesh) {
  try {
    return detail::analyze_surface(mesh).report;
  } catch (...) {
    // Only allocation can fail here; an empty report is the honest answer we can give.
    SurfaceReport r;
    r.vertices = mesh.num_vertices();
    r.faces = mesh.num_faces();
    return r;
  }
}

/// The surface the mesher can use: welded (exactly coincident vertices merged), without
/// collapsed faces and unreferenced vertices (the others keep their relative order), oriented
/// outward (all faces flipped when the enclosed volume is negative; that is unambiguous only
/// because orientation is required to be consistent). Tags follow their faces.
///
/// Fails with the first fatal problem, the message naming `source` and the counts, in this
/// order: no faces (EmptyFile when `source` is set, else InvalidArgument), tags not one per
/// face (InvalidArgument), NonFiniteValue, IndexOutOfRange, DegenerateElement (every face
/// degenerate), NonManifold (an edge used by 3+ faces), OpenSurface (boundary edges),
/// NonManifold (inconsistent orientation), FlatSurface (|volume| <= 1e-9 d^3 with d the
/// bounding-box diagonal, or a zero extent along an axis). Zero-area faces that leave the
/// surface usable are kept and only counted in the report. Several closed shells are fine
/// (a cavity is an inward shell inside an outward one); the flip is decided on the total volume.
///
/// @param mesh    #V by 3 vertices (m), #F by 3 faces, optional #F tags
/// @param source  name of the surface (file) for messages
/// @param report  optional; filled with check_surface's counts for the input
template <class Scalar>
Result<TriMesh<Scalar>> prepare_closed_surface(const TriMesh<Scalar>& mesh, const std::string& source, SurfaceReport* report = nullptr) {
  const std::string name = detail::source_name(source, "surface");
  try {
    detail::SurfaceAnalysis a = detail::analyze_surface(mesh);
    const SurfaceReport& r = a.report;
    if (report) *report = r;
    auto n = [](int v) { return std::to_string(v); };
    if (r.faces == 0) return Error{source.empty() ? ErrorCode::InvalidArgument : ErrorCode::EmptyFile, name + " has no faces"};
    if (mesh.tags.size() != 0 && mesh.tags.size() != r.faces)
      return Error{ErrorCode::InvalidArgument, name + ": " + n(static_cast<int>(mesh.tags.size())) + " tags for " + n(r.faces) + " faces"};
    if (r.non_finite_vertices > 0)
      return Error{ErrorCode::NonFiniteValue,
                   name + ": " + n(r.non_finite_vertices) + " vertex(es) with NaN or Inf coordinates; first: vertex " + n(r.first_non_finite_vertex)};
    if (r.out_of_range_indices > 0)
      return Error{ErrorCode::IndexOutOfRange, name + ": " + n(r.out_of_range_indices) + " face index(es) outside [0, " + n(r.vertices) +
                                                   "); first in face " + n(r.first_out_of_range_face)};
    if (r.degenerate_faces == r.faces)
      return Error{ErrorCode::DegenerateElement, name + ": all " + n(r.faces) + " faces are degenerate (zero area or a repeated vertex)"};
    if (r.non_manifold_edges > 0)
      return Error{ErrorCode::NonManifold, name + " is non-manifold: " + n(r.non_manifold_edges) +
                                               " edge(s) shared by three or more faces; first: edge " +
                                               detail::edge_string(r.first_non_manifold_edge)};
    if (r.boundary_edges > 0)
      return Error{ErrorCode::OpenSurface, name + " is open: " + n(r.boundary_edges) + " boundary edges (holes)" +
                                               (r.unwelded_boundary_edges != r.boundary_edges
                                                    ? " after welding duplicated vertices (" + n(r.unwelded_boundary_edges) + " before)"
                                                    : std::string()) +
                                               "; first: edge " + detail::edge_string(r.first_boundary_edge)};
    if (r.inconsistent_edges > 0)
      return Error{ErrorCode::NonManifold, name + " is inconsistently oriented: " + n(r.inconsistent_edges) +
                                               " edge(s) traversed in the same direction by both faces; first: edge " +
                                               detail::edge_string(r.first_inconsistent_edge)};
    const double diagonal = r.extent.norm();
    if (!(r.extent.minCoeff() > 0) || !(std::abs(r.volume) > 1e-9 * diagonal * diagonal * diagonal)) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), ": volume %.3g m^3, bounding box %.3g x %.3g x %.3g m", r.volume, r.extent.x(), r.extent.y(), r.extent.z());
      return Error{ErrorCode::FlatSurface, name + " encloses no volume" + buf};
    }

    // Compact: welded vertices used by kept faces, in their original order.
    const int nv = mesh.num_vertices(), nf = mesh.num_faces();
    std::vector<int> new_index(static_cast<size_t>(nv), -1);
    int kept_faces = 0;
    for (int f = 0; f < nf; ++f) {
      if (!a.face_kept[static_cast<size_t>(f)]) continue;
      ++kept_faces;
      for (int k = 0; k < 3; ++k) new_index[static_cast<size_t>(a.weld[static_cast<size_t>(mesh.faces(f, k))])] = 0;
    }
    int kept_vertices = 0;
    for (int i = 0; i < nv; ++i)
      if (new_index[static_cast<size_t>(i)] == 0) new_index[static_cast<size_t>(i)] = kept_vertices++;
    TriMesh<Scalar> out;
    out.vertices.resize(kept_vertices, 3);
    for (int i = 0; i < nv; ++i)
      if (new_index[static_cast<size_t>(i)] >= 0) out.vertices.row(new_index[static_cast<size_t>(i)]) = mesh.vertices.row(i);
    out.faces.resize(kept_faces, 3);
    const bool tagged = mesh.tags.size() != 0;
    if (tagged) out.tags.resize(kept_faces);
    const bool flip = r.volume < 0;
    for (int f = 0, g = 0; f < nf; ++f) {
      if (!a.face_kept[static_cast<size_t>(f)]) continue;
      for (int k = 0; k < 3; ++k) out.faces(g, k) = new_index[static_cast<size_t>(a.weld[static_cast<size_t>(mesh.faces(f, k))])];
      if (flip) std::swap(out.faces(g, 1), out.faces(g, 2));
      if (tagged) out.tags(g) = mesh.tags(f);
      ++g;
    }
    return out;
  } catch (...) {
    return detail::error_from_exception(name);
  }
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_MESH detail::SurfaceAnalysis detail::analyze_surface<double>(const TriMesh<double>&);
FRACTURE_EXTERN_TEMPLATE_MESH SurfaceReport check_surface<double>(const TriMesh<double>&);
FRACTURE_EXTERN_TEMPLATE_MESH Result<TriMesh<double>> prepare_closed_surface<double>(const TriMesh<double>&, const std::string&, SurfaceReport*);
}  // namespace fracture
#endif
