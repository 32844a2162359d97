// bench_rain: a rain of breakable bodies on a real engine (Bullet, ODE), against the same rain of
// unbreakable bodies, as a 60 Hz game runs it (each step starts on its wall-clock time, so the
// fracture workers get the idle part of each frame). Measures, per engine:
//  1. the frame budget: engine step + FractureSystem::update() over every step (p99 and max);
//  2. the mean step of the breakable rain over the steps WITHOUT a fracture event against the
//     plain rigid rain over the same steps ("quiet ratio"), split into the engine's step (which the
//     debris makes slower by itself) and update(); with the default debris policy and without one
//     (every piece a full body, none removed);
//  3. the time of each fracture event (FractureEvent::ms: the workers' phases, and the simulation
//     thread's insertion and wait), median and max;
//  4. what preparing bodies costs the game thread: K bodies registered by their surface with a
//     mesher, synchronously (add_body blocks while meshing and factorizing) or with
//     prepare_on_worker (add_body only checks the surface and makes a stand-in rigid body; the
//     body becomes breakable some frames later).
//
// The unbreakable rain is the same rigid bodies (same hulls, mass, principal frame, pose) made with
// World::create_body and no FractureSystem at all: the game without fracture. A third rain
// registers the same bodies in a FractureSystem that never breaks (min_speed_change = inf): the
// system's bookkeeping alone.
//
// Usage: bench_rain [--engine bullet|ode|both] [--bodies 100] [--seconds 5] [--dt 1/60]
//                   [--repeat 3] [--csv FILE] [--steps-csv FILE] [--tets 1000] [--size 0.2]
//                   [--prepare-bodies 10] [--max-pieces 16] [--max-debris 1000] [--max-events 4]
//                   [--no-pace] [--seed 1]
// Timings are medians over --repeat runs; every run is the same deterministic scene. The last line
// is one JSON object, an object per engine. Not a test: it measures, never asserts.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "embedded_mesh.hpp"
#include "engine_scene.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/pieces/piece_shape.hpp"
#include "fracture/sampling/rng.hpp"
#include "fracture/world/detail/rest_frame.hpp"
#include "fracture/world/fracture_system.hpp"
#include "fracture/detail/fnv1a.hpp"
#include "fracture/detail/statistics.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using Vec3 = Eigen::Vector3d;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

using fracture::detail::median;
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::ceil(q * static_cast<double>(v.size())) - 1))];
}
double max_of(const std::vector<double>& v) { return v.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::max_element(v.begin(), v.end()); }
// Mean of v over the indices where keep[i] is true.
double mean_where(const std::vector<double>& v, const std::vector<char>& keep) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < v.size() && i < keep.size(); ++i)
    if (keep[i]) sum += v[i], ++n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// ---- the scene --------------------------------------------------------------------------------

// Where one body of the rain starts: a grid 0.6 m apart (bodies of 0.2 m do not meet in the air),
// heights spread over [2, 8] m by the golden-ratio sequence so neighbours differ and the landings
// spread over ~0.65 s (fall times 0.64 to 1.28 s), a random orientation so they land on
// different features.
struct Drop {
  Vec3 position;
  Eigen::Quaterniond orientation;
  std::uint64_t seed = 1;
};

std::vector<Drop> make_drops(int n, std::uint64_t seed) {
  std::vector<Drop> drops;
  fracture::Rng rng(seed);
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double spacing = 0.6;
  for (int i = 0; i < n; ++i) {
    Drop d;
    const double u = std::fmod(0.5 + i * 0.6180339887498949, 1.0);
    d.position = Vec3((i % side - 0.5 * (side - 1)) * spacing, (i / side - 0.5 * (side - 1)) * spacing, 2.0 + 6.0 * u);
    // Uniform random rotation (Shoemake).
    const double a = rng.uniform(), b = 2 * M_PI * rng.uniform(), c = 2 * M_PI * rng.uniform();
    d.orientation =
        Eigen::Quaterniond(std::sqrt(a) * std::cos(c), std::sqrt(1 - a) * std::sin(b), std::sqrt(1 - a) * std::cos(b), std::sqrt(a) * std::sin(c))
            .normalized();
    d.seed = seed * 1000 + static_cast<std::uint64_t>(i);
    drops.push_back(d);
  }
  return drops;
}

// The game's budgets: by default 16 pieces per event, 1000 live debris, 4 events per step; pieces
// under 0.1 m (bounding-box diagonal) never break again, nor do pieces of pieces (max_depth 2).
fracture::FractureSystemSettings game_settings(int max_pieces, int max_debris, int max_events) {
  fracture::FractureSystemSettings s;
  s.max_pieces_per_event = max_pieces;
  s.max_debris = max_debris;
  s.max_events_per_step = max_events;
  s.min_breakable_size = 0.1;
  s.max_depth = 2;
  s.mesher = fracture::tetrahedralize_to;
  return s;
}

fracture::BreakableDesc breakable(const Drop& d, const fracture::Material& material) {
  fracture::BreakableDesc desc;
  desc.material = material;
  desc.fracture.seed = d.seed;
  desc.position = d.position;
  desc.orientation = d.orientation;
  return desc;  // friction 0.5, restitution 0: RigidBodyDesc's defaults too
}

// The rigid body FractureSystem::add_body makes for a body registered by its tet mesh (the same
// piece_shape: hulls, mass, principal frame), for the unbreakable rain. main() checks both worlds
// agree on mass, inertia and position.
struct RigidTemplate {
  fracture::PieceShape shape;
  fracture::MassProperties<double> mass;
};

RigidTemplate rigid_template(fracture::TetMesh<double> mesh, const fracture::Material& material, const fracture::PieceShapeSettings& shapes) {
  RigidTemplate t;
  mesh.update_topology();
  t.mass = fracture::mass_properties(mesh, material.density);
  t.shape = fracture::piece_shape(mesh, t.mass, fracture::principal_frame<double>(t.mass.inertia), shapes);
  return t;
}

fracture::RigidBodyDesc rigid_desc(const RigidTemplate& t, const Drop& d) {
  fracture::RigidBodyDesc r;
  r.hulls = t.shape.hulls;
  r.parts = t.shape.clouds;
  r.mass = t.mass.mass;
  r.principal_inertia = t.shape.moments;
  const Eigen::Matrix3d R = d.orientation.toRotationMatrix();
  r.position = d.position + R * t.mass.center;
  r.orientation = Eigen::Quaterniond(R * t.shape.axes).normalized();
  return r;
}

// ---- the rain ---------------------------------------------------------------------------------

enum class Mode {
  Rigid,      // plain rigid bodies (World::create_body), no FractureSystem: the game without fracture
  Idle,       // the same bodies registered in a FractureSystem that never breaks (min_speed_change = inf)
  Breakable,  // the breakable rain
};

struct RainRun {
  std::vector<double> engine_ms, update_ms;  // per step
  std::vector<double> contacts;              // per step: contact events the World reported
  std::vector<double> debris;                // per step: live debris after update()
  std::vector<double> moving;                // per second: bodies moving faster than Bullet's sleeping thresholds
  std::vector<double> asleep;                // per second: bodies the engine has put to sleep
  std::vector<char> event;                   // per step: update() reported a fracture event
  std::vector<char> analysed;                // per step: an impact was analysed (load, solve) but broke nothing
  std::vector<fracture::FractureTimings> events;
  int events_depth1 = 0, pieces_created = 0, skipped_by_budget = 0, unbroken = 0;
  int bodies_end = 0, debris_end = 0, max_contacts = 0;
  double max_piece_speed = 0;  // fastest piece at insertion (m/s, world)
  double max_speed_ratio = 0;  // the largest (fastest piece of an event) / (its impact's speed change)
  double dissipated = 0;       // E_S - E_F the pieces did not receive, all events (J)
  std::map<std::string, int> unbroken_reasons;
  double register_ms = 0;                             // registering every body (ms)
  fracture::BodyState first;                          // the first body right after creation (consistency check)
  std::uint64_t hash = fracture::detail::kFnvOffset;  // of every event's pieces, in order
  std::string error;
};

// With `pace` every step starts on a dt wall-clock boundary, as in a 60 Hz game: the workers get
// the idle part of each frame, as a game gives it.
RainRun run_rain(const std::string& engine, Mode mode, const fracture::FractureSystemSettings& base, const std::vector<Drop>& drops,
                 const fracture::TetMesh<double>& mesh, const fracture::Material& material, int steps, double dt, bool pace) {
  RainRun r;
  std::unique_ptr<drop::EngineScene> scene = drop::make_scene(engine, 0.5, 0.0);
  if (!scene) return r.error = "engine '" + engine + "' is not built in", r;
  fracture::World& world = scene->world();
  fracture::PieceShapeSettings shapes = base.shapes;
  shapes.hull.margin = world.collision_margin();  // as FractureSystem does
  const RigidTemplate rigid = rigid_template(mesh, material, shapes);
  fracture::FractureSystemSettings settings = base;
  if (mode == Mode::Idle) settings.min_speed_change = std::numeric_limits<double>::infinity();
  std::unique_ptr<fracture::FractureSystem> system;
  if (mode != Mode::Rigid) system = std::make_unique<fracture::FractureSystem>(world, settings);

  const auto t0 = Clock::now();
  std::vector<fracture::BodyId> ids;
  for (const Drop& d : drops) {
    if (system) {
      fracture::BreakableDesc desc = breakable(d, material);
      desc.mesh = mesh;  // prepared (factorized) here, at registration
      fracture::Result<fracture::BodyId> id = system->add_body(desc);
      if (!id) return r.error = "add_body: " + id.error().message, r;
      ids.push_back(id.value());
    } else {
      const fracture::BodyId id = world.create_body(rigid_desc(rigid, d));
      if (!id.valid()) return r.error = "create_body refused a body", r;
      ids.push_back(id);
    }
  }
  r.register_ms = ms_since(t0);
  r.first = *world.body_state(ids.front());
  if (system && system->breakable_count() != static_cast<int>(drops.size())) return r.error = "not every body is breakable (budget?)", r;

  // The bodies of the scene (the rain, then its pieces), to count the moving ones once a second.
  std::set<fracture::BodyId> live(ids.begin(), ids.end());
  const int per_second = static_cast<int>(std::lround(1 / dt));
  auto count_moving = [&] {
    int n = 0, sleeping = 0;
    for (fracture::BodyId id : live)
      if (auto st = world.body_state(id)) {
        n += st->linear_velocity.norm() > 0.1 || st->angular_velocity.norm() > 1.0;
        sleeping += st->asleep;
      }
    r.moving.push_back(n);
    r.asleep.push_back(sleeping);
  };
  const auto frames = Clock::now();
  for (int k = 0; k < steps; ++k) {
    if (k > 0 && k % per_second == 0) count_moving();  // between steps, outside the timings
    if (pace) std::this_thread::sleep_until(frames + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(k * dt)));
    auto ts = Clock::now();
    scene->step(dt);
    r.engine_ms.push_back(ms_since(ts));
    r.contacts.push_back(static_cast<double>(world.contact_events().size));
    r.max_contacts = std::max(r.max_contacts, static_cast<int>(world.contact_events().size));
    if (!system) {
      world.clear_contact_events();  // nobody reads them; FractureSystem::update() clears them otherwise
      r.update_ms.push_back(0);
      r.event.push_back(0);
      r.analysed.push_back(0);
      continue;
    }
    ts = Clock::now();
    const fracture::StepReport& report = system->update();
    r.update_ms.push_back(ms_since(ts));
    r.event.push_back(!report.events.empty());
    r.debris.push_back(system->debris_count());
    r.analysed.push_back(!report.unbroken.empty());
    r.unbroken += static_cast<int>(report.unbroken.size());
    for (const auto& u : report.unbroken) ++r.unbroken_reasons[fracture::to_string(u.hold)];
    for (const fracture::BudgetReached& b : report.budgets)
      if (b.budget == fracture::Budget::EventsPerStep) ++r.skipped_by_budget;
    for (const fracture::FractureEvent& e : report.events) {
      r.events.push_back(e.ms);
      r.events_depth1 += e.depth > 0;
      r.pieces_created += static_cast<int>(e.pieces.size());
      live.erase(e.parent);
      double fastest = 0;
      for (const fracture::PieceBody& p : e.pieces) {
        if (p.id.valid()) live.insert(p.id);
        fastest = std::max(fastest, p.linear_velocity.norm());
      }
      r.max_piece_speed = std::max(r.max_piece_speed, fastest);
      r.max_speed_ratio = std::max(r.max_speed_ratio, fastest / std::max(e.speed_change, 1e-30));
      r.dissipated += e.dissipated_energy;
      r.hash = fracture::detail::fnv1a_u64(r.hash, e.hash);
    }
    for (const fracture::ReportedError& err : report.errors)
      std::fprintf(stderr, "  [%s] update error (%s): %s\n", engine.c_str(), fracture::to_string(err.code), err.message.c_str());
  }
  count_moving();
  if (system) {
    r.bodies_end = system->breakable_count();
    r.debris_end = system->debris_count();
  }
  return r;
}

// ---- preparation: synchronous against the worker ----------------------------------------------

struct PrepareRun {
  std::vector<double> add_ms;     // per add_body (ms): what the game thread stalls
  std::vector<double> step_ms;    // per step: engine + update (ms)
  std::vector<char> event;        // per step
  int steps_until_prepared = -1;  // steps until every body was prepared (-1: not within the run)
  double ms_until_prepared = 0;   // wall time from the first add_body until then
  int first_impact = -1;          // the first step with a fracture event or an unbroken impact
  int unprepared_hits = 0;        // impacts on a body still being prepared (it could not break)
  int events = 0;
  double surface_checks_ms = 0, surface_hull_ms = 0;  // one prepare_closed_surface; one create_body of the surface's hull
  std::string error;
};

// K bodies by their surface, meshed to `tets` by the mesher, dropped as the first K of the rain.
// With `pace` every step starts on a dt wall-clock boundary, as in a 60 Hz game: then "steps
// until prepared" are frames, and the worker gets the idle part of each frame as a game gives it.
PrepareRun run_prepare(const std::string& engine, bool worker, const fracture::FractureSystemSettings& base, const std::vector<Drop>& drops,
                       const fracture::TriMesh<double>& surface, int tets, const fracture::Material& material, int steps, double dt, bool pace) {
  PrepareRun r;
  std::unique_ptr<drop::EngineScene> scene = drop::make_scene(engine, 0.5, 0.0);
  if (!scene) return r.error = "engine '" + engine + "' is not built in", r;
  fracture::FractureSystemSettings settings = base;
  settings.prepare_on_worker = worker;
  fracture::FractureSystem system(scene->world(), settings);
  std::vector<fracture::BodyId> ids;
  const auto start = Clock::now();
  for (const Drop& d : drops) {
    fracture::BreakableDesc desc = breakable(d, material);
    desc.surface = surface;
    desc.target_tets = tets;
    const auto t0 = Clock::now();
    fracture::Result<fracture::BodyId> id = system.add_body(desc);
    r.add_ms.push_back(ms_since(t0));
    if (!id) return r.error = "add_body: " + id.error().message, r;
    ids.push_back(id.value());
  }
  // A body that broke is no longer breakable (is_prepared is false again), so count the reports.
  std::set<fracture::BodyId> prepared;
  for (fracture::BodyId id : ids)
    if (system.is_prepared(id)) prepared.insert(id);
  const auto frames = Clock::now();
  for (int k = 0; k < steps; ++k) {
    if (pace) std::this_thread::sleep_until(frames + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(k * dt)));
    const auto ts = Clock::now();
    scene->step(dt);
    const fracture::StepReport& report = system.update();
    r.step_ms.push_back(ms_since(ts));
    r.event.push_back(!report.events.empty());
    r.events += static_cast<int>(report.events.size());
    for (const auto& u : report.unbroken) r.unprepared_hits += u.hold == fracture::HoldReason::StillPreparing;
    if (r.first_impact < 0 && (!report.events.empty() || !report.unbroken.empty())) r.first_impact = k;
    prepared.insert(report.prepared.begin(), report.prepared.end());  // update() attaches finished jobs
    if (r.steps_until_prepared < 0 && prepared.size() == ids.size()) {
      r.steps_until_prepared = k + 1;
      r.ms_until_prepared = ms_since(start);
    }
  }
  system.wait_until_prepared();
  // What add_body does on the game thread with a worker, besides queueing: the surface checks, and
  // a rigid body from the hull of every surface vertex (until the tets exist).
  auto t0 = Clock::now();
  fracture::Result<fracture::TriMesh<double>> closed = fracture::prepare_closed_surface(surface, "surface");
  r.surface_checks_ms = ms_since(t0);
  if (closed) {
    fracture::RigidBodyDesc hull;
    hull.parts.emplace_back();
    for (int i = 0; i < closed->num_vertices(); ++i) hull.parts[0].push_back(closed->vertices.row(i).transpose());
    hull.mass = 1;
    hull.principal_inertia = Vec3(1, 1, 1);
    hull.position = Vec3(0, 0, 20);
    t0 = Clock::now();
    scene->world().create_body(hull);
    r.surface_hull_ms = ms_since(t0);
  }
  return r;
}

// ---- report -----------------------------------------------------------------------------------

struct EngineSummary {  // one engine, one repetition
  int steps = 0, event_steps = 0, events = 0, events_depth1 = 0, pieces = 0, debris_end = 0, skipped = 0, unbroken = 0, max_contacts = 0;
  std::uint64_t hash = 0;
  double rigid = 0, rigid_all = 0, idle = 0, idle_update = 0;  // mean step (ms)
  double broken = 0, broken_engine = 0, broken_update = 0;     // mean over steps without an event (ms)
  double broken_all = 0, event_step = 0;                       // all steps; steps with events (ms)
  double ratio = 0, ratio_system = 0, ratio_engine = 0, ratio_idle = 0, ratio_all = 0;
  double event_median = 0, event_max = 0;
  double ph_prepare = 0, ph_load = 0, ph_solve = 0, ph_points = 0, ph_split = 0, ph_pieces = 0, ph_velocity = 0, ph_world = 0, ph_shapes = 0;
  double ph_wait = 0;
  double max_piece_speed = 0, max_speed_ratio = 0, dissipated = 0;  // m/s, -, J
  // The frame budget: engine + update() over every step of the breakable rain (ms); the same rain
  // without a debris policy (every piece a full body, none removed).
  double p99_step = 0, max_step = 0, p99_step_off = 0, max_step_off = 0, quiet_ratio_off = 0;
  int debris_end_off = 0;
  double register_per_body = 0, rigid_register_per_body = 0;
  double sync_add_median = 0, sync_add_total = 0, sync_step = 0;
  double worker_add_median = 0, worker_add_total = 0, worker_step = 0, worker_ms_until = 0;
  double worker_steps_until = 0, worker_unprepared_hits = 0, sync_events = 0, worker_events = 0, prepare_window = 0;
  double ratio_overhead = 0, contacts_mean = 0;
  double update_bookkeeping = 0, update_analysed = 0, analysed_steps = 0;  // update() on quiet steps without / with an unbroken impact
  double surface_checks_ms = 0, surface_hull_ms = 0;                       // what a worker add_body still does on the game thread
  // Per second of simulated time, steps without an event: rigid step, breakable engine, update (ms);
  // live debris and moving bodies (rigid rain, breakable rain) at the end of the second.
  std::vector<double> sec_rigid, sec_engine, sec_update, sec_debris, sec_rigid_moving, sec_moving, sec_asleep;
};

// The fields, in CSV order: name and pointer (one table for the CSV header, rows and medians).
struct Field {
  const char* name;
  double EngineSummary::*d;
  int EngineSummary::*i;
};
const std::vector<Field>& fields() {
  using S = EngineSummary;
  static const std::vector<Field> f = {{"steps", nullptr, &S::steps},
                                       {"event_steps", nullptr, &S::event_steps},
                                       {"events", nullptr, &S::events},
                                       {"events_depth1", nullptr, &S::events_depth1},
                                       {"pieces_created", nullptr, &S::pieces},
                                       {"debris_end", nullptr, &S::debris_end},
                                       {"impacts_skipped_by_event_budget_steps", nullptr, &S::skipped},
                                       {"unbroken_impacts", nullptr, &S::unbroken},
                                       {"max_contact_events_per_step", nullptr, &S::max_contacts},
                                       {"rigid_step_ms", &S::rigid, nullptr},
                                       {"rigid_step_ms_all", &S::rigid_all, nullptr},
                                       {"idle_step_ms", &S::idle, nullptr},
                                       {"idle_update_ms", &S::idle_update, nullptr},
                                       {"broken_step_ms", &S::broken, nullptr},
                                       {"broken_engine_ms", &S::broken_engine, nullptr},
                                       {"broken_update_ms", &S::broken_update, nullptr},
                                       {"broken_step_ms_all", &S::broken_all, nullptr},
                                       {"event_step_ms", &S::event_step, nullptr},
                                       {"ratio", &S::ratio, nullptr},
                                       {"ratio_system_only", &S::ratio_system, nullptr},
                                       {"ratio_engine", &S::ratio_engine, nullptr},
                                       {"ratio_idle", &S::ratio_idle, nullptr},
                                       {"ratio_all_steps", &S::ratio_all, nullptr},
                                       {"event_ms_median", &S::event_median, nullptr},
                                       {"event_ms_max", &S::event_max, nullptr},
                                       {"event_prepare_ms", &S::ph_prepare, nullptr},
                                       {"event_load_ms", &S::ph_load, nullptr},
                                       {"event_solve_ms", &S::ph_solve, nullptr},
                                       {"event_points_ms", &S::ph_points, nullptr},
                                       {"event_split_ms", &S::ph_split, nullptr},
                                       {"event_pieces_ms", &S::ph_pieces, nullptr},
                                       {"event_velocity_ms", &S::ph_velocity, nullptr},
                                       {"event_world_ms", &S::ph_world, nullptr},
                                       {"event_shapes_ms", &S::ph_shapes, nullptr},
                                       {"event_wait_ms", &S::ph_wait, nullptr},
                                       {"p99_step_ms", &S::p99_step, nullptr},
                                       {"max_step_ms", &S::max_step, nullptr},
                                       {"p99_step_ms_no_policy", &S::p99_step_off, nullptr},
                                       {"max_step_ms_no_policy", &S::max_step_off, nullptr},
                                       {"quiet_ratio_no_policy", &S::quiet_ratio_off, nullptr},
                                       {"debris_end_no_policy", nullptr, &S::debris_end_off},
                                       {"register_ms_per_body", &S::register_per_body, nullptr},
                                       {"rigid_create_ms_per_body", &S::rigid_register_per_body, nullptr},
                                       {"sync_add_body_ms_median", &S::sync_add_median, nullptr},
                                       {"sync_add_body_ms_total", &S::sync_add_total, nullptr},
                                       {"sync_step_ms_same_steps", &S::sync_step, nullptr},
                                       {"worker_add_body_ms_median", &S::worker_add_median, nullptr},
                                       {"worker_add_body_ms_total", &S::worker_add_total, nullptr},
                                       {"worker_step_ms_while_preparing", &S::worker_step, nullptr},
                                       {"worker_steps_until_prepared", &S::worker_steps_until, nullptr},
                                       {"worker_ms_until_prepared", &S::worker_ms_until, nullptr},
                                       {"worker_unprepared_hits", &S::worker_unprepared_hits, nullptr},
                                       {"sync_events", &S::sync_events, nullptr},
                                       {"worker_events", &S::worker_events, nullptr},
                                       {"prepare_compare_steps", &S::prepare_window, nullptr},
                                       {"ratio_overhead", &S::ratio_overhead, nullptr},
                                       {"contact_events_per_quiet_step", &S::contacts_mean, nullptr},
                                       {"update_ms_bookkeeping_only", &S::update_bookkeeping, nullptr},
                                       {"update_ms_unbroken_impact_steps", &S::update_analysed, nullptr},
                                       {"unbroken_impact_steps", &S::analysed_steps, nullptr},
                                       {"surface_checks_ms", &S::surface_checks_ms, nullptr},
                                       {"surface_hull_body_ms", &S::surface_hull_ms, nullptr},
                                       {"max_piece_speed", &S::max_piece_speed, nullptr},
                                       {"max_piece_speed_ratio", &S::max_speed_ratio, nullptr},
                                       {"dissipated_energy", &S::dissipated, nullptr}};
  return f;
}
double value(const EngineSummary& s, const Field& f) { return f.d ? s.*(f.d) : s.*(f.i); }

EngineSummary median_of(const std::vector<EngineSummary>& runs) {
  EngineSummary m = runs.front();
  for (auto member : {&EngineSummary::sec_rigid, &EngineSummary::sec_engine, &EngineSummary::sec_update, &EngineSummary::sec_debris,
                      &EngineSummary::sec_rigid_moving, &EngineSummary::sec_moving, &EngineSummary::sec_asleep})
    for (size_t i = 0; i < (m.*member).size(); ++i) {
      std::vector<double> v;
      for (const EngineSummary& s : runs) v.push_back((s.*member)[i]);
      (m.*member)[i] = median(v);
    }
  for (const Field& f : fields()) {
    std::vector<double> v;
    for (const EngineSummary& s : runs) v.push_back(value(s, f));
    if (f.d)
      m.*(f.d) = median(v);
    else
      m.*(f.i) = static_cast<int>(std::lround(median(v)));
  }
  return m;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

double parse_dt(const std::string& s) {  // "0.01" or "1/60"
  const size_t slash = s.find('/');
  return slash == std::string::npos ? std::stod(s) : std::stod(s.substr(0, slash)) / std::stod(s.substr(slash + 1));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rain of breakable bodies: step time against unbreakable bodies, fracture events, worker preparation"};
  std::string engine_arg = "both", dt_arg = "1/60", csv, material_name = "glass";
  int bodies = 100, repeat = 3, tets = 1000, prepare_bodies = 10, max_pieces = 16, max_debris = 1000, max_events = 4;
  double seconds = 5, size = 0.2;
  std::uint64_t seed = 1;
  bool pace = true;
  app.add_option("--engine", engine_arg, "bullet, ode or both");
  app.add_option("--bodies", bodies, "Bodies in the rain");
  app.add_option("--seconds", seconds, "Simulated time of each run (s)");
  app.add_option("--dt", dt_arg, "Engine step (s), e.g. 1/60 or 0.01");
  app.add_option("--repeat", repeat, "Runs per engine (timings are medians)");
  app.add_option("--csv", csv, "Write one row per engine and run, and a median row, here");
  app.add_option("--tets", tets, "Target tets of each body");
  app.add_option("--size", size, "Largest extent of each body (m)");
  app.add_option("--material", material_name, "Material preset (glass, porcelain, ...)");
  app.add_option("--max-pieces", max_pieces, "Budget: pieces per fracture event");
  app.add_option("--max-debris", max_debris, "Budget: live debris");
  app.add_option("--max-events", max_events, "Budget: fracture events per step");
  app.add_option("--prepare-bodies", prepare_bodies, "Bodies of the synchronous/worker preparation comparison");
  app.add_flag("!--no-pace", pace, "Do not pace the steps to dt of wall time (a game's frame rate)");
  std::string steps_csv;
  fracture::DebrisSettings debris;
  app.add_option("--dust-size", debris.dust_size, "Debris policy: pieces under this size (m) are dust, not simulated");
  app.add_option("--small-size", debris.small_size, "Debris policy: pieces under this size (m) do not collide with each other");
  app.add_option("--sleep-removal", debris.remove_after_sleep, "Debris policy: debris asleep this long (s) is removed (0: never)");
  app.add_option("--lifetime", debris.max_lifetime, "Debris policy: debris older than this (s) is removed (0: never)");
  app.add_option("--steps-csv", steps_csv, "Write every step of the breakable rains here (engine, policy, run, step, ms, live debris)");
  app.add_option("--seed", seed, "Seed of the scene (orientations, fracture seeds)");
  CLI11_PARSE(app, argc, argv);

  double dt = 0;
  try {
    dt = parse_dt(dt_arg);
  } catch (...) {
  }
  if (!(dt > 0 && dt <= 0.1)) return std::fprintf(stderr, "--dt must be in (0, 0.1] s\n"), 2;
  if (bodies < 1 || repeat < 1 || tets < 100 || prepare_bodies < 1 || !(seconds > 0) || !(size > 0) || max_pieces < 2 || max_debris < 0 ||
      max_events < 1)
    return std::fprintf(stderr, "bad arguments\n"), 2;
  std::vector<std::string> engines = engine_arg == "both" ? drop::available_engines() : std::vector<std::string>{engine_arg};
  fracture::Result<fracture::Material> material = fracture::material_by_name(material_name);
  if (!material) return std::fprintf(stderr, "%s\n", material.error().message.c_str()), 2;

  // The body: spot scaled to `size`, meshed once; every breakable body of the rain reuses the mesh.
  fracture::Result<fracture::TriMesh<double>> parsed = fracture::parse_obj(drop::kEmbeddedSpotObj, "embedded spot.obj");
  if (!parsed) return std::fprintf(stderr, "%s\n", parsed.error().message.c_str()), 2;
  fracture::TriMesh<double> surface = parsed.value();
  const Eigen::RowVector3d lo = surface.vertices.colwise().minCoeff(), hi = surface.vertices.colwise().maxCoeff();
  surface.vertices = (surface.vertices.rowwise() - 0.5 * (lo + hi)) * (size / (hi - lo).maxCoeff());
  fracture::TetrahedralizeSettings ts;
  ts.target_tets = tets;
  ts.measure = false;
  fracture::Result<fracture::TetMesh<double>> mesh = fracture::tetrahedralize(surface, ts);
  if (!mesh) return std::fprintf(stderr, "%s\n", mesh.error().message.c_str()), 2;
  fracture::FractureSystemSettings base = game_settings(max_pieces, max_debris, max_events);
  base.debris = debris;
  const RigidTemplate rigid = rigid_template(mesh.value(), material.value(), base.shapes);  // for the report (margin 0)
  // The same rain without a debris policy: every piece a full body that collides with all, none removed.
  fracture::FractureSystemSettings no_policy = base;
  no_policy.debris = fracture::DebrisSettings::keep_all();
  const std::vector<Drop> drops = make_drops(bodies, seed);
  const std::vector<Drop> prepare_drops(drops.begin(), drops.begin() + std::min(prepare_bodies, bodies));
  const int steps = static_cast<int>(std::ceil(seconds / dt - 1e-9));

#ifdef NDEBUG
  const char* build = "Release (NDEBUG)";
#else
  const char* build = "Debug (asserts on)";
#endif
  std::printf("bench_rain: %s, %u hardware threads, %s build\n", cpu_model().c_str(), std::thread::hardware_concurrency(), build);
  std::printf(
      "scene: %d x spot %.3g m of %s (%d tets, %.3g kg, %zu convex parts) from 2-8 m, 0.6 m apart; %d steps of %.4g s (%.3g s); "
      "budgets %d pieces/event, %d debris, %d events/step, min breakable 0.1 m, depth 2; %d run(s), medians\n",
      bodies, size, material_name.c_str(), mesh->num_tets(), rigid.mass.mass, static_cast<size_t>(rigid.shape.parts), steps, dt, steps * dt,
      max_pieces, max_debris, max_events, repeat);
  std::printf("preparation: %d bodies by their surface, mesher to %d tets; steps %s\n\n", static_cast<int>(prepare_drops.size()), tets,
              pace ? "paced to dt of wall time (a 60 Hz game's frames)" : "unpaced");
  std::printf(
      "fracture pipeline on %d worker thread(s) (FractureSystemSettings::worker_threads %d); pieces enter %d steps after "
      "their impact; debris policy: dust under %.3g m removed, small debris under %.3g m, removed after %.3g s asleep\n\n",
      base.worker_threads < 0 ? static_cast<int>(std::thread::hardware_concurrency()) : base.worker_threads, base.worker_threads,
      base.insert_delay_steps, base.debris.dust_size, base.debris.small_size, base.debris.remove_after_sleep);
  std::fflush(stdout);

  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "engine,run,bodies,max_pieces,max_debris,max_events";
    for (const Field& f : fields()) out << ',' << f.name;
    out << '\n';
  }
  auto write_row = [&](const std::string& engine, const std::string& run, const EngineSummary& s) {
    if (!out) return;
    out << engine << ',' << run << ',' << bodies << ',' << max_pieces << ',' << max_debris << ',' << max_events;
    for (const Field& f : fields()) out << ',' << value(s, f);
    out << '\n';
  };

  struct EngineRuns {
    std::vector<EngineSummary> runs;
    std::vector<double> all_event_ms;
    std::map<std::string, int> unbroken_reasons;  // of the first run
  };
  std::map<std::string, EngineRuns> by_engine;
  // A discarded rigid rain first: the first run in a process pays for page faults and cold caches.
  for (const std::string& engine : engines) run_rain(engine, Mode::Rigid, base, drops, mesh.value(), material.value(), steps, dt, false);
  std::ofstream step_rows;
  if (!steps_csv.empty()) {
    step_rows.open(steps_csv);
    step_rows << "engine,policy,run,step,step_ms,engine_ms,update_ms,debris,event\n";
  }
  auto write_steps = [&](const std::string& engine, const char* policy, int run, const RainRun& r) {
    if (!step_rows) return;
    for (size_t k = 0; k < r.engine_ms.size(); ++k)
      step_rows << engine << ',' << policy << ',' << run << ',' << k << ',' << r.engine_ms[k] + r.update_ms[k] << ',' << r.engine_ms[k] << ','
                << r.update_ms[k] << ',' << r.debris[k] << ',' << int(r.event[k]) << '\n';
  };
  // The engines take turns in each repetition, so a change of the machine's load weighs on both.
  for (int run = 0; run < repeat; ++run)
    for (const std::string& engine : engines) {
      std::vector<EngineSummary>& runs = by_engine[engine].runs;
      std::vector<double>& all_event_ms = by_engine[engine].all_event_ms;
      std::map<std::string, int>& unbroken_reasons = by_engine[engine].unbroken_reasons;
      // The three rains one after the other, so they share the machine's state of the moment.
      const RainRun rigid_run = run_rain(engine, Mode::Rigid, base, drops, mesh.value(), material.value(), steps, dt, pace);
      const RainRun idle_run = run_rain(engine, Mode::Idle, base, drops, mesh.value(), material.value(), steps, dt, pace);
      const RainRun broken_run = run_rain(engine, Mode::Breakable, base, drops, mesh.value(), material.value(), steps, dt, pace);
      const RainRun off_run = run_rain(engine, Mode::Breakable, no_policy, drops, mesh.value(), material.value(), steps, dt, pace);
      write_steps(engine, "default", run + 1, broken_run);
      write_steps(engine, "none", run + 1, off_run);
      for (const RainRun* r : {&rigid_run, &idle_run, &broken_run, &off_run})
        if (!r->error.empty()) return std::fprintf(stderr, "%s: %s\n", engine.c_str(), r->error.c_str()), 2;
      if (run == 0) unbroken_reasons = broken_run.unbroken_reasons;
      if (run == 0) {  // the unbreakable rain must be the same bodies
        const fracture::BodyState &a = rigid_run.first, &b = broken_run.first;
        const double dm = std::abs(a.mass - b.mass) / b.mass, dI = (a.principal_inertia - b.principal_inertia).norm() / b.principal_inertia.norm();
        const double dx = (a.position - b.position).norm();
        std::printf("[%s] unbreakable vs breakable body: mass %.1e, inertia %.1e (relative), position %.1e m apart\n", engine.c_str(), dm, dI, dx);
      }
      const PrepareRun sync = run_prepare(engine, false, base, prepare_drops, surface, tets, material.value(), steps, dt, pace);
      const PrepareRun work = run_prepare(engine, true, base, prepare_drops, surface, tets, material.value(), steps, dt, pace);
      if (!sync.error.empty() || !work.error.empty())
        return std::fprintf(stderr, "%s: %s%s\n", engine.c_str(), sync.error.c_str(), work.error.c_str()), 2;

      EngineSummary s;
      const RainRun& b = broken_run;
      std::vector<char> quiet(b.event.size()), all(b.event.size(), 1);
      for (size_t i = 0; i < quiet.size(); ++i) quiet[i] = !b.event[i];
      std::vector<char> loud = b.event;
      std::vector<double> b_total(b.engine_ms.size()), i_total(idle_run.engine_ms.size());
      for (size_t i = 0; i < b_total.size(); ++i) b_total[i] = b.engine_ms[i] + b.update_ms[i];
      for (size_t i = 0; i < i_total.size(); ++i) i_total[i] = idle_run.engine_ms[i] + idle_run.update_ms[i];
      s.steps = steps;
      s.event_steps = static_cast<int>(std::count(loud.begin(), loud.end(), 1));
      s.events = static_cast<int>(b.events.size());
      s.events_depth1 = b.events_depth1;
      s.pieces = b.pieces_created;
      s.debris_end = b.debris_end;
      s.max_piece_speed = b.max_piece_speed;
      s.max_speed_ratio = b.max_speed_ratio;
      s.dissipated = b.dissipated;
      s.skipped = b.skipped_by_budget;
      s.unbroken = b.unbroken;
      s.max_contacts = b.max_contacts;
      s.hash = b.hash;
      // The baselines over the same steps as the breakable rain's quiet ones (landings cost in both).
      s.rigid = mean_where(rigid_run.engine_ms, quiet);
      s.rigid_all = mean_where(rigid_run.engine_ms, all);
      s.idle = mean_where(i_total, quiet);
      s.idle_update = mean_where(idle_run.update_ms, quiet);
      s.broken = mean_where(b_total, quiet);
      s.broken_engine = mean_where(b.engine_ms, quiet);
      s.broken_update = mean_where(b.update_ms, quiet);
      s.broken_all = mean_where(b_total, all);
      s.event_step = mean_where(b_total, loud);
      s.ratio = s.broken / s.rigid;
      s.ratio_system = (s.rigid + s.broken_update) / s.rigid;
      s.ratio_overhead = s.broken / s.broken_engine;
      s.contacts_mean = mean_where(b.contacts, quiet);
      std::vector<char> bookkeeping(quiet.size()), analysed(quiet.size());
      for (size_t i = 0; i < quiet.size(); ++i) bookkeeping[i] = quiet[i] && !b.analysed[i], analysed[i] = quiet[i] && b.analysed[i];
      s.update_bookkeeping = mean_where(b.update_ms, bookkeeping);
      s.update_analysed = mean_where(b.update_ms, analysed);
      s.analysed_steps = static_cast<double>(std::count(analysed.begin(), analysed.end(), 1));
      s.surface_checks_ms = work.surface_checks_ms;
      s.surface_hull_ms = work.surface_hull_ms;
      const int per_second = static_cast<int>(std::lround(1 / dt));
      for (int first = 0; first < steps; first += per_second) {
        std::vector<char> in(quiet.size(), 0);
        for (int k = first; k < std::min(steps, first + per_second); ++k) in[static_cast<size_t>(k)] = quiet[static_cast<size_t>(k)];
        s.sec_rigid.push_back(mean_where(rigid_run.engine_ms, in));
        s.sec_engine.push_back(mean_where(b.engine_ms, in));
        s.sec_update.push_back(mean_where(b.update_ms, in));
        s.sec_debris.push_back(b.debris[static_cast<size_t>(std::min(steps, first + per_second) - 1)]);
        s.sec_rigid_moving.push_back(rigid_run.moving[s.sec_rigid_moving.size()]);
        s.sec_moving.push_back(b.moving[s.sec_moving.size()]);
        s.sec_asleep.push_back(b.asleep[s.sec_asleep.size()]);
      }
      s.p99_step = percentile(b_total, 0.99);
      s.max_step = max_of(b_total);
      {
        std::vector<double> off_total(off_run.engine_ms.size());
        std::vector<char> off_quiet(off_run.event.size());
        for (size_t i = 0; i < off_total.size(); ++i) off_total[i] = off_run.engine_ms[i] + off_run.update_ms[i], off_quiet[i] = !off_run.event[i];
        s.p99_step_off = percentile(off_total, 0.99);
        s.max_step_off = max_of(off_total);
        s.quiet_ratio_off = mean_where(off_total, off_quiet) / mean_where(rigid_run.engine_ms, off_quiet);
        s.debris_end_off = off_run.debris_end;
      }
      s.ratio_engine = s.broken_engine / s.rigid;
      s.ratio_idle = s.idle / s.rigid;
      s.ratio_all = s.broken_all / s.rigid_all;
      std::vector<double> total, prepare, load, solve, points, split, pieces, velocity, world, shapes, wait;
      for (const fracture::FractureTimings& t : b.events) {
        total.push_back(t.total), prepare.push_back(t.prepare), load.push_back(t.load), solve.push_back(t.solve);
        points.push_back(t.points), split.push_back(t.split), pieces.push_back(t.pieces), velocity.push_back(t.velocity);
        world.push_back(t.world), shapes.push_back(t.shapes), wait.push_back(t.wait);
        all_event_ms.push_back(t.total);
      }
      s.event_median = median(total);
      s.event_max = max_of(total);
      s.ph_prepare = median(prepare), s.ph_load = median(load), s.ph_solve = median(solve), s.ph_points = median(points);
      s.ph_split = median(split), s.ph_pieces = median(pieces), s.ph_velocity = median(velocity), s.ph_world = median(world);
      s.ph_shapes = median(shapes);
      s.ph_wait = median(wait);
      s.register_per_body = b.register_ms / bodies;
      s.rigid_register_per_body = rigid_run.register_ms / bodies;
      // Preparation: the worker's steps until every body was prepared, and the sync run's same steps.
      s.sync_add_median = median(sync.add_ms);
      s.sync_add_total = std::accumulate(sync.add_ms.begin(), sync.add_ms.end(), 0.0);
      s.worker_add_median = median(work.add_ms);
      s.worker_add_total = std::accumulate(work.add_ms.begin(), work.add_ms.end(), 0.0);
      s.worker_steps_until = work.steps_until_prepared;
      s.worker_ms_until = work.ms_until_prepared;
      // Same scene in both runs until the first landing: compare the steps before it (and before
      // the worker is done), so neither debris nor a landing weighs on one side only.
      int window = work.steps_until_prepared < 0 ? steps : work.steps_until_prepared;
      for (int first : {sync.first_impact, work.first_impact})
        if (first >= 0) window = std::min(window, first);
      std::vector<char> preparing(static_cast<size_t>(steps), 0);
      for (int k = 0; k < window; ++k) preparing[static_cast<size_t>(k)] = 1;
      s.prepare_window = window;
      s.worker_step = mean_where(work.step_ms, preparing);
      s.sync_step = mean_where(sync.step_ms, preparing);
      s.worker_unprepared_hits = work.unprepared_hits;
      s.sync_events = sync.events;
      s.worker_events = work.events;
      runs.push_back(s);
      write_row(engine, std::to_string(run + 1), s);
      std::printf(
          "[%s] run %d: %d events (%d of pieces) in %d of %d steps, %d pieces, hash %016llx; quiet step %.3f ms (engine %.3f + update %.3f) "
          "vs rigid %.3f ms: ratio %.2f; event median %.2f ms, max %.2f ms\n",
          engine.c_str(), run + 1, s.events, s.events_depth1, s.event_steps, steps, s.pieces, static_cast<unsigned long long>(s.hash), s.broken,
          s.broken_engine, s.broken_update, s.rigid, s.ratio, s.event_median, s.event_max);
      std::fflush(stdout);
    }
  for (const std::string& engine : engines) {
    const std::vector<EngineSummary>& runs = by_engine[engine].runs;
    const std::vector<double>& all_event_ms = by_engine[engine].all_event_ms;
    const std::map<std::string, int>& unbroken_reasons = by_engine[engine].unbroken_reasons;
    const EngineSummary m = median_of(runs);
    write_row(engine, "median", m);
    bool same = std::all_of(runs.begin(), runs.end(), [&](const EngineSummary& s) { return s.hash == runs.front().hash; });
    std::printf("\n== %s: %d bodies, %d steps, medians of %d run(s)%s ==\n", engine.c_str(), bodies, steps, repeat,
                same ? " (every run broke the same way: same hash)" : " (runs differ: hashes differ)");
    std::printf(
        "  fracture: %d events (%d of pieces) in %d steps with an event; %d pieces created, %d debris live at the end;\n"
        "            %d step(s) had impacts skipped by the events-per-step budget; %d impacts did not break\n",
        m.events, m.events_depth1, m.event_steps, m.pieces, m.debris_end, m.skipped, m.unbroken);
    for (const auto& [reason, n] : unbroken_reasons) std::printf("            not broken (run 1): %d x \"%s\"\n", n, reason.c_str());
    std::printf("  mean step over the %d steps without an event (ms):\n", m.steps - m.event_steps);
    std::printf("    rigid rain (no FractureSystem)          %8.3f\n", m.rigid);
    std::printf("    idle system (same bodies, never breaks) %8.3f  = engine + update %.3f   ratio %.2f\n", m.idle, m.idle_update, m.ratio_idle);
    std::printf("    breakable rain                          %8.3f  = engine %.3f + update %.3f\n", m.broken, m.broken_engine, m.broken_update);
    std::printf("    ratio breakable / rigid                 %8.2f  (target <= 2)\n", m.ratio);
    std::printf("      of which the engine with the debris   %8.2f  (engine step / rigid step)\n", m.ratio_engine);
    std::printf("      system only (rigid + update) / rigid  %8.2f  (without the debris' engine cost)\n", m.ratio_system);
    std::printf("      system overhead (engine + update) / engine, breakable rain  %.2f  (the debris in both)\n", m.ratio_overhead);
    std::printf("    contact events per step without an event: %.0f (max %d)\n", m.contacts_mean, m.max_contacts);
    std::printf(
        "    update() on those steps: %.3f ms with bookkeeping only; %.3f ms on the %d steps where an impact was analysed\n"
        "      (load + solve, lazy preparation of a piece) and broke nothing\n",
        m.update_bookkeeping, m.update_analysed, static_cast<int>(m.analysed_steps));
    std::printf(
        "    by second of simulated time (steps without an event; debris and moving bodies at the end of the second,\n"
        "    moving: faster than 0.1 m/s or 1 rad/s; asleep: as the engine says):\n      %-8s %10s %10s %10s %7s %7s %14s %14s %8s\n",
        "second", "rigid ms", "engine ms", "update ms", "ratio", "debris", "rigid moving", "broken moving", "asleep");
    for (size_t i = 0; i < m.sec_rigid.size(); ++i)
      std::printf("      %-8s %10.3f %10.3f %10.3f %7.2f %7.0f %14.0f %14.0f %8.0f\n", (std::to_string(i) + "-" + std::to_string(i + 1)).c_str(),
                  m.sec_rigid[i], m.sec_engine[i], m.sec_update[i], (m.sec_engine[i] + m.sec_update[i]) / m.sec_rigid[i], m.sec_debris[i],
                  m.sec_rigid_moving[i], m.sec_moving[i], m.sec_asleep[i]);
    std::printf("    all steps, events included: %.3f ms vs rigid %.3f ms, ratio %.2f; steps with events: %.3f ms\n", m.broken_all, m.rigid_all,
                m.ratio_all, m.event_step);
    std::printf(
        "  per event (ms): median %.2f, max %.2f (max over all runs %.2f); phase medians: prepare %.2f, load %.2f, solve %.2f, "
        "points %.2f, split %.2f, pieces %.2f, velocity %.2f, shapes %.2f (workers); world %.2f, wait %.2f (simulation thread)\n",
        m.event_median, m.event_max, max_of(all_event_ms), m.ph_prepare, m.ph_load, m.ph_solve, m.ph_points, m.ph_split, m.ph_pieces, m.ph_velocity,
        m.ph_shapes, m.ph_world, m.ph_wait);
    std::printf(
        "  frame budget, engine + update() over all %d steps: p99 %.2f ms, max %.2f ms (targets 16.7, 33); without a debris\n"
        "    policy: p99 %.2f ms, max %.2f ms, quiet steps %.2f x the rigid rain's, %d debris live at the end\n",
        m.steps, m.p99_step, m.max_step, m.p99_step_off, m.max_step_off, m.quiet_ratio_off, m.debris_end_off);
    std::printf("  registration by tet mesh (prepared at add_body): %.2f ms per body; a plain rigid body %.2f ms\n", m.register_per_body,
                m.rigid_register_per_body);
    std::printf("  preparation of %d bodies by their surface (mesher + factorization):\n", static_cast<int>(prepare_drops.size()));
    std::printf("    synchronous: add_body stalls %.2f ms per body (median), %.1f ms for all; they broke %d time(s)\n", m.sync_add_median,
                m.sync_add_total, static_cast<int>(m.sync_events));
    std::printf(
        "    worker:      add_body %.3f ms per body (median), %.2f ms for all; every body prepared after %d steps (%.0f ms);\n"
        "                 mean step while preparing %.3f ms vs %.3f ms synchronous (the %d steps before the first landing);\n"
        "                 %d impact(s) on a body not yet prepared (it stays whole); they broke %d time(s)\n",
        m.worker_add_median, m.worker_add_total, static_cast<int>(m.worker_steps_until), m.worker_ms_until, m.worker_step, m.sync_step,
        static_cast<int>(m.prepare_window), static_cast<int>(m.worker_unprepared_hits), static_cast<int>(m.worker_events));
    std::printf(
        "                 a worker add_body still runs, on the game thread: the surface checks %.2f ms and the engine's body from\n"
        "                 the hull of the %d surface vertices %.2f ms\n",
        m.surface_checks_ms, static_cast<int>(surface.num_vertices()), m.surface_hull_ms);
    std::printf("\n");
    std::fflush(stdout);
  }
  // The last line: one JSON object per engine (medians over the runs).
  std::string json = "{";
  for (const std::string& engine : engines) {
    const EngineSummary m = median_of(by_engine[engine].runs);
    char buffer[1024];
    std::snprintf(buffer, sizeof buffer,
                  "%s\"%s\": {\"p99_step_ms\": %.4g, \"max_step_ms\": %.4g, \"quiet_ratio\": %.4g, \"quiet_step_ms\": %.4g, "
                  "\"rigid_step_ms\": %.4g, \"events\": %d, \"pieces\": %d, \"debris_end\": %d, \"event_ms_median\": %.4g, "
                  "\"event_ms_max\": %.4g, \"world_ms_median\": %.4g, \"wait_ms_median\": %.4g, \"no_policy\": {\"p99_step_ms\": %.4g, "
                  "\"max_step_ms\": %.4g, \"quiet_ratio\": %.4g, \"debris_end\": %d}, \"max_piece_speed\": %.4g, "
                  "\"max_piece_speed_ratio\": %.4g, \"dissipated_energy\": %.4g, \"runs\": %d}",
                  json.size() > 1 ? ", " : "", engine.c_str(), m.p99_step, m.max_step, m.ratio, m.broken, m.rigid, m.events, m.pieces, m.debris_end,
                  m.event_median, m.event_max, m.ph_world, m.ph_wait, m.p99_step_off, m.max_step_off, m.quiet_ratio_off, m.debris_end_off,
                  m.max_piece_speed, m.max_speed_ratio, m.dissipated, static_cast<int>(by_engine[engine].runs.size()));
    json += buffer;
  }
  std::printf("%s}\n", json.c_str());
  return 0;
}
