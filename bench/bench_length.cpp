// bench_length: does the material length make the fracture mesh-independent? The same impact
// (the input surface's lowest vertex driven into rigid ground, the speed of a drop from --height)
// on spot meshed at each --targets tet count, run through break_body with each --lengths
// material length: the strength's stress (averaged, and the per-tet maximum beside it), E_S, the
// median piece count over --seeds seeds, and the cost of the average. Ends with one JSON line:
// per length, the largest change per doubling of tets of the stress, E_S and pieces.
//   bench_length [--mesh spot.obj] [--size 0.5] [--material glass] [--height 5]
//                [--targets 5000,10000,20000,40000] [--lengths 0,0.03,0.06] [--seeds 5] [--Gc 0] [--csv file]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "common/json_line.hpp"
#include "fracture/detail/statistics.hpp"
#include "fracture/break_body.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"

namespace {

// The hit of a drop from `height`: the body meets rigid ground at `point` (the same point for
// every mesh: the input surface's lowest vertex) at sqrt(2 g h), which stops it (the impulse
// m v, the cap its kinetic energy).
fracture::BreakInput drop_hit(const fracture::PreparedBody<double>& body, const Eigen::Vector3d& point, double height) {
  const double speed = std::sqrt(2 * 9.81 * height);
  fracture::BreakInput input;
  fracture::Contact contact;
  contact.point = point;
  contact.normal = Eigen::Vector3d::UnitY();
  contact.impulse = body.mass.mass * speed * Eigen::Vector3d::UnitY();
  input.impact.contacts = {contact};
  input.impact.body_velocity = -speed * Eigen::Vector3d::UnitY();
  input.motion.center = body.mass.center;
  input.kinetic_energy_removed = 0.5 * body.mass.mass * speed * speed;
  return input;
}

struct Row {
  int tets = 0;
  double length = 0, mesh_length = 0, stress = 0, local_stress = 0, energy = 0, source = 0, pieces = 0, points = 0, average_ms = 0;
  bool averaged = false;
};

}  // namespace

int main(int argc, char** argv) {
  std::string mesh_path = std::string(FRACTURE_ASSETS_DIR) + "/spot.obj", material_name = "glass";
  std::vector<int> targets = {5000, 10000, 20000, 40000};
  std::vector<double> lengths = {0, 0.03, 0.06};
  double size = 0.5, height = 5, toughness = 0;
  int seeds = 5;
  std::string csv_path;
  CLI::App app{"Mesh independence of the strength's stress, E_S and the pieces, with and without a material length"};
  app.add_option("--mesh", mesh_path, "Closed OBJ surface");
  app.add_option("--size", size, "Largest extent of the body (m)");
  app.add_option("--material", material_name, "Material preset");
  app.add_option("--height", height, "Drop height whose impact speed is used (m)");
  app.add_option("--targets", targets, "Target tet counts, comma-separated")->delimiter(',');
  app.add_option("--lengths", lengths, "Material lengths (m), comma-separated; 0: none")->delimiter(',');
  app.add_option("--Gc", toughness, "Fracture toughness (J/m^2); 0: the material's");
  app.add_option("--seeds", seeds, "Fracture seeds per mesh and length");
  app.add_option("--csv", csv_path, "Append one row per mesh and length to this CSV file (header written when it is new)");
  CLI11_PARSE(app, argc, argv);
  fracture::Result<fracture::Material> material = fracture::material_by_name(material_name);
  fracture::Result<fracture::TriMesh<double>> surface = fracture::read_obj(mesh_path);
  if (!material || !surface || targets.empty() || lengths.empty() || seeds < 1 || !(size > 0) || !(height > 0)) {
    std::fprintf(stderr, "bench_length: %s\n",
                 !material  ? material.error().message.c_str()
                 : !surface ? surface.error().message.c_str()
                            : "bad arguments");
    return 1;
  }
  fracture::TriMesh<double> s = surface.value();
  const Eigen::RowVector3d lo = s.vertices.colwise().minCoeff(), hi = s.vertices.colwise().maxCoeff();
  s.vertices = (s.vertices.rowwise() - 0.5 * (lo + hi)) * (size / (hi - lo).maxCoeff());
  Eigen::Index lowest = 0;
  s.vertices.col(1).minCoeff(&lowest);
  const Eigen::Vector3d hit_point = s.vertices.row(lowest).transpose();

  std::vector<Row> rows;
  std::printf("# bench_length: %s scaled to %.3g m, %s, the hit of a %.3g m drop, %d seeds\n", mesh_path.c_str(), size, material_name.c_str(), height,
              seeds);
  std::printf("%8s %9s %9s %12s %12s %9s %9s %8s %8s %10s\n", "tets", "length_m", "mesh_m", "stress_MPa", "per_tet_MPa", "E_S_J", "source_J",
              "points", "pieces", "average_ms");
  for (const int target : targets) {
    fracture::Result<fracture::TetMesh<double>> mesh = fracture::tetrahedralize_to(s, target);
    if (!mesh) {
      std::fprintf(stderr, "bench_length: meshing %d tets: %s\n", target, mesh.error().message.c_str());
      return 1;
    }
    for (const double length : lengths) {
      fracture::Material m = material.value();
      m.length = length;
      fracture::Result<fracture::PreparedBody<double>> body = fracture::prepare_body(mesh.value(), m);
      if (!body) {
        std::fprintf(stderr, "bench_length: %s\n", body.error().message.c_str());
        return 1;
      }
      const fracture::BreakInput hit = drop_hit(body.value(), hit_point, height);
      fracture::BreakSettings settings;
      settings.collision_shapes = false;
      settings.fracture.toughness = toughness;
      fracture::BreakScratch scratch;
      Row row;
      row.tets = mesh->num_tets();
      row.length = length;
      std::vector<double> pieces, points, average_ms;
      for (int seed = 1; seed <= seeds; ++seed) {
        settings.fracture.seed = static_cast<std::uint64_t>(seed);
        fracture::Result<fracture::BrokenBody> broken = fracture::break_body(body.value(), hit, settings, scratch);
        if (!broken) {
          std::fprintf(stderr, "bench_length: %s\n", broken.error().message.c_str());
          return 1;
        }
        row.mesh_length = broken->averaged.mesh_length;
        row.averaged = broken->averaged.applied;
        row.stress = broken->result.max_principal_stress;
        row.local_stress = broken->averaged.local_max_principal_stress;
        row.energy = broken->strain_energy;
        row.source = broken->result.crack_energy_source;
        pieces.push_back(broken->broken ? static_cast<double>(broken->result.pieces.size()) : 1.0);
        points.push_back(broken->result.points);
        average_ms.push_back(broken->ms.average);
      }
      row.points = fracture::detail::median(points);
      row.pieces = fracture::detail::median(pieces);
      row.average_ms = fracture::detail::median(average_ms);
      rows.push_back(row);
      std::printf("%8d %9.4g %9.4g %12.4g %12.4g %9.4g %9.4g %8.1f %8.1f %10.3f%s\n", row.tets, row.length, row.mesh_length, row.stress * 1e-6,
                  row.local_stress * 1e-6, row.energy, row.source, row.points, row.pieces, row.average_ms,
                  row.averaged ? "" : "  (length under the tets: not averaged)");
    }
  }

  if (!csv_path.empty()) {
    const bool fresh = !std::ifstream(csv_path).good();
    std::ofstream csv(csv_path, std::ios::app);
    if (fresh)
      csv << "material,size_m,height_m,Gc,seeds,tets,length_m,mesh_length_m,averaged,stress_Pa,per_tet_stress_Pa,strain_energy_J,crack_energy_source_"
             "J,points,pieces,average_ms\n";
    for (const Row& r : rows)
      csv << material_name << ',' << size << ',' << height << ',' << toughness << ',' << seeds << ',' << r.tets << ',' << r.length << ','
          << r.mesh_length << ',' << (r.averaged ? 1 : 0) << ',' << r.stress << ',' << r.local_stress << ',' << r.energy << ',' << r.source << ','
          << r.points << ',' << r.pieces << ',' << r.average_ms << '\n';
    if (!csv) {
      std::fprintf(stderr, "bench_length: cannot write %s\n", csv_path.c_str());
      return 1;
    }
  }

  // Per length: the largest |change| between consecutive resolutions, and over the whole range.
  fracture::tools::JsonLine json;
  json.add("mesh", mesh_path).add("material", material_name).add("height_m", height).add("seeds", seeds);
  std::string per_length = "[";
  for (const double length : lengths) {
    std::vector<Row> r;
    for (const Row& row : rows)
      if (row.length == length) r.push_back(row);
    double stress = 0, energy = 0, count = 0, average_ms = 0;
    for (size_t i = 1; i < r.size(); ++i) {
      stress = std::max(stress, std::abs(r[i].stress / r[i - 1].stress - 1));
      energy = std::max(energy, std::abs(r[i].energy / r[i - 1].energy - 1));
      count = std::max(count, std::abs(r[i].pieces / r[i - 1].pieces - 1));
    }
    for (const Row& row : r) average_ms = std::max(average_ms, row.average_ms);
    fracture::tools::JsonLine entry;
    entry.add("length_m", length)
        .add("stress_change_per_doubling", stress)
        .add("stress_change_over_range", std::abs(r.back().stress / r.front().stress - 1))
        .add("strain_energy_change_finest", std::abs(r.back().energy / r[r.size() > 1 ? r.size() - 2 : 0].energy - 1))
        .add("strain_energy_change_per_doubling", energy)
        .add("pieces_change_per_doubling", count)
        .add("max_average_ms", average_ms);
    per_length += (per_length.size() > 1 ? ", " : "") + entry.str();
  }
  json.raw("lengths", per_length + "]");
  std::printf("%s\n", json.str().c_str());
  return 0;
}
