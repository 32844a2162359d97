#include <catch2/catch.hpp>

#include "fracture/mesh/make_tet_mesh.hpp"
#include "fracture/mesh/tet_geometry.hpp"
#include "io_test_util.hpp"

using fracture::ErrorCode;
using fracture::make_tet_mesh;
using fracture::TetMesh;
using fracture::TetMeshReport;
using Nodes = TetMesh<double>::Nodes;
using Tets = TetMesh<double>::Tets;

namespace {
// A triangle in z = 0 and apexes over it: (0,1,2,3) is positive with node 3 at z = 1.
Nodes fan_nodes() {
  Nodes n(6, 3);
  n << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1, 0.2, 0.2, -1, 0.3, 0.3, 2;
  return n;
}
}  // namespace

TEST_CASE("make_tet_mesh accepts a valid grid unchanged and reports its topology", "[mesh][validate]") {
  const TetMesh<double> grid = fracture_test::kuhn_grid(2);
  TetMeshReport report;
  auto r = make_tet_mesh<double>(grid.nodes, grid.tets, &report, "grid.ele");
  REQUIRE(r.ok());
  CHECK(fracture_test::same(r->nodes, grid.nodes));
  CHECK(fracture_test::same(r->tets, grid.tets));
  CHECK(report.reoriented_tets == 0);
  CHECK(report.reoriented_examples.empty());
  CHECK(report.removed_unreferenced_nodes == 0);
  CHECK(report.components == 1);
  CHECK(report.boundary_faces == 48);  // 6 sides * 2^2 squares * 2 triangles
  // update_topology() was applied.
  CHECK(r->boundary_faces.rows() == 48);
  CHECK(r->neighbors.rows() == grid.num_tets());
  CHECK(fracture::tet_quality(*r).inverted == 0);
}

TEST_CASE("make_tet_mesh rejects empty, non-finite, out-of-range and degenerate input", "[mesh][validate]") {
  const TetMesh<double> grid = fracture_test::kuhn_grid(1);

  SECTION("no tets") {
    auto a = make_tet_mesh<double>(grid.nodes, Tets(0, 4));
    REQUIRE(!a.ok());
    CHECK(a.error().code == ErrorCode::InvalidArgument);
    auto b = make_tet_mesh<double>(grid.nodes, Tets(0, 4), nullptr, "empty.ele");
    REQUIRE(!b.ok());
    CHECK(b.error().code == ErrorCode::EmptyFile);
    CHECK_THAT(b.error().message, Catch::Contains("empty.ele"));
  }
  SECTION("NaN and Inf coordinates") {
    Nodes n = grid.nodes;
    n(3, 1) = std::numeric_limits<double>::quiet_NaN();
    n(5, 2) = std::numeric_limits<double>::infinity();
    auto r = make_tet_mesh<double>(n, grid.tets, nullptr, "nan.node");
    REQUIRE(!r.ok());
    CHECK(r.error().code == ErrorCode::NonFiniteValue);
    CHECK_THAT(r.error().message, Catch::Contains("nan.node") && Catch::Contains("2 node(s)") && Catch::Contains("first: node 3"));
  }
  SECTION("index out of range") {
    Tets t = grid.tets;
    t(2, 3) = 8;
    t(4, 0) = -1;
    auto r = make_tet_mesh<double>(grid.nodes, t, nullptr, "range.ele");
    REQUIRE(!r.ok());
    CHECK(r.error().code == ErrorCode::IndexOutOfRange);
    CHECK_THAT(r.error().message, Catch::Contains("range.ele") && Catch::Contains("2 tet(s)") && Catch::Contains("first: tet 2 references node 8"));
  }
  SECTION("repeated node") {
    Tets t = grid.tets;
    t(1, 2) = t(1, 0);
    auto r = make_tet_mesh<double>(grid.nodes, t, nullptr, "repeat.ele");
    REQUIRE(!r.ok());
    CHECK(r.error().code == ErrorCode::DegenerateElement);
    CHECK_THAT(r.error().message, Catch::Contains("repeat.ele") && Catch::Contains("first: tet 1"));
  }
  SECTION("zero volume") {
    Nodes n(4, 3);
    n << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1e-13;  // nearly coplanar: |V| = 1.7e-14 < 1e-12 * sqrt(2)^3
    Tets t(1, 4);
    t << 0, 1, 2, 3;
    auto r = make_tet_mesh<double>(n, t, nullptr, "flat.ele");
    REQUIRE(!r.ok());
    CHECK(r.error().code == ErrorCode::DegenerateElement);
    CHECK_THAT(r.error().message, Catch::Contains("flat.ele") && Catch::Contains("zero volume") && Catch::Contains("first: tet 0"));
    // A thin but real tet passes.
    n(3, 2) = 1e-6;
    CHECK(make_tet_mesh<double>(n, t).ok());
  }
}

TEST_CASE("make_tet_mesh re-orients inverted tets when that is unambiguous", "[mesh][validate]") {
  const TetMesh<double> grid = fracture_test::kuhn_grid(2);
  SECTION("a few inverted tets") {
    Tets t = grid.tets;
    std::swap(t(3, 0), t(3, 1));
    std::swap(t(17, 2), t(17, 3));
    TetMeshReport report;
    auto r = make_tet_mesh<double>(grid.nodes, t, &report, "inverted.ele");
    REQUIRE(r.ok());
    CHECK(report.reoriented_tets == 2);
    CHECK(report.reoriented_examples == std::vector<int>{3, 17});
    CHECK(fracture::tet_quality(*r).inverted == 0);
    CHECK(report.components == 1);
    CHECK(report.boundary_faces == 48);
    // The fixed tets hold the same nodes; the others are untouched.
    for (int e = 0; e < t.rows(); ++e) {
      std::array<int, 4> a{r->tets(e, 0), r->tets(e, 1), r->tets(e, 2), r->tets(e, 3)};
      std::array<int, 4> b{grid.tets(e, 0), grid.tets(e, 1), grid.tets(e, 2), grid.tets(e, 3)};
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      CHECK(a == b);
      if (e != 3 && e != 17) CHECK(fracture_test::same(r->tets.row(e), grid.tets.row(e)));
    }
  }
  SECTION("a mirrored mesh: every tet inverted") {
    Tets t = grid.tets;
    t.col(0).swap(t.col(1));
    TetMeshReport report;
    auto r = make_tet_mesh<double>(grid.nodes, t, &report);
    REQUIRE(r.ok());
    CHECK(report.reoriented_tets == grid.num_tets());
    CHECK(static_cast<int>(report.reoriented_examples.size()) == TetMeshReport::kMaxExamples);
    CHECK(fracture::tet_quality(*r).inverted == 0);
  }
}

TEST_CASE("make_tet_mesh rejects overlapping tets and faces shared by three tets", "[mesh][validate]") {
  const Nodes n = fan_nodes();
  SECTION("two positive tets on the same side of their shared face") {
    Tets t(2, 4);
    t << 0, 1, 2, 3, 0, 1, 2, 5;
    auto r = make_tet_mesh<double>(n, t, nullptr, "overlap.ele");
    REQUIRE(!r.ok());
    CHECK(r.error().code == ErrorCode::InvertedElement);
    CHECK_THAT(r.error().message, Catch::Contains("overlap.ele") && Catch::Contains("tet 1 overlaps tet 0"));
  }
  SECTION("an inverted tet that, re-oriented, overlaps its neighbour") {
    Tets t(2, 4);
    t << 0, 1, 2, 3, 0, 2, 1, 5;  // tet 1 is negative; flipped it lies above the face, like tet 0
    TetMeshReport report;
    auto r = make_tet_mesh<double>(n, t, &report, "folded.ele");
    REQUIRE(!r.ok());
    CHECK(r.error().code == ErrorCode::InvertedElement);
    CHECK_THAT(r.error().message, Catch::Contains("folded.ele") && Catch::Contains("tet 1 is inverted") && Catch::Contains("cannot be re-oriented"));
  }
  SECTION("an inverted tet below the face is re-oriented") {
    Tets t(2, 4);
    t << 0, 1, 2, 3, 0, 1, 2, 4;  // tet 1 negative, below: flipped it is the mirror neighbour
    TetMeshReport report;
    auto r = make_tet_mesh<double>(n, t, &report);
    REQUIRE(r.ok());
    CHECK(report.reoriented_tets == 1);
    CHECK(report.reoriented_examples == std::vector<int>{1});
    CHECK(report.removed_unreferenced_nodes == 1);  // node 5
    CHECK(report.boundary_faces == 6);
    CHECK(r->neighbors(0, 3) == 1);  // across face (0,2,1), opposite node 3
  }
  SECTION("a face shared by three tets") {
    Tets t(3, 4);
    t << 0, 1, 2, 3, 0, 2, 1, 4, 0, 1, 2, 5;
    auto r = make_tet_mesh<double>(n, t, nullptr, "fin.ele");
    REQUIRE(!r.ok());
    CHECK(r.error().code == ErrorCode::NonManifold);
    CHECK_THAT(r.error().message, Catch::Contains("fin.ele") && Catch::Contains("1 face(s)") && Catch::Contains("(0, 1, 2) shared by tets 0, 1, 2"));
  }
}

TEST_CASE("make_tet_mesh removes unreferenced nodes keeping the order, counts components", "[mesh][validate]") {
  const TetMesh<double> cube = fracture_test::kuhn_grid(1);
  // Two copies of the cube, apart, with unused nodes before, between and after them.
  const int n = cube.num_nodes();
  Nodes nodes(2 * n + 3, 3);
  nodes.row(0) << 9, 9, 9;
  nodes.block(1, 0, n, 3) = cube.nodes;
  nodes.row(n + 1) << -9, -9, -9;
  nodes.block(n + 2, 0, n, 3) = cube.nodes.rowwise() + Eigen::RowVector3d(5, 0, 0);
  nodes.row(2 * n + 2) << 7, 7, 7;
  Tets tets(2 * cube.num_tets(), 4);
  tets.topRows(cube.num_tets()) = cube.tets.array() + 1;
  tets.bottomRows(cube.num_tets()) = cube.tets.array() + n + 2;

  TetMeshReport report;
  auto r = make_tet_mesh<double>(nodes, tets, &report);
  REQUIRE(r.ok());
  CHECK(report.removed_unreferenced_nodes == 3);
  CHECK(report.components == 2);
  CHECK(report.boundary_faces == 24);
  REQUIRE(r->num_nodes() == 2 * n);
  CHECK(fracture_test::same(r->nodes.topRows(n), cube.nodes));
  CHECK(fracture_test::same(r->nodes.bottomRows(n), (cube.nodes.rowwise() + Eigen::RowVector3d(5, 0, 0))));
  CHECK(fracture_test::same(r->tets.topRows(cube.num_tets()), cube.tets));
  CHECK(fracture_test::same(r->tets.bottomRows(cube.num_tets()), (cube.tets.array() + n).matrix()));
}

TEST_CASE("make_tet_mesh works in float", "[mesh][validate]") {
  const TetMesh<double> grid = fracture_test::kuhn_grid(1);
  TetMesh<float>::Tets t = grid.tets;
  std::swap(t(0, 1), t(0, 2));
  TetMeshReport report;
  auto r = make_tet_mesh<float>(grid.nodes.cast<float>(), t, &report);
  REQUIRE(r.ok());
  CHECK(report.reoriented_tets == 1);
  CHECK(fracture::tet_quality(*r).inverted == 0);
}
