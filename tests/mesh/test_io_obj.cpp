#include <catch2/catch.hpp>

#include <cmath>

#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "io_test_util.hpp"

using fracture::ErrorCode;
using fracture::read_obj;
using fracture::TriMesh;
using fracture::write_obj;
using fracture_test::TempDir;

TEST_CASE("OBJ round trip keeps geometry to float precision, faces and tags exactly", "[mesh][io][obj]") {
  TempDir dir;
  TriMesh<double> m = fracture_test::box_surface(2, 3, 4);
  for (int i = 0; i < m.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) m.vertices(i, k) += 0.1 * std::sin(1.3 * i + 0.7 * k) + 1e3 * (k == 1);
  m.tags.resize(12);
  m.tags << 0, 0, 1, 1, 1, 0, 0, 0, 1, 0, 1, 1;  // runs of both tags, in an order to keep

  const std::string path = dir.file("tagged.obj");
  REQUIRE(write_obj(path, m).ok());
  auto r = read_obj(path);
  REQUIRE(r.ok());
  REQUIRE(r->num_vertices() == m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) {
      // tinyobjloader's float build: the value read is the float nearest the double written.
      const double x = m.vertices(i, k);
      CHECK(std::abs(r->vertices(i, k) - static_cast<double>(static_cast<float>(x))) <= 1e-7 * std::abs(x));
    }
  CHECK(fracture_test::same(r->faces, m.faces));
  CHECK(fracture_test::same(r->tags, m.tags));

  SECTION("untagged meshes read back untagged") {
    m.tags.resize(0);
    REQUIRE(write_obj(path, m).ok());
    auto u = read_obj(path);
    REQUIRE(u.ok());
    CHECK(u->tags.size() == 0);
    CHECK(fracture_test::same(u->faces, m.faces));
  }
}

TEST_CASE("write_obj writes doubles exactly and float meshes too", "[mesh][io][obj]") {
  TempDir dir;
  TriMesh<float> m;
  m.vertices.resize(3, 3);
  m.vertices << 0.1f, 0.2f, 0.3f, 1, 0, 0, 0, 1, 0;
  m.faces.resize(1, 3);
  m.faces << 0, 1, 2;
  const std::string path = dir.file("float.obj");
  REQUIRE(write_obj(path, m).ok());
  auto r = read_obj(path);
  REQUIRE(r.ok());
  CHECK(fracture_test::same(r->vertices.cast<float>(), m.vertices));
  const std::string text = fracture_test::read_all(path);
  CHECK_THAT(text, Catch::Contains("v 0.10000000149011612 0.20000000298023224 0.30000001192092896"));
}

TEST_CASE("A hand-written OBJ with polygons, comments, slashes and relative indices", "[mesh][io][obj]") {
  TempDir dir;
  const std::string path = dir.write("hand.obj",
                                     "# a unit square and a pentagon\n"
                                     "mtllib none.mtl\n"
                                     "o thing\n"
                                     "v 0 0 0\n"
                                     "v 1 0 0   # trailing comment\n"
                                     "v 1 1 0\n"
                                     "v 0 1 0\n"
                                     "vt 0 0\n"
                                     "vn 0 0 1\n"
                                     "usemtl red\n"
                                     "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
                                     "v 3 0 0\n"
                                     "v 4 0 0\n"
                                     "v 4.5 1 0\n"
                                     "v 3.5 2 0\n"
                                     "v 2.5 1 0\n"
                                     "f -5 -4 -3 -2 -1\n"
                                     "l 1 2\n");
  auto r = read_obj(path);
  REQUIRE(r.ok());
  CHECK(r->num_vertices() == 9);
  CHECK(r->tags.size() == 0);
  REQUIRE(r->num_faces() == 2 + 3);
  CHECK(fracture_test::same(r->vertices.row(6), Eigen::RowVector3d(4.5, 1, 0)));
  // The triangles tile the polygons: areas add up, all counter-clockwise (+z).
  double square = 0, pentagon = 0;
  for (int f = 0; f < r->num_faces(); ++f) {
    const Eigen::Vector3d a = r->vertices.row(r->faces(f, 0)), b = r->vertices.row(r->faces(f, 1)), c = r->vertices.row(r->faces(f, 2));
    const double z = 0.5 * (b - a).cross(c - a).z();
    CHECK(z > 0);
    (f < 2 ? square : pentagon) += z;
    for (int k = 0; k < 3; ++k) CHECK((f < 2 ? r->faces(f, k) < 4 : r->faces(f, k) >= 4));
  }
  CHECK(square == Approx(1.0));
  CHECK(pentagon == Approx(2.5));  // shoelace area of the pentagon
}

TEST_CASE("read_obj errors name the file and the line", "[mesh][io][obj]") {
  TempDir dir;
  auto expect = [](const std::string& path, ErrorCode code, const std::string& text) {
    auto r = read_obj(path);
    REQUIRE(!r.ok());
    CHECK(r.error().code == code);
    CHECK_THAT(r.error().message, Catch::Contains(path) && Catch::Contains(text));
  };
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect(dir.file("missing.obj"), ErrorCode::FileNotFound, "no such file");
  expect(dir.write("empty.obj", "\n  \n"), ErrorCode::EmptyFile, "is empty");
  expect(dir.write("nofaces.obj", tri), ErrorCode::EmptyFile, "no faces");
  expect(dir.write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n"), ErrorCode::NonFiniteValue, "first on line 3");
  expect(dir.write("inf.obj", "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n"), ErrorCode::NonFiniteValue, "line 2");
  expect(dir.write("overflow.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n"), ErrorCode::NonFiniteValue, "overflow float");
  expect(dir.write("range.obj", tri + "f 1 2 3\nf 1 2 4\nf 1 2 3 9\n"), ErrorCode::IndexOutOfRange,
         "2 face vertex reference(s) outside the 3 vertices; first on line 5 (index 4)");
  expect(dir.write("relative.obj", tri + "f -1 -2 -4\n"), ErrorCode::IndexOutOfRange, "line 4 (index -4)");
  expect(dir.write("zero.obj", tri + "f 0 1 2\n"), ErrorCode::ParseError, "line 4: face vertex index 0");
  expect(dir.write("garbage.obj", "v 0 0 0\nv 1 0x 0\n"), ErrorCode::ParseError, "line 2: cannot parse vertex coordinate '0x'");
  // A file cut mid-line: a vertex or a face short of its values.
  expect(dir.write("cut_vertex.obj", tri + "f 1 2 3\nv 1 2"), ErrorCode::ParseError, "line 5: vertex with fewer than 3");
  expect(dir.write("cut_face.obj", tri + "f 1 2 3\nf 1 2"), ErrorCode::ParseError, "line 5: face with fewer than 3");
}

TEST_CASE("write_obj rejects bad input and unwritable paths", "[mesh][io][obj]") {
  TempDir dir;
  TriMesh<double> m = fracture_test::box_surface();
  const std::string path = dir.file("out.obj");
  SECTION("tags not one per face") {
    m.tags = Eigen::VectorXi::Zero(3);
    auto s = write_obj(path, m);
    REQUIRE(!s.ok());
    CHECK(s.error().code == ErrorCode::InvalidArgument);
  }
  SECTION("unknown tag") {
    m.tags = Eigen::VectorXi::Zero(12);
    m.tags(4) = 7;
    auto s = write_obj(path, m);
    REQUIRE(!s.ok());
    CHECK(s.error().code == ErrorCode::InvalidArgument);
    CHECK_THAT(s.error().message, Catch::Contains("face 4 has tag 7"));
  }
  SECTION("index out of range") {
    m.faces(2, 2) = 8;
    auto s = write_obj(path, m);
    REQUIRE(!s.ok());
    CHECK(s.error().code == ErrorCode::InvalidArgument);
  }
  SECTION("directory does not exist") {
    auto s = write_obj(dir.file("no/such/dir/out.obj"), m);
    REQUIRE(!s.ok());
    CHECK(s.error().code == ErrorCode::FileNotFound);
    CHECK_THAT(s.error().message, Catch::Contains("out.obj"));
  }
}
