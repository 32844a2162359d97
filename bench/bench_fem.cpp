// bench_fem: cost and accuracy of the FEM stage on the bundled body (spot) meshed at several
// resolutions: prepare (elements, pattern, assembly, factorization) and one impact solve,
// linear and corotational, for each solver backend; medians of several runs; peak memory; and a
// CSV of (resolution, mode, backend, time, energy error against the finest mesh).
//
// The impact: the body falls 1 m on its side onto rigid ground, contact on the flank (the same
// input-surface point, projected onto each mesh), normal impulse 1.5 m v (coefficient of
// restitution 0.5), Hertz contact time and patch (or a
// fixed patch radius, --patch-radius: the Hertz radius of such a drop is a few cm, below the
// triangle size of these meshes, so the patch is raised to about one triangle and the energy
// follows the mesh like a point load's; a fixed radius that every mesh resolves shows the
// discretization error alone). Each (resolution, backend) runs in its own child process so that
// the peak resident memory it reports is its own (VmHWM above the resident size at its start).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

#include "common/json_line.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/detail/statistics.hpp"

using namespace fracture;

namespace {

using fracture::detail::median;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Resident-set peak (VmHWM) of this process in MB, and a reset of it (Linux >= 4.0).
double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}
double current_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}
bool reset_peak_rss() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  return static_cast<bool>(clear);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Row {
  int target = 0, tets = 0, nodes = 0;
  std::string backend, mode;
  double prepare_ms = 0, solve_ms = 0, energy = 0, iterations = 0, inner = 0, residual = 0, peak_mb = 0, peak_abs_mb = 0, body_mb = 0;
  bool converged = true;
  int runs = 0;
};

// One (mesh, backend) configuration: prepare (median of runs), load, linear and corotational
// solves (medians). Run in a child process so that its memory peak is its own.
int run_config(const TetMesh<double>& mesh_value, const Eigen::Vector3d& contact_point, int target, SolverBackend backend,
               const Material& material_value, int runs, double budget_s, double patch_radius, const SolveSettings& base, bool can_reset_peak,
               std::vector<Row>& rows) {
  const TetMesh<double>* mesh = &mesh_value;
  const Material* material = &material_value;
  const double v = std::sqrt(2 * 9.81 * 1.0);
  const double baseline_mb = current_rss_mb();
  reset_peak_rss();
  PrepareSettings ps;
  ps.solver.backend = backend;
  std::vector<double> prepare_ms;
  Result<PreparedBody<double>> body = Error{ErrorCode::InternalError, "not run"};
  double spent = 0;
  for (int r = 0; r < runs && (r == 0 || spent < 1000 * budget_s); ++r) {
    body = Error{ErrorCode::InternalError, "released"};  // one body alive at a time, for the memory peak
    const auto t0 = std::chrono::steady_clock::now();
    body = prepare_body(*mesh, *material, ps);
    prepare_ms.push_back(ms_since(t0));
    spent += prepare_ms.back();
    if (!body) {
      std::fprintf(stderr, "prepare (%s): %s\n", to_string(backend), body.error().message.c_str());
      return 1;
    }
  }
  ImpactInput in;
  Contact c;
  c.point = contact_point;  // the same point of the input surface for every mesh, projected onto each
  c.impulse = Eigen::Vector3d(-1.5 * body->mass.mass * v, 0, 0);
  in.contacts = {c};
  in.body_velocity = Eigen::Vector3d(v, 0, 0);
  in.patch_radius = patch_radius;
  const auto tl = std::chrono::steady_clock::now();
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), in);
  const double load_ms = ms_since(tl);
  if (!load) {
    std::fprintf(stderr, "load: %s\n", load.error().message.c_str());
    return 1;
  }
  for (const SolveMode mode : {SolveMode::Linear, SolveMode::Corotational}) {
    SolveSettings ss = base;
    ss.mode = mode;
    std::vector<double> solve_ms;
    Result<ImpactSolution<double>> sol = Error{ErrorCode::InternalError, "not run"};
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      sol = solve_impact(body.value(), load->load, ss);
      solve_ms.push_back(ms_since(t0));
      if (!sol) {
        std::fprintf(stderr, "solve: %s\n", sol.error().message.c_str());
        return 1;
      }
    }
    const auto te = std::chrono::steady_clock::now();
    Result<StrainEnergy<double>> energy = strain_energy(body.value(), sol.value());
    const double energy_ms = ms_since(te);
    Row row;
    row.target = target;
    row.tets = mesh->num_tets();
    row.nodes = mesh->num_nodes();
    row.backend = to_string(backend);
    row.mode = mode == SolveMode::Linear ? "linear" : "corotational";
    row.prepare_ms = median(prepare_ms);
    row.solve_ms = median(solve_ms);
    row.runs = static_cast<int>(prepare_ms.size());
    row.energy = energy->total;
    row.iterations = sol->iterations;
    row.inner = sol->inner_iterations;
    row.residual = sol->residual;
    row.converged = sol->converged;
    row.peak_abs_mb = peak_rss_mb();
    row.peak_mb = row.peak_abs_mb - (can_reset_peak ? baseline_mb : 0);
    row.body_mb = static_cast<double>(body->memory_bytes()) / (1024.0 * 1024.0);
    rows.push_back(row);
    const auto& t = body->timings;
    std::printf(
        "%6d tets %5d nodes %-10s %-12s prepare %8.1f ms (elements %.1f, pattern %.1f, assembly %.1f, analyze %.1f, factor %.1f; "
        "median of %d) | load %.2f ms | solve %7.2f ms (median of %d, %d it, %d CG it, residual %.1e%s) | energy %.2f ms | "
        "E_S %.6e J | peak RSS +%.1f MB over the mesh, %.1f MB in all (body %.1f MB) | t_c %.3e s, patch %.3e m (%d nodes)\n",
        row.tets, row.nodes, row.backend.c_str(), row.mode.c_str(), row.prepare_ms, t.elements, t.system.pattern, t.system.assembly, t.system.analyze,
        t.system.factorize, row.runs, load_ms, row.solve_ms, runs, sol->iterations, sol->inner_iterations, sol->residual,
        sol->converged ? "" : ", NOT CONVERGED", energy_ms, row.energy, row.peak_mb, row.peak_abs_mb, row.body_mb, load->patches[0].contact_time,
        load->patches[0].patch_radius, load->patches[0].nodes);
    std::fflush(stdout);
  }
  return 0;
}

std::string serialize(const Row& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%d %d %d %s %s %.17g %.17g %.17g %.17g %.17g %.17g %d %.17g %.17g %.17g %d\n", r.target, r.tets, r.nodes,
                r.backend.c_str(), r.mode.c_str(), r.prepare_ms, r.solve_ms, r.energy, r.iterations, r.inner, r.residual, r.converged ? 1 : 0,
                r.peak_mb, r.peak_abs_mb, r.body_mb, r.runs);
  return buffer;
}

bool deserialize(const std::string& line, Row& r) {
  std::istringstream ss(line);
  int converged = 0;
  ss >> r.target >> r.tets >> r.nodes >> r.backend >> r.mode >> r.prepare_ms >> r.solve_ms >> r.energy >> r.iterations >> r.inner >> r.residual >>
      converged >> r.peak_mb >> r.peak_abs_mb >> r.body_mb >> r.runs;
  r.converged = converged != 0;
  return static_cast<bool>(ss);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FEM benchmark: prepare and impact-solve times, memory, energy convergence"};
  std::string mesh_path = std::string(FRACTURE_ASSETS_DIR) + "/spot.obj";
  std::string targets_arg = "1000,10000,50000", backends_arg = "eigen-ldlt,cholmod,pcg", csv_path, material_name = "porcelain";
  int runs = 5;
  double budget_s = 60, patch_radius = 0;
  app.add_option("--mesh", mesh_path, "Closed OBJ surface");
  app.add_option("--targets", targets_arg, "Target tet counts, comma-separated (ascending; the last is the reference)");
  app.add_option("--backends", backends_arg, "Solver backends: eigen-ldlt, cholmod, pcg");
  app.add_option("--runs", runs, "Repetitions per measurement (the median is reported)");
  app.add_option("--budget", budget_s, "Fewer runs (at least one) when a configuration's prepare takes longer than this many seconds in total");
  app.add_option("--material", material_name, "Material preset");
  app.add_option("--csv", csv_path, "Write the CSV here");
  app.add_option("--patch-radius", patch_radius, "Contact patch radius (m); 0: Hertz (raised to about one triangle)");
  SolveSettings base;
  app.add_option("--tolerance", base.tolerance, "Corotational step tolerance (fraction of the body size)");
  app.add_option("--inner-tolerance", base.inner_tolerance, "Corotational inner CG tolerance");
  CLI11_PARSE(app, argc, argv);

  Result<TriMesh<double>> surface = read_obj(mesh_path);
  if (!surface) {
    std::fprintf(stderr, "%s\n", surface.error().message.c_str());
    return 2;
  }
  Result<Material> material = material_by_name(material_name);
  if (!material) {
    std::fprintf(stderr, "%s\n", material.error().message.c_str());
    return 2;
  }
  std::vector<int> targets;
  for (const std::string& t : split(targets_arg)) targets.push_back(std::stoi(t));
  std::vector<SolverBackend> backends;
  for (const std::string& b : split(backends_arg)) {
    Result<SolverBackend> r = solver_backend_by_name(b);
    if (!r) {
      std::fprintf(stderr, "%s\n", r.error().message.c_str());
      return 2;
    }
    if (r.value() == SolverBackend::Cholmod && !cholmod_available()) {
      std::fprintf(stderr, "cholmod not compiled in: skipped\n");
      continue;
    }
    backends.push_back(r.value());
  }
  const bool can_reset_peak = reset_peak_rss();
  // The impact point: on the flank, the input-surface vertex of largest x within 0.1 m (in y and
  // z) of the mean vertex; for spot that is mid-body, where every mesh resolves the shape (its
  // legs, horns and ears are only a few lattice cells thick at 1k tets).
  const Eigen::RowVector3d mean = surface->vertices.colwise().mean();
  Eigen::Index flank = -1;
  for (Eigen::Index i = 0; i < surface->vertices.rows(); ++i) {
    const Eigen::RowVector3d d = surface->vertices.row(i) - mean;
    if (std::abs(d.y()) < 0.1 && std::abs(d.z()) < 0.1 && (flank < 0 || surface->vertices(i, 0) > surface->vertices(flank, 0))) flank = i;
  }
  if (flank < 0) surface->vertices.col(0).maxCoeff(&flank);
  const Eigen::Vector3d contact_point = surface->vertices.row(flank).transpose();
  std::printf("impact: the body falls 1 m on its side; contact at (%.4f, %.4f, %.4f) m, impulse along -x\n", contact_point.x(), contact_point.y(),
              contact_point.z());

  std::vector<Row> rows;
  for (const int target : targets) {
    TetrahedralizeSettings ts;
    ts.target_tets = target;
    ts.measure = false;
    Result<TetMesh<double>> mesh = tetrahedralize(surface.value(), ts);
    if (!mesh) {
      std::fprintf(stderr, "%s\n", mesh.error().message.c_str());
      return 2;
    }
    for (const SolverBackend backend : backends) {
      // A child process per configuration: its peak resident memory is its own.
      std::fflush(stdout);
      int fds[2];
      if (pipe(fds) != 0) {
        std::perror("pipe");
        return 1;
      }
      const pid_t pid = fork();
      if (pid < 0) {
        std::perror("fork");
        return 1;
      }
      if (pid == 0) {
        close(fds[0]);
        std::vector<Row> mine;
        const int status =
            run_config(mesh.value(), contact_point, target, backend, material.value(), runs, budget_s, patch_radius, base, can_reset_peak, mine);
        std::fflush(stdout);
        std::string text;
        for (const Row& r : mine) text += serialize(r);
        for (std::size_t done = 0; done < text.size();) {
          const ssize_t n = write(fds[1], text.data() + done, text.size() - done);
          if (n <= 0) break;
          done += static_cast<std::size_t>(n);
        }
        close(fds[1]);
        _exit(status);
      }
      close(fds[1]);
      std::string text;
      char chunk[4096];
      for (ssize_t n; (n = read(fds[0], chunk, sizeof chunk)) > 0;) text.append(chunk, static_cast<std::size_t>(n));
      close(fds[0]);
      int status = 0;
      waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "configuration %d tets / %s failed\n", target, to_string(backend));
        return 1;
      }
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);) {
        Row r;
        if (deserialize(line, r)) rows.push_back(r);
      }
    }
  }

  // Energy error against the finest mesh of the same backend and mode.
  std::map<std::string, double> reference;
  const int finest = targets.empty() ? 0 : targets.back();
  for (const Row& r : rows)
    if (r.target == finest) reference[r.backend + "/" + r.mode] = r.energy;
  if (!csv_path.empty()) {
    std::ofstream csv(csv_path);
    csv << "target_tets,tets,nodes,backend,mode,prepare_ms,solve_ms,iterations,cg_iterations,energy_J,energy_error,peak_rss_mb,peak_rss_total_mb,"
           "runs\n";
    for (const Row& r : rows) {
      const double ref = reference[r.backend + "/" + r.mode];
      csv << r.target << ',' << r.tets << ',' << r.nodes << ',' << r.backend << ',' << r.mode << ',' << r.prepare_ms << ',' << r.solve_ms << ','
          << r.iterations << ',' << r.inner << ',' << r.energy << ',' << (ref > 0 ? std::abs(r.energy - ref) / ref : 0.0) << ',' << r.peak_mb << ','
          << r.peak_abs_mb << ',' << r.runs << '\n';
    }
    std::printf("wrote %s\n", csv_path.c_str());
  }
  for (const Row& r : rows) {
    const double ref = reference[r.backend + "/" + r.mode];
    tools::JsonLine json;
    json.add("tets", r.tets).add("nodes", r.nodes).add("backend", r.backend).add("mode", r.mode).add("prepare_ms", r.prepare_ms);
    json.add("solve_ms", r.solve_ms).add("iterations", static_cast<int>(r.iterations)).add("energy_J", r.energy);
    json.add("energy_error", ref > 0 ? std::abs(r.energy - ref) / ref : 0.0).add("peak_rss_mb", r.peak_mb).add("converged", r.converged);
    std::printf("%s\n", json.str().c_str());
  }
  return 0;
}
