// fracture_tool fracture MESH --material NAME [--Gc J_PER_M2] --point X Y Z --impulse JX JY JZ
//                        [--velocity VX VY VZ] [--seed S] [--cut midpoint|bisector] [--out DIR]
// One impact on a free body, then the fracture: pieces, their conservation checks and velocities.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/json_line.hpp"
#include "fracture/break_body.hpp"
#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/io_vtk.hpp"
#include "fracture_tool/body_input.hpp"
#include "fracture_tool/commands.hpp"

namespace fracture::tools {
namespace {

struct FractureOptions {
  FemMeshOptions mesh;
  std::string material, cut = "midpoint", out, share = "stiffness";
  double toughness = 0;
  double strength = -1;  // < 0: the material's
  double length = -1;    // < 0: the material's
  std::vector<double> point, impulse, velocity;
  std::uint64_t seed = 1;
  int max_points = 256;
};

// Relative errors of the conservation laws the fracture must keep.
struct Balance {
  double volume = 0, linear = 0, angular = 0, energy = 0;
  bool surfaces_closed = true;
  double min_piece_volume = 0;
};

Balance check_balance(const PreparedBody<double>& body, const RigidMotion<double>& motion, const FractureResult<double>& r) {
  Balance b;
  const auto& parent = body.mass;
  double volume = 0, kinetic = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), l = Eigen::Vector3d::Zero();
  b.min_piece_volume = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    const auto& m = r.mass[i];
    volume += r.pieces[i].volume;
    b.min_piece_volume = std::min(b.min_piece_volume, r.pieces[i].volume);
    p += m.mass * r.linear_velocity[i];
    l += m.center.cross(m.mass * r.linear_velocity[i]) + m.inertia * r.angular_velocity[i];
    kinetic += 0.5 * m.mass * r.linear_velocity[i].squaredNorm() + 0.5 * r.angular_velocity[i].dot(m.inertia * r.angular_velocity[i]);
    const SurfaceReport s = check_surface(r.pieces[i].surface);
    b.surfaces_closed = b.surfaces_closed && s.closed() && s.manifold() && s.consistently_oriented() && s.volume > 0;
  }
  const Eigen::Vector3d p0 = parent.mass * motion.linear_velocity;
  const Eigen::Vector3d l0 = parent.center.cross(p0) + parent.inertia * motion.angular_velocity;
  const double k0 =
      0.5 * parent.mass * motion.linear_velocity.squaredNorm() + 0.5 * motion.angular_velocity.dot(parent.inertia * motion.angular_velocity);
  const double released = r.strain_energy - r.fracture_energy;
  // Momenta compared to the parent's (or to the momentum the crack impulses carry when it is at rest).
  double crack_scale = 0;
  for (size_t i = 0; i < r.pieces.size(); ++i) crack_scale += r.mass[i].mass * (r.linear_velocity[i] - motion.linear_velocity).norm();
  b.volume = std::abs(volume / parent.volume - 1);
  b.linear = (p - p0).norm() / std::max(p0.norm(), crack_scale);
  b.angular = (l - l0).norm() / std::max(l0.norm(), crack_scale * body.size);
  b.energy = std::abs(kinetic - k0 - released) / std::max(released, 1e-300);
  return b;
}

Status write_outputs(const std::string& dir, const FractureResult<double>& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{ErrorCode::InvalidArgument, "cannot create '" + dir + "': " + ec.message()};
  TetMesh<double> all;
  int nodes = 0, tets = 0;
  for (const auto& piece : r.pieces) nodes += piece.mesh.num_nodes(), tets += piece.mesh.num_tets();
  all.nodes.resize(nodes, 3);
  all.tets.resize(tets, 4);
  VtkField piece_id;
  piece_id.name = "piece";
  piece_id.ints.resize(tets, 1);
  nodes = tets = 0;
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    const auto& m = r.pieces[i].mesh;
    all.nodes.middleRows(nodes, m.num_nodes()) = m.nodes;
    all.tets.middleRows(tets, m.num_tets()) = m.tets.array() + nodes;
    piece_id.ints.middleRows(tets, m.num_tets()).setConstant(static_cast<int>(i));
    nodes += m.num_nodes();
    tets += m.num_tets();
    char name[64];
    std::snprintf(name, sizeof name, "piece_%04zu.obj", i);
    if (Status s = write_obj((std::filesystem::path(dir) / name).string(), r.pieces[i].surface); !s) return s;
  }
  return write_vtk((std::filesystem::path(dir) / "pieces.vtk").string(), all, {piece_id});
}

int run_fracture(const FractureOptions& o) {
  Result<Material> material = material_by_name(o.material);
  if (!material) return report_bad_input(material.error().message);
  FractureSettings settings;
  settings.toughness = o.toughness;
  settings.seed = o.seed;
  settings.max_points = o.max_points;
  settings.tensile_strength = o.strength;
  const Result<CutPlacement> cut = cut_placement_by_name(o.cut);
  if (!cut) return report_bad_input(cut.error().message);
  settings.cut = cut.value();
  if (o.toughness != 0 && !(o.toughness > 0 && std::isfinite(o.toughness))) return report_bad_input("--Gc must be a positive number of J/m^2");
  if (o.strength != -1 && !(o.strength >= 0 && std::isfinite(o.strength))) return report_bad_input("--strength must be a number of Pa >= 0");
  if (o.length != -1 && !(o.length >= 0 && std::isfinite(o.length))) return report_bad_input("--length must be a number of m >= 0");
  if (o.length != -1) material->length = o.length;

  Result<TetMesh<double>> mesh = load_body_mesh(o.mesh);
  if (!mesh) return report_bad_input(mesh.error().message);
  Result<PreparedBody<double>> body = prepare_body(mesh.value(), material.value());
  if (!body) return report_bad_input(body.error().message);

  BreakInput in;
  Contact c;
  c.point = Eigen::Vector3d(o.point[0], o.point[1], o.point[2]);
  c.impulse = Eigen::Vector3d(o.impulse[0], o.impulse[1], o.impulse[2]);
  in.impact.contacts = {c};
  if (!o.velocity.empty()) in.impact.body_velocity = Eigen::Vector3d(o.velocity[0], o.velocity[1], o.velocity[2]);
  // The pieces start from the body's motion just after the impulse, which acts at the contact
  // point projected onto the surface (as make_impact_load projects it).
  const Eigen::Vector3d projected = body->boundary.tree.closest(c.point).point;
  in.motion.center = body->mass.center;
  in.motion.linear_velocity = in.impact.body_velocity + c.impulse / body->mass.mass;
  in.motion.angular_velocity = body->mass.inertia.ldlt().solve((projected - body->mass.center).cross(c.impulse));

  BreakSettings bs;
  Result<ContactShare> share = contact_share_by_name(o.share);
  if (!share) return report_bad_input(share.error().message);
  bs.load.share = share.value();
  bs.cap_energy = false;  // the tool reports the solve's E_S as it is
  bs.fracture = settings;
  bs.collision_shapes = false;
  BreakScratch scratch;
  Result<BrokenBody> broken = break_body(body.value(), in, bs, scratch);
  if (!broken) return report_bad_input(broken.error().message);
  const double ms_solve = broken->ms.load + broken->ms.solve, ms_total = broken->ms.total;
  const FractureResult<double>& r = broken->result;

  if (!o.out.empty() && r.fractured)
    if (Status s = write_outputs(o.out, r); !s) return report_bad_input(s.error().message);

  const Balance b = r.fractured ? check_balance(body.value(), in.motion, r) : Balance{};
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(broken->hash));
  const double Gc = o.toughness > 0 ? o.toughness : material->toughness;
  std::printf("%s: %d tets, %s (Gc %.4g J/m^2); strain energy %.6g J, eta*E_S %.6g J\n", o.mesh.input.c_str(), body->num_tets(), o.material.c_str(),
              Gc, r.strain_energy, r.available_energy);
  if (!r.fractured) {
    std::printf("  no fracture: %s\n", r.reason.c_str());
  } else {
    std::printf("  %zu pieces from %d points (%d tets cut, %d small pieces merged); crack area %.6g m^2, fracture energy %.6g J\n", r.pieces.size(),
                r.points, r.split_tets, r.merged_pieces, r.crack_area, r.fracture_energy);
    std::printf(
        "  conservation (relative errors): volume %.2e, momentum %.2e, angular momentum %.2e, energy balance %.2e; "
        "surfaces %s\n",
        b.volume, b.linear, b.angular, b.energy, b.surfaces_closed ? "closed" : "NOT CLOSED");
    std::printf("  time: solve %.2f ms, points %.2f ms, split %.2f ms, pieces %.2f ms, velocity %.2f ms, total %.2f ms\n", ms_solve, r.ms_points,
                r.ms_split, r.ms_pieces, r.ms_velocity, ms_total);
    if (!o.out.empty()) std::printf("  wrote %zu piece OBJs and pieces.vtk to %s\n", r.pieces.size(), o.out.c_str());
  }
  JsonLine json;
  json.add("fractured", r.fractured).add("pieces", static_cast<int>(r.fractured ? r.pieces.size() : 1)).add("points", r.points);
  json.add("points_budget_reached", r.points_budget_reached);
  json.add("strain_energy", r.strain_energy).add("fracture_energy", r.fracture_energy);
  json.add("max_principal_stress", r.max_principal_stress);
  json.add("volume_rel_error", b.volume).add("linear_momentum_rel_error", b.linear).add("angular_momentum_rel_error", b.angular);
  json.add("energy_balance_rel_error", b.energy).add("all_surfaces_closed", b.surfaces_closed);
  if (r.fractured)
    json.add("min_piece_volume", b.min_piece_volume);
  else
    json.null("min_piece_volume");
  json.add("hash", std::string(hash));
  if (!r.fractured) json.add("reason", r.reason);
  json.raw("ms", JsonLine()
                     .add("solve", ms_solve)
                     .add("points", r.ms_points)
                     .add("split", r.ms_split)
                     .add("pieces", r.ms_pieces)
                     .add("velocity", r.ms_velocity)
                     .add("total", ms_total)
                     .str());
  std::printf("%s\n", json.str().c_str());
  return kOk;
}

}  // namespace

void add_fracture_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<FractureOptions>();
  CLI::App* cmd = app.add_subcommand("fracture", "One impact on a free body and the fracture it causes");
  cmd->add_option("mesh", o->mesh.input, "Tet mesh (.node/.ele, .msh, .vtk) or closed surface (.obj)")->required();
  cmd->add_option("--material", o->material, "Material preset: glass, porcelain, concrete, marble, ice, pmma")->required();
  cmd->add_option("--Gc", o->toughness, "Fracture toughness (J/m^2) instead of the material's");
  cmd->add_option("--point", o->point, "Contact point X Y Z (m); projected onto the nearest surface point")->expected(3)->required();
  cmd->add_option("--impulse", o->impulse, "Impulse on the body JX JY JZ (N s)")->expected(3)->required();
  cmd->add_option("--velocity", o->velocity, "Body velocity before the impact VX VY VZ (m/s)")->expected(3);
  cmd->add_option("--contact-share", o->share,
                  "stiffness (default: the ground under the body is flat, every surface node close to it touches) or engine (the contact as given)");
  cmd->add_option("--seed", o->seed, "Seed of the fracture points (default 1)");
  cmd->add_option("--cut", o->cut, "Cut placement: midpoint (default) or bisector");
  cmd->add_option("--strength", o->strength, "Tensile strength (Pa) instead of the material's; 0: energy criterion only");
  cmd->add_option("--length", o->length, "Material length (m) instead of the material's: the strength's averaging length and smallest contact patch");
  cmd->add_option("--max-points", o->max_points, "Budget of fracture points (default 256)");
  cmd->add_option("--out", o->out, "Write each piece as OBJ (crack faces in group 'crack') and pieces.vtk here");
  auto* target = cmd->add_option("--target-tets", o->mesh.target_tets, "OBJ input: approximate number of tets (default 10000)");
  auto* cell = cmd->add_option("--cell", o->mesh.cell, "OBJ input: lattice cell size in metres");
  target->excludes(cell);
  cmd->callback([o, &exit_code] { exit_code = run_fracture(*o); });
}

}  // namespace fracture::tools
