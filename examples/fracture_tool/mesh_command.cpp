// fracture_tool mesh INPUT [--target-tets N | --cell SIZE] [--out OUT.vtk]
// Tetrahedralizes a closed OBJ surface (or checks a supplied tet mesh) and reports its quality.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/json_line.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/io_vtk.hpp"
#include "fracture/mesh/read_tet_mesh.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture_tool/body_input.hpp"
#include "fracture_tool/commands.hpp"

namespace fracture::tools {
namespace {

struct MeshOptions {
  std::string input;
  int target_tets = 10000;
  double cell = 0;
  std::string out;
};

int run_mesh(const MeshOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string name = std::filesystem::path(o.input).filename().string();
  const std::string ext = std::filesystem::path(o.input).extension().string();
  TetMesh<double> mesh;
  TetrahedralizeReport report;
  const bool from_surface = ext == ".obj" || ext == ".OBJ";
  if (from_surface) {
    Result<TriMesh<double>> surface = read_obj(o.input);
    if (!surface) return report_bad_input(surface.error().message);
    TetrahedralizeSettings settings;
    settings.target_tets = o.target_tets;
    settings.cell_size = o.cell;
    Result<TetMesh<double>> meshed = tetrahedralize(surface.value(), settings, &report, name);
    if (!meshed) return report_bad_input(meshed.error().message);
    mesh = std::move(meshed.value());
  } else {
    Result<TetMesh<double>> read = read_tet_mesh(o.input);
    if (!read) return report_bad_input(read.error().message);
    mesh = std::move(read.value());
    report.quality = tet_quality(mesh);
    report.components = face_connected_components(mesh);
  }
  const double total_ms = ms_since(t0);

  if (!o.out.empty()) {
    Status written = write_vtk(o.out, mesh);
    if (!written) return report_bad_input(written.error().message);
  }

  const TetQuality<double>& q = report.quality;
  std::printf("%s: %d nodes, %d tets, %d boundary faces, %d component(s)\n", name.c_str(), mesh.num_nodes(), mesh.num_tets(),
              static_cast<int>(mesh.boundary_faces.rows()), report.components);
  std::printf("  volume %.6g m^3", q.volume);
  if (from_surface) std::printf(" (surface encloses %.6g m^3: %+.3f%%)", report.surface_volume, 100 * (q.volume / report.surface_volume - 1));
  std::printf("\n  dihedral angles %.2f .. %.2f deg, %d inverted tets\n", q.min_dihedral_deg, q.max_dihedral_deg, q.inverted);
  if (from_surface) {
    const double h = report.cell_size;
    std::printf("  cell %.4g m (%d pass%s); boundary nodes within %.3g m of the surface (%.3f cells)\n", h, report.passes,
                report.passes == 1 ? "" : "es", report.boundary_distance_max, report.boundary_distance_max / h);
    std::printf("  sharp features rounded by up to %.3g m (%.3f cells): farthest input vertex from the mesh\n", report.surface_to_mesh_max,
                report.surface_to_mesh_max / h);
    std::printf("  time: surface checks %.1f ms, signed distance %.1f ms, stuffing %.1f ms, measurements %.1f ms\n", report.ms_surface,
                report.ms_distance, report.ms_stuffing, report.ms_report);
  }
  if (!o.out.empty()) std::printf("  wrote %s\n", o.out.c_str());

  JsonLine json;
  json.add("nodes", mesh.num_nodes()).add("tets", mesh.num_tets()).add("volume", q.volume);
  if (from_surface)
    json.add("surface_volume", report.surface_volume);
  else
    json.null("surface_volume");
  json.add("min_dihedral_deg", q.min_dihedral_deg).add("max_dihedral_deg", q.max_dihedral_deg).add("inverted", q.inverted);
  if (from_surface)
    json.add("boundary_distance_max", report.boundary_distance_max);
  else
    json.null("boundary_distance_max");
  json.add("input_open", false).add("components", report.components);
  if (from_surface) {
    json.add("cell", report.cell_size).add("surface_to_mesh_max", report.surface_to_mesh_max);
    json.raw("phases_ms", JsonLine()
                              .add("surface", report.ms_surface)
                              .add("distance", report.ms_distance)
                              .add("stuffing", report.ms_stuffing)
                              .add("measure", report.ms_report)
                              .str());
  }
  json.add("ms", total_ms);
  std::printf("%s\n", json.str().c_str());
  return kOk;
}

}  // namespace

void add_mesh_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<MeshOptions>();
  CLI::App* cmd = app.add_subcommand("mesh", "Tetrahedralize a closed surface (.obj) or check a tet mesh (.node/.ele, .msh, .vtk)");
  cmd->add_option("input", options->input, "Input mesh file")->required();
  auto* target = cmd->add_option("--target-tets", options->target_tets, "Approximate number of tets (default 10000)");
  auto* cell = cmd->add_option("--cell", options->cell, "Lattice cell size in metres (overrides --target-tets)");
  target->excludes(cell);
  cmd->add_option("--out", options->out, "Write the tet mesh as legacy VTK");
  cmd->callback([options, &exit_code] { exit_code = run_mesh(*options); });
}

}  // namespace fracture::tools
