#pragma once
// collision_hull: the convex collision hull of a piece's points for an engine, computed with
// Qhull (Barber, Dobkin & Huhdanpaa, "The Quickhull algorithm for convex hulls", ACM TOMS 22(4),
// 1996; Debian's libqhull-dev, reentrant API).
//
// Engines such as Bullet round a convex shape by a margin (its collision surface is the polytope
// swept by a sphere of that radius), so the polytope is the input's hull with every face plane
// moved inward by the margin: flat faces of the collision surface then lie on the input hull's
// faces, edges and corners are rounded inside it. Steps:
//  1. H = hull(points), coplanar facets merged (qhull's default C-0 pre-merge in 3-d);
//  2. more than max_vertices vertices: H = hull(H's support vertices in max_vertices directions of
//     a Fibonacci lattice, Gonzalez, "Measurement of areas on a sphere using Fibonacci and
//     latitude-longitude lattices", Math. Geosci. 42, 2010): a subset of H, so inside it. Steps 1-2
//     run qhull on the support points first and on the points outside their hull only if needed;
//  3. margin m = min(margin, inner_radius_fraction * r), r the distance from H's vertex centroid c
//     to its nearest face;
//  4. S = {x : n_f.x <= w_f - m for every face f of H}, by polar duality about c (Preparata &
//     Shamos, "Computational Geometry", 1985, sec. 2.2.2.1, as qhull's 'H' mode does): the
//     half-space n.(x - c) <= h (h > 0) is the dual point n / h, and every facet N.y + o = 0 of the
//     dual points' hull is the vertex c - N / o of S; S's faces are the dual hull's vertices. Faces
//     of S where more than three planes meet split into several vertices;
//  5. S's vertices closer than 1e-7 r welded (dropped), or more than max_vertices of them: the hull
//     of the remaining support vertices (inside S) instead.
// Each qhull run costs some 15 us of setup whatever its size (qh_new_qhull checks its random
// generator and reads the CPU clock on every run), so the steps avoid runs: a piece whose hull is
// over budget typically takes three (support points, dual, reduced S).

#include <libqhull_r/libqhull_r.h>  // the API subset of qhull_ra.h, without its short geometry macros

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fracture/result.hpp"
#include "fracture/world/convex_hull.hpp"

namespace fracture {

/// How collision_hull shrinks and reduces a hull.
struct CollisionHullSettings {
  double margin = 0;                    ///< (m) the engine's collision margin: the hull's planes move inward by it
  double inner_radius_fraction = 0.25;  ///< the shrink never exceeds this fraction of the hull's inner radius (about its vertex centroid)
  /// At most this many vertices (support points along directions spread over the sphere). On a
  /// 0.5 m body's pieces with a 4 mm margin: 16 vertices 0.19 ms a hull, 24 0.26 ms, 32 0.36 ms.
  int max_vertices = 24;
};

namespace detail {

/// One qhT (8.8 kB: on the heap, not on a worker's small stack) for a few runs in a row. Every run
/// ends with qh_freeqhull(!qh_ALL) + qh_memfreeshort: reusing the short-memory pools across runs
/// leaks (measured: 240 MB over 10^4 hulls). qhull writes its warnings and errors to the null
/// device, never to the engine's stdout/stderr.
class QhullContext {
 public:
  QhullContext() : qh_(std::make_unique<qhT>()) {
#ifdef _WIN32
    sink_ = std::fopen("NUL", "w");
#else
    sink_ = std::fopen("/dev/null", "w");
#endif
    if (sink_) qh_zero(qh_.get(), sink_);
  }
  ~QhullContext() {
    if (!sink_) return;
    release();
    std::fclose(sink_);
  }
  QhullContext(const QhullContext&) = delete;
  QhullContext& operator=(const QhullContext&) = delete;

  bool usable() const { return sink_ != nullptr; }
  qhT* qh() { return qh_.get(); }

  /// The hull of `count` 3-d points at `xyz` (qhull only reads them). qhull's exit code, 0 on
  /// success: its errors longjmp back into qh_new_qhull, which returns the code.
  int run(const double* xyz, int count) {
    release();
    char command[] = "qhull";  // default options: merged coplanar facets, no output
    live_ = true;
    return qh_new_qhull(qh_.get(), 3, count, const_cast<double*>(xyz), False, command, nullptr, sink_);
  }
  /// Frees the last run's hull and memory pools.
  void release() {
    if (!live_) return;
    qh_freeqhull(qh_.get(), !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh_.get(), &curlong, &totlong);
    live_ = false;
  }

 private:
  std::unique_ptr<qhT> qh_;
  std::FILE* sink_ = nullptr;
  bool live_ = false;
};

/// A finished qhull hull, copied out.
struct QhullFacets {
  std::vector<Eigen::Vector3d> vertices;  ///< (m)
  std::vector<int> source;                ///< each vertex's index in the run's input points
  std::vector<Eigen::Vector4d> planes;    ///< per facet: unit outward normal n and w (m): n.x = w on it
  std::vector<int> offsets{0}, indices;   ///< facet f's vertices: indices[offsets[f] .. offsets[f + 1] - 1], unordered
  int num_facets() const { return static_cast<int>(planes.size()); }
};

/// Copies the facets of qhull's last run (qhull's plane is n.x + offset = 0, so w = -offset).
/// Reads qhull's lists only: nothing here can raise a qhull error (which would exit the program
/// outside qh_new_qhull).
inline QhullFacets read_facets(qhT* qh) {
  QhullFacets out;
  std::vector<int> index(static_cast<size_t>(qh->vertex_id), -1);  // qhull vertex id -> ours
  for (facetT* facet = qh->facet_list; facet && facet->next; facet = facet->next) {
    for (void** e = &facet->vertices->e[0].p; *e; ++e) {
      const vertexT* vertex = static_cast<const vertexT*>(*e);
      int& i = index[vertex->id];
      if (i < 0) {
        i = static_cast<int>(out.vertices.size());
        out.vertices.emplace_back(vertex->point[0], vertex->point[1], vertex->point[2]);
        out.source.push_back(static_cast<int>((vertex->point - qh->first_point) / 3));
      }
      out.indices.push_back(i);
    }
    out.offsets.push_back(static_cast<int>(out.indices.size()));
    out.planes.emplace_back(facet->normal[0], facet->normal[1], facet->normal[2], -facet->offset);
  }
  return out;
}

/// Marks the points of `v` furthest along `directions` directions spread evenly over the sphere (a
/// Fibonacci lattice: z uniform, longitude stepping by the golden angle, by rotation rather than
/// sin/cos per direction); returns how many distinct points it marked.
inline int mark_support(const std::vector<Eigen::Vector3d>& v, int directions, std::vector<char>& taken) {
  taken.assign(v.size(), 0);
  int count = 0;
  const double golden_angle = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  const double step_cos = std::cos(golden_angle), step_sin = std::sin(golden_angle);
  double cos_phi = 1, sin_phi = 0;
  for (int i = 0; i < directions; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / directions, r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d d(r * cos_phi, r * sin_phi, z);
    size_t best = 0;
    double best_dot = d.dot(v[0]);
    for (size_t k = 1; k < v.size(); ++k)
      if (const double dot = d.dot(v[k]); dot > best_dot) best = k, best_dot = dot;
    count += !taken[best];
    taken[best] = 1;
    const double c = cos_phi;
    cos_phi = c * step_cos - sin_phi * step_sin;
    sin_phi = c * step_sin + sin_phi * step_cos;
  }
  return count;
}

/// At most n support points of `v` (points of v's hull boundary, vertices but for ties); all of v
/// when it has no more than n. n directions often share points (clustered vertices: a shrink
/// splits each vertex where more than three faces meet), so while fewer than n are distinct, up to
/// two denser lattices (at most 4n directions) are tried, and the last within budget is kept.
inline std::vector<Eigen::Vector3d> support_vertices(const std::vector<Eigen::Vector3d>& v, int n) {
  if (v.size() <= static_cast<size_t>(n)) return v;
  std::vector<char> taken, best;
  for (int directions = n, last = 0, tries = 0; tries < 3 && directions <= 4 * n; ++tries) {
    const int count = mark_support(v, directions, taken);
    if (count > n || count <= last) break;
    best.swap(taken);
    if (count == n) break;
    last = count;
    directions = std::max(directions + 1, directions * n / count);
  }
  std::vector<Eigen::Vector3d> out;
  for (size_t k = 0; k < v.size(); ++k)
    if (best[k]) out.push_back(v[k]);
  return out;
}

/// Why `p` (finite, at least 4) spans no volume, or "" when it does: the widths of the largest
/// segment, triangle and tetrahedron grown by furthest points (qhull's initial simplex, roughly)
/// against 1e-9 of the set's size. qhull would fail on such sets with a long message.
inline std::string no_volume_reason(const std::vector<Eigen::Vector3d>& p) {
  auto furthest = [&](auto&& distance) {
    std::pair<Eigen::Vector3d, double> best{p[0], distance(p[0])};
    for (size_t k = 1; k < p.size(); ++k)
      if (const double d = distance(p[k]); d > best.second) best = {p[k], d};
    return best;
  };
  const Eigen::Vector3d a = furthest([&](const Eigen::Vector3d& x) { return (x - p[0]).norm(); }).first;
  const auto [b, size] = furthest([&](const Eigen::Vector3d& x) { return (x - a).norm(); });
  if (!(size > 0)) return "all points coincide";
  const double tolerance = 1e-9 * size;
  const Eigen::Vector3d u = (b - a) / size;
  const auto [c, height] = furthest([&](const Eigen::Vector3d& x) { return (x - a - (x - a).dot(u) * u).norm(); });
  if (!(height > tolerance)) return "the points are collinear";
  const Eigen::Vector3d n = u.cross(c - a).normalized();
  if (!(furthest([&](const Eigen::Vector3d& x) { return std::abs(n.dot(x - a)); }).second > tolerance)) return "the points are coplanar";
  return "";
}

inline const char* qhull_error_name(int code) {
  switch (code) {
    case qh_ERRsingular: return "singular input";
    case qh_ERRprec: return "precision error";
    case qh_ERRmem: return "out of memory";
    case qh_ERRtopology: return "topology error";
    case qh_ERRwide: return "wide facet";
    default: return "qhull error";
  }
}

/// Runs qhull on a point set and copies its facets out; errors come back as a Status.
class HullRunner {
 public:
  explicit HullRunner(QhullContext& qhull) : qhull_(qhull) {}
  Status operator()(const std::vector<Eigen::Vector3d>& p, const char* what, QhullFacets& out) {
    const int code = qhull_.run(p[0].data(), static_cast<int>(p.size()));  // Vector3d: 3 packed doubles
    if (code == 0) out = read_facets(qhull_.qh());
    qhull_.release();
    if (code == 0) return {};
    return Error{code == qh_ERRsingular ? ErrorCode::FlatSurface : ErrorCode::InternalError,
                 std::string("collision_hull: qhull failed on the ") + what + " (" + std::to_string(p.size()) +
                     " points): " + qhull_error_name(code) + " (exit code " + std::to_string(code) + ")"};
  }

 private:
  QhullContext& qhull_;
};

/// Steps 1-2 without a qhull run on every point (the throw-away idea of Akl & Toussaint, "A fast
/// convex hull algorithm", Inf. Process. Lett. 7(5), 1978). The support points P of the cloud are
/// vertices of its hull (but for ties), and the support vertices of an over-budget hull are P
/// again: hull(P) is step 2's result. It is the hull when no point lies outside it; otherwise the
/// hull has at least |P| + (the distinct points furthest outside each face of hull(P)) vertices,
/// and only when that fits the budget is the hull of P and the outside points computed, and kept
/// if it does fit.
inline Status input_hull(const std::vector<Eigen::Vector3d>& points, int max_vertices, HullRunner& run, QhullFacets& out) {
  std::vector<Eigen::Vector3d> candidates = support_vertices(points, max_vertices);
  if (Status s = run(candidates, "input's support points", out); !s) return s;
  double scale = 0;  // roundoff grows with the coordinates' magnitude
  for (const Eigen::Vector3d& p : points) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double tolerance = 1e-12 * scale;
  const size_t reduced = candidates.size();
  std::vector<std::pair<double, size_t>> furthest(out.planes.size(), {tolerance, 0});  // per face: distance, candidate
  for (const Eigen::Vector3d& p : points) {
    bool outside = false;
    for (size_t f = 0; f < out.planes.size(); ++f) {
      const double d = out.planes[f].head<3>().dot(p) - out.planes[f].w();
      if (!(d > tolerance)) continue;
      if (!outside) candidates.push_back(p);
      outside = true;
      if (d > furthest[f].first) furthest[f] = {d, candidates.size() - 1};
    }
  }
  if (candidates.size() == reduced) return {};
  std::vector<size_t> extreme;
  for (const auto& [d, k] : furthest)
    if (k > 0) extreme.push_back(k);
  std::sort(extreme.begin(), extreme.end());
  const size_t at_least = out.vertices.size() + static_cast<size_t>(std::unique(extreme.begin(), extreme.end()) - extreme.begin());
  if (at_least > static_cast<size_t>(max_vertices)) return {};
  QhullFacets exact;  // should qhull fail on it, hull(P) is still a valid (reduced) hull
  if (run(candidates, "input", exact) && exact.vertices.size() <= static_cast<size_t>(max_vertices)) out = std::move(exact);
  return {};
}

/// Drops the points of `p` closer than `tolerance` (m) to a point kept before them, and says whether
/// it dropped any: S's vertices where more than three planes nearly meet come out as clusters with
/// edges of 1e-12 of its size, which engines handle badly. Keeping a subset keeps the hull inside S.
inline bool weld(std::vector<Eigen::Vector3d>& p, double tolerance) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.x() < b.x(); });
  size_t kept = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    bool near = false;
    for (size_t k = kept; k-- > 0 && p[i].x() - p[k].x() < tolerance;) near = near || (p[i] - p[k]).norm() < tolerance;
    if (!near) p[kept++] = p[i];
  }
  const bool dropped = kept < p.size();
  p.resize(kept);
  return dropped;
}

/// The faces of S straight from the dual hull (no further qhull run): face j of S is dual vertex
/// j, i.e. the shrunk plane of H's facet dual.source[j]; its vertices are the dual facets around it.
inline QhullFacets shrunk_faces(const QhullFacets& dual, std::vector<Eigen::Vector3d> vertices, const std::vector<Eigen::Vector4d>& planes,
                                double margin) {
  QhullFacets out;
  out.vertices = std::move(vertices);
  out.offsets.assign(dual.vertices.size() + 1, 0);
  for (int j : dual.indices) ++out.offsets[static_cast<size_t>(j) + 1];
  for (size_t j = 0; j < dual.vertices.size(); ++j) out.offsets[j + 1] += out.offsets[j];
  out.indices.resize(dual.indices.size());
  std::vector<int> next(out.offsets.begin(), out.offsets.end() - 1);
  for (int g = 0; g < dual.num_facets(); ++g)
    for (int k = dual.offsets[static_cast<size_t>(g)]; k < dual.offsets[static_cast<size_t>(g) + 1]; ++k)
      out.indices[static_cast<size_t>(next[static_cast<size_t>(dual.indices[static_cast<size_t>(k)])]++)] = g;
  for (int source : dual.source) out.planes.push_back(planes[static_cast<size_t>(source)] - Eigen::Vector4d(0, 0, 0, margin));
  return out;
}

/// The hull ready for an engine from qhull's facets: each face's vertices ordered counter-clockwise
/// seen from outside (by angle about their centroid, in the basis (u, n x u) of the facet's normal
/// n), its plane's w at the furthest vertex, so every vertex is inside every plane. The normal is
/// the given one when exact (S's faces are H's planes moved), else the face's Newell normal
/// (Newell's method: Sutherland, Sproull & Schumacker, "A characterization of ten hidden-surface
/// algorithms", Computing Surveys 6(1), 1974), which averages merged, nearly planar facets.
inline ConvexHull engine_hull(QhullFacets facets, double margin, bool exact_normals) {
  ConvexHull hull;
  hull.vertices = std::move(facets.vertices);
  hull.margin = margin;
  hull.face_offsets = std::move(facets.offsets);
  hull.face_vertices = std::move(facets.indices);
  hull.inner_radius = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, int>> by_angle;
  for (int f = 0; f < facets.num_facets(); ++f) {
    int* first = hull.face_vertices.data() + hull.face_offsets[static_cast<size_t>(f)];
    const int count = hull.face_offsets[static_cast<size_t>(f) + 1] - hull.face_offsets[static_cast<size_t>(f)];
    const Eigen::Vector3d normal = facets.planes[static_cast<size_t>(f)].head<3>();
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int k = 0; k < count; ++k) centroid += hull.vertices[static_cast<size_t>(first[k])];
    centroid /= count;
    const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
    by_angle.clear();
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector3d d = hull.vertices[static_cast<size_t>(first[k])] - centroid;
      by_angle.emplace_back(std::atan2(d.dot(v), d.dot(u)), first[k]);
    }
    std::sort(by_angle.begin(), by_angle.end());
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();
    for (int k = 0; k < count; ++k) {
      first[k] = by_angle[static_cast<size_t>(k)].second;
      const Eigen::Vector3d p = hull.vertices[static_cast<size_t>(by_angle[static_cast<size_t>(k)].second)] - centroid;
      const Eigen::Vector3d q = hull.vertices[static_cast<size_t>(by_angle[static_cast<size_t>((k + 1) % count)].second)] - centroid;
      newell += p.cross(q);
    }
    const Eigen::Vector3d n = exact_normals || !(newell.norm() > 0) ? normal : Eigen::Vector3d(newell.normalized());
    double w = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& x : hull.vertices) w = std::max(w, n.dot(x));
    hull.planes.emplace_back(n.x(), n.y(), n.z(), w);
    hull.inner_radius = std::min(hull.inner_radius, w + margin);  // distance of the origin: w - n.0
  }
  return hull;
}

/// collision_hull with a given qhull context (bench_hulls compares one reused across calls).
inline Result<ConvexHull> collision_hull(const std::vector<Eigen::Vector3d>& points, const CollisionHullSettings& settings, QhullContext& qhull) {
  using Vec3 = Eigen::Vector3d;
  const int n = static_cast<int>(points.size());
  const size_t max_vertices = static_cast<size_t>(std::max(settings.max_vertices, 0));
  if (!(settings.margin >= 0) || !std::isfinite(settings.margin))
    return Error{ErrorCode::InvalidArgument, "collision_hull: margin must be finite and >= 0, got " + std::to_string(settings.margin)};
  if (!(settings.inner_radius_fraction >= 0 && settings.inner_radius_fraction < 1))  // 1 could shrink to a point
    return Error{ErrorCode::InvalidArgument,
                 "collision_hull: inner_radius_fraction must be in [0, 1), got " + std::to_string(settings.inner_radius_fraction)};
  if (settings.max_vertices < 4)
    return Error{ErrorCode::InvalidArgument, "collision_hull: max_vertices must be >= 4, got " + std::to_string(settings.max_vertices)};
  if (n < 4) return Error{ErrorCode::InvalidArgument, "collision_hull: " + std::to_string(n) + " points, a hull needs at least 4"};
  for (int i = 0; i < n; ++i)
    if (!points[static_cast<size_t>(i)].allFinite())
      return Error{ErrorCode::NonFiniteValue, "collision_hull: point " + std::to_string(i) + " is not finite"};
  if (const std::string why = no_volume_reason(points); !why.empty())
    return Error{ErrorCode::FlatSurface, "collision_hull: no volume: " + why + " (" + std::to_string(n) + " points)"};
  if (!qhull.usable()) return Error{ErrorCode::InternalError, "collision_hull: cannot open the null device for qhull's messages"};

  HullRunner run(qhull);
  QhullFacets hull;
  if (Status s = input_hull(points, settings.max_vertices, run, hull); !s) return s.error();
  Vec3 c = Vec3::Zero();
  for (const Vec3& v : hull.vertices) c += v;
  c /= static_cast<double>(hull.vertices.size());
  double inner = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector4d& plane : hull.planes) inner = std::min(inner, plane.w() - plane.head<3>().dot(c));
  const double margin = std::min(settings.margin, settings.inner_radius_fraction * inner);
  if (!(margin > 0)) return engine_hull(std::move(hull), 0.0, false);

  // The shrunk hull S's vertices: one per facet of the hull of the dual points n_f / h_f (step 4).
  std::vector<Vec3> dual_points(hull.planes.size());
  for (size_t f = 0; f < dual_points.size(); ++f) {
    const Vec3 normal = hull.planes[f].head<3>();
    dual_points[f] = normal / (hull.planes[f].w() - margin - normal.dot(c));  // h_f >= (1 - fraction) r > 0
  }
  QhullFacets dual;
  if (Status s = run(dual_points, "dual of the shrunk planes", dual); !s) return s.error();
  std::vector<Vec3> shrunk;
  shrunk.reserve(dual.planes.size());
  for (const Eigen::Vector4d& plane : dual.planes) {
    if (!(plane.w() > 0))  // the dual hull contains the origin strictly: S is bounded
      return Error{ErrorCode::InternalError, "collision_hull: the dual hull does not contain the centroid"};
    shrunk.push_back(c + plane.head<3>() / plane.w());
  }
  if (shrunk.size() <= max_vertices) {
    std::vector<Vec3> welded = shrunk;
    if (!weld(welded, 1e-7 * inner)) return engine_hull(shrunk_faces(dual, std::move(shrunk), hull.planes, margin), margin, true);
    shrunk = std::move(welded);
  } else {
    weld(shrunk, 1e-7 * inner);
  }
  if (Status s = run(support_vertices(shrunk, settings.max_vertices), "shrunk hull's support vertices", hull); !s) return s.error();
  return engine_hull(std::move(hull), margin, false);
}

}  // namespace detail

/// The convex hull of `points` (body frame, m), shrunk by settings.margin by offsetting its face
/// planes inward (the collision surface, hull + margin, is then the input's hull on flat faces and
/// never outside it), reduced to at most max_vertices support vertices (the reduced hull lies inside
/// the shrunk one). Re-entrant (no globals). Errors (fracture::Result, see include/fracture/result.hpp):
/// fewer than 4 points, a non-finite point, a flat/collinear/coincident set (no volume).
inline Result<ConvexHull> collision_hull(const std::vector<Eigen::Vector3d>& points, const CollisionHullSettings& settings = {}) {
  // A qhull context per call costs ~4 us (qhT, null device); one kept per thread (thread_local)
  // measured no faster in bench_hulls, so nothing outlives the call.
  detail::QhullContext qhull;
  return detail::collision_hull(points, settings, qhull);
}

}  // namespace fracture
