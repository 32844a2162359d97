#pragma once
// The split of one tet whose nodes belong to different fracture points (SPEC §5): the four
// cases 1+3, 2+2, 2+1+1 and 1+1+1+1, with Midpoint or Bisector cut placement.
//
// Construction: each face of the tet is divided among the owners of its nodes (a face with two
// owners by the segment between its two cut edge points, a face with three owners by three
// segments meeting at a face point). Each face's division depends only on that face, so
// neighbouring tets agree. With two or three owners the crack is made of cut points alone and
// each region is the cone from one of its nodes over its other boundary triangles: 1+3 is one
// crack triangle and 1 + 3 sub-tets, 2+2 a crack quadrilateral and 3 + 3, 2+1+1 two
// quadrilaterals and a triangle and 6 + 3 + 3 (detail::lean_split says why these cones are
// always valid). With four owners the tet is the cone from one interior point over the face
// triangles (24 sub-tets), and the crack the cone over the face segments; every sub-tet is
// positive as long as the interior point is strictly inside, which the clamping guarantees.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// Where cuts cross the elements.
enum class CutPlacement {
  Midpoint,  ///< the thesis: edge midpoints, face centroids, tet centroid
  Bisector,  ///< on the bisector planes of the owners' points: planar, Voronoi-like facets
};

/// "midpoint" or "bisector".
inline const char* to_string(CutPlacement cut) { return cut == CutPlacement::Midpoint ? "midpoint" : "bisector"; }

/// Parses "midpoint" or "bisector".
inline Result<CutPlacement> cut_placement_by_name(const std::string& name) {
  if (name == "midpoint") return CutPlacement::Midpoint;
  if (name == "bisector") return CutPlacement::Bisector;
  return Error{ErrorCode::InvalidArgument, "unknown cut placement '" + name + "' (known: midpoint, bisector)"};
}

/// What kind of simplex a split point was created on; with the indices it names the point
/// uniquely across the whole mesh, so neighbouring tets share it.
enum class SplitPointKind : int { Node = 0, Edge = 1, Face = 2, Interior = 3 };

/// A split point's name: a node (a), an edge (a < b), a face (a < b < c) or a tet's interior (a = tet).
struct SplitPointKey {
  SplitPointKind kind = SplitPointKind::Node;
  int a = -1, b = -1, c = -1;
  bool operator==(const SplitPointKey& o) const { return kind == o.kind && a == o.a && b == o.b && c == o.c; }
};

/// The split of one tet: its points, its owner-labelled sub-tets and the crack triangles.
template <class Scalar>
struct TetSplit {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  struct Point {
    SplitPointKey key;
    Vec3 position;
  };
  struct SubTet {
    std::array<int, 4> points;  ///< indices into points, positively oriented
    int owner;
    Scalar volume;  ///< (m^3), positive
  };
  /// A triangle of the division of the parent's face `face` (local, kTetFaces), belonging to
  /// `owner`'s region and facing out of the parent.
  struct FaceTriangle {
    std::array<int, 3> points;
    int owner;
    int face;
  };
  /// A crack triangle, with the owner on one side (`owner`, one of whose sub-tets has the triangle
  /// as a face and `opposite` as its fourth point) and the other side (`other`). The points are
  /// ordered so that the triangle faces out of the owner's side (its normal points away from
  /// `opposite`).
  struct Crack {
    std::array<int, 3> points;
    int owner, other, opposite;
    Scalar area;  ///< (m^2)
  };

  std::array<Point, 15> points{};  // 4 nodes, <= 6 edge points, <= 4 face points, <= 1 interior
  std::array<SubTet, 24> sub_tets{};
  std::array<FaceTriangle, 24> face_triangles{};
  std::array<Crack, 12> cracks{};
  std::array<int, 4> face_points{};  ///< per local face (kTetFaces): index into points of its face point, -1 when none
  int num_points = 0, num_sub_tets = 0, num_face_triangles = 0, num_cracks = 0;

  /// Total crack area (m^2), each triangle counted once.
  Scalar crack_area() const {
    Scalar area = 0;
    for (int i = 0; i < num_cracks; ++i) area += cracks[static_cast<size_t>(i)].area;
    return area;
  }

  Scalar triangle_area(const std::array<int, 3>& t) const {
    const Vec3& a = points[static_cast<size_t>(t[0])].position;
    return (points[static_cast<size_t>(t[1])].position - a).cross(points[static_cast<size_t>(t[2])].position - a).norm() / Scalar(2);
  }
};

/// Settings of the split.
struct SplitSettings {
  CutPlacement placement = CutPlacement::Midpoint;
  /// Cut points stay at least this fraction (of an edge, in barycentric coordinates of a face
  /// or of the tet) away from the nodes, which bounds the sliver angles.
  double clamp = 0.1;
};

namespace detail {

template <class Scalar>
using SplitVec3 = Eigen::Matrix<Scalar, 3, 1>;

// Barycentric coordinates l (summing to 1) with one below c, moved along the line to the
// centroid until the smallest is c: the closest such point on that line, and every coordinate
// ends >= c. (Raising the small coordinates to c and renormalizing does not bound them: a point
// far outside, l = (-1e5, 1e5, 1), would land within 1e-6 of a node.)
template <class Scalar, int n>
Eigen::Matrix<Scalar, n, 1> shrink_to_clamp(const Eigen::Matrix<Scalar, n, 1>& l, Scalar c) {
  const Scalar centre = Scalar(1) / Scalar(n);  // > c: the clamp is at most 0.2
  Scalar s = 1;
  for (int i = 0; i < n; ++i)
    if (l(i) < c) s = std::min(s, (centre - c) / (centre - l(i)));
  Eigen::Matrix<Scalar, n, 1> out = Eigen::Matrix<Scalar, n, 1>::Constant(centre) + s * (l - Eigen::Matrix<Scalar, n, 1>::Constant(centre));
  out = out.cwiseMax(c);  // rounding
  return out / out.sum();
}

// x, or when one of its barycentric coordinates in the tet p[0..3] (ratios of signed volumes)
// is below c, the point moved towards the centroid until none is.
template <class Scalar>
SplitVec3<Scalar> clamp_in_tet(const SplitVec3<Scalar>& x, const std::array<SplitVec3<Scalar>, 4>& p, Scalar c) {
  const Scalar total = tet_signed_volume(p[0], p[1], p[2], p[3]);
  Eigen::Matrix<Scalar, 4, 1> l(tet_signed_volume(x, p[1], p[2], p[3]), tet_signed_volume(p[0], x, p[2], p[3]),
                                tet_signed_volume(p[0], p[1], x, p[3]), tet_signed_volume(p[0], p[1], p[2], x));
  l /= total;
  if (!l.allFinite()) l.setConstant(Scalar(0.25));
  if (l.minCoeff() >= c) return x;
  l = shrink_to_clamp<Scalar, 4>(l / l.sum(), c);
  return l(0) * p[0] + l(1) * p[1] + l(2) * p[2] + l(3) * p[3];
}

template <class Scalar>
SplitVec3<Scalar> clamp_in_triangle(const SplitVec3<Scalar>& x, const SplitVec3<Scalar>& a, const SplitVec3<Scalar>& b, const SplitVec3<Scalar>& c,
                                    Scalar clamp) {
  const SplitVec3<Scalar> e1 = b - a, e2 = c - a, r = x - a;
  const Scalar d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), r1 = r.dot(e1), r2 = r.dot(e2);
  const Scalar det = d11 * d22 - d12 * d12;
  Eigen::Matrix<Scalar, 3, 1> l;
  if (det > 0) {
    const Scalar s = (d22 * r1 - d12 * r2) / det, t = (d11 * r2 - d12 * r1) / det;
    l << 1 - s - t, s, t;
  } else {
    l.setConstant(Scalar(1) / 3);
  }
  if (!l.allFinite()) l.setConstant(Scalar(1) / 3);
  if (l.minCoeff() < clamp) {
    l = shrink_to_clamp<Scalar, 3>(l, clamp);
  } else {
    l /= l.sum();
  }
  return l(0) * a + l(1) * b + l(2) * c;
}

}  // namespace detail

namespace detail {

// Where a tet's cut points lie: on each edge between two owners, on each face with three owners,
// and inside. split_tet and split_crack_area share it, so their points agree bit for bit.
template <class Scalar>
struct CutPoints {
  SplitVec3<Scalar> edge[4][4];  // [i][j] = [j][i], for owner[i] != owner[j]
  SplitVec3<Scalar> face[4];     // for has_face[f]
  bool has_face[4] = {false, false, false, false};
  std::array<int, 3> face_nodes[4];  // face f's local nodes in the order of their global ids
  SplitVec3<Scalar> interior;
  std::array<int, 4> distinct{};  // the tet's distinct owners, in node order
  int owners = 0;
};

template <class Scalar, class OwnerPoint>
CutPoints<Scalar> place_cut_points(const std::array<int, 4>& node, const std::array<SplitVec3<Scalar>, 4>& x, const std::array<int, 4>& owner,
                                   OwnerPoint&& owner_point, const SplitSettings& settings) {
  using Vec3 = SplitVec3<Scalar>;
  const Scalar c = static_cast<Scalar>(std::clamp(settings.clamp, 1e-3, 0.2));
  const bool bisector = settings.placement == CutPlacement::Bisector;
  CutPoints<Scalar> out;
  // Bisector plane n.x = d between the points of owners oa and ob (equidistant points).
  auto bisector_plane = [&](int oa, int ob, Vec3& n, Scalar& d) {
    const Vec3 pa = owner_point(oa), pb = owner_point(ob);
    n = pb - pa;
    d = (pb.squaredNorm() - pa.squaredNorm()) / 2;
  };

  // Edge points, computed in the order of global ids so both tets on an edge agree exactly.
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      if (owner[static_cast<size_t>(i)] == owner[static_cast<size_t>(j)]) continue;
      const int p = node[static_cast<size_t>(i)] < node[static_cast<size_t>(j)] ? i : j, q = p == i ? j : i;
      Scalar t = Scalar(0.5);
      if (bisector) {
        Vec3 n;
        Scalar d;
        bisector_plane(owner[static_cast<size_t>(p)], owner[static_cast<size_t>(q)], n, d);
        const Scalar denominator = n.dot(x[static_cast<size_t>(q)] - x[static_cast<size_t>(p)]);
        const Scalar candidate = (d - n.dot(x[static_cast<size_t>(p)])) / denominator;
        if (std::isfinite(candidate)) t = candidate;
      }
      t = std::clamp(t, c, 1 - c);
      out.edge[i][j] = out.edge[j][i] = x[static_cast<size_t>(p)] + t * (x[static_cast<size_t>(q)] - x[static_cast<size_t>(p)]);
    }

  for (int i = 0; i < 4; ++i) {
    bool seen = false;
    for (int k = 0; k < out.owners; ++k) seen |= out.distinct[static_cast<size_t>(k)] == owner[static_cast<size_t>(i)];
    if (!seen) out.distinct[static_cast<size_t>(out.owners++)] = owner[static_cast<size_t>(i)];
  }

  // Face points for faces with three owners.
  for (int f = 0; f < 4; ++f) {
    const auto& fv = kTetFaces[static_cast<size_t>(f)];
    const int u = fv[0], v = fv[1], w = fv[2];
    const int ou = owner[static_cast<size_t>(u)], ov = owner[static_cast<size_t>(v)], ow = owner[static_cast<size_t>(w)];
    if (ou == ov || ov == ow || ou == ow) continue;
    std::array<int, 3> s = {u, v, w};  // canonical order by global id
    std::sort(s.begin(), s.end(), [&](int a, int b) { return node[static_cast<size_t>(a)] < node[static_cast<size_t>(b)]; });
    const Vec3 &a = x[static_cast<size_t>(s[0])], &b = x[static_cast<size_t>(s[1])], &cc = x[static_cast<size_t>(s[2])];
    Vec3 position = (a + b + cc) / Scalar(3);
    // The centroid's barycentric coordinates (1/3) are above any clamp (<= 0.2): only Bisector
    // points need clamping.
    if (bisector) {
      Eigen::Matrix<Scalar, 3, 3> A;
      Vec3 rhs, n1, n2;
      Scalar d1, d2;
      bisector_plane(owner[static_cast<size_t>(s[0])], owner[static_cast<size_t>(s[1])], n1, d1);
      bisector_plane(owner[static_cast<size_t>(s[0])], owner[static_cast<size_t>(s[2])], n2, d2);
      const Vec3 nf = (b - a).cross(cc - a);
      A.row(0) = n1.transpose();
      A.row(1) = n2.transpose();
      A.row(2) = nf.transpose();
      rhs << d1, d2, nf.dot(a);
      const Eigen::FullPivLU<Eigen::Matrix<Scalar, 3, 3>> lu(A);
      if (lu.isInvertible()) {
        const Vec3 solved = lu.solve(rhs);
        if (solved.allFinite()) position = solved;
      }
      position = clamp_in_triangle<Scalar>(position, a, b, cc, c);
    }
    out.face[f] = position;
    out.has_face[f] = true;
    out.face_nodes[f] = s;
  }

  // The interior point, for four owners (fewer need none): the tet's centroid (Midpoint,
  // barycentric coordinates 1/4, above any clamp) or the closest point to it on the owners'
  // common bisector locus (Bisector, clamped).
  if (out.owners < 4) return out;
  const Vec3 centroid = (x[0] + x[1] + x[2] + x[3]) / Scalar(4);
  out.interior = centroid;
  if (bisector) {
    Eigen::Matrix<Scalar, 3, 3> N;  // the bisector normals between owner 0 and the three others
    Vec3 d;
    for (int k = 1; k < 4; ++k) {
      Vec3 n;
      Scalar dk;
      bisector_plane(out.distinct[0], out.distinct[static_cast<size_t>(k)], n, dk);
      N.col(k - 1) = n;
      d(k - 1) = dk;
    }
    const Eigen::Matrix<Scalar, 3, 3> G = N.transpose() * N;
    const Eigen::FullPivLU<Eigen::Matrix<Scalar, 3, 3>> lu(G);
    if (lu.isInvertible()) {
      const Vec3 candidate = centroid + N * lu.solve(d - N.transpose() * centroid);
      if (candidate.allFinite()) out.interior = candidate;
    }
    out.interior = clamp_in_tet<Scalar>(out.interior, x, c);
  }
  return out;
}

// A split point of a tet with two or three owners, coded: edge(i, j) is the cut point on the
// edge between local nodes i and j, face(k) the face point of the face opposite node k.
constexpr int edge_code(int i, int j) { return 4 * i + j; }
constexpr int face_code(int k) { return 16 + k; }

// The split of a tet with two or three owners, which needs no interior point. The crack is made
// of triangles of cut points, and each region is the cone from one of its nodes (its apex) over
// its boundary triangles that do not contain the apex. The apexes and the crack's diagonals are
// chosen so that every such cone tet's volume is the parent's times a product of barycentric
// coordinates in (0, 1): positive for any cut points inside their edges and faces. In each
// region the faces' own diagonals (from the lower-id node of a pair) meet at the apex.
struct LeanSplit {
  int regions = 0;
  std::array<int, 3> apex{};  // per region, a local node
  int cracks = 0;
  std::array<std::array<int, 3>, 5> crack{};  // coded points
  std::array<int, 5> side{}, other_side{};    // regions on either side (indices into apex)
};

template <class Scalar>
LeanSplit lean_split(const std::array<int, 4>& node, const std::array<int, 4>& owner, const SplitVec3<Scalar> (&edge)[4][4]) {
  LeanSplit out;
  auto lower_first = [&](int& a, int& b) {
    if (node[static_cast<size_t>(b)] < node[static_cast<size_t>(a)]) std::swap(a, b);
  };
  std::array<int, 4> count{};  // per node, the nodes sharing its owner (itself included)
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) count[static_cast<size_t>(i)] += owner[static_cast<size_t>(i)] == owner[static_cast<size_t>(j)];
  auto add_crack = [&](std::array<int, 3> t, int side, int other) {
    out.crack[static_cast<size_t>(out.cracks)] = t;
    out.side[static_cast<size_t>(out.cracks)] = side;
    out.other_side[static_cast<size_t>(out.cracks++)] = other;
  };
  // The nodes whose owner no other node has: one (1+3), none (2+2) or two (2+1+1).
  std::array<int, 2> singles{-1, -1};
  int num_singles = 0;
  for (int i = 0; i < 4; ++i)
    if (count[static_cast<size_t>(i)] == 1) singles[static_cast<size_t>(std::min(num_singles++, 1))] = i;
  if (num_singles == 1) {
    // 1+3: the corner (apex: the single node b) and the prism of the others (apex: the lowest id
    // m), the crack one triangle.
    const int b = singles[0];
    std::array<int, 3> rest{};
    int k = 0;
    for (int i = 0; i < 4; ++i)
      if (i != b) rest[static_cast<size_t>(k++)] = i;
    lower_first(rest[0], rest[1]);
    lower_first(rest[1], rest[2]);
    lower_first(rest[0], rest[1]);
    out.regions = 2;
    out.apex = {b, rest[0], -1};
    add_crack({edge_code(b, rest[0]), edge_code(b, rest[1]), edge_code(b, rest[2])}, 0, 1);
    return out;
  }
  if (num_singles == 0) {
    // 2+2: pairs {p, q} and {r, s} (apexes p and r, the lower ids); the crack quadrilateral
    // e(p,r) e(p,s) e(q,s) e(q,r) split along its shorter diagonal (either keeps both cones valid).
    int p = 0, q = -1, r = -1, s2 = -1;
    for (int i = 1; i < 4; ++i) (owner[static_cast<size_t>(i)] == owner[0] ? q : (r < 0 ? r : s2)) = i;
    lower_first(p, q);
    lower_first(r, s2);
    out.regions = 2;
    out.apex = {p, r, -1};
    const Scalar d1 = (edge[p][r] - edge[q][s2]).squaredNorm(), d2 = (edge[p][s2] - edge[q][r]).squaredNorm();
    const int pr = edge_code(p, r), ps = edge_code(p, s2), qs = edge_code(q, s2), qr = edge_code(q, r);
    if (d1 <= d2) {
      add_crack({pr, ps, qs}, 0, 1);
      add_crack({pr, qs, qr}, 0, 1);
    } else {
      add_crack({ps, qs, qr}, 0, 1);
      add_crack({ps, qr, pr}, 0, 1);
    }
    return out;
  }
  // 2+1+1: the pair {a, o} (apex a, the lower id) and the single nodes r, s (their own apexes).
  // The a|r crack is the quadrilateral e(a,r) e(o,r) F(a) F(o), split along e(a,r)-F(a) (the
  // other diagonal would not keep the cone from a valid), likewise a|s; the r|s crack is the
  // triangle F(o) F(a) e(r,s).
  int a = -1, o = -1;
  for (int i = 0; i < 4; ++i)
    if (count[static_cast<size_t>(i)] == 2) (a < 0 ? a : o) = i;
  lower_first(a, o);
  const int r = singles[0], s2 = singles[1];
  out.regions = 3;
  out.apex = {a, r, s2};
  add_crack({edge_code(a, r), edge_code(o, r), face_code(a)}, 0, 1);
  add_crack({edge_code(a, r), face_code(a), face_code(o)}, 0, 1);
  add_crack({edge_code(a, s2), edge_code(o, s2), face_code(a)}, 0, 2);
  add_crack({edge_code(a, s2), face_code(a), face_code(o)}, 0, 2);
  add_crack({face_code(o), face_code(a), edge_code(r, s2)}, 1, 2);
  return out;
}

// The position of a coded point.
template <class Scalar>
const SplitVec3<Scalar>& coded_position(const CutPoints<Scalar>& cut, int code) {
  return code >= 16 ? cut.face[code - 16] : cut.edge[code / 4][code % 4];
}

template <class Scalar>
Scalar triangle_area(const SplitVec3<Scalar>& a, const SplitVec3<Scalar>& b, const SplitVec3<Scalar>& c) {
  return (b - a).cross(c - a).norm() / Scalar(2);
}

}  // namespace detail

/// The crack area (m^2) of the split of a tet (the same arguments as split_tet): exactly
/// split_tet(...).crack_area(), bit for bit, without building the split's keyed points,
/// sub-tets or oriented crack triangles. The point loop of fracture_body needs only this
/// number after every added point, for every tet whose owners changed.
template <class Scalar, class OwnerPoint>
Scalar split_crack_area(const std::array<int, 4>& node, const std::array<Eigen::Matrix<Scalar, 3, 1>, 4>& x, const std::array<int, 4>& owner,
                        OwnerPoint&& owner_point, const SplitSettings& settings) {
  const detail::CutPoints<Scalar> cut = detail::place_cut_points<Scalar>(node, x, owner, owner_point, settings);
  // The crack triangles in split_tet's order, each measured from its first point as there.
  Scalar area = 0;
  if (cut.owners < 4) {
    const detail::LeanSplit lean = detail::lean_split<Scalar>(node, owner, cut.edge);
    for (int i = 0; i < lean.cracks; ++i) {
      const auto& t = lean.crack[static_cast<size_t>(i)];
      area += detail::triangle_area(detail::coded_position(cut, t[0]), detail::coded_position(cut, t[1]), detail::coded_position(cut, t[2]));
    }
    return area;
  }
  // Four owners: every face has three, and the crack is the cone from the interior point.
  for (int f = 0; f < 4; ++f) {
    const auto& corner = kTetFaces[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k)
      area += detail::triangle_area(cut.interior, cut.face[f], cut.edge[corner[static_cast<size_t>(k)]][corner[static_cast<size_t>((k + 1) % 3)]]);
  }
  return area;
}

/// Splits tet `tet` with global node ids `node`, rest positions `x` and node owners `owner`
/// (at least two distinct). `owner_point(o)` gives fracture point o's position (m), used by
/// Bisector placement. Writes the result into `out`; with `cracks_only` the sub-tets and face
/// triangles are skipped (for the crack area alone).
template <class Scalar, class OwnerPoint>
void split_tet(int tet, const std::array<int, 4>& node, const std::array<Eigen::Matrix<Scalar, 3, 1>, 4>& x, const std::array<int, 4>& owner,
               OwnerPoint&& owner_point, const SplitSettings& settings, TetSplit<Scalar>& out, bool cracks_only = false) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  out.num_points = out.num_sub_tets = out.num_face_triangles = out.num_cracks = 0;
  for (int i = 0; i < 4; ++i)
    out.points[static_cast<size_t>(out.num_points++)] = {{SplitPointKind::Node, node[static_cast<size_t>(i)], -1, -1}, x[static_cast<size_t>(i)]};

  const detail::CutPoints<Scalar> cut = detail::place_cut_points<Scalar>(node, x, owner, owner_point, settings);
  int edge_point[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) edge_point[i][j] = -1;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      if (owner[static_cast<size_t>(i)] == owner[static_cast<size_t>(j)]) continue;
      edge_point[i][j] = edge_point[j][i] = out.num_points;
      out.points[static_cast<size_t>(out.num_points++)] = {
          {SplitPointKind::Edge, std::min(node[static_cast<size_t>(i)], node[static_cast<size_t>(j)]),
           std::max(node[static_cast<size_t>(i)], node[static_cast<size_t>(j)]), -1},
          cut.edge[i][j]};
    }
  auto& face_point = out.face_points;
  face_point = {-1, -1, -1, -1};
  for (int f = 0; f < 4; ++f) {
    if (!cut.has_face[f]) continue;
    const auto& s = cut.face_nodes[f];
    face_point[static_cast<size_t>(f)] = out.num_points;
    out.points[static_cast<size_t>(out.num_points++)] = {
        {SplitPointKind::Face, node[static_cast<size_t>(s[0])], node[static_cast<size_t>(s[1])], node[static_cast<size_t>(s[2])]}, cut.face[f]};
  }
  const int T = cut.owners == 4 ? out.num_points : -1;  // the interior point, when there is one
  if (T >= 0) out.points[static_cast<size_t>(out.num_points++)] = {{SplitPointKind::Interior, tet, -1, -1}, cut.interior};

  auto position = [&](int i) -> const Vec3& { return out.points[static_cast<size_t>(i)].position; };
  auto add_sub_tet = [&](int a, int b, int c, int d, int o) {
    std::array<int, 4> t = {a, b, c, d};
    Scalar volume = tet_signed_volume(position(t[0]), position(t[1]), position(t[2]), position(t[3]));
    if (volume < 0) {
      std::swap(t[2], t[3]);
      volume = -volume;  // exactly the swapped tet's volume: the cross product only changes sign
    }
    out.sub_tets[static_cast<size_t>(out.num_sub_tets++)] = {t, o, volume};
  };
  auto add_crack = [&](int s0, int s1, int s2, int o, int other, int opposite) {
    const Vec3& a = position(s0);
    const Vec3 n = (position(s1) - a).cross(position(s2) - a);
    if (n.dot(position(opposite) - a) > 0) std::swap(s1, s2);  // out of the owner's side
    out.cracks[static_cast<size_t>(out.num_cracks++)] = {{s0, s1, s2}, o, other, opposite, n.norm() / Scalar(2)};
  };

  // The division of every face, and the segments between owners on the faces with three (the
  // crack of four owners is the cone over them).
  struct Segment {
    int s1, s2, owner, other, opposite;
  };
  std::array<Segment, 12> segments{};  // with an interior point: the crack segments on the faces
  int num_segments = 0;
  for (int f = 0; f < 4; ++f) {
    const auto& fv = kTetFaces[static_cast<size_t>(f)];
    const int u = fv[0], v = fv[1], w = fv[2];
    const Vec3 face_normal = (x[static_cast<size_t>(v)] - x[static_cast<size_t>(u)]).cross(x[static_cast<size_t>(w)] - x[static_cast<size_t>(u)]);
    auto add_face_triangle = [&](int a, int b, int c, int o) {
      if (cracks_only) return;
      if ((position(b) - position(a)).cross(position(c) - position(a)).dot(face_normal) < 0) std::swap(b, c);  // outward
      out.face_triangles[static_cast<size_t>(out.num_face_triangles++)] = {{a, b, c}, o, f};
    };
    const int ou = owner[static_cast<size_t>(u)], ov = owner[static_cast<size_t>(v)], ow = owner[static_cast<size_t>(w)];
    if (ou == ov && ov == ow) {
      add_face_triangle(u, v, w, ou);
    } else if (face_point[static_cast<size_t>(f)] >= 0) {
      const int F = face_point[static_cast<size_t>(f)];
      const int corner[3] = {u, v, w};
      for (int k = 0; k < 3; ++k) {
        const int a = corner[k], b = corner[(k + 1) % 3], cc = corner[(k + 2) % 3];
        const int oa = owner[static_cast<size_t>(a)];
        add_face_triangle(a, edge_point[a][b], F, oa);
        add_face_triangle(a, F, edge_point[a][cc], oa);
        if (T >= 0) segments[static_cast<size_t>(num_segments++)] = {F, edge_point[a][b], oa, owner[static_cast<size_t>(b)], a};
      }
    } else {
      // Two owners: b is the node on its own, a and a2 share the other owner.
      const int b = ou == ov ? w : (ou == ow ? v : u);
      const int a = b == u ? v : u, a2 = u + v + w - a - b;
      const int ob = owner[static_cast<size_t>(b)], oa = owner[static_cast<size_t>(a)];
      const int eab = edge_point[a][b], ea2b = edge_point[a2][b];
      add_face_triangle(b, eab, ea2b, ob);
      // The quad (a, a2, e(a2,b), e(a,b)) is split by the diagonal from its lower-id node.
      if (node[static_cast<size_t>(a)] < node[static_cast<size_t>(a2)]) {
        add_face_triangle(a, a2, ea2b, oa);
        add_face_triangle(a, ea2b, eab, oa);
      } else {
        add_face_triangle(a2, a, eab, oa);
        add_face_triangle(a2, eab, ea2b, oa);
      }
    }
  }

  if (T >= 0) {  // four owners: the cone from the interior point
    if (!cracks_only)
      for (int i = 0; i < out.num_face_triangles; ++i) {
        const auto& ft = out.face_triangles[static_cast<size_t>(i)];
        add_sub_tet(T, ft.points[0], ft.points[1], ft.points[2], ft.owner);
      }
    for (int i = 0; i < num_segments; ++i) {
      const Segment& g = segments[static_cast<size_t>(i)];
      add_crack(T, g.s1, g.s2, g.owner, g.other, g.opposite);
    }
    return;
  }
  // Two or three owners: each region the cone from its apex (see detail::lean_split).
  const detail::LeanSplit lean = detail::lean_split<Scalar>(node, owner, cut.edge);
  auto index = [&](int code) { return code >= 16 ? face_point[static_cast<size_t>(code - 16)] : edge_point[code / 4][code % 4]; };
  std::array<std::array<int, 3>, 5> crack{};
  for (int i = 0; i < lean.cracks; ++i) {
    const auto& t = lean.crack[static_cast<size_t>(i)];
    crack[static_cast<size_t>(i)] = {index(t[0]), index(t[1]), index(t[2])};
    const int apex = lean.apex[static_cast<size_t>(lean.side[static_cast<size_t>(i)])];
    add_crack(crack[static_cast<size_t>(i)][0], crack[static_cast<size_t>(i)][1], crack[static_cast<size_t>(i)][2], owner[static_cast<size_t>(apex)],
              owner[static_cast<size_t>(lean.apex[static_cast<size_t>(lean.other_side[static_cast<size_t>(i)])])], apex);
  }
  if (cracks_only) return;
  auto contains = [](const std::array<int, 3>& t, int point) { return t[0] == point || t[1] == point || t[2] == point; };
  for (int region = 0; region < lean.regions; ++region) {
    const int apex = lean.apex[static_cast<size_t>(region)], o = owner[static_cast<size_t>(apex)];
    for (int i = 0; i < out.num_face_triangles; ++i) {
      const auto& ft = out.face_triangles[static_cast<size_t>(i)];
      if (ft.owner == o && !contains(ft.points, apex)) add_sub_tet(apex, ft.points[0], ft.points[1], ft.points[2], o);
    }
    for (int i = 0; i < lean.cracks; ++i)
      if (lean.side[static_cast<size_t>(i)] == region || lean.other_side[static_cast<size_t>(i)] == region) {
        const auto& t = crack[static_cast<size_t>(i)];
        add_sub_tet(apex, t[0], t[1], t[2], o);
      }
  }
}

}  // namespace fracture
