// The OpenVDB + isosurface-stuffing mesher on the bundled closed surfaces, and its refusals.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"

using fracture::ErrorCode;

namespace {

fracture::TriMesh<double> load(const std::string& path) {
  auto surface = fracture::read_obj(path);
  REQUIRE(surface.ok());
  return surface.value();
}

fracture::TriMesh<double> box_surface(double lo, double hi) {
  fracture::TriMesh<double> box;
  box.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) box.vertices.row(i) << ((i & 1) ? hi : lo), ((i & 2) ? hi : lo), ((i & 4) ? hi : lo);
  box.faces.resize(12, 3);
  box.faces << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return box;
}

}  // namespace

TEST_CASE("spot and fandisk at about 10k tets meet the quality targets", "[mesh][tetrahedralize]") {
  const std::string name = GENERATE(as<std::string>{}, "spot.obj", "fandisk.obj");
  const auto surface = load(std::string(FRACTURE_ASSETS_DIR) + "/" + name);
  fracture::TetrahedralizeSettings settings;
  settings.target_tets = 10000;
  fracture::TetrahedralizeReport report;
  auto mesh = fracture::tetrahedralize(surface, settings, &report, name);
  REQUIRE(mesh.ok());
  INFO(name << ": " << mesh->num_tets() << " tets, cell " << report.cell_size << " m, dihedral " << report.quality.min_dihedral_deg << ".."
            << report.quality.max_dihedral_deg << ", volume " << report.quality.volume << " vs " << report.surface_volume << ", boundary distance "
            << report.boundary_distance_max << ", sharp rounding " << report.surface_to_mesh_max);
  CHECK(std::abs(mesh->num_tets() / 10000.0 - 1) <= 0.1);
  CHECK(report.quality.inverted == 0);
  CHECK(report.quality.min_dihedral_deg >= 10.0);
  CHECK(report.quality.max_dihedral_deg <= 165.0);
  CHECK(std::abs(report.quality.volume / report.surface_volume - 1) <= 0.02);
  CHECK(report.boundary_distance_max <= 0.5 * report.cell_size);
  CHECK(report.components == 1);
  CHECK(fracture::face_connected_components(mesh.value()) == 1);
}

TEST_CASE("spot and fandisk stay one body at every resolution from 1k to 50k tets", "[mesh][tetrahedralize][reliability]") {
  // A closed, connected surface must give a body that can break (prepare_body refuses a mesh of
  // several face-connected components): thin necks (spot's legs and ears, fandisk's fins) must
  // not come apart at any tet count a game would use.
  const std::string name = GENERATE(as<std::string>{}, "spot.obj", "fandisk.obj");
  const auto surface = load(std::string(FRACTURE_ASSETS_DIR) + "/" + name);
  for (const int target : {1000, 1700, 3000, 5000, 9000, 16000, 28000, 50000}) {
    auto mesh = fracture::tetrahedralize_to(surface, target);
    REQUIRE(mesh.ok());
    INFO(name << " at " << target << " target tets: " << mesh->num_tets() << " tets");
    CHECK(fracture::face_connected_components(mesh.value()) == 1);
  }
}

TEST_CASE("A cube whose faces fall on lattice planes keeps its volume", "[mesh][tetrahedralize]") {
  fracture::TetrahedralizeSettings settings;
  settings.cell_size = 0.125;
  fracture::TetrahedralizeReport report;
  auto mesh = fracture::tetrahedralize(box_surface(0.0, 1.0), settings, &report, "cube");
  REQUIRE(mesh.ok());
  CHECK(report.surface_volume == Approx(1.0).epsilon(1e-12));
  // OpenVDB's distances are float: the cube is reproduced to float precision.
  CHECK(report.quality.volume == Approx(1.0).epsilon(1e-6));
  CHECK(report.quality.inverted == 0);
  CHECK(report.surface_to_mesh_max < 1e-6);
}

TEST_CASE("The mesher is deterministic and honours an explicit cell size", "[mesh][tetrahedralize]") {
  const auto surface = load(std::string(FRACTURE_ASSETS_DIR) + "/spot.obj");
  fracture::TetrahedralizeSettings settings;
  settings.cell_size = 0.08;
  fracture::TetrahedralizeReport report;
  auto a = fracture::tetrahedralize(surface, settings, &report);
  auto b = fracture::tetrahedralize(surface, settings);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(report.cell_size == 0.08);
  CHECK(report.passes == 1);
  CHECK(a->tets == b->tets);
  CHECK(a->nodes == b->nodes);
}

TEST_CASE("The mesher refuses open surfaces, naming the problem", "[mesh][tetrahedralize]") {
  const std::string file = GENERATE(as<std::string>{}, "stanford-bunny.obj", "teapot.obj");
  const auto surface = load(std::string(FRACTURE_TEST_DATA_DIR) + "/" + file);
  auto mesh = fracture::tetrahedralize(surface, {}, nullptr, file);
  REQUIRE_FALSE(mesh.ok());
  CHECK(mesh.error().code == ErrorCode::OpenSurface);
  CHECK_THAT(mesh.error().message, Catch::Contains(file) && Catch::Contains("open") && Catch::Contains("boundary edges"));
}

TEST_CASE("The mesher refuses bodies thinner than its cell and bad settings", "[mesh][tetrahedralize]") {
  fracture::TetrahedralizeSettings settings;
  settings.cell_size = 0.1;
  auto tiny = fracture::tetrahedralize(box_surface(0.0, 0.001), settings, nullptr, "pebble");
  REQUIRE_FALSE(tiny.ok());
  CHECK(tiny.error().code == ErrorCode::TooSmall);
  CHECK_THAT(tiny.error().message, Catch::Contains("pebble"));

  settings.cell_size = std::nan("");
  auto nan_cell = fracture::tetrahedralize(box_surface(0.0, 1.0), settings);
  REQUIRE_FALSE(nan_cell.ok());
  CHECK(nan_cell.error().code == ErrorCode::InvalidArgument);

  settings.cell_size = 1e-6;  // a billion lattice nodes for a 1 m cube
  auto huge = fracture::tetrahedralize(box_surface(0.0, 1.0), settings);
  REQUIRE_FALSE(huge.ok());
  CHECK(huge.error().code == ErrorCode::BudgetExceeded);
}
