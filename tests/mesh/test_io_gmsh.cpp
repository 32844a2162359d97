#include <catch2/catch.hpp>

#include "fracture/mesh/io_gmsh.hpp"
#include "io_test_util.hpp"

using fracture::ErrorCode;
using fracture::GmshVersion;
using fracture::read_gmsh;
using fracture::TetMesh;
using fracture::TetMeshReport;
using fracture::write_gmsh;
using fracture_test::TempDir;

namespace {
const char* kHeader22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
const char* kHeader41 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

// Written by Gmsh 4.8.4 from a unit cube (OpenCASCADE Box, element size 5, Physical Volume "body"):
// `gmsh -3 -format msh41` and `gmsh -3 -format msh22 -save_all` (points, lines, triangles, tets).
const char* kGmsh41Cube = R"msh($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
1
3 1 "body"
$EndPhysicalNames
$Entities
8 12 6 1
1 0 0 1 0 
2 0 0 0 0 
3 0 1 1 0 
4 0 1 0 0 
5 1 0 1 0 
6 1 0 0 0 
7 1 1 1 0 
8 1 1 0 0 
1 -1e-07 -1e-07 -9.999999994736442e-08 1e-07 1e-07 1.0000001 0 2 2 -1 
2 -1e-07 -9.999999994736442e-08 0.9999999000000001 1e-07 1.0000001 1.0000001 0 2 1 -3 
3 -1e-07 0.9999999000000001 -9.999999994736442e-08 1e-07 1.0000001 1.0000001 0 2 4 -3 
4 -1e-07 -9.999999994736442e-08 -1e-07 1e-07 1.0000001 1e-07 0 2 2 -4 
5 0.9999999000000001 -1e-07 -9.999999994736442e-08 1.0000001 1e-07 1.0000001 0 2 6 -5 
6 0.9999999000000001 -9.999999994736442e-08 0.9999999000000001 1.0000001 1.0000001 1.0000001 0 2 5 -7 
7 0.9999999000000001 0.9999999000000001 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 0 2 8 -7 
8 0.9999999000000001 -9.999999994736442e-08 -1e-07 1.0000001 1.0000001 1e-07 0 2 6 -8 
9 -9.999999994736442e-08 -1e-07 -1e-07 1.0000001 1e-07 1e-07 0 2 2 -6 
10 -9.999999994736442e-08 -1e-07 0.9999999000000001 1.0000001 1e-07 1.0000001 0 2 1 -5 
11 -9.999999994736442e-08 0.9999999000000001 -1e-07 1.0000001 1.0000001 1e-07 0 2 4 -8 
12 -9.999999994736442e-08 0.9999999000000001 0.9999999000000001 1.0000001 1.0000001 1.0000001 0 2 3 -7 
1 -1e-07 -9.999999994736442e-08 -9.999999994736442e-08 1e-07 1.0000001 1.0000001 0 4 1 2 -3 -4 
2 0.9999999000000001 -9.999999994736442e-08 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 0 4 5 6 -7 -8 
3 -9.999999994736442e-08 -1e-07 -9.999999994736442e-08 1.0000001 1e-07 1.0000001 0 4 9 5 -10 -1 
4 -9.999999994736442e-08 0.9999999000000001 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 0 4 11 7 -12 -3 
5 -9.999999994736442e-08 -9.999999994736442e-08 -1e-07 1.0000001 1.0000001 1e-07 0 4 4 11 -8 -9 
6 -9.999999994736442e-08 -9.999999994736442e-08 0.9999999000000001 1.0000001 1.0000001 1.0000001 0 4 2 12 -6 -10 
1 -9.999999994736442e-08 -9.999999994736442e-08 -9.999999994736442e-08 1.0000001 1.0000001 1.0000001 1 1 6 1 2 3 4 5 6 
$EndEntities
$Nodes
15 14 1 14
0 1 0 1
1
0 0 1
0 2 0 1
2
0 0 0
0 3 0 1
3
0 1 1
0 4 0 1
4
0 1 0
0 5 0 1
5
1 0 1
0 6 0 1
6
1 0 0
0 7 0 1
7
1 1 1
0 8 0 1
8
1 1 0
2 1 0 1
9
0 0.5 0.5
2 2 0 1
10
1 0.5 0.5
2 3 0 1
11
0.5 0 0.5
2 4 0 1
12
0.5 1 0.5
2 5 0 1
13
0.5 0.5 0
2 6 0 1
14
0.5 0.5 1
3 1 0 0
$EndNodes
$Elements
1 24 1 24
3 1 4 24
1 10 11 12 13 
2 9 12 14 11 
3 12 14 11 10 
4 9 12 11 13 
5 2 9 1 11 
6 1 9 3 14 
7 11 14 1 5 
8 4 9 12 3 
9 2 4 9 13 
10 12 3 14 7 
11 5 10 14 7 
12 7 10 12 8 
13 11 10 5 6 
14 12 4 8 13 
15 13 8 10 6 
16 13 11 2 6 
17 14 1 9 11 
18 9 12 3 14 
19 11 2 9 13 
20 12 9 4 13 
21 8 10 12 13 
22 14 11 10 5 
23 12 14 10 7 
24 13 10 11 6 
$EndElements
)msh";
const char* kGmsh22CubeAll = R"msh($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
1
3 1 "body"
$EndPhysicalNames
$Nodes
14
1 0 0 1
2 0 0 0
3 0 1 1
4 0 1 0
5 1 0 1
6 1 0 0
7 1 1 1
8 1 1 0
9 0 0.5 0.5
10 1 0.5 0.5
11 0.5 0 0.5
12 0.5 1 0.5
13 0.5 0.5 0
14 0.5 0.5 1
$EndNodes
$Elements
68
1 15 2 0 1 1
2 15 2 0 2 2
3 15 2 0 3 3
4 15 2 0 4 4
5 15 2 0 5 5
6 15 2 0 6 6
7 15 2 0 7 7
8 15 2 0 8 8
9 1 2 0 1 2 1
10 1 2 0 2 1 3
11 1 2 0 3 4 3
12 1 2 0 4 2 4
13 1 2 0 5 6 5
14 1 2 0 6 5 7
15 1 2 0 7 8 7
16 1 2 0 8 6 8
17 1 2 0 9 2 6
18 1 2 0 10 1 5
19 1 2 0 11 4 8
20 1 2 0 12 3 7
21 2 2 0 1 2 1 9
22 2 2 0 1 1 3 9
23 2 2 0 1 4 2 9
24 2 2 0 1 3 4 9
25 2 2 0 2 6 10 5
26 2 2 0 2 5 10 7
27 2 2 0 2 8 10 6
28 2 2 0 2 7 10 8
29 2 2 0 3 1 2 11
30 2 2 0 3 5 1 11
31 2 2 0 3 2 6 11
32 2 2 0 3 6 5 11
33 2 2 0 4 3 12 4
34 2 2 0 4 7 12 3
35 2 2 0 4 4 12 8
36 2 2 0 4 8 12 7
37 2 2 0 5 2 4 13
38 2 2 0 5 6 2 13
39 2 2 0 5 4 8 13
40 2 2 0 5 8 6 13
41 2 2 0 6 1 14 3
42 2 2 0 6 5 14 1
43 2 2 0 6 3 14 7
44 2 2 0 6 7 14 5
45 4 2 0 1 10 11 12 13
46 4 2 0 1 9 12 14 11
47 4 2 0 1 12 14 11 10
48 4 2 0 1 9 12 11 13
49 4 2 0 1 2 9 1 11
50 4 2 0 1 1 9 3 14
51 4 2 0 1 11 14 1 5
52 4 2 0 1 4 9 12 3
53 4 2 0 1 2 4 9 13
54 4 2 0 1 12 3 14 7
55 4 2 0 1 5 10 14 7
56 4 2 0 1 7 10 12 8
57 4 2 0 1 11 10 5 6
58 4 2 0 1 12 4 8 13
59 4 2 0 1 13 8 10 6
60 4 2 0 1 13 11 2 6
61 4 2 0 1 14 1 9 11
62 4 2 0 1 9 12 3 14
63 4 2 0 1 11 2 9 13
64 4 2 0 1 12 9 4 13
65 4 2 0 1 8 10 12 13
66 4 2 0 1 14 11 10 5
67 4 2 0 1 12 14 10 7
68 4 2 0 1 13 10 11 6
$EndElements
)msh";

void expect_gmsh_error(const std::string& path, ErrorCode code, const std::string& text) {
  auto r = read_gmsh(path);
  REQUIRE(!r.ok());
  CHECK(r.error().code == code);
  CHECK_THAT(r.error().message, Catch::Contains(path) && Catch::Contains(text));
}
}  // namespace

TEST_CASE("Gmsh round trips (2.2 and 4.1) are exact", "[mesh][io][gmsh]") {
  TempDir dir;
  const TetMesh<double> grid = fracture_test::kuhn_grid(3);
  for (GmshVersion v : {GmshVersion::V22, GmshVersion::V41}) {
    const std::string path = dir.file(v == GmshVersion::V22 ? "grid22.msh" : "grid41.msh");
    INFO(path);
    REQUIRE(write_gmsh(path, grid, v).ok());
    CHECK(fracture_test::read_all(path).rfind(v == GmshVersion::V22 ? kHeader22 : kHeader41, 0) == 0);
    TetMeshReport report;
    auto r = read_gmsh(path, &report);
    REQUIRE(r.ok());
    CHECK(fracture_test::same(r->nodes, grid.nodes));
    CHECK(fracture_test::same(r->tets, grid.tets));
    CHECK(report.reoriented_tets == 0);
    CHECK(report.removed_unreferenced_nodes == 0);
  }
}

TEST_CASE("A hand-written MSH 4.1 file: sparse tags, parametric nodes, mixed elements", "[mesh][io][gmsh]") {
  TempDir dir;
  const std::string path = dir.write("hand41.msh", std::string(kHeader41) +
                                                       "$PhysicalNames\n1\n3 1 \"body\"\n$EndPhysicalNames\n"
                                                       "$Entities\n1 0 0 1\n1 0 0 0 0\n1 0 0 0 1 1 1 1 1 0\n$EndEntities\n"
                                                       "$Nodes\n"
                                                       "3 6 10 99\n"
                                                       "0 1 0 1\n10\n0 0 0\n"
                                                       "1 1 1 1\n99\n0.5 0 0 0.5\n"  // on a curve: x y z u
                                                       "3 1 0 4\n50\n20\n40\n30\n1 1 1\n1 0 0\n0 0 1\n0 1 0\n"
                                                       "$EndNodes\n"
                                                       "$Elements\n"
                                                       "4 6 1 200\n"
                                                       "0 1 15 1\n1 10\n"
                                                       "1 1 1 2\n2 10 99\n3 99 20\n"
                                                       "2 1 2 1\n4 10 20 30\n"
                                                       "3 1 4 2\n100 10 20 30 40\n200 20 30 40 50\n"
                                                       "$EndElements\n"
                                                       "$NodeData\n1\n\"t\"\n1\n0.0\n3\n0\n1\n1\n10 1.5\n$EndNodeData\n");
  TetMeshReport report;
  auto r = read_gmsh(path, &report);
  REQUIRE(r.ok());
  // Nodes in file order, without node 99 (used by a line only).
  TetMesh<double>::Nodes nodes(5, 3);
  nodes << 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0;
  TetMesh<double>::Tets tets(2, 4);
  tets << 0, 2, 4, 3, 2, 4, 3, 1;
  CHECK(fracture_test::same(r->nodes, nodes));
  CHECK(fracture_test::same(r->tets, tets));
  CHECK(report.removed_unreferenced_nodes == 1);
  CHECK(report.boundary_faces == 6);
}

TEST_CASE("A hand-written MSH 2.2 file: sparse unordered tags, element tags, triangles", "[mesh][io][gmsh]") {
  TempDir dir;
  const std::string path = dir.write("hand22.msh", std::string(kHeader22) +
                                                       "$Nodes\n5\n3 0 1 0\n1 0 0 0\n7 1 1 1\n2 1 0 0\n4 0 0 1\n$EndNodes\n"
                                                       "$Elements\n4\n"
                                                       "1 15 2 0 1 1\n"
                                                       "2 2 2 0 1 1 2 3\n"
                                                       "3 4 2 0 1 1 2 3 4\n"
                                                       "9 4 3 0 1 5 2 3 4 7\n"
                                                       "$EndElements\n");
  auto r = read_gmsh(path);
  REQUIRE(r.ok());
  TetMesh<double>::Nodes nodes(5, 3);
  nodes << 0, 1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 1;
  TetMesh<double>::Tets tets(2, 4);
  tets << 1, 3, 0, 4, 3, 0, 4, 2;
  CHECK(fracture_test::same(r->nodes, nodes));
  CHECK(fracture_test::same(r->tets, tets));
}

TEST_CASE("read_gmsh errors name the file", "[mesh][io][gmsh]") {
  TempDir dir;
  const std::string nodes22 = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";
  const std::string nodes41 = "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n";
  const std::string tet22 = "$Elements\n1\n1 4 2 0 1 1 2 3 4\n$EndElements\n";
  const std::string h22(kHeader22), h41(kHeader41);

  SECTION("missing, empty, not Gmsh") {
    expect_gmsh_error(dir.file("none.msh"), ErrorCode::FileNotFound, "no such file");
    expect_gmsh_error(dir.write("empty.msh", ""), ErrorCode::EmptyFile, "is empty");
    expect_gmsh_error(dir.write("text.msh", "hello\n"), ErrorCode::ParseError, "line 1: not a Gmsh file");
  }
  SECTION("unsupported versions and encodings") {
    expect_gmsh_error(dir.write("bin.msh", "$MeshFormat\n4.1 1 8\n\x01\x00\x00\x00\n$EndMeshFormat\n"), ErrorCode::UnsupportedFormat, "binary");
    expect_gmsh_error(dir.write("v40.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n"), ErrorCode::UnsupportedFormat, "MSH version 4 is not supported");
    expect_gmsh_error(dir.write("v1.msh", "$NOD\n1\n1 0 0 0\n$ENDNOD\n"), ErrorCode::UnsupportedFormat, "MSH 1.0");
  }
  SECTION("elements other than linear tets") {
    expect_gmsh_error(dir.write("tet10_22.msh", h22 + nodes22 + "$Elements\n1\n1 11 2 0 1 1 2 3 4 1 2 3 4 1 2\n$EndElements\n"),
                      ErrorCode::UnsupportedFormat, "line 13: element type 11 (10-node second-order tetrahedron)");
    expect_gmsh_error(dir.write("tet10_41.msh", h41 + nodes41 + "$Elements\n1 1 1 1\n3 1 11 1\n1 1 2 3 4 1 2 3 4 1 2\n$EndElements\n"),
                      ErrorCode::UnsupportedFormat, "second-order tetrahedron");
    expect_gmsh_error(dir.write("hex.msh", h22 + nodes22 + "$Elements\n1\n1 5 2 0 1 1 2 3 4 1 2 3 4\n$EndElements\n"), ErrorCode::UnsupportedFormat,
                      "8-node hexahedron");
  }
  SECTION("truncated files") {
    const TetMesh<double> grid = fracture_test::kuhn_grid(2);
    for (GmshVersion v : {GmshVersion::V22, GmshVersion::V41}) {
      const std::string full = dir.file("full.msh");
      REQUIRE(write_gmsh(full, grid, v).ok());
      const std::string text = fracture_test::read_all(full);
      // Cut in the middle of $Elements, at a line end: fewer tets than announced.
      const size_t cut = text.find('\n', text.find("$Elements") + 40);
      expect_gmsh_error(dir.write("cut.msh", text.substr(0, cut + 1)), ErrorCode::TruncatedFile, "is truncated");
      // Cut after $Nodes: no $Elements at all.
      const size_t nodes_end = text.find("$EndNodes\n") + 10;
      expect_gmsh_error(dir.write("noelem.msh", text.substr(0, nodes_end)), ErrorCode::TruncatedFile, "no $Elements");
    }
    expect_gmsh_error(dir.write("early.msh", h22 + "$Nodes\n5\n1 0 0 0\n$EndNodes\n" + tet22), ErrorCode::TruncatedFile,
                      "announces 5 nodes but $EndNodes comes after 1");
    expect_gmsh_error(dir.write("huge.msh", h22 + "$Nodes\n1000000000\n1 0 0 0\n$EndNodes\n"), ErrorCode::TruncatedFile,
                      "announces 1000000000 nodes but only");
    expect_gmsh_error(dir.write("open.msh", h22 + nodes22 + tet22 + "$Comments\nabc\n"), ErrorCode::TruncatedFile,
                      "section $Comments opened on line 15 is not closed");
  }
  SECTION("parse errors give the line") {
    expect_gmsh_error(dir.write("coord.msh", h22 + "$Nodes\n2\n1 0 0 0\n2 1 zero 0\n$EndNodes\n" + tet22), ErrorCode::ParseError,
                      "line 7: cannot parse coordinate 'zero'");
    expect_gmsh_error(dir.write("extra.msh", h22 + nodes22 + "$Elements\n1\n1 4 2 0 1 1 2 3 4\n2 4 2 0 1 1 2 3 4\n$EndElements\n"),
                      ErrorCode::ParseError, "line 14: expected $EndElements");
    expect_gmsh_error(dir.write("dup.msh", h22 + "$Nodes\n2\n1 0 0 0\n1 1 0 0\n$EndNodes\n" + tet22), ErrorCode::ParseError,
                      "line 7: node tag 1 appears twice");
  }
  SECTION("invalid meshes") {
    expect_gmsh_error(dir.write("tag.msh", h22 + nodes22 + "$Elements\n1\n1 4 2 0 1 1 2 3 8\n$EndElements\n"), ErrorCode::IndexOutOfRange,
                      "line 13: tetrahedron references node 8, which is not in $Nodes");
    expect_gmsh_error(dir.write("nan.msh", h41 + "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\nnan 1 0\n0 0 1\n$EndNodes\n" +
                                               "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 4\n$EndElements\n"),
                      ErrorCode::NonFiniteValue, "first: node 2");
    expect_gmsh_error(dir.write("notets.msh", h22 + nodes22 + "$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n"), ErrorCode::EmptyFile,
                      "contains no tetrahedra");
  }
}

TEST_CASE("Files written by Gmsh itself read: a meshed unit cube in 4.1 and 2.2", "[mesh][io][gmsh]") {
  TempDir dir;
  for (const char* text : {kGmsh41Cube, kGmsh22CubeAll}) {
    const std::string path = dir.write("gmsh_cube.msh", text);
    TetMeshReport report;
    auto r = read_gmsh(path, &report);
    REQUIRE(r.ok());
    CHECK(r->num_nodes() == 14);  // 8 corners and 6 face centres, all used by tets
    CHECK(r->num_tets() == 24);
    CHECK(fracture_test::same(r->nodes.row(8), Eigen::RowVector3d(0, 0.5, 0.5)));  // node tag 9
    const auto q = fracture::tet_quality(*r);
    CHECK(q.volume == Approx(1.0).epsilon(1e-12));
    CHECK(q.inverted == 0);
    CHECK(report.reoriented_tets == 0);
    CHECK(report.removed_unreferenced_nodes == 0);
    CHECK(report.boundary_faces == 24);  // each side: 4 triangles around its centre
    CHECK(report.components == 1);
  }
}
