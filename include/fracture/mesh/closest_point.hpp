#pragma once
// Exact closest points on a triangle surface through an AABB tree: distances from mesh nodes
// to the input surface, and projection of impact points onto a body.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "fracture/mesh/tri_mesh.hpp"

namespace fracture {

/// Closest point on the triangle (a,b,c) to p (Ericson, "Real-Time Collision Detection",
/// 2005, section 5.1.5: Voronoi regions of the vertices, edges and face).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> closest_point_on_triangle(const Eigen::Matrix<Scalar, 3, 1>& p, const Eigen::Matrix<Scalar, 3, 1>& a,
                                                      const Eigen::Matrix<Scalar, 3, 1>& b, const Eigen::Matrix<Scalar, 3, 1>& c) {
  using V = Eigen::Matrix<Scalar, 3, 1>;
  const V ab = b - a, ac = c - a, ap = p - a;
  const Scalar d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V bp = p - b;
  const Scalar d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const Scalar vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const V cp = p - c;
  const Scalar d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const Scalar vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const Scalar va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const Scalar denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate triangle: fall back to the closest of its edges' ends
    const Scalar da = (p - a).squaredNorm(), db = (p - b).squaredNorm(), dc = (p - c).squaredNorm();
    return da <= db && da <= dc ? a : (db <= dc ? b : c);
  }
  return a + ab * (vb / denom) + ac * (vc / denom);
}

/// AABB tree over the faces of a TriMesh for exact closest-point queries. The tree keeps a
/// copy of the surface, so it stays valid when the mesh it was built from goes away.
template <class Scalar = double>
class ClosestPointTree {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  /// The answer to a query: closest point (m), its distance (m) and the face it lies on.
  struct Hit {
    Vec3 point = Vec3::Zero();
    Scalar distance = std::numeric_limits<Scalar>::infinity();
    int face = -1;
  };

  ClosestPointTree() = default;
  explicit ClosestPointTree(const TriMesh<Scalar>& surface) : surface_(surface) {
    const int F = surface_.num_faces();
    if (F == 0) return;
    order_.resize(static_cast<size_t>(F));
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.reserve(static_cast<size_t>(2 * F));
    nodes_.emplace_back();
    build(0, 0, F);
  }

  bool empty() const { return nodes_.empty(); }

  /// Closest point of the surface to p.
  Hit closest(const Vec3& p) const {
    Hit best;
    if (nodes_.empty()) return best;
    Scalar best_sq = std::numeric_limits<Scalar>::infinity();
    // Depth-first with the nearer child first; boxes farther than the best hit are skipped.
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[static_cast<size_t>(stack[--top])];
      if (box_distance_sq(node, p) >= best_sq) continue;
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const int f = order_[static_cast<size_t>(i)];
          const Vec3 q = closest_point_on_triangle<Scalar>(p, vertex(f, 0), vertex(f, 1), vertex(f, 2));
          const Scalar d = (q - p).squaredNorm();
          if (d < best_sq) {
            best_sq = d;
            best.point = q;
            best.face = f;
          }
        }
        continue;
      }
      const int l = node.first, r = node.first + 1;
      const Scalar dl = box_distance_sq(nodes_[static_cast<size_t>(l)], p), dr = box_distance_sq(nodes_[static_cast<size_t>(r)], p);
      if (top + 2 > 128) continue;  // cannot happen for a median-split tree of < 2^60 faces
      if (dl < dr) {
        stack[top++] = r;
        stack[top++] = l;
      } else {
        stack[top++] = l;
        stack[top++] = r;
      }
    }
    best.distance = std::sqrt(best_sq);
    return best;
  }

 private:
  struct Node {
    Vec3 lo, hi;
    int first = 0;  // leaf: first index into order_; inner: index of the left child (right = +1)
    int count = 0;  // leaf: number of faces; inner: 0
  };

  Vec3 vertex(int f, int k) const { return surface_.vertices.row(surface_.faces(f, k)).transpose(); }

  static Scalar box_distance_sq(const Node& n, const Vec3& p) {
    const Vec3 d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(Vec3::Zero());
    return d.squaredNorm();
  }

  // Fills node `index` with the box of faces [begin,end) and, above 4 faces, splits them at
  // the median centroid along the longest axis into two children stored side by side.
  void build(int index, int begin, int end) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<Scalar>::infinity()), hi = -lo;
    for (int i = begin; i < end; ++i)
      for (int k = 0; k < 3; ++k) {
        const Vec3 v = vertex(order_[static_cast<size_t>(i)], k);
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    nodes_[static_cast<size_t>(index)].lo = lo;
    nodes_[static_cast<size_t>(index)].hi = hi;
    if (end - begin <= 4) {
      nodes_[static_cast<size_t>(index)].first = begin;
      nodes_[static_cast<size_t>(index)].count = end - begin;
      return;
    }
    int axis;
    (hi - lo).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    auto centroid = [&](int f) {
      return surface_.vertices(surface_.faces(f, 0), axis) + surface_.vertices(surface_.faces(f, 1), axis) +
             surface_.vertices(surface_.faces(f, 2), axis);
    };
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int a, int b) { return centroid(a) < centroid(b); });
    const int left = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[static_cast<size_t>(index)].first = left;
    build(left, begin, mid);
    build(left + 1, mid, end);
  }

  TriMesh<Scalar> surface_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace fracture
