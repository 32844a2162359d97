#include <catch2/catch.hpp>

#include "fracture/mesh/io_tetgen.hpp"
#include "io_test_util.hpp"

using fracture::ErrorCode;
using fracture::read_tetgen;
using fracture::TetMesh;
using fracture::TetMeshReport;
using fracture::write_tetgen;
using fracture_test::TempDir;

namespace {
// Two tets sharing the face (1, 2, 3) of the unit corner tet, 0-based.
TetMesh<double>::Tets two_tets() {
  TetMesh<double>::Tets t(2, 4);
  t << 0, 1, 2, 3, 1, 2, 3, 4;
  return t;
}

void expect_tetgen_error(const std::string& path, ErrorCode code, const std::string& text) {
  auto r = read_tetgen(path);
  REQUIRE(!r.ok());
  CHECK(r.error().code == code);
  CHECK_THAT(r.error().message, Catch::Contains(text));
}
}  // namespace

TEST_CASE("TetGen round trip is exact", "[mesh][io][tetgen]") {
  TempDir dir;
  const TetMesh<double> grid = fracture_test::kuhn_grid(3);
  REQUIRE(write_tetgen(dir.file("grid"), grid).ok());
  for (const char* name : {"grid", "grid.node", "grid.ele"}) {
    INFO(name);
    TetMeshReport report;
    auto r = read_tetgen(dir.file(name), &report);
    REQUIRE(r.ok());
    CHECK(fracture_test::same(r->nodes, grid.nodes));
    CHECK(fracture_test::same(r->tets, grid.tets));
    CHECK(report.reoriented_tets == 0);
    CHECK(report.boundary_faces == 12 * 9);
  }
  // TetGen's own default numbering: from 1.
  const std::string ele = fracture_test::read_all(dir.file("grid.ele"));
  CHECK(ele.find("\n162 4 0\n1 ") != std::string::npos);
}

TEST_CASE("A hand-written TetGen mesh: 1-based, attributes, markers, comments", "[mesh][io][tetgen]") {
  TempDir dir;
  dir.write("hand.node",
            "# corner tet and its mirror across x + y + z = 1\n"
            "5  3  2  1\n"
            "1   0 0 0   0.5 7   1\n"
            "2   1 0 0   0.5 7   1   # a comment\n"
            "\n"
            "3   0 1 0   0.5 7   0\n"
            "4   0 0 1   0.5 7   1\n"
            "5   1 1 1   0   0   1\n");
  dir.write("hand.ele",
            "2 4 1\n"
            "1   1 2 3 4   10\n"
            "2   2 3 4 5   -1\n");
  TetMeshReport report;
  auto r = read_tetgen(dir.file("hand.ele"), &report);
  REQUIRE(r.ok());
  TetMesh<double>::Nodes expected(5, 3);
  expected << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  CHECK(fracture_test::same(r->nodes, expected));
  CHECK(fracture_test::same(r->tets, two_tets()));
  CHECK(report.components == 1);
  CHECK(report.boundary_faces == 6);

  SECTION("the same mesh 0-based, without attributes") {
    dir.write("zero.node", "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 1 1 1\n");
    dir.write("zero.ele", "2 4 0\n0 0 1 2 3\n1 1 2 3 4\n");
    auto z = read_tetgen(dir.file("zero.node"));
    REQUIRE(z.ok());
    CHECK(fracture_test::same(z->nodes, expected));
    CHECK(fracture_test::same(z->tets, two_tets()));
  }
}

TEST_CASE("read_tetgen errors name the file", "[mesh][io][tetgen]") {
  TempDir dir;
  const std::string nodes = "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n";
  const std::string eles = "2 4 0\n1 1 2 3 4\n2 2 3 4 5\n";
  auto pair = [&](const std::string& base, const std::string& n, const std::string& e) {
    dir.write(base + ".node", n);
    dir.write(base + ".ele", e);
    return dir.file(base);
  };
  SECTION("missing files") {
    expect_tetgen_error(dir.file("none"), ErrorCode::FileNotFound, "none.node");
    dir.write("half.node", nodes);
    expect_tetgen_error(dir.file("half.node"), ErrorCode::FileNotFound, "half.ele");
  }
  SECTION("empty files") {
    expect_tetgen_error(pair("empty", "# only a comment\n", eles), ErrorCode::EmptyFile, "empty.node");
    expect_tetgen_error(pair("empty2", nodes, ""), ErrorCode::EmptyFile, "empty2.ele");
  }
  SECTION("truncated files") {
    expect_tetgen_error(pair("cut", nodes.substr(0, nodes.size() - 8), eles), ErrorCode::TruncatedFile,
                        "cut.node' is truncated: it announces 5 points but ends after 4");
    expect_tetgen_error(pair("cut2", nodes, "2 4 0\n1 1 2 3 4\n"), ErrorCode::TruncatedFile, "announces 2 tetrahedra but ends after 1");
    // A corrupt header cannot make the reader allocate: the count is checked against the size.
    expect_tetgen_error(pair("huge", "1000000000000 3 0 0\n1 0 0 0\n", eles), ErrorCode::ParseError, "invalid number of points");
    expect_tetgen_error(pair("big", "100000000 3 0 0\n1 0 0 0\n", eles), ErrorCode::TruncatedFile, "only");
  }
  SECTION("parse errors give the line") {
    expect_tetgen_error(pair("bad", "3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 one 0\n", eles), ErrorCode::ParseError,
                        "bad.node' line 4: cannot parse coordinate 'one'");
    expect_tetgen_error(pair("short", "1 3 2 0\n1 0 0 0 1\n", eles), ErrorCode::ParseError, "line 2: expected 6 values, found 5");
    expect_tetgen_error(pair("gap", "3 3 0 0\n1 0 0 0\n3 1 0 0\n", eles), ErrorCode::ParseError, "line 3: point number 3");
    expect_tetgen_error(pair("base", "1 3 0 0\n7 0 0 0\n", eles), ErrorCode::ParseError, "numbered from 0 or 1");
  }
  SECTION("unsupported content") {
    expect_tetgen_error(pair("quad", nodes, "1 10 0\n1 1 2 3 4 5 1 2 3 4 5\n"), ErrorCode::UnsupportedFormat, "10-node tetrahedra (second order)");
    expect_tetgen_error(pair("flat", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n", eles), ErrorCode::UnsupportedFormat, "dimension 2");
  }
  SECTION("invalid meshes, reported by make_tet_mesh with the file name") {
    expect_tetgen_error(pair("nan", "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 nan 0\n4 0 0 1\n5 1 1 1\n", eles), ErrorCode::NonFiniteValue,
                        "nan.node/.ele': 1 node(s) with NaN");
    expect_tetgen_error(pair("range", nodes, "2 4 0\n1 1 2 3 4\n2 2 3 4 6\n"), ErrorCode::IndexOutOfRange, "first: tet 1 references node 5");
    expect_tetgen_error(pair("range0", nodes, "2 4 0\n1 0 2 3 4\n2 2 3 4 5\n"), ErrorCode::IndexOutOfRange, "first: tet 0 references node -1");
    expect_tetgen_error(pair("flat", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 0\n", "1 4 0\n1 1 2 3 4\n"), ErrorCode::DegenerateElement,
                        "zero volume");
    // Node 5 of `fan` is above the face (1, 2, 3) like node 4, node 6 below it.
    const std::string fan = "6 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0.2 0.2 1\n5 0.3 0.3 2\n6 0.2 0.2 -1\n";
    expect_tetgen_error(pair("overlap", fan, "2 4 0\n1 1 2 3 4\n2 1 3 2 5\n"), ErrorCode::InvertedElement,
                        "overlap.node/.ele': tet 1 is inverted and cannot be re-oriented");
    expect_tetgen_error(pair("three", fan, "3 4 0\n1 1 2 3 4\n2 1 3 2 6\n3 1 2 3 5\n"), ErrorCode::NonManifold,
                        "three.node/.ele': 1 face(s) shared by more than two tets");
  }
  SECTION("an inverted tet is re-oriented and reported") {
    TetMeshReport report;
    auto r = read_tetgen(pair("inv", nodes, "2 4 0\n1 1 2 3 4\n2 3 2 4 5\n"), &report);
    REQUIRE(r.ok());
    CHECK(report.reoriented_tets == 1);
    CHECK(report.reoriented_examples == std::vector<int>{1});
    CHECK(fracture_test::same(r->tets.row(1), Eigen::RowVector4i(2, 3, 1, 4)));  // nodes 1 and 2 swapped
  }
}
