// fracture_tool impact MESH --material NAME --point X Y Z --impulse JX JY JZ [--velocity VX VY VZ]
//                           [--bc inertia-relief|local-radius --radius R] [--mode linear|corotational]
//                           [--contact-time S]
// One impact on a free body: Hertz contact load, boundary condition, quasi-static solve, energy.
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/json_line.hpp"
#include "fracture/energy/cap_strain_energy.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture_tool/body_input.hpp"
#include "fracture_tool/commands.hpp"
#include "fracture/solve/make_linear_solver.hpp"

namespace fracture::tools {
namespace {

struct ImpactOptions {
  FemMeshOptions mesh;
  std::string material, bc = "inertia-relief", mode = "linear", backend = "auto", share = "stiffness";
  std::vector<double> point, impulse, velocity;
  double radius = 0, contact_time = 0, patch_radius = 0;
  bool radius_given = false;
};

int run_impact(const ImpactOptions& o) {
  Result<Material> material = material_by_name(o.material);
  if (!material) return report_bad_input(material.error().message);
  Result<SolveMode> mode = solve_mode_by_name(o.mode);
  if (!mode) return report_bad_input(mode.error().message);
  Result<SolverBackend> backend = solver_backend_by_name(o.backend);
  if (!backend) return report_bad_input(backend.error().message);
  ImpactLoadSettings ls;
  Result<ContactShare> share = contact_share_by_name(o.share);
  if (!share) return report_bad_input(share.error().message);
  ls.share = share.value();
  if (o.bc == "inertia-relief") {
    ls.boundary = BoundaryCondition::InertiaRelief;
    if (o.radius_given) return report_bad_input("--radius applies to --bc local-radius only");
  } else if (o.bc == "local-radius") {
    ls.boundary = BoundaryCondition::LocalRadius;
    if (!o.radius_given) return report_bad_input("--bc local-radius needs --radius R (m)");
    ls.local_radius = o.radius;
  } else {
    return report_bad_input("unknown boundary condition '" + o.bc + "' (known: inertia-relief, local-radius)");
  }
  ImpactInput in;
  Contact c;
  c.point = Eigen::Vector3d(o.point[0], o.point[1], o.point[2]);
  c.impulse = Eigen::Vector3d(o.impulse[0], o.impulse[1], o.impulse[2]);
  in.contacts = {c};
  if (!o.velocity.empty()) in.body_velocity = Eigen::Vector3d(o.velocity[0], o.velocity[1], o.velocity[2]);
  in.contact_time = o.contact_time;
  in.patch_radius = o.patch_radius;

  Result<TetMesh<double>> mesh = load_body_mesh(o.mesh);
  if (!mesh) return report_bad_input(mesh.error().message);

  auto t0 = std::chrono::steady_clock::now();
  PrepareSettings ps;
  ps.solver.backend = backend.value();
  ps.factorize = ls.boundary == BoundaryCondition::InertiaRelief;  // local-radius factors its own system per impact
  Result<PreparedBody<double>> body = prepare_body(mesh.value(), material.value(), ps);
  if (!body) return report_bad_input(body.error().message);
  const double ms_prepare = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), in, ls);
  if (!load) return report_bad_input(load.error().message);
  SolveSettings ss;
  ss.mode = mode.value();
  Result<ImpactSolution<double>> sol = solve_impact(body.value(), load->load, ss);
  if (!sol) return report_bad_input(sol.error().message);
  const double ms_solve = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  Result<StrainEnergy<double>> energy = strain_energy(body.value(), sol.value());
  if (!energy) return report_bad_input(energy.error().message);
  const double ms_energy = ms_since(t0);
  const double ke_loss = body_kinetic_energy_loss(body.value(), in);
  const EnergyCap cap = cap_strain_energy(energy->total, ke_loss);

  const ContactPatch& p = load->patches.at(0);
  const double max_u = sol->displacements.rowwise().norm().maxCoeff();
  const double max_principal = std::max(0.0, energy->max_principal_stress);
  std::printf("%s: %d nodes, %d tets, mass %.6g kg, material %s\n", o.mesh.input.c_str(), mesh->num_nodes(), mesh->num_tets(), body->mass.mass,
              o.material.c_str());
  std::printf("  contact at (%.6g, %.6g, %.6g) m (projected %.3g m), approach speed %.4g m/s%s, R* %.4g m, M* %.6g kg\n", p.point.x(), p.point.y(),
              p.point.z(), p.projection_distance, p.approach_speed, p.speed_from_impulse ? " (from the impulse)" : "", p.effective_radius,
              p.effective_mass);
  std::printf("  contact time %.4e s%s, force %.6g N, Hertz radius %.4e m, patch %.4e m over %d nodes%s\n", p.contact_time,
              o.contact_time > 0 ? " (given)" : " (Hertz)", p.force.norm(), p.hertz_radius, p.patch_radius, p.nodes,
              p.patch_clamped ? " (raised to about one triangle)" : "");
  std::printf("  %s, %s: net force %.2e, net moment %.2e (relative)%s\n", o.bc.c_str(), o.mode.c_str(), load->net_force_rel, load->net_moment_rel,
              ls.boundary == BoundaryCondition::LocalRadius ? " (the fixed nodes react)" : "");
  std::printf("  %d iteration(s)%s, residual %.3e, %d inverted tets; max displacement %.4e m, max principal stress %.4e Pa\n", sol->iterations,
              sol->converged ? "" : " (NOT CONVERGED)", sol->residual, sol->inverted_count, max_u, max_principal);
  std::printf("  strain energy %.6e J", energy->total);
  if (std::isfinite(ke_loss)) std::printf(" (kinetic energy removed %.6e J%s)", ke_loss, cap.capped ? ": would be capped" : "");
  std::printf("; prepare %.1f ms, load + solve %.2f ms, energy %.2f ms\n", ms_prepare, ms_solve, ms_energy);

  JsonLine json;
  json.add("strain_energy", energy->total).add("contact_time", p.contact_time).add("patch_radius", p.patch_radius);
  json.add("net_force_rel", load->net_force_rel).add("net_moment_rel", load->net_moment_rel);
  json.add("iterations", sol->iterations).add("converged", sol->converged).add("residual", sol->residual);
  json.raw("point", json_vector(p.point)).add("max_displacement", max_u).add("max_principal_stress", max_principal);
  if (std::isfinite(ke_loss))
    json.add("kinetic_energy_removed", ke_loss);
  else
    json.null("kinetic_energy_removed");
  json.raw("ms", JsonLine().add("prepare", ms_prepare).add("solve", ms_solve).add("energy", ms_energy).str());
  std::printf("%s\n", json.str().c_str());
  return kOk;
}

}  // namespace

void add_impact_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ImpactOptions>();
  CLI::App* cmd = app.add_subcommand("impact", "One impact on a free body: contact load, quasi-static solve, strain energy");
  cmd->add_option("mesh", o->mesh.input, "Tet mesh (.node/.ele, .msh, .vtk) or closed surface (.obj, tetrahedralized as by `mesh`)")->required();
  cmd->add_option("--material", o->material, "Material preset: glass, porcelain, concrete, marble, ice, pmma")->required();
  cmd->add_option("--point", o->point, "Contact point X Y Z (m); projected onto the nearest surface point")->expected(3)->required();
  cmd->add_option("--impulse", o->impulse, "Impulse on the body JX JY JZ (N s)")->expected(3)->required();
  cmd->add_option("--velocity", o->velocity, "Body velocity before the impact VX VY VZ (m/s); default: estimated from the impulse")->expected(3);
  cmd->add_option("--bc", o->bc, "inertia-relief (default) or local-radius");
  cmd->add_option("--contact-share", o->share,
                  "stiffness (default: the ground under the body is flat, every surface node close to it touches) or engine (the contact as given)");
  auto* radius = cmd->add_option("--radius", o->radius, "local-radius: nodes farther than R (m) from the contact are fixed");
  cmd->add_option("--mode", o->mode, "linear (default) or corotational");
  cmd->add_option("--contact-time", o->contact_time, "Contact time (s) instead of Hertz");
  cmd->add_option("--patch-radius", o->patch_radius, "Contact patch radius (m) instead of Hertz");
  cmd->add_option("--backend", o->backend, "Solver: auto (default), eigen-ldlt, cholmod, pcg");
  auto* target = cmd->add_option("--target-tets", o->mesh.target_tets, "OBJ input: approximate number of tets (default 10000)");
  auto* cell = cmd->add_option("--cell", o->mesh.cell, "OBJ input: lattice cell size in metres");
  target->excludes(cell);
  cmd->callback([o, radius, &exit_code] {
    o->radius_given = radius->count() > 0;
    exit_code = run_impact(*o);
  });
}

}  // namespace fracture::tools
