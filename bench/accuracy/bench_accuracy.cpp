// bench_accuracy: speed against accuracy of the FEM stage, and mesh independence of the fracture
// (issue 7, chart 2).
//
// One fixed impact on spot (assets/spot.obj): the body falls 1 m on its side onto rigid ground,
// contact on the flank (the same input-surface point, projected onto each mesh), normal impulse
// 1.5 m v (restitution 0.5), Hertz contact time. The patch radius is fixed (--patch-radius, default
// 0.25 m), so that every mesh resolves the load and the energy difference between meshes is
// discretization error (of the shape, which the mesher approximates: the volume grows by 14% from
// 532 to 157k tets, and of the displacement field); with the Hertz radius (a few cm for this drop, raised to about one
// surface triangle by make_impact_load) the energy follows the mesh like a point load's and never
// converges. --hertz adds that load as a second series (first backend only), to show it.
//
// For every mesh resolution (--targets, ascending; the last is the reference) × solver backend
// (--backends) × solve mode (linear, corotational) it measures, each as the median (and the
// fastest) of up to --runs runs (fewer once a measurement's runs took --budget seconds):
//   prepare (elements, pattern, assembly, factorization; reported apart, not part of an impact),
//   an impact = load (make_impact_load) + solve (solve_impact) + strain energy,
// and the strain energy E_S, how much of it lies within 0.25 m and 0.5 m of the contact, and the
// largest principal stress. The error of a row is |E_S - E_ref| / E_ref, E_ref the finest mesh's
// energy for the same load and mode (plot_accuracy.py computes it from the CSV; the closing table
// here too). Eigen LDLT is skipped above --ldlt-max-tets (default 100k: its prepare took 230-360 s at
// 105k tets against CHOLMOD's 5-10 s, and would take longer than the rest of the run at 157k).
//
// Then, on each mesh (first backend, linear mode, the energy capped by the kinetic energy removed
// as FractureSystem does: break_body), the fracture of that impact with seeds 1..--seeds, at --Gc: the series
// (material's tensile strength, Midpoint cuts), (energy criterion only, Midpoint) and (material's
// strength, Bisector) on the fixed-patch load, and the first of them on the Hertz load: pieces,
// points and phase times, to see whether the piece count depends on the mesh.
//
// Output: PREFIX.csv (one row per load × mesh × backend × mode), PREFIX_pieces.csv (one row per
// fracture), PREFIX_meshes.csv (one row per mesh); the log on stdout. Each mesh is built once and
// kept for every backend, mode and seed. Rows stream to the CSVs as they are measured.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fracture/break_body.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/detail/statistics.hpp"

using namespace fracture;

namespace {

using Clock = std::chrono::steady_clock;

using fracture::detail::median;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct SolveRow {
  std::string load, backend, mode;
  int target = 0, tets = 0, nodes = 0;
  double prepare_ms = 0, prepare_min_ms = 0;  // median and fastest of the runs
  int prepare_runs = 0;
  double load_ms = 0, solve_ms = 0, energy_ms = 0, impact_ms = 0, impact_min_ms = 0;
  int solve_runs = 0;
  int iterations = 0, cg_iterations = 0;
  double residual = 0;
  bool converged = false;
  double energy = 0, body_mb = 0;
  double energy_near = 0, energy_mid = 0;  // (J) in the tets whose centroid lies within 0.25 / 0.5 m of the contact point
  double max_stress = 0;                   // largest principal stress of any tet (Pa)
};

// The impact of this benchmark on a prepared body.
ImpactInput make_input(const PreparedBody<double>& body, const Eigen::Vector3d& point, double patch_radius) {
  const double v = std::sqrt(2 * 9.81 * 1.0);
  ImpactInput in;
  Contact c;
  c.point = point;
  c.impulse = Eigen::Vector3d(-1.5 * body.mass.mass * v, 0, 0);
  in.contacts = {c};
  in.body_velocity = Eigen::Vector3d(v, 0, 0);
  in.patch_radius = patch_radius;
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Speed against accuracy of the impact analysis (resolution x mode x backend) and piece-count spread against resolution"};
  std::string mesh_path = std::string(FRACTURE_ASSETS_DIR) + "/spot.obj";
  std::string targets_arg = "500,1000,2000,5000,10000,20000,50000,100000,150000";
  std::string backends_arg = "cholmod,eigen-ldlt,pcg", modes_arg = "linear,corotational";
  std::string prefix = "accuracy", material_name = "porcelain";
  int runs = 5, seeds = 10, max_points = 256;
  double budget_s = 10, patch_radius = 0.25, toughness = 100;
  std::string strengths_arg = "-1,0", cuts_arg = "midpoint,bisector";
  int ldlt_max_tets = 100000, pcg_max_tets = 0;
  bool hertz = false, fracture = true;
  app.add_option("--mesh", mesh_path, "Closed OBJ surface");
  app.add_option("--targets", targets_arg, "Target tet counts, comma-separated, ascending; the last is the reference");
  app.add_option("--backends", backends_arg,
                 "Solver backends, comma-separated: cholmod, eigen-ldlt, pcg (the first is the reference and runs the fracture)");
  app.add_option("--modes", modes_arg, "Solve modes: linear, corotational");
  app.add_option("--runs", runs, "Repetitions per measurement (medians reported)");
  app.add_option("--budget", budget_s, "Stop repeating a measurement (after the first run) once its runs took this many seconds");
  app.add_option("--ldlt-max-tets", ldlt_max_tets, "Skip eigen-ldlt above this many target tets (0: no cap)");
  app.add_option("--pcg-max-tets", pcg_max_tets, "Skip pcg above this many target tets (0: no cap)");
  app.add_option("--material", material_name, "Material preset");
  app.add_option("--patch-radius", patch_radius, "Contact patch radius (m) of the fixed load; 0: Hertz");
  app.add_flag("--hertz", hertz, "Also measure the Hertz-radius load (first backend only)");
  app.add_option("--seeds", seeds, "Fracture seeds per mesh (1..N); 0: no fracture");
  app.add_option("--cuts", cuts_arg, "Cut placements of the fracture series, comma-separated: midpoint, bisector");
  app.add_option("--Gc", toughness, "Fracture toughness (J/m^2); 0: the material's");
  app.add_option("--strengths", strengths_arg,
                 "Tensile strengths (Pa), comma-separated, one fracture series each; -1: the material's; 0: energy criterion only");
  app.add_option("--max-points", max_points, "Budget of fracture points per event");
  app.add_option("--prefix", prefix, "Output prefix: writes PREFIX.csv, PREFIX_pieces.csv, PREFIX_meshes.csv");
  CLI11_PARSE(app, argc, argv);
  fracture = seeds > 0;
  std::vector<double> strengths;
  for (const std::string& t : split(strengths_arg)) strengths.push_back(std::stod(t));
  std::vector<CutPlacement> cuts;
  for (const std::string& t : split(cuts_arg)) {
    if (t == "midpoint")
      cuts.push_back(CutPlacement::Midpoint);
    else if (t == "bisector")
      cuts.push_back(CutPlacement::Bisector);
    else
      return std::fprintf(stderr, "unknown cut placement '%s' (known: midpoint, bisector)\n", t.c_str()), 2;
  }
  if (seeds > 0 && (strengths.empty() || cuts.empty())) return std::fprintf(stderr, "--strengths and --cuts need a value each\n"), 2;

  Result<TriMesh<double>> surface = read_obj(mesh_path);
  if (!surface) return std::fprintf(stderr, "%s\n", surface.error().message.c_str()), 2;
  Result<Material> material = material_by_name(material_name);
  if (!material) return std::fprintf(stderr, "%s\n", material.error().message.c_str()), 2;
  std::vector<int> targets;
  for (const std::string& t : split(targets_arg)) targets.push_back(std::stoi(t));
  if (targets.empty()) return std::fprintf(stderr, "no targets\n"), 2;
  std::vector<SolverBackend> backends;
  for (const std::string& b : split(backends_arg)) {
    Result<SolverBackend> r = solver_backend_by_name(b);
    if (!r) return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 2;
    if (r.value() == SolverBackend::Cholmod && !cholmod_available()) {
      std::fprintf(stderr, "cholmod not compiled in: skipped\n");
      continue;
    }
    backends.push_back(r.value());
  }
  std::vector<SolveMode> modes;
  for (const std::string& m : split(modes_arg)) {
    Result<SolveMode> r = solve_mode_by_name(m);
    if (!r) return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 2;
    modes.push_back(r.value());
  }
  struct LoadCase {
    std::string name;
    double radius;
  };
  std::vector<LoadCase> loads;
  {
    char name[64];
    if (patch_radius > 0)
      std::snprintf(name, sizeof name, "patch %.3g m", patch_radius);
    else
      std::snprintf(name, sizeof name, "hertz");
    loads.push_back({name, patch_radius});
    if (hertz && patch_radius > 0) loads.push_back({"hertz", 0.0});
  }

  // The impact point: on the flank, the input-surface vertex of largest x within 0.1 m (in y and z)
  // of the mean vertex (as bench_fem): mid-body, where every mesh resolves the shape.
  const Eigen::RowVector3d mean = surface->vertices.colwise().mean();
  Eigen::Index flank = -1;
  for (Eigen::Index i = 0; i < surface->vertices.rows(); ++i) {
    const Eigen::RowVector3d d = surface->vertices.row(i) - mean;
    if (std::abs(d.y()) < 0.1 && std::abs(d.z()) < 0.1 && (flank < 0 || surface->vertices(i, 0) > surface->vertices(flank, 0))) flank = i;
  }
  if (flank < 0) surface->vertices.col(0).maxCoeff(&flank);
  const Eigen::Vector3d contact_point = surface->vertices.row(flank).transpose();
  std::printf("impact: %s, %s, falls 1 m on its side; contact at (%.4f, %.4f, %.4f) m, impulse along -x; loads:", mesh_path.c_str(),
              material_name.c_str(), contact_point.x(), contact_point.y(), contact_point.z());
  for (const auto& l : loads) std::printf(" [%s]", l.name.c_str());
  std::printf("\n");

  std::ofstream csv(prefix + ".csv"), pieces_csv, meshes_csv(prefix + "_meshes.csv");
  if (!csv || !meshes_csv) return std::fprintf(stderr, "cannot write %s.csv\n", prefix.c_str()), 2;
  csv << "load,target_tets,tets,nodes,backend,mode,prepare_ms,prepare_runs,load_ms,solve_ms,energy_ms,impact_ms,solve_runs,iterations,"
         "cg_iterations,residual,converged,energy_J,body_mb,prepare_min_ms,impact_min_ms,energy_within_0.25m_J,energy_within_0.5m_J,max_principal_"
         "stress_Pa\n";
  meshes_csv << "target_tets,tets,nodes,surface_nodes,mesh_ms,volume_m3,mass_kg\n";
  if (fracture) {
    pieces_csv.open(prefix + "_pieces.csv");
    pieces_csv
        << "load,strength_Pa,cut,target_tets,tets,seed,energy_J,kinetic_energy_removed_J,capped,Gc,fractured,pieces,points,points_budget_reached,"
           "crack_area_m2,fracture_energy_J,max_principal_stress_Pa,ms_points,ms_split,ms_pieces,ms_velocity,ms_fracture,reason\n";
  }
  std::vector<SolveRow> rows;
  const auto t_start = Clock::now();

  for (const int target : targets) {
    TetrahedralizeSettings ts;
    ts.target_tets = target;
    ts.measure = false;
    const auto tm = Clock::now();
    Result<TetMesh<double>> mesh = tetrahedralize(surface.value(), ts);
    const double mesh_ms = ms_since(tm);
    if (!mesh) return std::fprintf(stderr, "%s\n", mesh.error().message.c_str()), 2;
    std::printf("mesh: target %d -> %d tets, %d nodes in %.0f ms\n", target, mesh->num_tets(), mesh->num_nodes(), mesh_ms);
    bool mesh_row = false;

    for (size_t bi = 0; bi < backends.size(); ++bi) {
      const SolverBackend backend = backends[bi];
      if (backend == SolverBackend::EigenLdlt && ldlt_max_tets > 0 && target > ldlt_max_tets) continue;
      if (backend == SolverBackend::Pcg && pcg_max_tets > 0 && target > pcg_max_tets) continue;
      PrepareSettings ps;
      ps.solver.backend = backend;
      std::vector<double> prepare_ms;
      Result<PreparedBody<double>> body = Error{ErrorCode::InternalError, "not run"};
      double spent = 0;
      for (int r = 0; r < runs && (r == 0 || spent < 1000 * budget_s); ++r) {
        body = Error{ErrorCode::InternalError, "released"};  // one body alive at a time
        const auto t0 = Clock::now();
        body = prepare_body(mesh.value(), material.value(), ps);
        prepare_ms.push_back(ms_since(t0));
        spent += prepare_ms.back();
        if (!body) return std::fprintf(stderr, "prepare (%s): %s\n", to_string(backend), body.error().message.c_str()), 1;
      }
      if (!mesh_row) {
        meshes_csv << target << ',' << mesh->num_tets() << ',' << mesh->num_nodes() << ',' << body->boundary.nodes.size() << ',' << mesh_ms << ','
                   << body->mass.volume << ',' << body->mass.mass << '\n'
                   << std::flush;
        mesh_row = true;
      }

      for (const LoadCase& lc : loads) {
        if (&lc != &loads.front() && bi != 0) continue;  // the second load: first backend only
        const ImpactInput in = make_input(body.value(), contact_point, lc.radius);
        for (const SolveMode mode : modes) {
          SolveSettings ss;
          ss.mode = mode;
          std::vector<double> t_load, t_solve, t_energy, t_impact;
          Result<ImpactSolution<double>> sol = Error{ErrorCode::InternalError, "not run"};
          Result<StrainEnergy<double>> energy = Error{ErrorCode::InternalError, "not run"};
          Result<ImpactLoad<double>> load = Error{ErrorCode::InternalError, "not run"};
          double solve_spent = 0;
          for (int r = 0; r < runs && (r == 0 || solve_spent < 1000 * budget_s); ++r) {
            const auto t0 = Clock::now();
            load = make_impact_load(body.value(), in);
            const double a = ms_since(t0);
            if (!load) return std::fprintf(stderr, "load: %s\n", load.error().message.c_str()), 1;
            const auto t1 = Clock::now();
            sol = solve_impact(body.value(), load->load, ss);
            const double b = ms_since(t1);
            if (!sol) return std::fprintf(stderr, "solve (%s, %s): %s\n", to_string(backend), to_string(mode), sol.error().message.c_str()), 1;
            const auto t2 = Clock::now();
            energy = strain_energy(body.value(), sol.value());
            const double c = ms_since(t2);
            if (!energy) return std::fprintf(stderr, "energy: %s\n", energy.error().message.c_str()), 1;
            t_load.push_back(a), t_solve.push_back(b), t_energy.push_back(c), t_impact.push_back(a + b + c);
            solve_spent += a + b + c;
          }
          SolveRow row;
          row.load = lc.name;
          row.backend = to_string(backend);
          row.mode = to_string(mode);
          row.target = target;
          row.tets = mesh->num_tets();
          row.nodes = mesh->num_nodes();
          row.prepare_ms = median(prepare_ms);
          row.prepare_min_ms = *std::min_element(prepare_ms.begin(), prepare_ms.end());
          row.prepare_runs = static_cast<int>(prepare_ms.size());
          row.load_ms = median(t_load), row.solve_ms = median(t_solve), row.energy_ms = median(t_energy), row.impact_ms = median(t_impact);
          row.impact_min_ms = *std::min_element(t_impact.begin(), t_impact.end());
          row.solve_runs = static_cast<int>(t_impact.size());
          row.iterations = sol->iterations, row.cg_iterations = sol->inner_iterations;
          row.residual = sol->residual, row.converged = sol->converged;
          row.energy = energy->total;
          row.body_mb = static_cast<double>(body->memory_bytes()) / (1024.0 * 1024.0);
          {
            const Eigen::Vector3d p = load->patches.at(0).point;
            for (int t = 0; t < mesh->num_tets(); ++t) {
              Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
              for (int k = 0; k < 4; ++k) centroid += mesh->nodes.row(mesh->tets(t, k)).transpose() / 4;
              const double d = (centroid - p).norm();
              if (d <= 0.25) row.energy_near += energy->energy(t);
              if (d <= 0.5) row.energy_mid += energy->energy(t);
            }
            row.max_stress = energy->max_principal_stress;
          }
          rows.push_back(row);
          csv << '"' << row.load << "\"," << row.target << ',' << row.tets << ',' << row.nodes << ',' << row.backend << ',' << row.mode << ','
              << row.prepare_ms << ',' << row.prepare_runs << ',' << row.load_ms << ',' << row.solve_ms << ',' << row.energy_ms << ','
              << row.impact_ms << ',' << row.solve_runs << ',' << row.iterations << ',' << row.cg_iterations << ',' << row.residual << ','
              << (row.converged ? 1 : 0) << ',';
          csv.precision(12);
          csv << row.energy;
          csv.precision(6);
          csv << ',' << row.body_mb << ',' << row.prepare_min_ms << ',' << row.impact_min_ms << ',' << row.energy_near << ',' << row.energy_mid << ','
              << row.max_stress << '\n'
              << std::flush;
          std::printf(
              "  %-11s %6d tets %-10s %-12s prepare %9.1f ms (x%d) | impact %9.2f ms (load %.2f, solve %.2f, energy %.2f; x%d) | "
              "%d it, %d CG it, residual %.1e%s | E_S %.8e J | t_c %.3e s, patch %.3e m (%d nodes) | body %.1f MB | %.0f s\n",
              row.load.c_str(), row.tets, row.backend.c_str(), row.mode.c_str(), row.prepare_ms, row.prepare_runs, row.impact_ms, row.load_ms,
              row.solve_ms, row.energy_ms, row.solve_runs, row.iterations, row.cg_iterations, row.residual, row.converged ? "" : " NOT CONVERGED",
              row.energy, load->patches[0].contact_time, load->patches[0].patch_radius, load->patches[0].nodes, row.body_mb,
              ms_since(t_start) / 1000);
          std::fflush(stdout);

          // The fracture of this impact on this mesh, with several seeds: first backend, linear mode.
          // break_body runs the impact again as FractureSystem does: the energy capped by the kinetic
          // energy removed (cap_energy), then the fracture.
          if (!fracture || bi != 0 || mode != modes.front()) continue;
          const Contact& c = in.contacts.front();
          BreakInput hit;
          hit.impact = in;
          hit.motion.center = body->mass.center;
          hit.motion.linear_velocity = in.body_velocity + c.impulse / body->mass.mass;
          hit.motion.angular_velocity = body->mass.inertia.ldlt().solve((load->patches.at(0).point - body->mass.center).cross(c.impulse));
          BreakSettings bs;
          bs.solve.mode = mode;
          bs.collision_shapes = false;
          bs.fracture.toughness = toughness;
          bs.fracture.max_points = max_points;
          BreakScratch scratch;
          // Series: the first strength and cut; on the first load also every other strength (first cut)
          // and every other cut (first strength).
          std::vector<std::pair<double, CutPlacement>> series;
          for (size_t si = 0; si < strengths.size(); ++si)
            for (size_t ci = 0; ci < cuts.size(); ++ci)
              if ((si == 0 && ci == 0) || (&lc == &loads.front() && (si == 0 || ci == 0))) series.push_back({strengths[si], cuts[ci]});
          for (const auto& [strength, cut] : series) {
            std::vector<double> counts;
            const double sigma = strength < 0 ? material->tensile_strength : strength;
            const char* cut_name = fracture::to_string(cut);
            bs.fracture.tensile_strength = strength;
            bs.fracture.cut = cut;
            double e_total = 0;  // E_S after the cap (the same for every seed)
            bool capped = false;
            for (int seed = 1; seed <= seeds; ++seed) {
              bs.fracture.seed = static_cast<std::uint64_t>(seed);
              Result<BrokenBody> broken = break_body(body.value(), hit, bs, scratch);
              if (!broken) return std::fprintf(stderr, "break: %s\n", broken.error().message.c_str()), 1;
              const FractureResult<double>& fr = broken->result;
              const double ms = broken->ms.total - broken->ms.load - broken->ms.solve;  // the fracture's part
              e_total = broken->strain_energy;
              capped = broken->strain_energy < broken->strain_energy_uncapped;
              const int n = fr.fractured ? static_cast<int>(fr.pieces.size()) : 1;
              counts.push_back(n);
              std::string reason = fr.reason;
              std::replace(reason.begin(), reason.end(), '"', '\'');
              pieces_csv << '"' << lc.name << "\"," << sigma << ',' << cut_name << ',' << target << ',' << row.tets << ',' << seed << ',' << e_total
                         << ',' << broken->kinetic_energy_removed << ',' << (capped ? 1 : 0) << ','
                         << (toughness > 0 ? toughness : material->toughness) << ',' << (fr.fractured ? 1 : 0) << ',' << n << ',' << fr.points << ','
                         << (fr.points_budget_reached ? 1 : 0) << ',' << fr.crack_area << ',' << fr.fracture_energy << ',' << fr.max_principal_stress
                         << ',' << fr.ms_points << ',' << fr.ms_split << ',' << fr.ms_pieces << ',' << fr.ms_velocity << ',' << ms << ",\"" << reason
                         << "\"\n"
                         << std::flush;
            }
            std::sort(counts.begin(), counts.end());
            std::printf(
                "  %-11s %6d tets fracture over %d seeds, strength %.3g MPa, %s cuts: pieces median %.1f, min %.0f, max %.0f "
                "(E_S %.4g J%s)\n",
                lc.name.c_str(), row.tets, seeds, sigma / 1e6, cut_name, median(counts), counts.front(), counts.back(), e_total,
                capped ? ", capped" : "");
            std::fflush(stdout);
          }
        }
      }
    }
  }

  // The error against the finest mesh (same load and mode), from the first backend that ran there.
  std::map<std::string, double> reference;
  const int finest = targets.back();
  for (const SolveRow& r : rows)
    if (r.target == finest && !reference.count(r.load + "/" + r.mode)) reference[r.load + "/" + r.mode] = r.energy;
  std::printf("\n%-11s %8s %-10s %-12s %10s %10s %12s %10s\n", "load", "tets", "backend", "mode", "prepare ms", "impact ms", "E_S J", "error");
  for (const SolveRow& r : rows) {
    const auto it = reference.find(r.load + "/" + r.mode);
    const double err = it == reference.end() ? NAN : std::abs(r.energy - it->second) / it->second;
    std::printf("%-11s %8d %-10s %-12s %10.1f %10.2f %12.6g %10.3e\n", r.load.c_str(), r.tets, r.backend.c_str(), r.mode.c_str(), r.prepare_ms,
                r.impact_ms, r.energy, err);
  }
  std::printf("wrote %s.csv, %s_meshes.csv%s; total %.0f s, peak RSS %.0f MB\n", prefix.c_str(), prefix.c_str(),
              fracture ? (", " + prefix + "_pieces.csv").c_str() : "", ms_since(t_start) / 1000, peak_rss_mb());
  return 0;
}
