#include <catch2/catch.hpp>

#include <cmath>

#include "fracture/mesh/io_vtk.hpp"
#include "io_test_util.hpp"

using fracture::ErrorCode;
using fracture::read_vtk;
using fracture::TetMesh;
using fracture::TetMeshReport;
using fracture::VtkData;
using fracture::VtkField;
using fracture::write_vtk;
using fracture_test::TempDir;

namespace {
void expect_vtk_error(const std::string& path, ErrorCode code, const std::string& text) {
  auto r = read_vtk(path);
  REQUIRE(!r.ok());
  CHECK(r.error().code == code);
  CHECK_THAT(r.error().message, Catch::Contains(path) && Catch::Contains(text));
}

const std::string kHead = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
const std::string kPoints = "POINTS 5 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n";
}  // namespace

TEST_CASE("VTK round trip keeps geometry, connectivity and cell/point arrays exactly", "[mesh][io][vtk]") {
  TempDir dir;
  const TetMesh<double> grid = fracture_test::kuhn_grid(2);
  const int T = grid.num_tets(), N = grid.num_nodes();
  Eigen::VectorXi piece(T);
  Eigen::VectorXd stress(T);
  Eigen::MatrixXd direction(T, 3);
  for (int t = 0; t < T; ++t) {
    piece(t) = t % 5 - 2;
    stress(t) = 1e6 * std::sin(0.37 * t);
    direction.row(t) << std::cos(t), std::sin(t), 1.0 / (t + 3);
  }
  Eigen::VectorXd temperature(N);
  Eigen::VectorXi id(N);
  for (int i = 0; i < N; ++i) {
    temperature(i) = 293.15 + std::exp(0.1 * i);
    id(i) = 1000 + i;
  }
  const std::vector<VtkField> cells = {{"piece", {}, piece}, {"stress", stress, {}}, {"direction", direction, {}}};
  const std::vector<VtkField> points = {{"temperature", temperature, {}}, {"id", {}, id}, {"position", grid.nodes, {}}};
  const std::string path = dir.file("grid.vtk");
  REQUIRE(write_vtk(path, grid, cells, points).ok());

  VtkData data;
  TetMeshReport report;
  auto r = read_vtk(path, &data, &report);
  REQUIRE(r.ok());
  CHECK(fracture_test::same(r->nodes, grid.nodes));
  CHECK(fracture_test::same(r->tets, grid.tets));
  CHECK(report.reoriented_tets == 0);
  REQUIRE(data.cell_data.size() == 3);
  REQUIRE(data.point_data.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(data.cell_data[i].name == cells[i].name);
    CHECK(data.cell_data[i].is_int() == cells[i].is_int());
    CHECK(data.point_data[i].name == points[i].name);
  }
  CHECK(fracture_test::same(data.cell("piece")->ints, Eigen::MatrixXi(piece)));
  CHECK(fracture_test::same(data.cell("stress")->scalars, Eigen::MatrixXd(stress)));
  CHECK(fracture_test::same(data.cell("direction")->scalars, direction));
  CHECK(data.cell("direction")->num_components() == 3);
  CHECK(fracture_test::same(data.point("temperature")->scalars, Eigen::MatrixXd(temperature)));
  CHECK(fracture_test::same(data.point("id")->ints, Eigen::MatrixXi(id)));
  CHECK(fracture_test::same(data.point("position")->scalars, Eigen::MatrixXd(grid.nodes)));
  CHECK(data.point("missing") == nullptr);

  SECTION("an empty CELL_DATA section at the end is legal") {
    const std::string bare = dir.file("bare.vtk");
    REQUIRE(write_vtk(bare, grid).ok());
    const std::string text = fracture_test::read_all(bare) + "CELL_DATA 48\nPOINT_DATA 27\n";
    VtkData none;
    auto m = read_vtk(dir.write("empty_sections.vtk", text), &none);
    REQUIRE(m.ok());
    CHECK(none.cell_data.empty());
  }
  SECTION("without arrays") {
    REQUIRE(write_vtk(path, grid).ok());
    VtkData none;
    auto m = read_vtk(path, &none);
    REQUIRE(m.ok());
    CHECK(fracture_test::same(m->tets, grid.tets));
    CHECK(none.cell_data.empty());
    CHECK(none.point_data.empty());
  }
  SECTION("float meshes") {
    TetMesh<float> f;
    f.nodes = grid.nodes.cast<float>();
    f.tets = grid.tets;
    REQUIRE(write_vtk(path, f).ok());
    auto m = read_vtk(path);
    REQUIRE(m.ok());
    CHECK(fracture_test::same(m->nodes.cast<float>(), f.nodes));
  }
}

TEST_CASE("A hand-written VTK 3.0 file: SCALARS, VECTORS, FIELD, an unused point", "[mesh][io][vtk]") {
  TempDir dir;
  const std::string path = dir.write("hand.vtk",
                                     "# vtk DataFile Version 3.0\n"
                                     "two tets\n"
                                     "ASCII\n"
                                     "\n"
                                     "DATASET UNSTRUCTURED_GRID\n"
                                     "FIELD FieldData 1\n"
                                     "TIME 1 1 double\n"
                                     "0.5\n"
                                     "POINTS 6 float\n"
                                     "0 0 0 1 0 0 0 1 0\n"
                                     "0 0 1 1 1 1 9 9 9\n"
                                     "CELLS 2 10\n"
                                     "4 0 1 2 3\n"
                                     "4 1 2 3 4\n"
                                     "CELL_TYPES 2\n"
                                     "10\n"
                                     "10\n"
                                     "CELL_DATA 2\n"
                                     "SCALARS material int 1\n"
                                     "LOOKUP_TABLE default\n"
                                     "3 4\n"
                                     "POINT_DATA 6\n"
                                     "SCALARS temperature double\n"
                                     "LOOKUP_TABLE default\n"
                                     "1 2 3 4 5 6\n"
                                     "VECTORS velocity float\n"
                                     "1 0 0 0 1 0 0 0 1 1 1 1 2 2 2 9 9 9\n"
                                     "FIELD FieldData 2\n"
                                     "pressure 1 6 double\n"
                                     "0.1 0.2 0.3 0.4 0.5 0.6\n"
                                     "flags 2 6 int\n"
                                     "1 2 3 4 5 6 7 8 9 10 11 12\n");
  VtkData data;
  TetMeshReport report;
  auto r = read_vtk(path, &data, &report);
  REQUIRE(r.ok());
  TetMesh<double>::Nodes nodes(5, 3);
  nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  TetMesh<double>::Tets tets(2, 4);
  tets << 0, 1, 2, 3, 1, 2, 3, 4;
  CHECK(fracture_test::same(r->nodes, nodes));
  CHECK(fracture_test::same(r->tets, tets));
  CHECK(report.removed_unreferenced_nodes == 1);
  REQUIRE(data.cell_data.size() == 1);
  CHECK(fracture_test::same(data.cell("material")->ints, Eigen::MatrixXi((Eigen::MatrixXi(2, 1) << 3, 4).finished())));
  REQUIRE(data.point_data.size() == 4);
  // Point arrays follow the nodes: the unused 6th point is gone.
  CHECK(fracture_test::same(data.point("temperature")->scalars, Eigen::MatrixXd((Eigen::MatrixXd(5, 1) << 1, 2, 3, 4, 5).finished())));
  Eigen::MatrixXd velocity(5, 3);
  velocity << 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2;
  CHECK(fracture_test::same(data.point("velocity")->scalars, velocity));
  CHECK(data.point("pressure")->scalars(4, 0) == 0.5);
  Eigen::MatrixXi flags(5, 2);
  flags << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10;
  CHECK(fracture_test::same(data.point("flags")->ints, flags));
}

TEST_CASE("A hand-written VTK 5.1 file: OFFSETS/CONNECTIVITY and METADATA", "[mesh][io][vtk]") {
  TempDir dir;
  const std::string path = dir.write("v51.vtk",
                                     "# vtk DataFile Version 5.1\n"
                                     "vtk output\n"
                                     "ASCII\n"
                                     "DATASET UNSTRUCTURED_GRID\n"
                                     "POINTS 5 float\n"
                                     "0 0 0 1 0 0 0 1 0\n"
                                     "0 0 1 1 1 1\n"
                                     "METADATA\n"
                                     "INFORMATION 0\n"
                                     "\n"
                                     "CELLS 3 8\n"
                                     "OFFSETS vtktypeint64\n"
                                     "0 4 8\n"
                                     "CONNECTIVITY vtktypeint64\n"
                                     "0 1 2 3 1 2 3 4\n"
                                     "CELL_TYPES 2\n"
                                     "10\n"
                                     "10\n"
                                     "\n"
                                     "CELL_DATA 2\n"
                                     "FIELD FieldData 1\n"
                                     "id 1 2 vtktypeint64\n"
                                     "7 8\n"
                                     "METADATA\n"
                                     "INFORMATION 1\n"
                                     "NAME L2_NORM_RANGE LOCATION vtkDataArray\n"
                                     "DATA 2 7 8\n"
                                     "\n");
  VtkData data;
  auto r = read_vtk(path, &data);
  REQUIRE(r.ok());
  TetMesh<double>::Tets tets(2, 4);
  tets << 0, 1, 2, 3, 1, 2, 3, 4;
  CHECK(fracture_test::same(r->tets, tets));
  CHECK(r->num_nodes() == 5);
  REQUIRE(data.cell_data.size() == 1);
  CHECK(fracture_test::same(data.cell("id")->ints, Eigen::MatrixXi((Eigen::MatrixXi(2, 1) << 7, 8).finished())));
}

TEST_CASE("read_vtk errors name the file", "[mesh][io][vtk]") {
  TempDir dir;
  const std::string cells = "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10\n10\n";
  SECTION("missing, empty, not VTK") {
    expect_vtk_error(dir.file("none.vtk"), ErrorCode::FileNotFound, "no such file");
    expect_vtk_error(dir.write("empty.vtk", "\n"), ErrorCode::EmptyFile, "is empty");
    expect_vtk_error(dir.write("text.vtk", "hello\n"), ErrorCode::ParseError, "line 1: not a legacy VTK file");
  }
  SECTION("unsupported content") {
    expect_vtk_error(dir.write("bin.vtk", "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\n"), ErrorCode::UnsupportedFormat,
                     "binary VTK");
    expect_vtk_error(dir.write("poly.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n"), ErrorCode::UnsupportedFormat,
                     "DATASET POLYDATA");
    expect_vtk_error(dir.write("v6.vtk", "# vtk DataFile Version 6.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"), ErrorCode::UnsupportedFormat,
                     "version 6");
    expect_vtk_error(dir.write("tri.vtk", kHead + kPoints + "CELLS 2 9\n4 0 1 2 3\n3 1 2 3\nCELL_TYPES 2\n10\n5\n"), ErrorCode::UnsupportedFormat,
                     "cell 1 has 3 nodes");
    expect_vtk_error(dir.write("quad.vtk", kHead + kPoints + "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10\n9\n"), ErrorCode::UnsupportedFormat,
                     "cell 1 has VTK type 9");
  }
  SECTION("truncated files") {
    const TetMesh<double> grid = fracture_test::kuhn_grid(2);
    Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(grid.num_tets(), 0, 1);
    const std::string full = dir.file("full.vtk");
    REQUIRE(write_vtk(full, grid, {{"s", s, {}}}).ok());
    const std::string text = fracture_test::read_all(full);
    expect_vtk_error(dir.write("cut_points.vtk", text.substr(0, text.find("CELLS") - 20)), ErrorCode::TruncatedFile,
                     "announces 81 point coordinates");
    expect_vtk_error(dir.write("cut_cells.vtk", text.substr(0, text.find("CELL_TYPES") - 15)), ErrorCode::TruncatedFile, "announces 48 cells");
    expect_vtk_error(dir.write("cut_data.vtk", text.substr(0, text.size() - 30)), ErrorCode::TruncatedFile, "values of 's'");
    expect_vtk_error(dir.write("no_types.vtk", text.substr(0, text.find("CELL_TYPES"))), ErrorCode::TruncatedFile, "no CELL_TYPES");
    expect_vtk_error(dir.write("huge.vtk", kHead + "POINTS 2000000000 double\n0 0 0\n"), ErrorCode::TruncatedFile,
                     "announces 2000000000 points but only");
  }
  SECTION("parse errors give the line") {
    expect_vtk_error(dir.write("coord.vtk", kHead + "POINTS 3 double\n0 0 0\n1 0 0\n0 x 0\n"), ErrorCode::ParseError,
                     "line 8: cannot parse 'x' in point coordinates");
    expect_vtk_error(dir.write("keyword.vtk", kHead + kPoints + cells + "BOGUS 3\n"), ErrorCode::ParseError, "line 17: unknown keyword 'BOGUS'");
    expect_vtk_error(dir.write("count.vtk", kHead + kPoints + cells + "CELL_DATA 3\nSCALARS a double\nLOOKUP_TABLE default\n1 2 3\n"),
                     ErrorCode::ParseError, "cell array 'a' has 3 items for 2 cells");
  }
  SECTION("invalid meshes") {
    expect_vtk_error(dir.write("range.vtk", kHead + kPoints + "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 5\nCELL_TYPES 2\n10\n10\n"), ErrorCode::IndexOutOfRange,
                     "first: tet 1 references node 5");
    expect_vtk_error(dir.write("inf.vtk", kHead + "POINTS 5 double\n0 0 0\n1 0 0\n0 1 0\n0 0 inf\n1 1 1\n" + cells), ErrorCode::NonFiniteValue,
                     "first: node 3");
  }
}

TEST_CASE("write_vtk rejects malformed arrays", "[mesh][io][vtk]") {
  TempDir dir;
  const TetMesh<double> grid = fracture_test::kuhn_grid(1);
  const std::string path = dir.file("bad.vtk");
  auto expect = [&](const std::vector<VtkField>& cells, const std::vector<VtkField>& points, const std::string& text) {
    auto s = write_vtk(path, grid, cells, points);
    REQUIRE(!s.ok());
    CHECK(s.error().code == ErrorCode::InvalidArgument);
    CHECK_THAT(s.error().message, Catch::Contains(text));
  };
  expect({{"s", Eigen::VectorXd::Zero(5), {}}}, {}, "CELL_DATA array 's' is 5 by 1, expected 6 rows");
  expect({}, {{"p", Eigen::VectorXd::Zero(6), {}}}, "POINT_DATA array 'p' is 6 by 1, expected 8 rows");
  expect({{"two words", Eigen::VectorXd::Zero(6), {}}}, {}, "whitespace");
  expect({{"both", Eigen::VectorXd::Zero(6), Eigen::VectorXi::Zero(6)}}, {}, "both scalars and ints");
}
