#include "fracture/bullet/convex_shape.hpp"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btConvexHullComputer.h>

#include <Eigen/Geometry>
#include <fracture/world/adapter_kit/support_points.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fracture::bullet {
namespace {

using Eigen::Vector3d;

Vector3d to_eigen(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }

// Calls f(a, b, c) for a fan triangulation of every face of the hull, counter-clockwise seen
// from outside (btConvexHullComputer's face order).
template <class F>
void for_each_face_triangle(const btConvexHullComputer& hull, F&& f) {
  for (int i = 0; i < hull.faces.size(); ++i) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[i]];
    const Vector3d a = to_eigen(hull.vertices[first->getSourceVertex()]);
    const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
    while (e != first && e->getTargetVertex() != first->getSourceVertex()) {
      f(a, to_eigen(hull.vertices[e->getSourceVertex()]), to_eigen(hull.vertices[e->getTargetVertex()]));
      e = e->getNextEdgeOfFace();
    }
  }
}

// Smallest distance from `p` to the hull's face planes (negative when p is outside).
double inner_distance(const btConvexHullComputer& hull, const Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < hull.faces.size(); ++i) {
    const btConvexHullComputer::Edge* e0 = &hull.edges[hull.faces[i]];
    const btConvexHullComputer::Edge* e1 = e0->getNextEdgeOfFace();
    const Vector3d a = to_eigen(hull.vertices[e0->getSourceVertex()]);
    const Vector3d b = to_eigen(hull.vertices[e0->getTargetVertex()]);
    const Vector3d c = to_eigen(hull.vertices[e1->getTargetVertex()]);
    const Vector3d n = (b - a).cross(c - b).normalized();  // outward
    d = std::min(d, n.dot(a - p));
  }
  return hull.faces.size() > 0 ? d : 0.0;
}

std::vector<Vector3d> vertices_of(const btConvexHullComputer& hull) {
  std::vector<Vector3d> out(std::size_t(hull.vertices.size()));
  for (int i = 0; i < hull.vertices.size(); ++i) out[std::size_t(i)] = to_eigen(hull.vertices[i]);
  return out;
}

}  // namespace

ShrunkHull shrink_hull(const std::vector<Vector3d>& points, const HullSettings& settings) {
  ShrunkHull out;
  if (points.empty()) return out;
  const int stride = int(sizeof(Vector3d));
  const int max_vertices = std::max(4, settings.max_vertices);
  btConvexHullComputer hull;
  hull.compute(points[0].data(), stride, int(points.size()), 0, 0);
  std::vector<Vector3d> input = vertices_of(hull);
  out.hull_vertices = int(input.size());
  // Bullet's shrink costs about 10 us per vertex and multiplies the vertices (each vertex where
  // more than 3 faces meet splits), so it gets at most max_vertices of them.
  if (int(input.size()) > max_vertices) input = adapter_kit::support_points(input, max_vertices);
  // The shrink is clamped by Bullet to inner_radius_fraction × (distance from the hull's volume
  // centroid to its nearest face); it returns the amount actually applied, which is the margin.
  const double margin = std::max(0.0, settings.margin);
  const double shift =
      hull.compute(input[0].data(), stride, int(input.size()), btScalar(margin), btScalar(std::max(0.0, settings.inner_radius_fraction)));
  out.margin = shift;
  if (!(shift > 0)) {
    // Flat, a segment or a point (no volume to shrink into), or the shrink failed: keep the hull
    // as it is and let the margin thicken it (Bullet needs a margin > 0 for such shapes).
    hull.compute(input[0].data(), stride, int(input.size()), 0, 0);
    out.degenerate = margin > 0;
    out.margin = margin;
  }
  out.vertices = vertices_of(hull);
  if (!out.degenerate && int(out.vertices.size()) > max_vertices) {
    out.vertices = adapter_kit::support_points(out.vertices, max_vertices);
    hull.compute(out.vertices[0].data(), stride, int(out.vertices.size()), 0, 0);  // its faces
    out.vertices = vertices_of(hull);
  }
  out.origin_inner_radius = out.degenerate ? 0.0 : inner_distance(hull, Vector3d::Zero()) + out.margin;
  return out;
}

namespace {
std::unique_ptr<btConvexHullShape> hull_shape(const std::vector<Vector3d>& vertices, double margin) {
  auto shape = std::make_unique<btConvexHullShape>();
  shape->setMargin(btScalar(margin));  // before the points: the cached local AABB includes it
  for (const Vector3d& p : vertices) shape->addPoint(btVector3(btScalar(p.x()), btScalar(p.y()), btScalar(p.z())), false);
  shape->recalcLocalAabb();
  return shape;
}
}  // namespace

std::unique_ptr<btConvexHullShape> make_hull_shape(const ShrunkHull& hull) { return hull_shape(hull.vertices, hull.margin); }

std::unique_ptr<btConvexHullShape> make_hull_shape(const ConvexHull& hull) { return hull_shape(hull.vertices, hull.margin); }

double hull_volume(const std::vector<Vector3d>& points) {
  if (points.size() < 4) return 0;
  btConvexHullComputer hull;
  hull.compute(points[0].data(), int(sizeof(Vector3d)), int(points.size()), 0, 0);
  const Vector3d o = hull.vertices.size() > 0 ? to_eigen(hull.vertices[0]) : Vector3d::Zero();
  double six_v = 0;
  for_each_face_triangle(hull, [&](const Vector3d& a, const Vector3d& b, const Vector3d& c) { six_v += (a - o).dot((b - o).cross(c - o)); });
  return six_v / 6;
}

}  // namespace fracture::bullet
