// fracture_tool solve MESH --fixed FIXED.txt --forces FORCES.txt [--E PA --nu X | --material NAME]
//                          [--mode linear|corotational]
// Quasi-static solve of a tet mesh under nodal forces with fixed nodes; reports the strain energy.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/json_line.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture_tool/body_input.hpp"
#include "fracture_tool/commands.hpp"
#include "fracture/solve/make_linear_solver.hpp"

namespace fracture::tools {
namespace {

struct SolveOptions {
  FemMeshOptions mesh;
  std::string fixed, forces, material, mode = "linear", backend = "auto";
  double E = 0, nu = -1;
  bool E_given = false, nu_given = false;
};

// Lines of a text file without comments (#...) and blank lines, with their line numbers.
Result<std::vector<std::pair<int, std::string>>> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{ErrorCode::FileNotFound, "cannot open '" + path + "'"};
  std::vector<std::pair<int, std::string>> lines;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.emplace_back(number, line);
  }
  return lines;
}

Result<int> parse_node(const std::string& token, int num_nodes, const std::string& where) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(token, &used);
  } catch (...) {
    used = 0;
  }
  if (used != token.size()) return Error{ErrorCode::ParseError, where + ": '" + token + "' is not a node index"};
  if (v < 0 || v >= num_nodes)
    return Error{ErrorCode::IndexOutOfRange, where + ": node " + token + " outside [0, " + std::to_string(num_nodes) + ")"};
  return static_cast<int>(v);
}

int run_solve(const SolveOptions& o) {
  Material material = materials::glass();
  std::string material_name = "glass (default)";
  if (o.E_given != o.nu_given) return report_bad_input("--E and --nu must be given together");
  if (o.E_given && !o.material.empty()) return report_bad_input("give either --E/--nu or --material, not both");
  if (o.E_given) {
    material = Material{o.E, o.nu, 1000.0, 1.0};  // density and toughness do not enter a solve with fixed nodes
    material_name = "E = " + std::to_string(o.E) + " Pa, nu = " + std::to_string(o.nu);
  } else if (!o.material.empty()) {
    Result<Material> m = material_by_name(o.material);
    if (!m) return report_bad_input(m.error().message);
    material = m.value();
    material_name = o.material;
  }
  if (Status s = validate_material(material); !s) return report_bad_input(s.error().message);
  Result<SolveMode> mode = solve_mode_by_name(o.mode);
  if (!mode) return report_bad_input(mode.error().message);
  Result<SolverBackend> backend = solver_backend_by_name(o.backend);
  if (!backend) return report_bad_input(backend.error().message);

  Result<TetMesh<double>> mesh = load_body_mesh(o.mesh);
  if (!mesh) return report_bad_input(mesh.error().message);
  const int N = mesh->num_nodes();

  NodalLoad<double> load;
  load.forces.setZero(N, 3);
  Result<std::vector<std::pair<int, std::string>>> fixed_lines = read_lines(o.fixed);
  if (!fixed_lines) return report_bad_input(fixed_lines.error().message);
  for (const auto& [number, text] : fixed_lines.value()) {
    std::istringstream ss(text);
    std::string token, extra;
    ss >> token;
    const std::string where = o.fixed + ":" + std::to_string(number);
    if (ss >> extra) return report_bad_input(where + ": expected one node index per line");
    Result<int> node = parse_node(token, N, where);
    if (!node) return report_bad_input(node.error().message);
    load.fixed_nodes.push_back(node.value());
  }
  std::sort(load.fixed_nodes.begin(), load.fixed_nodes.end());
  load.fixed_nodes.erase(std::unique(load.fixed_nodes.begin(), load.fixed_nodes.end()), load.fixed_nodes.end());
  if (load.fixed_nodes.empty()) return report_bad_input(o.fixed + ": no fixed nodes (at least three non-collinear are needed)");
  Result<std::vector<std::pair<int, std::string>>> force_lines = read_lines(o.forces);
  if (!force_lines) return report_bad_input(force_lines.error().message);
  for (const auto& [number, text] : force_lines.value()) {
    std::istringstream ss(text);
    std::string token, extra;
    double f[3];
    const std::string where = o.forces + ":" + std::to_string(number);
    if (!(ss >> token >> f[0] >> f[1] >> f[2]) || (ss >> extra)) return report_bad_input(where + ": expected 'node fx fy fz'");
    if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2])) return report_bad_input(where + ": force is not finite");
    Result<int> node = parse_node(token, N, where);
    if (!node) return report_bad_input(node.error().message);
    for (int k = 0; k < 3; ++k) load.forces(node.value(), k) += f[k];  // repeated nodes add up
  }

  const auto t0 = std::chrono::steady_clock::now();
  PrepareSettings ps;
  ps.solver.backend = backend.value();
  ps.factorize = false;  // the fixed nodes define their own system
  Result<PreparedBody<double>> body = prepare_body(mesh.value(), material, ps);
  if (!body) return report_bad_input(body.error().message);
  SolveSettings ss;
  ss.mode = mode.value();
  Result<ImpactSolution<double>> sol = solve_impact(body.value(), load, ss);
  if (!sol) return report_bad_input(sol.error().message);
  Result<StrainEnergy<double>> energy = strain_energy(body.value(), sol.value());
  if (!energy) return report_bad_input(energy.error().message);
  const double ms = ms_since(t0);
  const double max_u = sol->displacements.rowwise().norm().maxCoeff();

  std::printf("%s: %d nodes, %d tets; material %s; %zu fixed nodes; total force (%.6g, %.6g, %.6g) N\n", o.mesh.input.c_str(), N, mesh->num_tets(),
              material_name.c_str(), load.fixed_nodes.size(), load.forces.col(0).sum(), load.forces.col(1).sum(), load.forces.col(2).sum());
  std::printf("  %s solve (%s): %d iteration(s)%s, residual %.3e, %d inverted tets\n", o.mode.c_str(),
              to_string(resolve_backend<double>(body->solver_settings.backend)), sol->iterations, sol->converged ? "" : " (NOT CONVERGED)",
              sol->residual, sol->inverted_count);
  std::printf("  strain energy %.6e J, max displacement %.6e m, %.1f ms (factorization %.1f ms)\n", energy->total, max_u, ms, sol->ms_system);
  JsonLine json;
  json.add("strain_energy", energy->total).add("max_displacement", max_u).add("iterations", sol->iterations);
  json.add("residual", sol->residual).add("converged", sol->converged).add("inverted", sol->inverted_count);
  json.add("nodes", N).add("tets", mesh->num_tets()).add("ms", ms);
  std::printf("%s\n", json.str().c_str());
  return kOk;
}

}  // namespace

void add_solve_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* cmd = app.add_subcommand("solve", "Quasi-static solve of a tet mesh under nodal forces with fixed nodes");
  cmd->add_option("mesh", o->mesh.input, "Tet mesh (.node/.ele, .msh, .vtk) or closed surface (.obj, tetrahedralized as by `mesh`)")->required();
  cmd->add_option("--fixed", o->fixed, "Fixed nodes: one 0-based node index per line")->required();
  cmd->add_option("--forces", o->forces, "Nodal forces: 'node fx fy fz' (N) per line")->required();
  auto* E = cmd->add_option("--E", o->E, "Young's modulus (Pa), with --nu");
  auto* nu = cmd->add_option("--nu", o->nu, "Poisson's ratio, with --E");
  auto* material = cmd->add_option("--material", o->material, "Material preset (glass, porcelain, concrete, marble, ice, pmma); default glass");
  material->excludes(E)->excludes(nu);
  cmd->add_option("--mode", o->mode, "linear (default) or corotational");
  cmd->add_option("--backend", o->backend, "Solver: auto (default), eigen-ldlt, cholmod, pcg");
  auto* target = cmd->add_option("--target-tets", o->mesh.target_tets, "OBJ input: approximate number of tets (default 10000)");
  auto* cell = cmd->add_option("--cell", o->mesh.cell, "OBJ input: lattice cell size in metres");
  target->excludes(cell);
  cmd->callback([o, E, nu, &exit_code] {
    o->E_given = E->count() > 0;
    o->nu_given = nu->count() > 0;
    exit_code = run_solve(*o);
  });
}

}  // namespace fracture::tools
