#include "drop.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include "energy_ledger.hpp"
#include "engine_scene.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/world/fracture_system.hpp"
#include "fracture/detail/fnv1a.hpp"

namespace drop {
namespace {

using fracture::BodyId;
using fracture::BodyState;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::min<double>(v.size() - 1, std::ceil(q * v.size()) - 1))];
}

}  // namespace

DropResult run_drop(const DropConfig& c) {
  DropResult r;
  std::unique_ptr<EngineScene> scene = make_scene(c.engine, 0.5, 0.0);
  if (!scene) {
    r.error = "engine '" + c.engine + "' is not built into this executable";
    return r;
  }
  fracture::World& world = scene->world();

  // The body, scaled to `size`, its lowest point at `height`.
  fracture::TriMesh<double> surface = c.surface;
  const Eigen::RowVector3d lo = surface.vertices.colwise().minCoeff(), hi = surface.vertices.colwise().maxCoeff();
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) {
    r.error = "the mesh is flat or empty";
    return r;
  }
  surface.vertices = (surface.vertices.rowwise() - 0.5 * (lo + hi)) * (c.size / extent);

  fracture::FractureSystemSettings settings;
  settings.max_pieces_per_event = c.max_pieces;
  settings.max_tets_per_body = std::max(c.tets, settings.max_tets_per_body);
  settings.worker_threads = c.threads;
  settings.executor = c.executor;
  settings.mesher = fracture::tetrahedralize_to;
  settings.load.share = c.contact_share;
  if (c.tune) c.tune(settings);
  fracture::FractureSystem system(world, settings);
  fracture::BreakableDesc desc;
  desc.surface = surface;
  desc.name = c.mesh_name;
  desc.material = c.material;
  desc.fracture.toughness = c.toughness;
  desc.fracture.seed = c.seed;
  desc.fracture.max_points = c.max_pieces;
  desc.fracture.speeds = c.speeds;
  desc.fracture.crack_energy = c.crack_energy;
  desc.target_tets = c.tets;
  desc.orientation = c.orientation.normalized();
  const Eigen::VectorXd z = (surface.vertices * desc.orientation.toRotationMatrix().transpose()).col(2);
  desc.position = Eigen::Vector3d(0, 0, c.height - z.minCoeff());
  auto t0 = std::chrono::steady_clock::now();
  fracture::Result<BodyId> body = system.add_body(desc);
  r.prepare_ms = ms_since(t0);
  if (!body) {
    r.error = body.error().message;
    return r;
  }
  r.tets = system.prepared_body(body.value()) ? system.prepared_body(body.value())->num_tets() : 0;
  const double body_mass = world.body_state(body.value())->mass;
  r.body_mass = body_mass;

  std::set<BodyId> family{body.value()};  // the body, or the pieces it became
  std::uint64_t hash = fracture::detail::kFnvOffset;
  EnergyLedger ledger;  // opened at the first fracture
  double step_ms = 0, world_ms = 0;
  std::vector<double> frame_ms;  // engine step + update(), per step
  r.pieces = 1;
  const int steps = static_cast<int>(std::ceil(c.seconds / c.dt - 1e-9));
  DropStep view;
  view.world = &world;
  view.body = body.value();
  view.surface = &desc.surface;
  view.world_from_rest = Eigen::Translation3d(desc.position) * desc.orientation;
  if (c.on_step) c.on_step(view);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    if (c.pace) std::this_thread::sleep_until(start + std::chrono::duration<double>(k * c.dt));
    std::map<BodyId, BodyState> before;  // the states FractureSystem sees (after the step)
    auto ts = std::chrono::steady_clock::now();
    scene->step(c.dt);
    const double engine_ms = ms_since(ts);
    step_ms += engine_ms;
    for (BodyId id : family)
      if (auto s = world.body_state(id)) before[id] = *s;
    const Energy before_swap = energy_of(world, family);
    const fracture::StepReport& report = system.update();
    r.max_update_ms = std::max(r.max_update_ms, report.ms);
    frame_ms.push_back(engine_ms + report.ms);
    for (const auto& b : report.budgets) r.budgets.push_back(b);
    r.unbroken += static_cast<int>(report.unbroken.size());
    for (const auto& u : report.unbroken)
      if (r.first_unbroken_reason.empty()) {
        r.first_unbroken_reason = u.reason + " (speed change " + std::to_string(u.speed_change) + " m/s)";
        if (r.events == 0) r.max_principal_stress = u.max_principal_stress;
      }
    for (const fracture::FractureEvent& e : report.events) {
      if (!family.count(e.parent)) continue;
      family.erase(e.parent);
      r.pieces += static_cast<int>(e.pieces.size()) - 1;
      for (const auto& p : e.pieces)
        if (p.id.valid()) family.insert(p.id), ++r.bodies_created;
      r.insert_latency_steps = std::max(r.insert_latency_steps, e.latency_steps);
      world_ms += e.ms.world;
      hash = fracture::detail::fnv1a_u64(hash, e.hash);
      r.fracture_ms += e.ms.total;
      r.ms_load += e.ms.load;
      r.ms_solve += e.ms.solve;
      r.ms_points += e.ms.points;
      r.ms_split += e.ms.split;
      r.ms_pieces += e.ms.pieces;
      r.ms_velocity += e.ms.velocity;
      r.ms_world += e.ms.world;
      r.ms_shapes += e.ms.shapes;
      r.collision_parts += e.collision_parts;
      r.event_depths.push_back(e.depth);
      r.event_ms.push_back(e.ms);
      r.event_pieces.push_back(static_cast<int>(e.pieces.size()));
      {  // SPEC §7: the swap adds E_S - E_F of kinetic energy, no more (dust takes its share out of the world)
        double pieces_ke = 0;
        for (const auto& p : e.pieces)
          if (auto s = world.body_state(p.id)) pieces_ke += fracture::kinetic_energy(*s);
        const double allowed = fracture::kinetic_energy(before.at(e.parent)) + e.strain_energy - e.fracture_energy;
        r.max_swap_energy_excess = std::max(r.max_swap_energy_excess, (pieces_ke - allowed) / std::max(allowed, 1e-30));
      }
      for (const auto& p : e.pieces) {
        r.max_piece_speed = std::max(r.max_piece_speed, p.linear_velocity.norm());
        r.piece_speeds.push_back({static_cast<double>(r.events + 1), p.mass, p.linear_velocity.norm()});
      }
      r.dissipated_energy += e.dissipated_energy;
      if (r.events++ == 0) {
        r.strain_energy = e.strain_energy;
        r.fracture_energy = e.fracture_energy;
        r.max_principal_stress = e.max_principal_stress;
        r.impact_speed_change = e.speed_change;
        const BodyState& parent = before.at(e.parent);
        double mass = 0;
        Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
        for (const auto& p : e.pieces)
          if (auto s = world.body_state(p.id)) {
            mass += s->mass;
            momentum += s->mass * s->linear_velocity;
          } else if (p.dust) {  // not simulated: as the event reports it
            mass += p.mass;
            momentum += p.mass * p.linear_velocity;
          }
        const Eigen::Vector3d parent_momentum = parent.mass * parent.linear_velocity;
        r.mass_rel_error = std::abs(mass - body_mass) / body_mass;
        r.momentum_rel_error = (momentum - parent_momentum).norm() / std::max(parent_momentum.norm(), 1e-30);
      }
    }
    if (c.on_step) {
      view.step = k;
      view.time = (k + 1) * c.dt;
      view.report = &report;
      c.on_step(view);
    }
    const Energy now = energy_of(world, family);
    if (!ledger.is_open()) {
      if (!report.events.empty()) ledger.open(now);  // the ratio is over the steps after the first fracture
      continue;
    }
    if (!report.events.empty()) ledger.credit_swap(before_swap, now);
    r.max_energy_ratio = std::max(r.max_energy_ratio, ledger.ratio(now, 0));
  }
  r.fractured = r.events > 0;
  for (BodyId id : family) r.bodies += world.body_state(id) ? 1 : 0;
  r.step_ms = steps > 0 ? step_ms / steps : 0;
  r.p99_step_ms = percentile(frame_ms, 0.99);
  r.max_step_ms = percentile(frame_ms, 1.0);
  r.world_us_per_piece = r.bodies_created > 0 ? 1000 * world_ms / r.bodies_created : 0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(r.fractured ? hash : 0));
  r.hash = buffer;
  return r;
}

}  // namespace drop
