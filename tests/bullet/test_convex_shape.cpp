// fracture::bullet::shrink_hull and make_hull_shape against Bullet's hull computer and shapes.
#include <catch2/catch.hpp>

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <fracture/bullet/convex_shape.hpp>

#include <cmath>
#include <random>

using Eigen::Vector3d;
using fracture::bullet::HullSettings;
using fracture::bullet::make_hull_shape;
using fracture::bullet::shrink_hull;
using fracture::bullet::ShrunkHull;

namespace {

std::vector<Vector3d> box_points(const Vector3d& half, const Vector3d& centre = Vector3d::Zero()) {
  std::vector<Vector3d> p;
  for (int i = 0; i < 8; ++i) p.push_back(centre + Vector3d((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z()));
  return p;
}

// Points on a sphere (all on its hull) plus interior points (none on it).
std::vector<Vector3d> sphere_points(int surface, int interior, double radius) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 0.9);
  std::vector<Vector3d> p;
  for (int i = 0; i < surface + interior; ++i) {
    const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized();
    p.push_back(d * radius * (i < surface ? 1.0 : u(rng)));
  }
  return p;
}

// The collision surface's extent along a unit direction: Bullet's support point with margin.
double support(const btConvexHullShape& shape, const Vector3d& d) {
  const btVector3 bd(btScalar(d.x()), btScalar(d.y()), btScalar(d.z()));
  return double(shape.localGetSupportingVertex(bd).dot(bd));
}

}  // namespace

TEST_CASE("shrink_hull: a box shrunk by the margin plus the margin is the box", "[bullet][hull]") {
  const Vector3d half(0.3, 0.2, 0.1);
  const ShrunkHull h = shrink_hull(box_points(half));
  CHECK_FALSE(h.degenerate);
  CHECK(h.margin == Approx(0.004).epsilon(1e-3));
  CHECK(h.hull_vertices == 8);
  REQUIRE(h.vertices.size() == 8);
  for (const Vector3d& v : h.vertices)
    for (int k = 0; k < 3; ++k) CHECK(std::abs(v[k]) == Approx(half[k] - h.margin).margin(1e-4 * half.x()));
  CHECK(h.origin_inner_radius == Approx(0.1).epsilon(1e-3));
  const auto shape = make_hull_shape(h);
  CHECK(double(shape->getMargin()) == Approx(h.margin));
  for (int k = 0; k < 3; ++k) {  // faces of the collision surface on the box's faces
    CHECK(support(*shape, Vector3d::Unit(k)) == Approx(half[k]).margin(1e-4));
    CHECK(support(*shape, -Vector3d::Unit(k)) == Approx(half[k]).margin(1e-4));
  }
  // Corners are rounded inside the box: never outside it.
  CHECK(support(*shape, Vector3d(1, 1, 1).normalized()) < half.sum() / std::sqrt(3.0));
}

TEST_CASE("shrink_hull: the margin is at most 1/8 of a thin part's thickness", "[bullet][hull]") {
  const ShrunkHull h = shrink_hull(box_points({0.05, 0.05, 0.008}));  // 16 mm thick
  CHECK_FALSE(h.degenerate);
  CHECK(h.margin == Approx(0.016 / 8).epsilon(1e-2));
  CHECK(h.origin_inner_radius == Approx(0.008).epsilon(1e-3));
}

TEST_CASE("shrink_hull: the inner radius is measured from the frame origin", "[bullet][hull]") {
  const ShrunkHull off = shrink_hull(box_points(Vector3d::Constant(0.1), Vector3d(0.05, 0, 0)));
  CHECK(off.origin_inner_radius == Approx(0.05).epsilon(1e-3));
  const ShrunkHull outside = shrink_hull(box_points(Vector3d::Constant(0.1), Vector3d(0.5, 0, 0)));
  CHECK(outside.origin_inner_radius < 0);
}

TEST_CASE("shrink_hull: many hull vertices are reduced to a hull inside the shrunk one", "[bullet][hull]") {
  const double r = 0.1;
  const std::vector<Vector3d> points = sphere_points(400, 200, r);
  HullSettings s;
  const ShrunkHull h = shrink_hull(points, s);
  INFO("hull vertices " << h.hull_vertices << ", kept " << h.vertices.size());
  CHECK(h.hull_vertices > 300);
  CHECK(int(h.vertices.size()) <= s.max_vertices);
  CHECK(h.vertices.size() >= 30);
  // The support directions keep the extreme vertices: every kept vertex is on the shrunk sphere.
  for (const Vector3d& v : h.vertices) CHECK(v.norm() <= r - h.margin + 1e-4);
  // The reduced hull loses little volume: measured 0.89 of the unreduced shrunk hull (which has
  // 1580 vertices: shrinking a finely faceted hull splits its vertices).
  const double full = fracture::bullet::hull_volume(points);
  s.max_vertices = 100000;
  const ShrunkHull all = shrink_hull(points, s);
  const double kept = fracture::bullet::hull_volume(h.vertices), shrunk = fracture::bullet::hull_volume(all.vertices);
  INFO("volume: input " << full << ", shrunk " << shrunk << ", reduced " << kept << " (" << kept / shrunk << ")");
  CHECK(full == Approx(4.0 / 3 * 3.14159265358979 * r * r * r).epsilon(0.05));  // 400 points: 97%
  CHECK(kept / shrunk > 0.85);
  CHECK(kept < shrunk);
}

TEST_CASE("shrink_hull: flat, segment and point parts keep their points and get the margin", "[bullet][hull]") {
  const std::vector<Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}};
  const std::vector<Vector3d> segment = {{0, 0, 0}, {0.1, 0.1, 0.1}, {0.05, 0.05, 0.05}};
  const std::vector<Vector3d> point = {{0.2, 0.3, 0.4}};
  for (const auto& pts : {flat, segment, point}) {
    const ShrunkHull h = shrink_hull(pts);
    CHECK(h.degenerate);
    CHECK(h.margin == Approx(0.004));
    CHECK(h.origin_inner_radius == 0);
    CHECK_FALSE(h.vertices.empty());
    CHECK(h.vertices.size() <= pts.size());
    CHECK(make_hull_shape(h)->getNumPoints() == int(h.vertices.size()));
  }
  CHECK(shrink_hull({}).vertices.empty());
}
