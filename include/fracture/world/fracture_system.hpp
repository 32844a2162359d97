#pragma once
// FractureSystem: breakable bodies in an engine's world (SPEC §0, §8). It runs between engine
// steps: after each step it reads the contact impulses the World reports, decides which are
// impacts, runs load -> solve -> energy cap -> fracture on the bodies that were hit, and swaps
// each broken body for its pieces. It only sequences the core's stages; it talks to the engine
// only through World.
//
// Threading: construct, add bodies and call update() on the thread that steps the engine. With
// prepare_on_worker, meshing and factorizing run on one background thread that never touches the
// World; a body stays an unbreakable rigid body until its preparation is done, so the moment it
// becomes breakable depends on the machine (call wait_until_prepared() for repeatable runs).

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/detail/timing.hpp"
#include "fracture/energy/cap_strain_energy.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/fracture_body.hpp"
#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/pieces/convex_parts.hpp"
#include "fracture/pieces/principal_frame.hpp"
#include "fracture/result.hpp"
#include "fracture/world/detail/rest_frame.hpp"
#include "fracture/world/detail/worker_thread.hpp"
#include "fracture/world/fracture_report.hpp"
#include "fracture/world/world.hpp"

namespace fracture {

/// Turns a closed surface into a tet mesh of about `target_tets` tets (for bodies registered by
/// their surface). fracture/mesh/tetrahedralize.hpp's tetrahedralize() is the usual one (needs
/// the fracture::openvdb component): [](const TriMesh<double>& s, int n) { TetrahedralizeSettings
/// t; t.target_tets = n; t.measure = false; return tetrahedralize(s, t); }. Runs on the worker
/// thread when prepare_on_worker is set, so it must be re-entrant.
using Mesher = std::function<Result<TetMesh<double>>(const TriMesh<double>& surface, int target_tets)>;

/// A breakable body to add. Give `mesh` (a tet mesh) or `surface` (a closed surface, meshed by
/// FractureSystemSettings::mesher). Coordinates of either are the body's rest frame (m).
struct BreakableDesc {
  TetMesh<double> mesh;
  TriMesh<double> surface;
  Material material;                  ///< SI (see material_by_name for presets)
  FractureSettings fracture;          ///< per event; its seed is mixed with the event number
  int target_tets = 0;                ///< surface input: tets to mesh with; 0: chosen from the scene's tet budget by size
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< where the rest frame's origin is in the world (m)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< rest frame -> world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< of the centre of mass (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< (rad/s)
  double friction = 0.5;     ///< (dimensionless)
  double restitution = 0.0;  ///< (dimensionless)
  std::string name = "body"; ///< for error messages (e.g. the file the surface came from)
};

/// How the system decides and what it may spend. Every budget, when reached, is reported in
/// StepReport::budgets.
struct FractureSystemSettings {
  // --- impact decision ---
  /// An impact needs a speed change |sum J| / m of at least this (m/s) ...
  double min_speed_change = 0.5;
  /// ... and of at least this many times what resting contact gives in the step, |g| dt (so a body
  /// resting on the ground never breaks, whatever the step size).
  double resting_factor = 8;
  /// Material of bodies the system does not know (the user's ground, props): nullopt = rigid.
  /// FractureSystem::set_material gives one body its own.
  std::optional<Material> default_other_material;
  bool cap_energy = true;  ///< SPEC §3: E_S never exceeds this body's share of the kinetic energy the collision removed
  int max_contacts = 16;   ///< contact points per impact (the strongest; weaker ones join their nearest)
  /// (s) the steps of one impact are gathered until a step without one, or for this long at most:
  /// an engine may spread a collision over several steps (ODE's soft contacts, small steps).
  double max_impact_duration = 0.05;
  ImpactLoadSettings load;
  /// Linear by default: contacts are taken into the body's rest frame, so no rigid rotation
  /// reaches the solve. No equilibrium residual: nothing here reads it (a force pass per impact).
  SolveSettings solve = [] {
    SolveSettings s;
    s.compute_residual = false;
    return s;
  }();
  PrepareSettings prepare; ///< solver backend of the factorization
  // --- budgets ---
  int max_events_per_step = 4;    ///< fracture events per update (the strongest impacts first)
  int max_pieces_per_event = 64;  ///< caps FractureSettings::max_points
  int max_debris = 2000;          ///< live pieces created by the system
  int max_depth = 2;              ///< pieces of depth >= max_depth never break again (registered bodies: depth 0)
  double min_breakable_size = 0.1;  ///< (m) bounding-box diagonal: smaller pieces are plain rigid bodies
  long long tet_budget = 300000;    ///< prepared tets over the whole scene
  int max_tets_per_body = 20000;    ///< surface input: the most tets one body gets from the budget
  int min_tets_per_body = 1000;     ///< surface input: below this share the body stays unbreakable
  ConvexPartsSettings parts;        ///< collision parts of bodies and pieces
  // --- preparation ---
  bool prepare_on_worker = false;  ///< mesh and factorize registered bodies on a background thread
  Mesher mesher;                   ///< for bodies given by their surface
};

class FractureSystem {
 public:
  FractureSystem(World& world, FractureSystemSettings settings = {}) : world_(world), settings_(std::move(settings)) {
    if (settings_.prepare_on_worker) worker_ = std::make_unique<detail::WorkerThread>();
  }
  FractureSystem(const FractureSystem&) = delete;
  FractureSystem& operator=(const FractureSystem&) = delete;
  ~FractureSystem() { worker_.reset(); }  // joins before the jobs' owners go

  /// Adds a breakable body: creates its rigid body in the World now and prepares it (now, or on
  /// the worker). Errors: bad material or fracture settings, a surface without a mesher, the
  /// mesher's and prepare_body's errors (synchronous preparation), a body the World refused.
  Result<BodyId> add_body(const BreakableDesc& desc);

  /// Runs after each engine step: see the header comment. Never throws.
  const StepReport& update() noexcept;

  /// Blocks until every queued preparation has finished (they become breakable at the next update()).
  void wait_until_prepared() {
    if (worker_) worker_->wait_idle();
  }
  /// The material of a body the system did not create (for the contact load of impacts against it).
  void set_material(BodyId id, const Material& m) { materials_[id] = m; }

  bool is_breakable(BodyId id) const { return bodies_.count(id) != 0; }
  bool is_prepared(BodyId id) const {
    auto it = bodies_.find(id);
    return it != bodies_.end() && it->second.prepared != nullptr;
  }
  int breakable_count() const { return static_cast<int>(bodies_.size()); }
  int debris_count() const { return static_cast<int>(debris_.size()); }
  long long prepared_tets() const { return prepared_tets_; }
  /// The prepared body behind a breakable body (nullptr until prepared).
  const PreparedBody<double>* prepared_body(BodyId id) const {
    auto it = bodies_.find(id);
    return it == bodies_.end() ? nullptr : it->second.prepared.get();
  }
  const FractureSystemSettings& settings() const { return settings_; }
  const StepReport& last_report() const { return report_; }

 private:
  struct PrepareJob {
    std::atomic<bool> done{false};
    Result<PreparedBody<double>> result = Error{ErrorCode::InternalError, "not run"};
  };
  struct Breakable {
    std::shared_ptr<PreparedBody<double>> prepared;  // null until prepared
    std::shared_ptr<PrepareJob> job;                 // a preparation on the worker
    TetMesh<double> lazy_mesh;                       // a piece's mesh, prepared when first hit hard
    Material material;
    FractureSettings fracture;
    detail::RestFrame frame;
    int depth = 0;
    double friction = 0.5, restitution = 0;  // passed on to the pieces
    std::uint64_t group = 0;                 // sibling group of a piece (0: a registered body)
    long long tets = 0;  // counted in prepared_tets_ once prepared
  };
  // An impact: the contacts of the consecutive steps in which a body was hit harder than resting
  // contact (an engine may spread one collision over several steps).
  struct Candidate {
    BodyId body, other;
    double other_inverse_mass = 0;
    double other_impulse = -1;      // |impulse| of the strongest contact with `other`
    std::vector<Contact> contacts;  // of the strongest step, rest frame of the body: impulse received, normal into it
    double peak = 0;                // |impulse| of that step (N s)
    Eigen::Vector3d impulse = Eigen::Vector3d::Zero();       // total, world (N s)
    Eigen::Vector3d point_sum = Eigen::Vector3d::Zero();     // world points weighted by |impulse|
    double weight = 0;
    Eigen::Vector3d v0 = Eigen::Vector3d::Zero(), w0 = Eigen::Vector3d::Zero();  // before the first step, world
    Eigen::Vector3d other_v0 = Eigen::Vector3d::Zero();
    double duration = 0;  // (s) of the steps so far
    bool hit_this_step = false;
    double speed_change = 0;
  };

  BodyId create_rigid(const TetMesh<double>* mesh, const std::vector<Eigen::Vector3d>* hull_points, const MassProperties<double>& mass,
                      const detail::RestFrame& frame, const Eigen::Matrix3d& rest_to_world, const Eigen::Vector3d& world_center,
                      const Eigen::Vector3d& v, const Eigen::Vector3d& w, double friction, double restitution, std::uint64_t group);
  int target_tets_for(double volume) const;
  template <class Work>
  std::shared_ptr<PrepareJob> post_job(Work&& work);
  Status attach(Breakable& b, Result<PreparedBody<double>>&& prepared);
  void collect_candidates(std::vector<Candidate>& out);
  void process(Candidate& c);
  std::optional<Material> material_of(BodyId id) const;

  World& world_;
  FractureSystemSettings settings_;
  std::map<BodyId, Breakable> bodies_;
  std::map<BodyId, Material> materials_;
  std::set<BodyId> debris_;
  std::map<BodyId, Candidate> pending_;  // impacts still going on
  long long prepared_tets_ = 0;
  double registered_volume_ = 0;  // (m^3) of all registered bodies, for the budget share
  std::uint64_t events_ = 0, groups_ = 0;
  int last_parts_ = 1;    // convex parts of the last body created
  double parts_ms_ = 0;   // time in convex_parts since the last reset (ms)
  std::vector<std::string> pending_budgets_, pending_errors_, pending_warnings_;
  FractureScratch<double> scratch_;  // fracture_body's temporaries, kept between events (update() runs on one thread)
  StepReport report_;
  std::unique_ptr<detail::WorkerThread> worker_;  // last: joined first
};

// ------------------------------------------------------------------------------------------
// Definitions: here, or compiled once in fracture::compiled (detail/compiled_lib.hpp).
#if FRACTURE_SYSTEM_DEFINITIONS

namespace detail {
// A per-event seed: the body's seed and the event number, spread by the generator.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t event) { return Rng(seed ^ (0x9e3779b97f4a7c15ULL * (event + 1))).next(); }
}  // namespace detail

FRACTURE_INLINE int FractureSystem::target_tets_for(double volume) const {
  const double share = registered_volume_ > 0 ? volume / registered_volume_ : 1.0;
  const double by_budget = static_cast<double>(settings_.tet_budget) * share;
  return static_cast<int>(std::min<double>(settings_.max_tets_per_body, by_budget));
}

FRACTURE_INLINE BodyId FractureSystem::create_rigid(const TetMesh<double>* mesh, const std::vector<Eigen::Vector3d>* hull_points,
                                                    const MassProperties<double>& mass, const detail::RestFrame& frame,
                                                    const Eigen::Matrix3d& rest_to_world, const Eigen::Vector3d& world_center,
                                                    const Eigen::Vector3d& v, const Eigen::Vector3d& w, double friction, double restitution,
                                                    std::uint64_t group) {
  RigidBodyDesc d;
  auto to_body = [&](const std::vector<Eigen::Vector3d>& rest_points) {
    std::vector<Eigen::Vector3d> points;
    points.reserve(rest_points.size());
    for (const auto& X : rest_points) points.push_back(frame.to_body(X));
    return points;
  };
  if (mesh) {
    const auto t0 = std::chrono::steady_clock::now();
    const ConvexParts<double> parts = convex_parts(*mesh, settings_.parts);
    parts_ms_ += detail::elapsed_ms(t0);
    for (const auto& p : parts.points) d.parts.push_back(to_body(p));
    last_parts_ = static_cast<int>(parts.points.size());
  } else if (hull_points) {
    d.parts.push_back(to_body(*hull_points));
  }
  d.mass = mass.mass;
  d.principal_inertia = frame.moments;
  d.position = world_center;
  d.orientation = Eigen::Quaterniond(rest_to_world * frame.axes).normalized();
  d.linear_velocity = v;
  d.angular_velocity = w;
  d.friction = friction;
  d.restitution = restitution;
  d.sibling_group = group;
  return world_.create_body(d);
}

FRACTURE_INLINE Result<BodyId> FractureSystem::add_body(const BreakableDesc& desc) {
  if (Status s = validate_material(desc.material); !s) return s.error();
  if (!(desc.fracture.toughness >= 0) || !std::isfinite(desc.fracture.toughness))
    return Error{ErrorCode::InvalidArgument, "add_body: fracture.toughness Gc = " + std::to_string(desc.fracture.toughness) +
                                                 " must be finite and > 0 (J/m^2), or 0 for the material's"};
  const double Gc = desc.fracture.toughness > 0 ? desc.fracture.toughness : desc.material.toughness;
  if (!(Gc > 0) || !std::isfinite(Gc)) return Error{ErrorCode::InvalidArgument, "add_body: toughness Gc must be positive and finite"};
  if (!(desc.fracture.eta > 0 && desc.fracture.eta < 1)) return Error{ErrorCode::InvalidArgument, "add_body: eta must lie in (0, 1)"};
  if (!desc.position.allFinite() || !desc.orientation.coeffs().allFinite() || !desc.linear_velocity.allFinite() ||
      !desc.angular_velocity.allFinite())
    return Error{ErrorCode::NonFiniteValue, "add_body: the pose or velocity contains NaN or Inf"};
  if (std::abs(desc.orientation.norm() - 1) > 1e-6) return Error{ErrorCode::InvalidArgument, "add_body: orientation must be a unit quaternion"};
  const bool from_surface = desc.mesh.num_tets() == 0;
  if (from_surface && desc.surface.num_faces() == 0) return Error{ErrorCode::InvalidArgument, "add_body: give a tet mesh or a closed surface"};
  if (from_surface && !settings_.mesher)
    return Error{ErrorCode::InvalidArgument, "add_body: a surface needs FractureSystemSettings::mesher (see fracture/mesh/tetrahedralize.hpp)"};

  Breakable b;
  b.material = desc.material;
  b.fracture = desc.fracture;
  b.friction = desc.friction;
  b.restitution = desc.restitution;
  const Eigen::Matrix3d rest_to_world = desc.orientation.toRotationMatrix();
  auto create = [&](const TetMesh<double>* mesh, const std::vector<Eigen::Vector3d>* hull, const MassProperties<double>& mass) {
    b.frame = detail::RestFrame::from(mass);
    return create_rigid(mesh, hull, mass, b.frame, rest_to_world, desc.position + rest_to_world * mass.center, desc.linear_velocity,
                        desc.angular_velocity, desc.friction, desc.restitution, 0);
  };
  const PrepareSettings prepare = settings_.prepare;
  const Material material = desc.material;

  TetMesh<double> mesh;
  if (from_surface) {
    Result<TriMesh<double>> closed = prepare_closed_surface(desc.surface, desc.name);
    if (!closed) return closed.error();
    const MassProperties<double> mass = surface_mass_properties(closed.value(), desc.material.density);
    if (!(mass.volume > 0) || !mass.inertia.allFinite()) return Error{ErrorCode::FlatSurface, "add_body: the surface encloses no volume"};
    registered_volume_ += mass.volume;
    const int target = desc.target_tets > 0 ? desc.target_tets : target_tets_for(mass.volume);
    if (target < settings_.min_tets_per_body || worker_) {
      // The rigid body exists before its tets: the hull of the surface, the surface's exact mass.
      std::vector<Eigen::Vector3d> hull(static_cast<size_t>(closed->num_vertices()));
      for (int i = 0; i < closed->num_vertices(); ++i) hull[static_cast<size_t>(i)] = closed->vertices.row(i).transpose();
      const BodyId body = create(nullptr, &hull, mass);
      if (!body.valid()) return Error{ErrorCode::InvalidArgument, "add_body: the World refused the rigid body"};
      if (target < settings_.min_tets_per_body) {
        pending_budgets_.push_back("tet budget: a body left unbreakable (its share would be " + std::to_string(target) + " tets, under " +
                                   std::to_string(settings_.min_tets_per_body) + ")");
        return body;
      }
      const Mesher mesher = settings_.mesher;
      b.job = post_job([surface = std::move(closed.value()), mesher, prepare, material, mass, target]() -> Result<PreparedBody<double>> {
        Result<TetMesh<double>> meshed = mesher(surface, target);
        if (!meshed) return meshed.error();
        // Agree with the rigid body: the same centre of mass and mass (the mesher's volume error
        // is a percent or two), so the pieces conserve the body's momentum exactly.
        TetMesh<double> m = std::move(meshed.value());
        const MassProperties<double> tets = mass_properties(m, material.density);
        m.nodes.rowwise() += (mass.center - tets.center).transpose();
        Material scaled = material;
        scaled.density *= mass.mass / tets.mass;
        return prepare_body(m, scaled, prepare);
      });
      bodies_[body] = std::move(b);
      return body;
    }
    Result<TetMesh<double>> meshed = settings_.mesher(closed.value(), target);
    if (!meshed) return meshed.error();
    mesh = std::move(meshed.value());
  } else {
    mesh = desc.mesh;
    if (mesh.update_topology() != 0) return Error{ErrorCode::NonManifold, "add_body: faces shared by more than two tets"};
    registered_volume_ += mass_properties(mesh, 1.0).volume;
  }

  const MassProperties<double> mass = mass_properties(mesh, desc.material.density);
  if (!(mass.volume > 0) || !mass.inertia.allFinite()) return Error{ErrorCode::DegenerateElement, "add_body: the mesh has no volume"};
  const BodyId body = create(&mesh, nullptr, mass);
  if (!body.valid()) return Error{ErrorCode::InvalidArgument, "add_body: the World refused the rigid body"};
  if (worker_) {
    b.job = post_job([mesh, prepare, material]() { return prepare_body(mesh, material, prepare); });
  } else if (Status s = attach(b, prepare_body(mesh, desc.material, settings_.prepare)); !s) {
    if (s.error().code != ErrorCode::BudgetExceeded) {
      world_.destroy_body(body);
      return Error{s.error().code, "add_body: " + s.error().message};
    }
    pending_budgets_.push_back(s.error().message);
    return body;  // a plain rigid body
  }
  bodies_[body] = std::move(b);
  return body;
}

template <class Work>
std::shared_ptr<FractureSystem::PrepareJob> FractureSystem::post_job(Work&& work) {
  auto job = std::make_shared<PrepareJob>();
  worker_->post([job, work = std::forward<Work>(work)]() mutable {
    job->result = work();
    job->done = true;
  });
  return job;
}

// Makes `b` breakable with its prepared body, within the scene's tet budget.
FRACTURE_INLINE Status FractureSystem::attach(Breakable& b, Result<PreparedBody<double>>&& prepared) {
  if (!prepared) return Error{prepared.error().code, "preparation failed, the body stays unbreakable: " + prepared.error().message};
  const long long tets = prepared->num_tets();
  if (prepared_tets_ + tets > settings_.tet_budget)
    return Error{ErrorCode::BudgetExceeded, "tet budget: " + std::to_string(prepared_tets_) + " + " + std::to_string(tets) + " > " +
                                                std::to_string(settings_.tet_budget) + " prepared tets; the body stays unbreakable"};
  prepared_tets_ += tets;
  b.tets = tets;
  b.prepared = std::make_shared<PreparedBody<double>>(std::move(prepared.value()));
  if (b.group == 0)  // a piece inherits its body's material: its body already warned
    for (const std::string& w : b.prepared->warnings) pending_warnings_.push_back(w);
  return {};
}

// Where a failed preparation is reported.
inline void report_preparation(const Status& s, std::vector<std::string>& budgets, std::vector<std::string>& errors) {
  if (s) return;
  (s.error().code == ErrorCode::BudgetExceeded ? budgets : errors).push_back(s.error().message);
}

FRACTURE_INLINE std::optional<Material> FractureSystem::material_of(BodyId id) const {
  if (auto it = bodies_.find(id); it != bodies_.end()) return it->second.material;
  if (auto it = materials_.find(id); it != materials_.end()) return it->second;
  return settings_.default_other_material;
}

FRACTURE_INLINE void FractureSystem::collect_candidates(std::vector<Candidate>& out) {
  using Vec3 = Eigen::Vector3d;
  const ContactEvents events = world_.contact_events();
  report_.contact_events = static_cast<int>(events.size);
  // This step's contacts per breakable body (world frame).
  struct Hit {
    std::vector<Contact> contacts;
    Vec3 impulse = Vec3::Zero();
    BodyId other;
    double other_inverse_mass = 0, other_impulse = -1;
  };
  std::map<BodyId, Hit> hits;
  int last_step = 0;
  auto add = [&](BodyId body, BodyId other, double other_inverse_mass, const Vec3& point, const Vec3& normal, const Vec3& impulse) {
    Hit& h = hits[body];
    Contact k;
    k.point = point;
    k.normal = normal;
    k.impulse = impulse;
    h.contacts.push_back(k);
    h.impulse += impulse;
    if (impulse.norm() > h.other_impulse) {
      h.other_impulse = impulse.norm();
      h.other = other;
      h.other_inverse_mass = other_inverse_mass;
    }
  };
  int bad_events = 0;
  std::string first_bad;
  for (const ContactEvent& e : events) {
    // An engine's NaN/Inf (or a negative inverse mass) never reaches the load: the event is
    // dropped and, when it touches a breakable body, reported.
    auto inverse_mass_ok = [](double w) { return w >= 0 && std::isfinite(w); };
    const char* bad = !e.impulse.allFinite() ? "impulse" : !e.point.allFinite() ? "point" : !e.normal.allFinite() ? "normal"
                      : !inverse_mass_ok(e.inverse_mass_a) || !inverse_mass_ok(e.inverse_mass_b) ? "inverse mass" : nullptr;
    if (bad) {
      if ((bodies_.count(e.a) || bodies_.count(e.b)) && bad_events++ == 0)
        first_bad = std::string(bad) + " of a contact between bodies " + std::to_string(e.a.index) + " and " + std::to_string(e.b.index);
      continue;
    }
    last_step = std::max(last_step, e.step);
    if (bodies_.count(e.a)) add(e.a, e.b, e.inverse_mass_b, e.point, e.normal, e.impulse);
    if (bodies_.count(e.b)) add(e.b, e.a, e.inverse_mass_a, e.point, -e.normal, -e.impulse);
  }
  if (bad_events > 0)
    report_.errors.push_back("contact events: " + std::to_string(bad_events) +
                             " with a NaN/Inf value (or a negative inverse mass) from the engine ignored; first: the " + first_bad);
  const double step = world_.step_size() * (last_step + 1);
  const double resting = settings_.resting_factor * world_.gravity().norm() * step;

  for (auto& [id, h] : hits) {
    auto b = bodies_.find(id);
    const std::optional<BodyState> s = world_.body_state(id);
    if (b == bodies_.end() || !s || !(s->mass > 0) || !std::isfinite(s->mass)) continue;
    if (h.impulse.norm() / s->mass < resting) continue;  // resting contact, not an impact
    auto [it, fresh] = pending_.try_emplace(id);
    Candidate& c = it->second;
    const Eigen::Matrix3d Rb = s->orientation.toRotationMatrix();
    const Eigen::Matrix3d R = b->second.frame.rest_to_world(*s);
    if (fresh) {
      // The velocities before this step's impulses.
      const Eigen::Matrix3d Iw_inv = Rb * s->principal_inertia.cwiseInverse().asDiagonal() * Rb.transpose();
      Vec3 L = Vec3::Zero();
      for (const Contact& k : h.contacts) L += (k.point - s->position).cross(k.impulse);
      c.body = id;
      c.v0 = s->linear_velocity - h.impulse / s->mass;
      c.w0 = s->angular_velocity - Iw_inv * L;
      if (h.other_inverse_mass > 0) {  // the other body received -impulse
        const std::optional<BodyState> o = h.other.valid() ? world_.body_state(h.other) : std::nullopt;
        c.other_v0 = (o ? o->linear_velocity : Vec3::Zero()) + h.impulse * h.other_inverse_mass;
      }
    }
    // The load keeps the contacts of the strongest step (where the body struck; later steps may
    // find it rolling onto other points), scaled to the whole impact's impulse at the end.
    if (h.impulse.norm() > c.peak) {
      c.peak = h.impulse.norm();
      c.contacts.clear();
      for (const Contact& k : h.contacts) {
        Contact r;
        r.point = b->second.frame.to_rest(k.point, *s);
        r.normal = R.transpose() * k.normal;
        r.impulse = R.transpose() * k.impulse;
        c.contacts.push_back(r);
      }
    }
    for (const Contact& k : h.contacts) {
      c.point_sum += k.point * k.impulse.norm();
      c.weight += k.impulse.norm();
    }
    c.impulse += h.impulse;
    if (h.other_impulse > c.other_impulse) {
      c.other_impulse = h.other_impulse;
      c.other = h.other;
      c.other_inverse_mass = h.other_inverse_mass;
    }
    c.duration += step;
    c.hit_this_step = true;
  }
  // An impact is over at the first step without a hit (or when it has lasted long enough).
  for (auto it = pending_.begin(); it != pending_.end();) {
    Candidate& c = it->second;
    if (c.hit_this_step && c.duration < settings_.max_impact_duration && bodies_.count(it->first)) {
      c.hit_this_step = false;
      ++it;
      continue;
    }
    const std::optional<BodyState> s = world_.body_state(it->first);
    if (s && bodies_.count(it->first) && s->mass > 0 && std::isfinite(s->mass)) {
      c.speed_change = c.impulse.norm() / s->mass;
      if (c.peak > 0)
        for (Contact& k : c.contacts) k.impulse *= c.impulse.norm() / c.peak;
      if (c.speed_change >= settings_.min_speed_change) out.push_back(std::move(c));
    }
    it = pending_.erase(it);
  }
  // The strongest impacts first; ties broken by id, so the order is reproducible.
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.speed_change != b.speed_change ? a.speed_change > b.speed_change : a.body < b.body;
  });
}

FRACTURE_INLINE const StepReport& FractureSystem::update() noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  report_ = StepReport{};
  try {
    // Preparations that finished on the worker.
    for (auto& [id, b] : bodies_)
      if (b.job && b.job->done) {
        report_preparation(attach(b, std::move(b.job->result)), report_.budgets, report_.errors);
        b.job.reset();
        if (b.prepared) report_.prepared.push_back(id);
      }
    // Bodies the user removed, and debris that is gone.
    for (auto it = bodies_.begin(); it != bodies_.end();)
      if (!world_.body_state(it->first)) {
        prepared_tets_ -= it->second.prepared ? it->second.tets : 0;
        it = bodies_.erase(it);
      } else {
        ++it;
      }
    for (auto it = debris_.begin(); it != debris_.end();) it = world_.body_state(*it) ? std::next(it) : debris_.erase(it);

    std::vector<Candidate> candidates;
    collect_candidates(candidates);
    report_.impacts = static_cast<int>(candidates.size());
    int events = 0;
    for (Candidate& c : candidates) {
      if (events >= settings_.max_events_per_step) {
        report_.budgets.push_back("events per step: " + std::to_string(settings_.max_events_per_step) + " reached, " +
                                  std::to_string(candidates.size() - static_cast<size_t>(events)) + " impacts skipped");
        break;
      }
      const size_t before = report_.events.size();
      process(c);
      if (report_.events.size() > before) ++events;
    }
  } catch (const std::exception& e) {
    report_.errors.push_back(std::string("update: ") + e.what());
  } catch (...) {
    report_.errors.push_back("update: unknown exception");
  }
  world_.clear_contact_events();
  for (auto& m : pending_budgets_) report_.budgets.push_back(std::move(m));
  for (auto& m : pending_errors_) report_.errors.push_back(std::move(m));
  for (auto& m : pending_warnings_) report_.warnings.push_back(std::move(m));
  pending_budgets_.clear();
  pending_errors_.clear();
  pending_warnings_.clear();
  report_.ms = detail::elapsed_ms(t0);
  return report_;
}

FRACTURE_INLINE void FractureSystem::process(Candidate& c) {
  using Vec3 = Eigen::Vector3d;
  auto found = bodies_.find(c.body);
  Breakable& b = found->second;
  FractureEvent event;
  const auto t0 = std::chrono::steady_clock::now();
  auto tp = t0;
  // No room for two more pieces: nothing to compute.
  const int room = settings_.max_debris - static_cast<int>(debris_.size()) + (b.depth > 0 ? 1 : 0);
  if (std::min(room, settings_.max_pieces_per_event) < 2) {
    report_.unbroken.push_back({c.body, c.speed_change, 0, "debris budget reached"});
    report_.budgets.push_back("debris: " + std::to_string(settings_.max_debris) + " live pieces; an impact was not evaluated");
    return;
  }
  if (!b.prepared) {
    if (b.job) {
      report_.unbroken.push_back({c.body, c.speed_change, 0, "still being prepared"});
      return;
    }
    if (b.lazy_mesh.num_tets() == 0) return;  // its preparation failed before: unbreakable
    // A piece hit hard for the first time: prepare it now (it is small).
    b.lazy_mesh.update_topology();
    const Status s = attach(b, prepare_body(b.lazy_mesh, b.material, settings_.prepare));
    b.lazy_mesh = TetMesh<double>();
    report_preparation(s, report_.budgets, report_.errors);
    if (!s) return;
    event.ms.prepare = detail::lap_ms(tp);
  }
  const PreparedBody<double>& body = *b.prepared;
  const std::optional<BodyState> state = world_.body_state(c.body);
  if (!state) return;

  // Keep the strongest contacts; a weaker one joins its nearest kept contact (total impulse kept).
  std::vector<Contact>& k = c.contacts;
  std::stable_sort(k.begin(), k.end(), [](const Contact& x, const Contact& y) { return x.impulse.norm() > y.impulse.norm(); });
  const size_t keep = static_cast<size_t>(std::max(1, settings_.max_contacts));
  for (size_t i = keep; i < k.size(); ++i) {
    size_t nearest = 0;
    for (size_t j = 1; j < keep; ++j)
      if ((k[j].point - k[i].point).squaredNorm() < (k[nearest].point - k[i].point).squaredNorm()) nearest = j;
    k[nearest].impulse += k[i].impulse;
  }
  if (k.size() > keep) k.resize(keep);

  // The kinetic energy the collision removed (world frame), this body's and the other's.
  const Eigen::Matrix3d Rb = state->orientation.toRotationMatrix();
  auto ke = [&](const Vec3& v, const Vec3& w) {
    const Vec3 wb = Rb.transpose() * w;
    return 0.5 * state->mass * v.squaredNorm() + 0.5 * wb.dot(state->principal_inertia.cwiseProduct(wb));
  };
  const double own_loss = ke(c.v0, c.w0) - ke(state->linear_velocity, state->angular_velocity);
  double other_loss = 0;
  if (c.other_inverse_mass > 0) {
    const std::optional<BodyState> o = c.other.valid() ? world_.body_state(c.other) : std::nullopt;
    const Vec3 v_now = o ? o->linear_velocity : Vec3(c.other_v0 - c.impulse * c.other_inverse_mass);
    other_loss = 0.5 / c.other_inverse_mass * (c.other_v0.squaredNorm() - v_now.squaredNorm());
  }
  // The strain energy is shared by the two bodies as their compliances (1 - nu^2) / E (Hertz).
  const std::optional<Material> other_material = material_of(c.other);
  const double mine = (1 - b.material.poisson_ratio * b.material.poisson_ratio) / b.material.youngs_modulus;
  const double theirs = other_material ? (1 - other_material->poisson_ratio * other_material->poisson_ratio) / other_material->youngs_modulus : 0;
  const double removed = (own_loss + other_loss) * mine / (mine + theirs);

  // The impact in the body's rest frame.
  const Eigen::Matrix3d R = b.frame.rest_to_world(*state);
  ImpactInput in;
  in.contacts = k;
  if (c.weight > 0) event.impact_point = c.point_sum / c.weight;
  in.body_velocity = R.transpose() * (c.v0 - c.other_v0);
  in.body_angular_velocity = R.transpose() * c.w0;
  in.other_mass = c.other_inverse_mass > 0 ? 1 / c.other_inverse_mass : std::numeric_limits<double>::infinity();
  in.other_material = other_material;

  Result<ImpactLoad<double>> load = make_impact_load(body, in, settings_.load);
  if (!load) {
    report_.errors.push_back("impact load: " + load.error().message);
    return;
  }
  event.ms.load = detail::lap_ms(tp);
  Result<ImpactSolution<double>> solution = solve_impact(body, load->load, settings_.solve);
  if (!solution) {
    report_.errors.push_back("solve: " + solution.error().message);
    return;
  }
  Result<StrainEnergy<double>> energy = strain_energy(body, solution.value());
  if (!energy) {
    report_.errors.push_back("strain energy: " + energy.error().message);
    return;
  }
  event.ms.solve = detail::lap_ms(tp);
  event.strain_energy_uncapped = energy->total;
  event.kinetic_energy_removed = removed;
  if (settings_.cap_energy) apply_energy_cap(cap_strain_energy(energy->total, removed), energy.value());
  event.strain_energy = energy->total;
  for (const ContactPatch& p : load->patches) event.contact_time = std::max(event.contact_time, p.contact_time);

  // Budgets on the pieces of this event: the points are capped; a concave body can give more
  // pieces than points (a region that falls apart), so a result over the budget is redone with
  // proportionally fewer points.
  FractureSettings fs = b.fracture;
  event.seed = fs.seed = detail::mix_seed(b.fracture.seed, events_);
  const int limit = std::min(settings_.max_pieces_per_event, room);
  if (limit < fs.max_points) {
    fs.max_points = limit;
    report_.budgets.push_back(limit == room ? "debris: " + std::to_string(settings_.max_debris) + " live pieces; this event may add " +
                                                  std::to_string(std::max(room, 0))
                                            : "pieces per event: " + std::to_string(limit));
  }
  if (fs.max_points < 2) {
    report_.unbroken.push_back({c.body, c.speed_change, event.strain_energy, "debris budget reached"});
    return;
  }
  RigidMotion<double> motion;
  motion.center = body.mass.center;
  motion.linear_velocity = R.transpose() * state->linear_velocity;
  motion.angular_velocity = R.transpose() * state->angular_velocity;
  Result<FractureResult<double>> fractured = Error{ErrorCode::InternalError, "not run"};
  for (int attempt = 0; attempt < 4; ++attempt) {
    fractured = fracture_body(body.mesh, energy.value(), body.material, motion, fs, scratch_);
    if (!fractured || !fractured->fractured || static_cast<int>(fractured->pieces.size()) <= limit) break;
    fs.max_points = std::max(2, fs.max_points * limit / static_cast<int>(fractured->pieces.size()) - 1);
  }
  if (!fractured) {
    report_.errors.push_back("fracture: " + fractured.error().message);
    return;
  }
  if (fractured->fractured && static_cast<int>(fractured->pieces.size()) > limit) {
    report_.budgets.push_back("pieces: " + std::to_string(fractured->pieces.size()) + " pieces over the limit of " + std::to_string(limit) +
                              "; the body stays whole");
    report_.unbroken.push_back({c.body, c.speed_change, event.strain_energy, "piece budget"});
    return;
  }
  if (!fractured->fractured) {
    report_.unbroken.push_back({c.body, c.speed_change, event.strain_energy, fractured->reason});
    return;
  }
  ++events_;
  FractureResult<double>& r = fractured.value();
  event.ms.points = r.ms_points;
  event.ms.split = r.ms_split;
  event.ms.pieces = r.ms_pieces;
  event.ms.velocity = r.ms_velocity;
  tp = std::chrono::steady_clock::now();

  // Swap the body for its pieces.
  event.parent = c.body;
  event.depth = b.depth;
  event.impulse = c.impulse;
  event.speed_change = c.speed_change;
  event.fracture_energy = r.fracture_energy;
  event.points = r.points;
  event.points_budget_reached = r.points_budget_reached;
  event.hash = hash_pieces(r);
  const Breakable parent = std::move(b);
  bodies_.erase(found);
  prepared_tets_ -= parent.tets;
  debris_.erase(c.body);
  world_.destroy_body(c.body);
  // A piece that breaks again gives its pieces its own group: they then also ignore the siblings
  // of their parent that they overlap at creation, instead of being pushed out of them.
  const std::uint64_t group = parent.group != 0 ? parent.group : ++groups_;
  parts_ms_ = 0;
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    Piece<double>& piece = r.pieces[i];
    detail::RestFrame frame;
    frame.center = r.mass[i].center;
    frame.axes = r.principal[i].axes;
    frame.moments = r.principal[i].moments.cwiseMax(1e-12 * r.principal[i].moments.maxCoeff());
    const Vec3 center = state->position + R * (frame.center - parent.frame.center);
    const BodyId id = create_rigid(&piece.mesh, nullptr, r.mass[i], frame, R, center, R * r.linear_velocity[i], R * r.angular_velocity[i],
                                   parent.friction, parent.restitution, group);
    if (!id.valid()) {
      report_.errors.push_back("the World refused piece " + std::to_string(i));
      continue;
    }
    debris_.insert(id);
    event.collision_parts += last_parts_;
    PieceBody pb;
    pb.id = id;
    pb.body_from_rest = frame.body_from_rest();
    const double size = (piece.mesh.nodes.colwise().maxCoeff() - piece.mesh.nodes.colwise().minCoeff()).norm();
    pb.breakable = parent.depth + 1 < settings_.max_depth && size >= settings_.min_breakable_size;
    if (pb.breakable) {
      Breakable child;
      child.lazy_mesh = piece.mesh;
      child.material = parent.prepared->material;
      child.fracture = parent.fracture;
      child.frame = frame;
      child.depth = parent.depth + 1;
      child.friction = parent.friction;
      child.group = group;
      child.restitution = parent.restitution;
      bodies_[id] = std::move(child);
    }
    event.pieces.push_back(pb);
  }
  event.ms.world = detail::lap_ms(tp);
  event.ms.parts = parts_ms_;
  event.ms.total = detail::elapsed_ms(t0);
  event.result = std::make_shared<const FractureResult<double>>(std::move(r));
  report_.events.push_back(std::move(event));
}

#endif  // FRACTURE_SYSTEM_DEFINITIONS

}  // namespace fracture
