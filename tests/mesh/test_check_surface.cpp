#include <catch2/catch.hpp>

#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "io_test_util.hpp"

using fracture::check_surface;
using fracture::ErrorCode;
using fracture::prepare_closed_surface;
using fracture::SurfaceReport;
using fracture::TriMesh;

namespace {
// Every triangle with its own three vertices (a "triangle soup", as some exporters write).
TriMesh<double> soup(const TriMesh<double>& m) {
  TriMesh<double> s;
  s.vertices.resize(3 * m.num_faces(), 3);
  s.faces.resize(m.num_faces(), 3);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      s.vertices.row(3 * f + k) = m.vertices.row(m.faces(f, k));
      s.faces(f, k) = 3 * f + k;
    }
  return s;
}

TriMesh<double> load(const std::string& path) {
  auto m = fracture::read_obj(path);
  REQUIRE(m.ok());
  return std::move(m).value();
}
}  // namespace

TEST_CASE("check_surface: a closed outward box", "[mesh][surface]") {
  const TriMesh<double> box = fracture_test::box_surface(2, 3, 4);
  const SurfaceReport r = check_surface(box);
  CHECK(r.vertices == 8);
  CHECK(r.faces == 12);
  CHECK(r.boundary_edges == 0);
  CHECK(r.non_manifold_edges == 0);
  CHECK(r.inconsistent_edges == 0);
  CHECK(r.duplicate_vertices == 0);
  CHECK(r.unreferenced_vertices == 0);
  CHECK(r.degenerate_faces == 0);
  CHECK(r.components == 1);
  CHECK(r.volume == Approx(24.0).epsilon(1e-12));
  CHECK(r.extent.isApprox(Eigen::Vector3d(2, 3, 4)));
  CHECK(r.closed());
  CHECK(r.manifold());
  CHECK(r.consistently_oriented());

  auto p = prepare_closed_surface(box, "box.obj");
  REQUIRE(p.ok());
  CHECK(fracture_test::same(p->vertices, box.vertices));
  CHECK(fracture_test::same(p->faces, box.faces));
}

TEST_CASE("prepare_closed_surface flips an inward box outward", "[mesh][surface]") {
  TriMesh<double> inward = fracture_test::box_surface(2, 3, 4);
  inward.faces.col(1).swap(inward.faces.col(2));
  CHECK(check_surface(inward).volume == Approx(-24.0).epsilon(1e-12));
  SurfaceReport report;
  auto p = prepare_closed_surface(inward, "inward.obj", &report);
  REQUIRE(p.ok());
  CHECK(report.volume == Approx(-24.0).epsilon(1e-12));  // the report describes the input
  CHECK(check_surface(*p).volume == Approx(24.0).epsilon(1e-12));
  CHECK(fracture_test::same(p->faces, fracture_test::box_surface(2, 3, 4).faces));
}

TEST_CASE("Duplicated vertices are welded: a soup box is closed", "[mesh][surface]") {
  const TriMesh<double> s = soup(fracture_test::box_surface());
  const SurfaceReport r = check_surface(s);
  CHECK(r.vertices == 36);
  CHECK(r.duplicate_vertices == 28);
  CHECK(r.unwelded_boundary_edges == 36);
  CHECK(r.boundary_edges == 0);
  CHECK(r.inconsistent_edges == 0);
  CHECK(r.components == 1);
  CHECK(r.volume == Approx(24.0).epsilon(1e-12));
  auto p = prepare_closed_surface(s, "soup.obj");
  REQUIRE(p.ok());
  CHECK(p->num_vertices() == 8);
  CHECK(p->num_faces() == 12);
  const SurfaceReport q = check_surface(*p);
  CHECK(q.duplicate_vertices == 0);
  CHECK(q.unwelded_boundary_edges == 0);
}

TEST_CASE("A triangle soup with one flipped triangle is inconsistently oriented", "[mesh][surface]") {
  TriMesh<double> s = soup(fracture_test::box_surface());
  std::swap(s.faces(5, 1), s.faces(5, 2));
  const SurfaceReport r = check_surface(s);
  CHECK(r.boundary_edges == 0);
  CHECK(r.inconsistent_edges == 3);
  CHECK_FALSE(r.consistently_oriented());
  auto p = prepare_closed_surface(s, "flipped.obj");
  REQUIRE(!p.ok());
  CHECK(p.error().code == ErrorCode::NonManifold);
  CHECK_THAT(p.error().message, Catch::Contains("flipped.obj") && Catch::Contains("inconsistently oriented") && Catch::Contains("3 edge(s)"));
}

TEST_CASE("An edge shared by three triangles is non-manifold", "[mesh][surface]") {
  TriMesh<double> m = fracture_test::box_surface();
  // A fin on the edge (0, 1) of the box.
  m.vertices.conservativeResize(9, 3);
  m.vertices.row(8) << 1, -1, -1;
  m.faces.conservativeResize(13, 3);
  m.faces.row(12) << 0, 1, 8;
  const SurfaceReport r = check_surface(m);
  CHECK(r.non_manifold_edges == 1);
  CHECK(r.first_non_manifold_edge == std::array<int, 2>{0, 1});
  CHECK(r.boundary_edges == 2);
  CHECK_FALSE(r.manifold());
  auto p = prepare_closed_surface(m, "fin.obj");
  REQUIRE(!p.ok());
  CHECK(p.error().code == ErrorCode::NonManifold);
  CHECK_THAT(p.error().message, Catch::Contains("fin.obj") && Catch::Contains("1 edge(s) shared by three"));
}

TEST_CASE("A doubly covered square is closed but flat", "[mesh][surface]") {
  TriMesh<double> m;
  m.vertices.resize(4, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.faces.resize(4, 3);
  m.faces << 0, 1, 2, 0, 2, 3,  // up, diagonal (0, 2)
      0, 3, 1, 1, 3, 2;         // down, diagonal (1, 3): no edge has more than two faces
  const SurfaceReport r = check_surface(m);
  CHECK(r.boundary_edges == 0);
  CHECK(r.non_manifold_edges == 0);
  CHECK(r.inconsistent_edges == 0);
  CHECK(r.volume == 0.0);
  CHECK(r.extent.z() == 0.0);
  auto p = prepare_closed_surface(m, "square.obj");
  REQUIRE(!p.ok());
  CHECK(p.error().code == ErrorCode::FlatSurface);
  CHECK_THAT(p.error().message, Catch::Contains("square.obj") && Catch::Contains("encloses no volume"));
}

TEST_CASE("Bad vertices and indices are fatal - degenerate faces are counted", "[mesh][surface]") {
  const TriMesh<double> box = fracture_test::box_surface();
  SECTION("NaN vertex") {
    TriMesh<double> m = box;
    m.vertices(6, 0) = std::numeric_limits<double>::quiet_NaN();
    CHECK(check_surface(m).non_finite_vertices == 1);
    auto p = prepare_closed_surface(m, "nan.obj");
    REQUIRE(!p.ok());
    CHECK(p.error().code == ErrorCode::NonFiniteValue);
    CHECK_THAT(p.error().message, Catch::Contains("nan.obj") && Catch::Contains("first: vertex 6"));
  }
  SECTION("index out of range") {
    TriMesh<double> m = box;
    m.faces(4, 1) = 8;
    m.faces(9, 0) = -2;
    const SurfaceReport r = check_surface(m);
    CHECK(r.out_of_range_indices == 2);
    CHECK(r.first_out_of_range_face == 4);
    auto p = prepare_closed_surface(m, "range.obj");
    REQUIRE(!p.ok());
    CHECK(p.error().code == ErrorCode::IndexOutOfRange);
    CHECK_THAT(p.error().message, Catch::Contains("range.obj") && Catch::Contains("2 face index(es)"));
  }
  SECTION("collapsed and zero-area faces, an unreferenced vertex") {
    TriMesh<double> m = box;
    m.vertices.conservativeResize(10, 3);
    m.vertices.row(8) << 7, 7, 7;           // unused
    m.vertices.row(9) = m.vertices.row(3);  // duplicate of 3
    m.faces.conservativeResize(14, 3);
    m.faces.row(12) << 0, 0, 5;  // collapsed
    m.faces.row(13) << 3, 9, 1;  // collapsed after welding 9 into 3
    m.tags = Eigen::VectorXi::LinSpaced(14, 0, 13).unaryExpr([](int f) { return f % 2; });
    const SurfaceReport r = check_surface(m);
    CHECK(r.collapsed_faces == 2);
    CHECK(r.degenerate_faces == 2);
    CHECK(r.first_degenerate_face == 12);
    CHECK(r.unreferenced_vertices == 1);
    CHECK(r.duplicate_vertices == 1);
    CHECK(r.boundary_edges == 0);
    auto p = prepare_closed_surface(m, "collapsed.obj");
    REQUIRE(p.ok());
    CHECK(p->num_vertices() == 8);
    CHECK(fracture_test::same(p->faces, box.faces));
    CHECK(fracture_test::same(p->tags, m.tags.head(12)));
  }
  SECTION("zero-area faces that leave the surface usable are kept") {
    // Split the box edge (0, 1) at its midpoint: the two faces on it become three, one of
    // them a sliver of zero area (0, m, 1) closing the T-junction.
    TriMesh<double> m = box;
    m.vertices.conservativeResize(9, 3);
    m.vertices.row(8) = 0.5 * (m.vertices.row(0) + m.vertices.row(1));
    m.faces.row(0) << 0, 2, 8;  // z = 0: (0,2,1) split into (0,2,8) and (8,2,1)
    m.faces.conservativeResize(14, 3);
    m.faces.row(12) << 8, 2, 1;
    m.faces.row(13) << 0, 8, 1;  // zero area, on edge (0,1), paired with y = 0 face (0,1,4)
    const SurfaceReport r = check_surface(m);
    CHECK(r.degenerate_faces == 1);
    CHECK(r.collapsed_faces == 0);
    CHECK(r.boundary_edges == 0);
    CHECK(r.non_manifold_edges == 0);
    auto p = prepare_closed_surface(m, "sliver.obj");
    REQUIRE(p.ok());
    CHECK(p->num_faces() == 14);
  }
  SECTION("every face degenerate") {
    TriMesh<double> m;
    m.vertices.resize(3, 3);
    m.vertices << 0, 0, 0, 1, 0, 0, 2, 0, 0;
    m.faces.resize(2, 3);
    m.faces << 0, 1, 2, 0, 2, 1;
    auto p = prepare_closed_surface(m, "line.obj");
    REQUIRE(!p.ok());
    CHECK(p.error().code == ErrorCode::DegenerateElement);
    CHECK_THAT(p.error().message, Catch::Contains("line.obj") && Catch::Contains("all 2 faces"));
  }
  SECTION("no faces") {
    auto p = prepare_closed_surface(TriMesh<double>(), "none.obj");
    REQUIRE(!p.ok());
    CHECK(p.error().code == ErrorCode::EmptyFile);
  }
}

TEST_CASE("Real open surfaces: bunny and teapot", "[mesh][surface][data]") {
  const std::string dir = FRACTURE_TEST_DATA_DIR;
  SECTION("stanford-bunny.obj: 223 boundary edges") {
    const TriMesh<double> bunny = load(dir + "/stanford-bunny.obj");
    const SurfaceReport r = check_surface(bunny);
    CHECK(r.boundary_edges == 223);
    CHECK(r.unwelded_boundary_edges == 223);
    CHECK(r.non_manifold_edges == 0);
    CHECK(r.unreferenced_vertices == 1113);
    CHECK(r.components == 1);
    CHECK_FALSE(r.closed());
    auto p = prepare_closed_surface(bunny, dir + "/stanford-bunny.obj");
    REQUIRE(!p.ok());
    CHECK(p.error().code == ErrorCode::OpenSurface);
    CHECK_THAT(p.error().message, Catch::Contains("stanford-bunny.obj' is open: 223 boundary edges (holes)"));
  }
  SECTION("teapot.obj: 1036 boundary edges as stored, 160 after welding its seams") {
    const TriMesh<double> teapot = load(dir + "/teapot.obj");
    const SurfaceReport r = check_surface(teapot);
    CHECK(r.unwelded_boundary_edges == 1036);
    CHECK(r.duplicate_vertices == 403);
    CHECK(r.boundary_edges == 160);
    CHECK(r.non_manifold_edges == 0);
    auto p = prepare_closed_surface(teapot, dir + "/teapot.obj");
    REQUIRE(!p.ok());
    CHECK(p.error().code == ErrorCode::OpenSurface);
    CHECK_THAT(p.error().message, Catch::Contains("teapot.obj' is open: 160 boundary edges") && Catch::Contains("1036 before"));
  }
}

TEST_CASE("Real closed surfaces: spot and fandisk", "[mesh][surface][data]") {
  const std::string dir = FRACTURE_ASSETS_DIR;
  for (const char* name : {"spot.obj", "fandisk.obj"}) {
    INFO(name);
    const TriMesh<double> m = load(dir + "/" + name);
    const SurfaceReport r = check_surface(m);
    CHECK(r.closed());
    CHECK(r.manifold());
    CHECK(r.consistently_oriented());
    CHECK(r.components == 1);
    CHECK(r.non_finite_vertices == 0);
    CHECK(r.volume > 0);
    // Genus 0: V - E + F = 2, with E = 3F/2 on a closed surface.
    CHECK(m.num_vertices() - r.unreferenced_vertices - r.duplicate_vertices - 3 * m.num_faces() / 2 + m.num_faces() == 2);
    auto p = prepare_closed_surface(m, name);
    REQUIRE(p.ok());
    CHECK(check_surface(*p).volume == Approx(r.volume));
    if (std::string(name) == "spot.obj") CHECK(r.volume == Approx(0.718).epsilon(0.01));
  }
}

TEST_CASE("check_surface and prepare_closed_surface work in float", "[mesh][surface]") {
  TriMesh<float> m;
  const TriMesh<double> box = fracture_test::box_surface();
  m.vertices = box.vertices.cast<float>();
  m.faces = box.faces;
  m.faces.col(0).swap(m.faces.col(1));
  CHECK(check_surface(m).volume == Approx(-24.0));
  auto p = prepare_closed_surface(m, "float.obj");
  REQUIRE(p.ok());
  CHECK(check_surface(*p).volume == Approx(24.0));
}
