// collision_hull: qhull's hull shrunk by the margin and reduced to a vertex budget, with merged
// counter-clockwise faces and exact planes, checked on cubes, slabs and random clouds.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <thread>

#include "fracture/pieces/collision_hull.hpp"
#include "fracture/sampling/rng.hpp"

namespace collision_hull_test {  // named, test cases too: the test files build as one unity file

using Vec3 = Eigen::Vector3d;
using fracture::ConvexHull;

// Face f's vertex k (k wraps around).
Vec3 face_vertex(const ConvexHull& h, int f, int k) {
  const int begin = h.face_offsets[static_cast<size_t>(f)], count = h.face_offsets[static_cast<size_t>(f) + 1] - begin;
  return h.vertices[static_cast<size_t>(h.face_vertices[static_cast<size_t>(begin + (k % count + count) % count)])];
}
int face_size(const ConvexHull& h, int f) { return h.face_offsets[static_cast<size_t>(f) + 1] - h.face_offsets[static_cast<size_t>(f)]; }

// Twice the face's vector area, from its vertex order (Newell): outward when counter-clockwise.
Vec3 newell(const ConvexHull& h, int f) {
  Vec3 n = Vec3::Zero();
  for (int k = 0; k < face_size(h, f); ++k) n += face_vertex(h, f, k).cross(face_vertex(h, f, k + 1));
  return n;
}

// Volume (m^3) and area (m^2) from the faces (divergence theorem, fans about vertex 0).
double volume(const ConvexHull& h) {
  double six_v = 0;
  const Vec3 o = h.vertices[0];
  for (int f = 0; f < h.num_faces(); ++f)
    for (int k = 1; k + 1 < face_size(h, f); ++k)
      six_v += (face_vertex(h, f, 0) - o).dot((face_vertex(h, f, k) - o).cross(face_vertex(h, f, k + 1) - o));
  return six_v / 6;
}
double area(const ConvexHull& h) {
  double a = 0;
  for (int f = 0; f < h.num_faces(); ++f) a += newell(h, f).norm() / 2;
  return a;
}

// The largest n.p - w over the points and planes (m): <= 0 when every point is inside every plane.
double max_outside(const std::vector<Vec3>& points, const std::vector<Eigen::Vector4d>& planes) {
  double d = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : points)
    for (const Eigen::Vector4d& plane : planes) d = std::max(d, plane.head<3>().dot(p) - plane.w());
  return d;
}

// Everything an engine relies on, to `tol` (m): a closed polytope with unit outward planes,
// counter-clockwise faces on their planes, every vertex inside every plane, V - E + F = 2, no
// needle edges.
void check_polytope(const ConvexHull& h, double tol) {
  REQUIRE(h.num_vertices() >= 4);
  REQUIRE(h.num_faces() >= 4);
  REQUIRE(h.face_offsets.size() == h.planes.size() + 1);
  REQUIRE(h.face_offsets.front() == 0);
  REQUIRE(h.face_offsets.back() == static_cast<int>(h.face_vertices.size()));
  std::map<std::pair<int, int>, int> directed;  // each edge once each way: closed and consistently oriented
  std::vector<int> uses(h.vertices.size(), 0);
  for (int f = 0; f < h.num_faces(); ++f) {
    const Eigen::Vector4d& plane = h.planes[static_cast<size_t>(f)];
    const Vec3 n = plane.head<3>();
    REQUIRE(face_size(h, f) >= 3);
    CHECK(n.norm() == Approx(1).epsilon(1e-12));
    const Vec3 area_vector = newell(h, f);
    CHECK(area_vector.dot(n) > 0);  // counter-clockwise seen from outside, normal outward
    CHECK(area_vector.normalized().dot(n) == Approx(1).epsilon(1e-9));
    for (int k = 0; k < face_size(h, f); ++k) {
      CHECK(std::abs(n.dot(face_vertex(h, f, k)) - plane.w()) <= tol);
      const int a = h.face_vertices[static_cast<size_t>(h.face_offsets[static_cast<size_t>(f)] + k)];
      const int b = h.face_vertices[static_cast<size_t>(h.face_offsets[static_cast<size_t>(f)] + (k + 1) % face_size(h, f))];
      ++directed[{a, b}];
      ++uses[static_cast<size_t>(a)];
    }
  }
  CHECK(max_outside(h.vertices, h.planes) <= tol);
  for (const auto& [edge, count] : directed) {
    CHECK(count == 1);
    CHECK(directed.count({edge.second, edge.first}) == 1);
  }
  for (int u : uses) CHECK(u >= 3);
  // No near-duplicate vertices (a shrink splits vertices where more than three planes meet).
  Vec3 lo = h.vertices[0], hi = lo;
  for (const Vec3& v : h.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  double shortest = std::numeric_limits<double>::infinity();
  for (const auto& [edge, count] : directed)
    shortest = std::min(shortest, (h.vertices[static_cast<size_t>(edge.first)] - h.vertices[static_cast<size_t>(edge.second)]).norm());
  CHECK(shortest > 1e-9 * (hi - lo).norm());
  const int edges = static_cast<int>(directed.size()) / 2;
  CHECK(h.num_vertices() - edges + h.num_faces() == 2);
  CHECK(volume(h) > 0);
  double inner = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector4d& plane : h.planes) inner = std::min(inner, plane.w() + h.margin);
  CHECK(h.inner_radius == Approx(inner).margin(1e-15));
}

// `n` points uniform in an ellipsoid of semi-axes `axes` (m) about `center`.
std::vector<Vec3> cloud(std::uint64_t seed, int n, const Vec3& axes, const Vec3& center = Vec3::Zero()) {
  fracture::Rng rng(seed);
  std::vector<Vec3> p;
  while (static_cast<int>(p.size()) < n) {
    const Vec3 x(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    if (x.squaredNorm() <= 1) p.push_back(center + x.cwiseProduct(axes));
  }
  return p;
}

std::vector<Vec3> unit_cube_corners() {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  return p;
}

fracture::CollisionHullSettings settings(double margin, int max_vertices = 32) {
  fracture::CollisionHullSettings s;
  s.margin = margin;
  s.max_vertices = max_vertices;
  return s;
}

TEST_CASE("collision_hull of a cube: 8 vertices, 6 square faces, exact planes, shrunk by the margin", "[pieces][hull]") {
  std::vector<Vec3> points = unit_cube_corners();
  // Interior points, and points on the faces and edges that must not become vertices.
  for (const Vec3& p : cloud(3, 50, Vec3(0.49, 0.49, 0.49))) points.push_back(p);
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-0.5, 0.5}) {
      Vec3 face = Vec3::Zero(), edge = Vec3::Constant(0.5);
      face[axis] = side;
      edge[axis] = 0.1 * side;
      points.push_back(face);
      points.push_back(edge);
      points.push_back(-edge);
    }
  for (double m : {0.0, 0.01, 0.05, 0.1}) {
    INFO("margin " << m);
    auto hull = fracture::collision_hull(points, settings(m));
    REQUIRE(hull.ok());
    check_polytope(*hull, 1e-12);
    CHECK(hull->margin == m);
    CHECK(hull->inner_radius == Approx(0.5).epsilon(1e-12));  // the collision surface is the cube's faces
    REQUIRE(hull->num_vertices() == 8);
    REQUIRE(hull->num_faces() == 6);
    for (int f = 0; f < 6; ++f) CHECK(face_size(*hull, f) == 4);
    for (const Vec3& v : hull->vertices)
      for (int c = 0; c < 3; ++c) CHECK(std::abs(v[c]) == Approx(0.5 - m).epsilon(1e-12));
    std::vector<int> seen(6, 0);  // one face per axis direction, at w = 0.5 - m
    for (const Eigen::Vector4d& plane : hull->planes) {
      int axis = 0;
      plane.head<3>().cwiseAbs().maxCoeff(&axis);
      CHECK(std::abs(plane[axis]) == Approx(1).epsilon(1e-14));
      CHECK(plane.head<3>().cwiseAbs().sum() == Approx(1).epsilon(1e-14));
      CHECK(plane.w() == Approx(0.5 - m).epsilon(1e-12));
      ++seen[static_cast<size_t>(2 * axis + (plane[axis] > 0))];
    }
    CHECK(seen == std::vector<int>(6, 1));
    CHECK(volume(*hull) == Approx(std::pow(1 - 2 * m, 3)).epsilon(1e-12));
  }
}

TEST_CASE("collision_hull of random clouds: valid polytopes inside the input hull shrunk by the margin", "[pieces][hull]") {
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed)
    for (int n : {6, 40, 400})
      for (int max_vertices : {6, 32, 1 << 20}) {
        const std::vector<Vec3> points = cloud(seed, n, Vec3(0.3, 0.2, 0.1 + 0.02 * static_cast<double>(seed)), Vec3(0.02, -0.01, 0.03));
        auto exact = fracture::collision_hull(points, settings(0, 1 << 20));
        REQUIRE(exact.ok());
        // The exact hull holds every input point, and each of its vertices is one.
        CHECK(max_outside(points, exact->planes) <= 1e-14);
        for (const Vec3& v : exact->vertices) CHECK(std::find(points.begin(), points.end(), v) != points.end());
        const double v_exact = volume(*exact), a_exact = area(*exact);
        for (double margin : {0.0, 0.002, 0.01}) {
          INFO("seed " << seed << ", " << n << " points, max_vertices " << max_vertices << ", margin " << margin);
          auto hull = fracture::collision_hull(points, settings(margin, max_vertices));
          REQUIRE(hull.ok());
          ++cases;
          check_polytope(*hull, 1e-12);
          CHECK(hull->num_vertices() <= max_vertices);
          CHECK(hull->margin <= margin);
          CHECK(hull->margin >= 0);
          const double m = hull->margin;
          // Hull + margin never leaves the input hull: every vertex is m inside each input plane.
          CHECK(max_outside(hull->vertices, exact->planes) <= -m + 1e-12);
          // Steiner: the collision surface's volume is at least V + m A, and at most the input's.
          const double v_hull = volume(*hull);
          CHECK(v_hull + m * area(*hull) <= v_exact * (1 + 1e-12));
          if (max_vertices == 1 << 20) {
            // No reduction: the inner parallel body itself, whose volume is at least V - m A.
            CHECK(v_hull >= v_exact - m * a_exact - 1e-12 * v_exact);
            if (m == 0) CHECK(v_hull == Approx(v_exact).epsilon(1e-12));
          }
        }
      }
  CHECK(cases == 12 * 3 * 3 * 3);
}

TEST_CASE("collision_hull keeps most of the volume of dense clouds within its vertex budget", "[pieces][hull]") {
  for (std::uint64_t seed = 20; seed < 25; ++seed) {
    const std::vector<Vec3> points = cloud(seed, 2000, Vec3(0.1, 0.07, 0.05));
    auto exact = fracture::collision_hull(points, settings(0, 1 << 20));
    REQUIRE(exact.ok());
    CHECK(exact->num_vertices() > 150);
    // Volume kept by the polytope, and by the collision surface (at least V + m A, Steiner).
    for (const auto& [max_vertices, kept] : {std::pair<int, double>{32, 0.75}, {128, 0.95}}) {
      INFO("seed " << seed << ", max_vertices " << max_vertices);
      auto hull = fracture::collision_hull(points, settings(0, max_vertices));
      auto rounded = fracture::collision_hull(points, settings(0.001, max_vertices));
      REQUIRE(hull.ok());
      REQUIRE(rounded.ok());
      CHECK(hull->num_vertices() <= max_vertices);
      CHECK(hull->num_vertices() >= max_vertices * 8 / 10);  // the budget is used
      CHECK(rounded->margin == 0.001);
      CHECK(volume(*hull) / volume(*exact) > kept);
      CHECK((volume(*rounded) + rounded->margin * area(*rounded)) / volume(*exact) > kept);
    }
  }
}

TEST_CASE("collision_hull welds the vertices of a shrunk apex where four planes nearly meet", "[pieces][hull]") {
  // A square pyramid's apex: shrunk, its four planes meet in two vertices 1e-13..1e-11 m apart
  // unless one corner is exactly in place.
  for (double offset : {0.0, 1e-10, 1e-8}) {
    INFO("corner offset " << offset);
    const std::vector<Vec3> pyramid = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1 + offset, 0}, {0, 0, 1}};
    auto hull = fracture::collision_hull(pyramid, settings(0.01));
    REQUIRE(hull.ok());
    check_polytope(*hull, 1e-12);
    CHECK(hull->num_vertices() == 5);
    CHECK(hull->num_faces() == 5);
  }
}

TEST_CASE("collision_hull clamps the margin to a quarter of a thin slab's inner radius", "[pieces][hull]") {
  const double t = 0.01;  // half thickness (m)
  std::vector<Vec3> slab;
  for (int i = 0; i < 8; ++i) slab.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? t : -t);
  auto hull = fracture::collision_hull(slab, settings(0.004));
  REQUIRE(hull.ok());
  check_polytope(*hull, 1e-12);
  CHECK(hull->margin == Approx(0.25 * t).epsilon(1e-12));
  CHECK(hull->inner_radius == Approx(t).epsilon(1e-12));
  for (const Vec3& v : hull->vertices) {
    CHECK(std::abs(v.z()) == Approx(t - 0.25 * t).epsilon(1e-12));
    CHECK(std::abs(v.x()) == Approx(1 - 0.25 * t).epsilon(1e-12));
  }
  auto thick = fracture::collision_hull(slab, settings(0.002));  // below the clamp: as asked
  REQUIRE(thick.ok());
  CHECK(thick->margin == 0.002);
}

TEST_CASE("collision_hull returns an error for sets without volume and bad settings", "[pieces][hull]") {
  auto expect = [](const std::vector<Vec3>& points, fracture::ErrorCode code, const std::string& words,
                   const fracture::CollisionHullSettings& s = {}) {
    auto hull = fracture::collision_hull(points, s);
    REQUIRE_FALSE(hull.ok());
    CHECK(hull.error().code == code);
    CHECK_THAT(hull.error().message, Catch::Contains(words));
  };
  std::vector<Vec3> cube = unit_cube_corners();
  expect({cube[0], cube[1], cube[2]}, fracture::ErrorCode::InvalidArgument, "3 points, a hull needs at least 4");
  std::vector<Vec3> nan = cube;
  nan[5].y() = std::numeric_limits<double>::quiet_NaN();
  expect(nan, fracture::ErrorCode::NonFiniteValue, "point 5 is not finite");
  nan[5].y() = std::numeric_limits<double>::infinity();
  expect(nan, fracture::ErrorCode::NonFiniteValue, "point 5 is not finite");
  std::vector<Vec3> plane, line, same(10, Vec3(1, 2, 3));
  for (const Vec3& p : cloud(5, 30, Vec3(1, 1, 1))) {
    plane.emplace_back(p.x(), p.y(), 0.2 * p.x() - 0.3 * p.y() + 1);
    line.push_back(Vec3(1, 2, 3) + p.x() * Vec3(0.3, -0.1, 0.7));
  }
  expect(plane, fracture::ErrorCode::FlatSurface, "coplanar");
  expect(line, fracture::ErrorCode::FlatSurface, "collinear");
  expect(same, fracture::ErrorCode::FlatSurface, "coincide");
  expect(cube, fracture::ErrorCode::InvalidArgument, "margin", settings(-0.1));
  expect(cube, fracture::ErrorCode::InvalidArgument, "max_vertices", settings(0, 3));
  fracture::CollisionHullSettings whole;
  whole.inner_radius_fraction = 1;
  expect(cube, fracture::ErrorCode::InvalidArgument, "inner_radius_fraction", whole);
}

TEST_CASE("qhull's own failures come back as error values and print nothing", "[pieces][hull]") {
  // Past collision_hull's checks: qhull itself on a flat set (its error longjmps into qh_new_qhull).
  std::vector<Vec3> flat;
  for (const Vec3& p : cloud(7, 20, Vec3(1, 1, 1))) flat.emplace_back(p.x(), p.y(), 0.5);
  std::fflush(stdout);
  std::fflush(stderr);
  std::FILE* capture = std::tmpfile();
  REQUIRE(capture);
  const int saved_out = dup(1), saved_err = dup(2);
  dup2(fileno(capture), 1);
  dup2(fileno(capture), 2);
  fracture::detail::QhullContext context;
  fracture::detail::HullRunner run(context);
  fracture::detail::QhullFacets facets;
  const fracture::Status status = run(flat, "test set", facets);
  auto after = fracture::collision_hull(cloud(8, 50, Vec3(1, 1, 1)), settings(0.01));  // the context recovers
  std::fflush(stdout);
  std::fflush(stderr);
  dup2(saved_out, 1);
  dup2(saved_err, 2);
  close(saved_out);
  close(saved_err);
  CHECK(std::ftell(capture) == 0);
  std::fclose(capture);
  REQUIRE_FALSE(status.ok());
  CHECK(status.error().code == fracture::ErrorCode::FlatSurface);
  CHECK_THAT(status.error().message, Catch::Contains("qhull failed on the test set (20 points): singular input"));
  CHECK(after.ok());
}

TEST_CASE("collision_hull on nearly degenerate sets gives a valid hull or an error, never a crash", "[pieces][hull]") {
  for (double thickness : {1e-13, 1e-11, 1e-9, 1e-7, 1e-5}) {
    for (std::uint64_t seed = 30; seed < 34; ++seed) {
      std::vector<Vec3> points = cloud(seed, 60, Vec3(1, 1, thickness), Vec3(100, 0, 0));
      for (int i = 0; i < 10; ++i) points.push_back(points[static_cast<size_t>(i)]);  // duplicates
      auto hull = fracture::collision_hull(points, settings(0.001));
      INFO("thickness " << thickness << ": " << (hull ? "ok" : hull.error().message));
      if (hull) {
        CHECK(hull->num_vertices() <= 32);
        CHECK(max_outside(hull->vertices, hull->planes) <= 1e-10);
      } else {
        CHECK(hull.error().code == fracture::ErrorCode::FlatSurface);
      }
      if (thickness <= 1e-11) CHECK_FALSE(hull.ok());
      if (thickness >= 1e-7) CHECK(hull.ok());
    }
  }
}

TEST_CASE("collision_hull's inner radius is <= 0 when the origin is outside", "[pieces][hull]") {
  const std::vector<Vec3> centred = cloud(9, 200, Vec3(0.2, 0.2, 0.2));
  auto inside = fracture::collision_hull(centred, settings(0.01));
  REQUIRE(inside.ok());
  CHECK(inside->inner_radius > 0.1);
  CHECK(inside->inner_radius < 0.2);
  const std::vector<Vec3> moved = cloud(9, 200, Vec3(0.2, 0.2, 0.2), Vec3(0.5, 0, 0));
  auto outside = fracture::collision_hull(moved, settings(0.01));
  REQUIRE(outside.ok());
  check_polytope(*outside, 1e-12);
  CHECK(outside->inner_radius <= 0);
  CHECK(outside->inner_radius >= inside->inner_radius - 0.5 - 1e-12);  // the origin moved by 0.5 m
}

TEST_CASE("collision_hull gives the same hulls on several threads and with one qhull context reused", "[pieces][hull]") {
  std::vector<std::vector<Vec3>> clouds;
  for (std::uint64_t seed = 40; seed < 60; ++seed) clouds.push_back(cloud(seed, 300, Vec3(0.3, 0.2, 0.1)));
  auto hulls = [&] {
    std::vector<ConvexHull> out;
    for (const auto& c : clouds) out.push_back(fracture::collision_hull(c, settings(0.005)).value());
    return out;
  };
  const std::vector<ConvexHull> reference = hulls();
  std::vector<ConvexHull> a, b;
  std::thread ta([&] { a = hulls(); }), tb([&] { b = hulls(); });
  ta.join();
  tb.join();
  fracture::detail::QhullContext reused;
  for (size_t i = 0; i < clouds.size(); ++i) {
    const ConvexHull c = fracture::detail::collision_hull(clouds[i], settings(0.005), reused).value();
    for (const ConvexHull* h : std::initializer_list<const ConvexHull*>{&a[i], &b[i], &c}) {
      CHECK(h->vertices == reference[i].vertices);
      CHECK(h->planes == reference[i].planes);
      CHECK(h->face_vertices == reference[i].face_vertices);
    }
  }
}

}  // namespace collision_hull_test
